"""legible.Observer from Python: inference (Eqs. 3.11-3.18), scores, gradients, bad input."""
import numpy as np
import pytest

import legible as lg

GOALS = [[0.4, 1.0], [-0.4, 1.0]]


def bumpy(n=30, seed=0, goal=(0.4, 1.0)):
    rng = np.random.default_rng(seed)
    s = np.linspace(0, 1, n)[:, None]
    return s * np.asarray(goal) + np.sin(np.pi * s) * rng.normal(scale=0.2, size=2)


def test_probabilities_sum_to_one_and_start_at_prior():
    obs = lg.Observer(GOALS, prior=[1, 3])
    p = obs.goal_probabilities(bumpy())
    assert p.shape == (30, 2) and p.flags.c_contiguous
    np.testing.assert_allclose(p.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(p[0], [0.25, 0.75], atol=1e-12)
    np.testing.assert_allclose(p[-1], [1.0, 0.0], atol=1e-12)  # t = 1: the reached goal
    np.testing.assert_allclose(np.exp(obs.log_goal_probabilities(bumpy())), p, atol=1e-12)


def test_one_goal_and_extreme_scales():
    assert np.all(lg.Observer([[1.0, 1.0]]).goal_probabilities(bumpy()) == 1.0)
    for scale in (1e3, 1e-3):
        obs = lg.Observer(np.asarray(GOALS) * scale)
        xi = bumpy(goal=np.asarray(GOALS[0]) * scale) * 1.0
        p = obs.goal_probabilities(xi)
        assert np.all(np.isfinite(p))
        assert np.all(np.isfinite(obs.legibility_gradient(xi, 0)))


def test_scores_match_their_definitions():
    obs = lg.Observer(GOALS)
    line = lg.straight_line([0, 0], GOALS[0], 50)
    assert obs.cost(line) == pytest.approx(0.5 * (0.4 ** 2 + 1.0))  # Eq. 3.7 of a straight line
    assert obs.predictability(line) == pytest.approx(np.exp(-obs.cost(line)))  # Eq. 3.9
    f = 1 - np.linspace(0, 1, 50)
    p = obs.goal_probabilities(line)[:, 0]
    assert obs.legibility(line, 0) == pytest.approx(np.sum(f * p) / np.sum(f))  # Eq. 3.19
    assert obs.legibility(line, 0, weighting=np.ones(50)) == pytest.approx(p.mean())
    assert obs.value_function([0.0, 0.5], 0, 0.5) == pytest.approx((0.16 + 0.25) / (2 * 0.5))
    t = obs.first_confident_time(line, 0)
    assert obs.goal_probabilities(line)[round(t * 49), 0] > 0.8


def fd(f, x, h=1e-6):
    g = np.zeros_like(x)
    for idx in np.ndindex(x.shape):
        xp, xm = x.copy(), x.copy()
        xp[idx] += h
        xm[idx] -= h
        g[idx] = (f(xp) - f(xm)) / (2 * h)
    return g


def test_gradients_match_finite_differences():
    obs = lg.Observer(GOALS + [[0.0, 1.3]], weights=[1.0, 2.0])
    xi = bumpy(20, 3)
    g = obs.legibility_gradient(xi, 0)
    num = fd(lambda x: obs.legibility(x, 0), xi)
    assert np.abs(g - num).max() / np.abs(num).max() < 1e-5
    num = fd(obs.cost, xi)
    assert np.abs(obs.cost_gradient(xi) - num).max() / np.abs(num).max() < 1e-5
    for s in ("decoy", "switching", "ambiguity", "max_entropy"):
        num = fd(lambda x: obs.deception(x, 0, s, 1), xi)
        got = obs.deception_gradient(xi, 0, s, 1)
        assert np.abs(got - num).max() / np.abs(num).max() < 1e-5, s


def test_end_effector_and_camera_observers():
    wam = lg.wam7()
    goals = [[0.659, 0.278, 0.125], [0.659, -0.278, 0.125]]
    obs = lg.Observer(goals, space="end_effector", robot=wam)
    q0 = np.array([0, -0.5, 0, 2.0, 0, 0.5, 0.0])
    q1 = np.array([0.4, 0.6, 0, 1.6, 0, 0.4, 0.0])
    xi = lg.straight_line(q0, q1, 20)
    assert obs.goal_probabilities(xi).shape == (20, 2)
    np.testing.assert_allclose(obs.observe(xi)[0], wam.fk(q0)[:3, 3], atol=1e-12)
    cam = lg.Camera.look_at([2.0, 0.5, 1.0], [0.5, 0.0, 0.2])
    view = lg.Observer(goals, space="camera", robot=wam, camera=cam)
    assert view.observed_dim == 2 and "camera" in repr(view)
    num = fd(lambda x: view.legibility(x, 1), xi)
    assert np.abs(view.legibility_gradient(xi, 1) - num).max() / np.abs(num).max() < 1e-5


def test_occluded_waypoints_keep_the_last_visible_belief():
    obs = lg.Observer(GOALS, occluders=[((-5, 0.3), (5, 0.6))])
    xi = lg.straight_line([0, 0], GOALS[0], 51)
    vis = np.asarray(obs.visibility(xi))
    p = obs.goal_probabilities(xi)
    last = np.max(np.nonzero(vis[:20])[0])
    hidden = np.nonzero(~vis)[0]
    assert len(hidden) > 5
    np.testing.assert_array_equal(p[hidden[0]], p[last])


@pytest.mark.parametrize("kwargs, needle", [
    (dict(goals=[]), "goals"),
    (dict(goals=[[1.0, 1.0], [1.0, 1.0]]), "distinct"),
    (dict(goals=[[np.nan, 1.0], [0.0, 1.0]]), "goals"),
    (dict(goals=GOALS, prior=[1.0]), "prior"),
    (dict(goals=GOALS, weights=[1.0, -1.0]), "weights"),
    (dict(goals=GOALS, weighting="cubic"), "weighting"),
    (dict(goals=GOALS, space="retina"), "space"),
    (dict(goals=GOALS, space="end_effector"), "robot"),
])
def test_bad_observer_input(kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        lg.Observer(**kwargs)


def test_bad_call_input():
    obs = lg.Observer(GOALS, weighting=np.ones(5))
    with pytest.raises(ValueError, match="weighting"):
        obs.legibility(bumpy(30), 0)
    obs = lg.Observer(GOALS)
    with pytest.raises(ValueError, match="goal_index"):
        obs.legibility(bumpy(), 2)
    with pytest.raises(ValueError, match="trajectory"):
        obs.goal_probabilities(np.ones((10, 3)))
    with pytest.raises(ValueError, match="trajectory"):
        obs.goal_probabilities(np.full((10, 2), np.nan))
    with pytest.raises(ValueError, match="goals must have shape"):
        lg.Observer([[1.0, 2.0], [0.0, 1.0]], space="end_effector", robot=lg.PointRobot(2))
    assert "Observer(n_goals=2" in repr(obs)
