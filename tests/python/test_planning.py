"""plan_predictable / plan_legible / plan_deceptive (thesis §6.1-6.2, §8.2) from Python."""
import numpy as np
import pytest

import legible as lg

GOALS = [[0.4, 1.0], [-0.4, 1.0]]
START = [0.0, 0.0]


def test_legible_bends_away_and_beats_predictable():
    robot = lg.PointRobot(2)
    pred = lg.plan_predictable(robot, START, GOALS, 0, n_waypoints=60)
    beta = 1.3 * pred.scores["cost"]
    res = lg.plan_legible(robot, START, GOALS, 0, trust_region=beta, n_waypoints=60)
    assert res.success and res.trajectory.shape == (60, 2)
    s = np.linspace(0, 1, 60)
    assert (res.trajectory[:, 0] - 0.4 * s).max() > 0.03  # toward +x, away from the other goal
    assert res.scores["legibility"] > pred.scores["legibility"] + 0.02
    assert res.scores["predictability"] < pred.scores["predictability"]
    assert res.scores["cost"] <= beta * (1 + 1e-9)
    assert 0 < res.scores["confident_time"] < pred.scores["confident_time"]
    hist = np.asarray(res.cost_history["legibility"])
    assert hist[-1] < hist[0]


def test_trust_region_sweep_and_infeasible_beta():
    robot = lg.PointRobot(2)
    c_pred = lg.Observer(GOALS).cost(lg.straight_line(START, GOALS[0], 60))
    last = -1.0
    for b in (0, 10, 20, 40, 80, 160, 320):
        res = lg.plan_legible(robot, START, GOALS, 0, trust_region=c_pred * (1 + b / 100), n_waypoints=60)
        assert res.scores["cost"] <= c_pred * (1 + b / 100) * (1 + 1e-9)
        assert res.scores["legibility"] >= last - 1e-4
        last = res.scores["legibility"]
    res = lg.plan_legible(robot, START, GOALS, 0, trust_region=0.5 * c_pred, n_waypoints=60)
    assert res.status == "trust_region_infeasible" and not res.success
    np.testing.assert_allclose(res.trajectory, lg.straight_line(START, GOALS[0], 60), atol=1e-6)


def test_deceptive_strategies_order_p_actual():
    robot = lg.PointRobot(2)
    beta = 2.0 * 0.58
    p = {s: lg.plan_deceptive(robot, START, GOALS, 0, strategy=s, trust_region=beta, n_waypoints=60)
         .scores["mean_p_goal"] for s in ("decoy", "switching", "ambiguity")}
    assert p["decoy"] < p["switching"] and p["decoy"] < p["ambiguity"]


def test_wam_end_effector_observer():
    wam = lg.wam7()
    start = np.array([0, -0.5, 0, 2.0, 0, 0.5, 0.0])
    bottles = [[0.659, 0.278, 0.125], [0.659, -0.278, 0.125]]
    pred = lg.plan_predictable(wam, start, bottles, 0, n_waypoints=40, space="end_effector")
    np.testing.assert_allclose(wam.fk(pred.trajectory[-1])[:3, 3], bottles[0], atol=1e-4)  # IK goal
    res = lg.plan_legible(wam, start, bottles, 0, trust_region=1.5 * pred.scores["cost"], n_waypoints=40,
                          space="end_effector", initial=pred.trajectory)
    assert res.success
    assert res.scores["legibility"] > pred.scores["legibility"]


def test_scene_keeps_legible_motion_collision_free():
    scene = lg.Scene()
    scene.add_box(size=(0.1, 1.2, 1.0), position=(0.75, 0.5, 0.0))
    res = lg.plan_legible(lg.PointRobot(2), START, GOALS, 0, scene=scene, trust_region=0.75, n_waypoints=60)
    assert res.collision_free
    assert res.trajectory[:, 0].max() < 0.65 + 1e-6


def test_multi_start_is_deterministic_and_not_worse():
    robot = lg.PointRobot(2)
    goals = GOALS + [[0.1, 1.2]]
    one = lg.plan_legible(robot, START, goals, 0, trust_region=0.9, n_waypoints=40)
    many = lg.plan_legible(robot, START, goals, 0, trust_region=0.9, n_waypoints=40, multi_start=3, seed=1)
    again = lg.plan_legible(robot, START, goals, 0, trust_region=0.9, n_waypoints=40, multi_start=3, seed=1)
    assert many.scores["legibility"] >= one.scores["legibility"] - 1e-9
    np.testing.assert_array_equal(many.trajectory, again.trajectory)


@pytest.mark.parametrize("kwargs, needle", [
    (dict(goal_index=2), "goal_index"),
    (dict(goals=[]), "goals"),
    (dict(trust_region=-1.0), "trust_region"),
    (dict(space="retina"), "space"),
    (dict(goals=[[0.4, 1.0, 0.0], [-0.4, 1.0, 0.0]]), "goal"),
    (dict(weighting=np.ones(7)), "weighting"),
])
def test_bad_input(kwargs, needle):
    args = dict(robot=lg.PointRobot(2), start=START, goals=GOALS, goal_index=0, n_waypoints=30)
    args.update(kwargs)
    with pytest.raises(ValueError, match=needle):
        lg.plan_legible(**args)
    with pytest.raises(ValueError, match="strategy"):
        lg.plan_deceptive(lg.PointRobot(2), START, GOALS, 0, strategy="bluff")
