"""Per-iteration callbacks and verbose logging of CHOMP (legible.chomp(callback=, verbose=),
the observer planners, ChompOptions::on_iteration)."""

import logging

import numpy as np
import pytest

import legible as lg

START = np.array([-1.2, 0.7, 0.0, 1.3, 0.0, 0.4, 0.0])
GOAL = np.array([1.2, 0.7, 0.0, 1.3, 0.0, 0.4, 0.0])
GOALS_2D = np.array([[0.4, 1.0], [-0.4, 1.0]])


def box_scene():
    scene = lg.Scene()
    scene.add_box(size=(0.2, 0.2, 0.3), position=(0.7, 0.0, 0.15), name="box")
    return scene


@pytest.mark.parametrize("scene, step_control", [(None, "safeguarded"), (None, "fixed"), ("box", "safeguarded")])
def test_callback_sees_every_accepted_iteration(scene, step_control):
    robot = lg.robots.wam7()
    init = lg.straight_line(START, GOAL, 30)
    init[1:-1] += 0.3 * np.sin(np.linspace(0, np.pi, 30))[1:-1, None]  # far from the optimum
    seen = []
    res = lg.chomp(robot, box_scene() if scene else None, START, GOAL, init=init, step_control=step_control,
                   max_iterations=40, callback=seen.append)
    assert res.iterations > 0
    assert len(seen) == res.iterations
    assert [i.iteration for i in seen] == list(range(1, res.iterations + 1))
    total = res.cost_history["total"]
    np.testing.assert_array_equal([i.cost for i in seen], total[1:])  # row 0 = the initial trajectory
    for name, values in res.cost_history.items():
        if name != "total":
            np.testing.assert_array_equal([i.terms[name] for i in seen], values[1:])
    assert all(i.eta >= 10.0 and i.stationarity > 0 and i.attempt == 0 for i in seen)
    if step_control == "fixed":
        assert all(i.eta == 10.0 and i.rejected_trials == 0 for i in seen)


def test_returning_false_stops_with_status_stopped():
    robot, scene = lg.robots.wam7(), box_scene()
    full = lg.chomp(robot, scene, START, GOAL, n_waypoints=40)
    assert full.iterations > 5
    calls = []

    def stop_at_3(info):
        calls.append(info.iteration)
        return info.iteration < 3

    res = lg.chomp(robot, scene, START, GOAL, n_waypoints=40, restarts=2, callback=stop_at_3)
    assert res.status == "stopped" and res.plan_status == lg.PlanStatus.STOPPED
    assert res.iterations == 3 and calls == [1, 2, 3]  # no restart after a stop
    assert "stopped by the iteration observer" in res.message
    # success is exactly whether the returned trajectory is collision-free (FCL re-check).
    checker = lg.CollisionChecker(robot, scene)
    path = np.linspace(res.trajectory[:-1], res.trajectory[1:], 10).reshape(-1, 7)
    assert res.success == res.collision_free == (not any(checker.in_collision(q) for q in path))
    # The straight line through the box collides: stopping at once returns it, unsuccessful.
    res0 = lg.chomp(robot, scene, START, GOAL, n_waypoints=40, callback=lambda info: False)
    assert res0.status == "stopped" and res0.iterations == 1
    # None and truthy returns never stop.
    res1 = lg.chomp(robot, scene, START, GOAL, n_waypoints=40, callback=lambda info: None)
    assert res1.status == full.status and res1.iterations == full.iterations
    np.testing.assert_array_equal(res1.trajectory, full.trajectory)


def test_callback_exception_propagates_as_itself():
    class Boom(RuntimeError):
        pass

    def cb(info):
        if info.iteration == 2:
            raise Boom("from the callback")

    init = lg.straight_line(START, GOAL, 30)
    init[1:-1] += 0.3 * np.sin(np.linspace(0, np.pi, 30))[1:-1, None]
    with pytest.raises(Boom, match="from the callback"):
        lg.chomp(lg.robots.wam7(), None, START, GOAL, init=init, callback=cb)
    # The interpreter and the solver are fine afterwards.
    assert lg.chomp(lg.robots.wam7(), None, START, GOAL, n_waypoints=20).success


