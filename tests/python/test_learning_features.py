"""The six goal features of thesis §4.3.2 on hand-built scenes where each value is known, their
domain adaptation, and the errors for bad input."""

import dataclasses

import numpy as np
import pytest

import legible as lg
from legible import learning as L


@dataclasses.dataclass
class _Problem:
    robot: object
    scene: object
    start: np.ndarray
    region: object
    target: str = "target"


WALL_FACE, R_POINT, R_TARGET, EPS = 0.425, 0.05, 0.1, 0.1
TARGET = np.array([0.0, 1.0, 0.0])


@pytest.fixture(scope="module")
def corridor():
    """A 3-D point robot (radius 0.05) whose goals lie on the x axis (region x in [-1, 1]); a
    wall's face at x = 0.425 and a target sphere (radius 0.1) at (0, 1, 0) between the start
    (0, 2, 0) and the goals."""
    robot = lg.PointRobot(3, radius=R_POINT)
    scene = lg.Scene()
    scene.add_box(size=(0.1, 1.0, 1.0), position=(WALL_FACE + 0.05, 0.0, 0.0), name="wall")
    scene.add_sphere(radius=R_TARGET, position=TARGET, name="target")
    bounds = np.zeros((6, 2))
    bounds[0] = (-1.0, 1.0)
    return _Problem(robot, scene, np.array([0.0, 2.0, 0.0]), lg.GoalRegion(np.eye(4), bounds))


def _features(problem, goals, **kw):
    opts = dict(n_waypoints=21, target_waypoints=15, radius_steps=5, radius_step=0.1,
                elbow_link="point", epsilon=EPS)
    opts.update(kw)
    return L.goal_features(problem, np.asarray(goals, dtype=float), **opts)


def _eq_4_1(d):
    return np.where(d < 0, -d + EPS / 2, np.where(d <= EPS, (d - EPS) ** 2 / (2 * EPS), 0.0))


def _analytic_cost(p):
    """Eq. 4.1 for the point's sphere from the exact distances to the wall and the target."""
    d_wall = WALL_FACE - p[0]
    d_target = np.linalg.norm(p - TARGET) - R_TARGET
    return float(_eq_4_1(min(d_wall, d_target) - R_POINT))


def test_start_goal_distance_is_the_configuration_space_norm(corridor):
    f = _features(corridor, [[0, 0, 0], [0.2, 0.1, 0.0]])
    np.testing.assert_allclose(f[:, 0], [2.0, np.linalg.norm([0.2, -1.9, 0.0])], rtol=1e-12)


def test_goal_obstacle_cost_is_eq_4_1_at_the_goal(corridor):
    # x = 0.3: the sphere is 0.075 from the wall, inside the 0.1 band; x = 0: outside the band.
    f = _features(corridor, [[0.3, 0, 0], [0, 0, 0], [0.36, 0, 0]])
    np.testing.assert_allclose(f[:, 1], [(0.075 - EPS) ** 2 / (2 * EPS), 0.0, (0.015 - EPS) ** 2 / (2 * EPS)],
                               atol=2e-5)


def test_line_obstacle_cost_integrates_eq_4_1_along_the_straight_line(corridor):
    f = _features(corridor, [[0, 0, 0]])
    t = np.linspace(0, 1, 21)
    line = [(1 - s) * corridor.start for s in t]
    c = np.array([_analytic_cost(p) for p in line])
    expected = (c.sum() - 0.5 * (c[0] + c[-1])) / 20
    assert expected > 0.01
    assert f[0, 2] == pytest.approx(expected, rel=0.02)


def test_goal_radius_counts_free_neighbours_along_the_free_axis(corridor):
    # Steps of 0.1 along x; the point collides with the wall for x > 0.375 and the region ends
    # at |x| = 1; at most 5 per side.
    goals = [[0, 0, 0], [0.2, 0, 0], [0.3, 0, 0], [-0.8, 0, 0], [-0.5, 0, 0]]
    f = _features(corridor, goals)
    np.testing.assert_array_equal(f[:, 3], [3, 1, 0, 2, 5])
    assert _features(corridor, goals, radius_steps=0)[:, 3].tolist() == [0] * 5


