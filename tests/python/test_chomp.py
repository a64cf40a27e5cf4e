"""legible.chomp, ChompOptions, Result and Metric from Python (thesis §4.1)."""

import threading

import numpy as np
import pytest

import legible as lg
from legible import _core


def wam():
    return lg.robots.wam7() if hasattr(lg.robots, "wam7") else _core.wam7()


def scene_with_box():
    scene = lg.Scene()
    scene.add_box(size=(0.2, 0.2, 0.3), position=(0.7, 0.0, 0.15), name="box")
    return scene


WAM_START = np.array([-1.2, 0.7, 0.0, 1.3, 0.0, 0.4, 0.0])
WAM_GOAL = np.array([1.2, 0.7, 0.0, 1.3, 0.0, 0.4, 0.0])


def test_lemma1_one_unit_step_returns_the_straight_line():
    robot = wam()
    line = lg.straight_line(WAM_START, WAM_GOAL, 40)
    init = line.copy()
    init[1:-1] += 0.2 * np.sin(np.linspace(0, np.pi, 40))[1:-1, None]
    res = lg.chomp(robot, None, WAM_START, WAM_GOAL, init=init, eta=1.0, max_iterations=1)
    assert res.iterations == 1
    np.testing.assert_allclose(res.trajectory, line, atol=1e-10)
    assert res.trajectory.flags["C_CONTIGUOUS"] and res.trajectory.shape == (40, 7)
    # C of the straight line is 1/2 |goal - start|^2 exactly (Eq. 4.7 discretisation).
    assert res.cost_history["smoothness"][-1] == pytest.approx(0.5 * np.sum((WAM_GOAL - WAM_START) ** 2))


def test_result_fields_and_repr():
    res = lg.chomp(wam(), None, WAM_START, WAM_GOAL, n_waypoints=30)
    assert res.success and res.collision_free
    assert res.status in ("converged", "iteration_limit")
    assert str(res.plan_status) == res.status
    assert isinstance(res.cost_history["total"], np.ndarray)
    assert len(res.cost_history["total"]) == res.iterations + 1
    assert res.path_length == pytest.approx(np.linalg.norm(WAM_GOAL - WAM_START))
    assert res.time_to_first_feasible is not None and res.time_to_first_feasible <= res.time_s
    assert "Result(status=" in repr(res)


def test_wam_box_collision_free_and_bit_identical():
    robot, scene = wam(), scene_with_box()
    checker = lg.CollisionChecker(robot, scene)
    a = lg.chomp(robot, scene, WAM_START, WAM_GOAL, n_waypoints=60)
    b = lg.chomp(robot, scene, WAM_START, WAM_GOAL, n_waypoints=60)
    assert a.success, a.message
    assert not any(checker.in_collision(q) for q in np.linspace(a.trajectory[:-1], a.trajectory[1:], 5).reshape(-1, 7))
    assert a.min_clearance > 0
    assert np.array_equal(a.trajectory, b.trajectory)
    assert set(a.cost_history) == {"smoothness", "obstacle", "total"}


def test_two_basins_of_figure_4_15():
    problem, inits = lg.scenes.two_basins()
    results = {side: lg.chomp(problem.robot, problem.scene, problem.start, problem.goal, init=xi,
                              epsilon=0.15)
               for side, xi in inits.items()}
    assert all(r.success for r in results.values())
    mid = len(inits["left"]) // 2
    assert results["left"].trajectory[mid, 1] > 0.3 and results["right"].trajectory[mid, 1] < -0.3
    assert results["left"].cost_history["total"][-1] > 1.05 * results["right"].cost_history["total"][-1]


def test_options_defaults_overrides_and_errors():
    opts = lg.ChompOptions(eta=5.0, max_iterations=10)
    assert opts.eta == 5.0 and opts.max_iterations == 10 and opts.epsilon == 0.05
    assert "eta" in lg.ChompOptions.__doc__ and "obstacle_weight" in lg.ChompOptions.__doc__
    with pytest.raises(TypeError):
        lg.ChompOptions(not_an_option=1)
    with pytest.raises(ValueError, match="eta"):
        lg.chomp(wam(), None, WAM_START, WAM_GOAL, eta=-1.0)
    res = lg.chomp(wam(), None, WAM_START, WAM_GOAL, options=opts, max_iterations=3)
    assert res.iterations <= 3 and opts.max_iterations == 10  # overrides do not leak


