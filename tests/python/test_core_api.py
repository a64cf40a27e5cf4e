"""Core API edges: C_W joint weights for chomp (Eq. 5.20), typed errors for bad robots, and an
Observer that stays finite (or raises) for finite but extreme inputs."""

import numpy as np
import pytest

import legible as lg

GOALS = np.array([[0.4, 1.0], [-0.4, 1.0]])


def test_chomp_joint_weights_shape_the_detour():
    robot = lg.PointRobot(2, radius=0.05)
    scene = lg.Scene()
    scene.add_sphere(0.15, (0.53, 0.47, 0.0))
    line = lg.straight_line([0, 0], [1, 1], 40)
    devs = {}
    for w in ((1.0, 30.0), (30.0, 1.0)):
        res = lg.chomp(robot, scene, [0, 0], [1, 1], n_waypoints=40, metric=list(w))
        assert res.success, res.message
        devs[w] = np.abs(res.trajectory - line).max(axis=0)
    # The expensive joint moves less: the detour is taken in the cheap one (Eq. 5.20).
    assert devs[(1.0, 30.0)][0] > devs[(1.0, 30.0)][1]
    assert devs[(30.0, 1.0)][1] > devs[(30.0, 1.0)][0]
    # The prior is the weighted smoothness: for the line 1/2 (w_x + w_y) |1|^2.
    res = lg.chomp(robot, None, [0, 0], [1, 1], n_waypoints=40, metric=[1.0, 30.0], max_iterations=0)
    assert res.cost_history["smoothness"][0] == pytest.approx(15.5, rel=1e-12)


def test_chomp_metric_and_robot_errors():
    robot = lg.PointRobot(2)
    with pytest.raises(ValueError, match="metric"):
        lg.chomp(robot, None, [0, 0], [1, 1], metric=[1.0])
    with pytest.raises(ValueError, match="joint_weights"):
        lg.chomp(robot, None, [0, 0], [1, 1], metric=[1.0, -1.0])
    with pytest.raises(TypeError, match="robot"):
        lg.chomp(None, None, [0, 0], [1, 1])


def test_observer_extreme_finite_inputs_stay_finite_or_raise():
    xi = lg.straight_line([0, 0], GOALS[0], 10)
    p = lg.Observer(GOALS * 1e154).goal_probabilities(xi * 1e154)
    assert np.all(np.isfinite(p))
    obs = lg.Observer(GOALS, prior=[1e308, 1e308])
    assert np.all(np.isfinite(obs.goal_probabilities(xi)))
    assert np.isfinite(obs.legibility(xi, 0))
    with pytest.raises(ValueError):
        lg.Observer(GOALS, weights=[1.8e308, 1.8e308])
    # Finite coordinates whose squared distances overflow raise instead of returning NaN.
    big = lg.Observer(GOALS * 1e200)
    with pytest.raises(ValueError, match="overflows"):
        big.goal_probabilities(xi * 1e200)
    with pytest.raises(ValueError, match="overflows"):
        big.cost(xi * 1e200)
    heavy = lg.Observer(GOALS * 1e150, weights=[1e100, 1e100])
    with pytest.raises(ValueError, match="overflows"):
        heavy.legibility(xi * 1e150, 0)
    with pytest.raises(ValueError, match="prior"):
        lg.Observer(GOALS, prior=[1e308, 1e-20])


def test_chomp_time_budget_includes_the_distance_field():
    # A 6 mm field of the clutter scene takes longer to build than the 10 ms budget: the solve
    # reports time_limit (with the field's build in time_s) instead of overrunning silently.
    p = lg.scenes.grasp_in_clutter(split="test", levels=("high",))[0]
    res = lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=50, sdf_resolution=0.006,
                   time_limit_s=0.01)
    assert res.status == "time_limit"
    assert res.iterations == 0 and res.time_s >= 0.01
