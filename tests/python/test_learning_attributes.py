"""Trajectory attributes (Eq. 4.21) and the attribute-to-trajectory map of §4.3.1."""

import numpy as np
import pytest

import legible as lg
from legible import learning as L


def test_no_waypoint_attribute_gives_the_straight_line():
    xi = L.attributes_to_trajectory([0, 0], [1, 2], [], n_waypoints=11)
    np.testing.assert_allclose(xi, lg.straight_line([0, 0], [1, 2], 11))


def test_one_constraint_gives_two_segments_through_the_nearest_feasible_via_point():
    # Fig. 4.17: one constraint on the mid-point gives two straight segments. From (-1, 0) to
    # (1, 0) with y(0.5) <= -0.35 the energy-optimal via point is (0, -0.35).
    xi = L.attributes_to_trajectory([-1, 0], [1, 0], [L.below(0.5, -0.35, axis=1, dof=2)], n_waypoints=21)
    np.testing.assert_allclose(xi[10], [0.0, -0.35], atol=1e-6)
    np.testing.assert_allclose(xi[5], [-0.5, -0.175], atol=1e-6)
    # An inactive attribute changes nothing.
    xi2 = L.attributes_to_trajectory([-1, 0], [1, 0], [L.below(0.5, 0.2, axis=1, dof=2)], n_waypoints=21)
    np.testing.assert_allclose(xi2, lg.straight_line([-1, 0], [1, 0], 21), atol=1e-8)


def test_two_attributes_and_a_goal_attribute():
    # "above X and then to the left of Y": two constraints on two waypoints, goal chosen.
    attrs = [L.above(0.3, 0.5, axis=1, dof=2), L.left_of(0.7, 0.8, axis=0, dof=2), L.GoalAttribute([1.0, 0.0])]
    xi = L.attributes_to_trajectory([0, 0], None, attrs, n_waypoints=11)
    assert xi[3, 1] >= 0.5 - 1e-7 and xi[7, 0] >= 0.8 - 1e-7
    np.testing.assert_allclose(xi[-1], [1.0, 0.0])
    # Optimality: the energy is no larger than at any nearby feasible perturbation of the via points.
    def energy(t):
        return 0.5 * np.sum(np.diff(t, axis=0) ** 2) * (len(t) - 1)
    base = energy(xi)
    rng = np.random.default_rng(0)
    for _ in range(20):
        p = xi.copy()
        p[1:-1] += 0.01 * rng.normal(size=p[1:-1].shape)
        if p[3, 1] >= 0.5 and p[7, 0] >= 0.8:
            assert energy(p) >= base - 1e-9


def test_attributes_pick_the_basin_of_the_two_basins_world():
    # Fig. 4.15: predicting one bit (pass right/below vs left/above the obstacle) decides the
    # basin CHOMP converges to; the right one is cheaper.
    problem, _ = lg.scenes.two_basins()
    costs = {}
    for side, attr in (("left", L.above(0.5, 0.4, axis=1, dof=2)), ("right", L.below(0.5, -0.4, axis=1, dof=2))):
        init = L.attributes_to_trajectory(problem.start, problem.goal, [attr], n_waypoints=50)
        r = lg.chomp(problem.robot, problem.scene, problem.start, problem.goal, init=init)
        assert r.success
        costs[side] = (np.sign(r.trajectory[25, 1]), r.scores["smoothness"] + 10 * r.scores["obstacle"])
    assert costs["left"][0] > 0 and costs["right"][0] < 0
    assert costs["right"][1] < costs["left"][1]


def test_bad_attributes_get_typed_errors():
    with pytest.raises(lg.InvalidArgumentError, match="infeasible"):
        L.attributes_to_trajectory([0, 0], [1, 0], [L.above(0.5, 1.0, 1, 2), L.below(0.5, 0.0, 1, 2)])
    with pytest.raises(lg.InvalidArgumentError, match=r"\(0, 1\)"):
        L.WaypointAttribute(1.0, [[1.0, 0.0]], [0.0])
    with pytest.raises(lg.InvalidArgumentError, match="columns"):
        L.attributes_to_trajectory([0, 0], [1, 0], [L.WaypointAttribute(0.5, [[1.0, 0.0, 0.0]], [0.0])])
    with pytest.raises(lg.InvalidArgumentError, match="goal is required"):
        L.attributes_to_trajectory([0, 0], None, [])