@pytest.mark.parametrize("kwargs, match", [
    (dict(start=np.zeros(6)), "start"),
    (dict(goal=[0.0] * 7 + [1.0]), "goal"),
    (dict(start=[np.nan] + [0.0] * 6), "start"),
    (dict(n_waypoints=2), "n_waypoints"),
    (dict(goal=[5.0] + [0.0] * 6), "goal"),
    (dict(start=[0.0, 3.0] + [0.0] * 5), "start"),
    (dict(init=np.zeros((10, 3))), "init"),
])
def test_bad_input_raises_value_error_naming_the_argument(kwargs, match):
    args = dict(start=WAM_START, goal=WAM_GOAL)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        lg.chomp(wam(), None, args.pop("start"), args.pop("goal"), **args)


def test_start_in_collision_is_a_status():
    robot = _core.point_robot(2, 0.05, 10.0)
    scene = lg.Scene()
    scene.add_sphere(radius=0.2, position=(-1.0, 0.0, 0.0))
    res = lg.chomp(robot, scene, [-1.0, 0.0], [1.0, 0.0], n_waypoints=10)
    assert res.status == "start_in_collision" and not res.success


def test_metric_binding_matches_dense():
    m = lg.Metric.velocity(20)
    a = m.dense()
    b = np.random.default_rng(0).normal(size=(20, 3))
    np.testing.assert_allclose(m.solve(b), np.linalg.solve(a, b), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(m.multiply(b), a @ b, rtol=1e-12)
    assert m.squared_norm(b) == pytest.approx(np.sum(b * (a @ b)))
    s = m + 0.1 * lg.Metric.acceleration(20)
    assert s.bandwidth == 2 and "Metric(size=20" in repr(s)
    w = m.with_joint_weights([1.0, 2.0, 3.0])
    np.testing.assert_allclose(w.solve(b), np.linalg.solve(a, b) / [1.0, 2.0, 3.0], rtol=1e-9)
    r = m.reweighted(np.linspace(1, 2, m.differencing_rows))
    assert r.size == 20
    bands = np.vstack([np.full(5, 1.0), np.full(5, 2.0)])
    with pytest.raises(ValueError):
        lg.Metric.from_bands(bands)  # not SPD
    with pytest.raises(ValueError):
        m.solve(np.zeros((3, 3)))


def test_gil_is_released_during_solves():
    robot, scene = wam(), scene_with_box()
    results = []
    threads = [threading.Thread(target=lambda: results.append(
        lg.chomp(robot, scene, WAM_START, WAM_GOAL, n_waypoints=60))) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 2 and np.array_equal(results[0].trajectory, results[1].trajectory)


def test_planar_arm_bends_around_an_obstacle():
    # The tip sweeps through a disc just beyond its reach; CHOMP folds the wrist past it.
    # alpha balances rad^2 of smoothness against metres of swept arc; this arm needs 30.
    robot = _core.planar_arm([0.5, 0.4, 0.3], 0.03)
    scene = lg.Scene()
    scene.add_sphere(radius=0.08, position=(1.25, 0.05, 0.0))
    start, goal = np.array([0.0, 0.9, 0.6]), np.array([0.0, -0.9, -0.6])
    checker = lg.CollisionChecker(robot, scene)
    assert any(checker.in_collision(q) for q in lg.straight_line(start, goal, 50))
    res = lg.chomp(robot, scene, start, goal, n_waypoints=50, obstacle_weight=30.0)
    assert res.success, res.message
    assert res.min_clearance > 0 and res.path_length > np.linalg.norm(goal - start)


def test_infeasible_result_reports_no_first_feasible_time():
    robot = _core.point_robot(2, 0.05, 10.0)
    scene = lg.Scene()
    scene.add_sphere(radius=0.3, position=(0.0, 0.0, 0.0))
    res = lg.chomp(robot, scene, [-1.0, 0.0], [1.0, 0.0], n_waypoints=30, max_iterations=1)
    assert not res.success and res.time_to_first_feasible is None
    assert res.time_to_first_feasible_s == -1
    assert res.min_clearance < 0


def test_stationary_colliding_iterate_is_stalled_not_converged():
    # With a tiny obstacle weight the straight line through the sphere's centre is (nearly) a
    # stationary point of U that collides and no collision-free iterate is ever found: the
    # stationarity test passes, but that is a stuck solve, not a converged one.
    robot = _core.point_robot(2, 0.05, 10.0)
    scene = lg.Scene()
    scene.add_sphere(radius=0.3, position=(0.0, 0.0, 0.0))
    res = lg.chomp(robot, scene, [-1.0, 0.0], [1.0, 0.0], n_waypoints=30, obstacle_weight=1e-3)
    assert res.stationarity <= res.stationarity_tolerance
    assert not res.success and not res.collision_free
    assert res.status == "stalled", res.message
    assert "no collision-free iterate" in res.message and "0.000000" not in res.message