def test_elbow_room_is_the_largest_free_sphere_at_the_elbow(corridor):
    f = _features(corridor, [[0, 0, 0], [0.2, 0.3, 0.0], [0.0, 0.8, 0.0]])
    np.testing.assert_allclose(f[:, 4], [WALL_FACE, WALL_FACE - 0.2, 0.1], atol=2e-3)


def test_target_collision_is_the_fraction_of_the_last_m_waypoints_hitting_the_target(corridor):
    # Waypoints y = 2 - 0.1 i; the last 15 are i = 6..20 and i = 9, 10, 11 (y = 1.1, 1.0, 0.9)
    # are closer than 0.15 to the target's centre.
    f = _features(corridor, [[0, 0, 0]])
    assert f[0, 5] == pytest.approx(3 / 15)
    assert _features(corridor, [[0, 0, 0]], target_waypoints=5)[0, 5] == 0.0
    assert _features(corridor, [[0.5, 0.0, 0.0]])[0, 5] < 3 / 15


def test_features_of_a_wam_grasp_situation():
    s = L.grasp_situations("train", levels=("medium",), n_goals=12, limit=1)[0]
    f = L.goal_features(s, s.goals)
    assert f.shape == (len(s.goals), 6) and np.all(np.isfinite(f))
    np.testing.assert_allclose(f[:, 0], np.linalg.norm(s.goals - s.start, axis=1))
    assert np.all(f[:, 1:3] >= 0) and np.all((f[:, 5] >= 0) & (f[:, 5] <= 1))
    assert np.all(f[:, 3] == np.round(f[:, 3])) and np.all(f[:, 3] <= 8)
    # Goals next to each other on the circle see each other: some radius is positive.
    assert f[:, 3].max() >= 1
    assert np.all(f[:, 4] > 0)


def test_domain_adaptation_normalises_per_situation_and_appends_the_means():
    rng = np.random.default_rng(0)
    raw = rng.uniform(0.0, 5.0, size=(7, 6))
    a = L.adapt_features(raw)
    assert a.shape == (7, 8)
    for col in (0, 2):
        assert a[:, col].min() == 0.0 and a[:, col].max() == pytest.approx(1.0)
    np.testing.assert_allclose(a[:, 6], raw[:, 0].mean())
    np.testing.assert_allclose(a[:, 7], raw[:, 2].mean())
    np.testing.assert_array_equal(a[:, [1, 3, 4, 5]], raw[:, [1, 3, 4, 5]])
    # Scaling a situation's distances and line costs changes only the appended means.
    scaled = raw.copy()
    scaled[:, [0, 2]] *= 3.0
    np.testing.assert_allclose(L.adapt_features(scaled)[:, :6], a[:, :6])
    scaler = L.FeatureScaler().fit([raw, scaled])
    z = np.vstack([scaler.transform(raw), scaler.transform(scaled)])
    np.testing.assert_allclose(z.mean(axis=0), 0.0, atol=1e-12)
    assert np.all(np.abs(z.std(axis=0) - 1.0) < 1e-9)


def test_bad_input_gets_typed_errors(corridor):
    with pytest.raises(lg.InvalidArgumentError, match="non-empty"):
        _features(corridor, np.zeros((0, 3)))
    with pytest.raises(lg.InvalidArgumentError, match="3 columns"):
        _features(corridor, np.zeros((2, 4)))
    with pytest.raises(lg.InvalidArgumentError, match="goals"):
        _features(corridor, [[0.0, np.nan, 0.0]])
    with pytest.raises(lg.InvalidArgumentError, match="bottle"):
        L.goal_features(dataclasses.replace(corridor, target="bottle"), [[0.0, 0.0, 0.0]])
    with pytest.raises(lg.ModelError):
        _features(corridor, [[0.0, 0.0, 0.0]], elbow_link="elbow")
    with pytest.raises(lg.InvalidArgumentError, match="target_waypoints"):
        _features(corridor, [[0.0, 0.0, 0.0]], target_waypoints=30)
    with pytest.raises(lg.InvalidArgumentError, match="problem must have"):
        L.goal_features(object(), [[0.0, 0.0, 0.0]])
    with pytest.raises(lg.InvalidArgumentError, match=r"\(n_goals, 6\)"):
        L.adapt_features(np.ones((3, 4)))