@pytest.mark.parametrize("bad", [3, "print", [1]])
def test_bad_callback_type_is_a_type_error(bad):
    with pytest.raises(TypeError, match="callback"):
        lg.chomp(lg.robots.wam7(), None, START, GOAL, n_waypoints=20, callback=bad)
    with pytest.raises(TypeError, match="callback"):
        lg.plan_legible(lg.PointRobot(2), [0, 0], GOALS_2D, 0, callback=bad)
    with pytest.raises(TypeError, match="callback"):
        lg.ChompOptions()._set_on_iteration(bad)


def test_verbose_emits_one_debug_record_per_iteration(caplog):
    init = lg.straight_line(START, GOAL, 30)
    init[1:-1] += 0.3 * np.sin(np.linspace(0, np.pi, 30))[1:-1, None]
    level = lg.log.logger.level
    res = lg.chomp(lg.robots.wam7(), None, START, GOAL, init=init, max_iterations=15, verbose=True)
    records = [r for r in caplog.records if r.name == "legible" and r.levelno == logging.DEBUG
               and r.getMessage().startswith("chomp iteration")]
    assert len(records) == res.iterations > 0
    assert f"U={res.cost_history['total'][1]:.6g}" in records[0].getMessage()
    assert lg.log.logger.level == level  # restored after the call
    caplog.clear()
    lg.chomp(lg.robots.wam7(), None, START, GOAL, init=init, max_iterations=15)
    assert not [r for r in caplog.records if r.levelno == logging.DEBUG]  # silent without verbose


def test_observer_planners_take_callback_and_verbose(caplog):
    robot = lg.PointRobot(2)
    seen = []
    res = lg.plan_legible(robot, [0, 0], GOALS_2D, 0, n_waypoints=30, callback=seen.append)
    assert len(seen) == res.iterations > 0
    np.testing.assert_array_equal([i.cost for i in seen], res.cost_history["total"][1:])
    stopped = lg.plan_legible(robot, [0, 0], GOALS_2D, 0, n_waypoints=30, multi_start=2,
                              callback=lambda info: info.iteration < 2)
    assert stopped.status == "stopped" and stopped.iterations == 2
    pred_seen = []
    pred = lg.plan_predictable(robot, [0, 0], GOALS_2D, 0, n_waypoints=30, callback=pred_seen.append)
    assert len(pred_seen) == pred.iterations
    dec = lg.plan_deceptive(robot, [0, 0], GOALS_2D, 0, n_waypoints=30, verbose=True)
    assert len([r for r in caplog.records if r.getMessage().startswith("plan_decoy iteration")]) == dec.iterations


def test_constrained_and_goal_set_paths_call_back_too():
    robot = lg.robots.wam7()
    init = lg.straight_line(START, GOAL, 20)
    init[1:-1] += 0.3 * np.sin(np.linspace(0, np.pi, 20))[1:-1, None]
    # START and GOAL differ by a base yaw, which keeps the hand's angle to the world z axis.
    tip_axis = robot.fk(START)[:3, :3].T @ np.array([0.0, 0.0, 1.0])
    upright = lg.OrientationConstraint(robot, tip_axis=tip_axis, world_axis=(0, 0, 1))
    for kwargs in (dict(goal=GOAL, goal_set=[GOAL + 0.2, GOAL - 0.2]),
                   dict(goal=GOAL, init=init, constraints=[upright])):
        seen = []
        res = lg.chomp(robot, None, START, n_waypoints=20, max_iterations=30, callback=seen.append, **kwargs)
        assert len(seen) == res.iterations > 0, res.message
        assert all(isinstance(i, lg.IterationInfo) for i in seen)
        np.testing.assert_array_equal([i.cost for i in seen], res.cost_history["total"][1:])
