"""Consistency (thesis §3.1.2, Eq. 3.2) on cases with known answers."""

import numpy as np
import pytest

import legible as lg

M = lg.metrics


def test_a_norm_of_a_moved_straight_line_is_the_move():
    start, goal, delta = np.zeros(3), np.array([1.0, 2.0, -1.0]), np.array([0.01, -0.02, 0.005])
    xi1, xi2 = lg.straight_line(start, goal, 40), lg.straight_line(start, goal + delta, 40)
    assert M.a_norm_distance(xi1, xi2) == pytest.approx(np.linalg.norm(delta), rel=1e-12)
    assert M.a_norm_distance(xi1, xi1 + 0.3) == pytest.approx(0.0, abs=1e-12)  # shape, not offset
    with pytest.raises(ValueError, match="same shape"):
        M.a_norm_distance(xi1, xi1[:-1])


def test_consistency_of_the_straight_line_planner_is_known():
    """The straight line moves by exactly the perturbation (A-norm and max deviation) and its
    length changes by the change of |goal - start|."""
    start, goal = np.zeros(2), np.array([1.0, 1.0])
    problem = M.ConsistencyProblem(lg.PointRobot(2), None, start, goal, n_waypoints=30)
    d = np.array([0.01, 0.0])
    rows = M.consistency(lambda p: lg.straight_line(p.start, p.goal, 30), problem,
                         [M.move_goal(d), M.move_start(d), M.move_goal(0.02, dof=2, seed=4)])
    g = rows[0]
    assert g["a_norm"] == pytest.approx(0.01) and g["max_deviation"] == pytest.approx(0.01)
    assert g["path_length_change"] == pytest.approx(abs(np.hypot(1.01, 1.0) - np.sqrt(2)))
    assert rows[1]["a_norm"] == pytest.approx(0.01)
    assert rows[2]["size"] == pytest.approx(0.02) and rows[2]["a_norm"] == pytest.approx(0.02)
    assert all(r["success"] for r in rows)


def test_chomp_is_consistent_and_obstacles_are_put_back():
    robot = lg.PointRobot(2, radius=0.05)
    scene = lg.Scene()
    scene.add_sphere(0.3, (0.5, 0.05, 0.0), name="ball")
    before = scene.object("ball")["pose"]
    problem = M.ConsistencyProblem(robot, scene, np.array([-0.5, 0.0]), np.array([1.5, 0.0]), n_waypoints=40)
    rows = M.consistency("chomp", problem, [M.move_obstacle("ball", (0.0, 0.01, 0.0)), M.move_goal((0.0, 0.01))])
    np.testing.assert_array_equal(scene.object("ball")["pose"], before)
    for r in rows:
        assert r["success"]
        assert 0 < r["a_norm"] < 0.2  # a small change of the problem, a small change of the path
    with pytest.raises(ValueError, match="no object named"):
        M.consistency("chomp", problem, [M.move_obstacle("box", 0.01)])
    with pytest.raises(ValueError, match="planner"):
        M.consistency("prm", problem, [M.move_goal((0.0, 0.01))])
    with pytest.raises(ValueError, match="goals"):
        M.consistency("legible", problem, [M.move_goal((0.0, 0.01))])
