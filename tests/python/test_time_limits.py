"""Every time-limited planner stops near its limit on a problem it cannot finish, and says so.

Only a hang guard here (elapsed < limit + 2 s, far from any scheduling noise): the overshoot
itself (target 1.1 x limit + 10 ms) is measured by benchmarks/bench_time_limits.py, never by a
timed assertion in a test."""

import time

import numpy as np
import pytest

import legible as lg

LIMIT = 0.05
GUARD = 2.0
NEVER_CONVERGE = dict(max_iterations=10**6, relative_tolerance=0.0, absolute_tolerance=0.0)


@pytest.fixture(scope="module")
def clutter():
    return lg.scenes.grasp_in_clutter(split="test", levels=("high",))[0]


def timed(call):
    t0 = time.perf_counter()
    res = call()
    return res, time.perf_counter() - t0


def test_chomp_stops_at_its_limit_on_a_fine_field(clutter):
    p = clutter
    res, elapsed = timed(lambda: lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=200, epsilon=0.2,
                                          sdf_resolution=0.015, time_limit_s=LIMIT, **NEVER_CONVERGE))
    assert res.status == "time_limit"
    assert elapsed < LIMIT + GUARD


def test_legible_multi_start_shares_one_budget(clutter):
    goals = np.array([[0.55, 0.25, 0.3], [0.55, -0.25, 0.3]])
    obs = lg.Observer(goals, space="end_effector", robot=clutter.robot, weights=[3.0] * 3)
    res, elapsed = timed(lambda: lg.plan_legible(
        clutter.robot, np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0]), goals, 0, scene=clutter.scene, observer=obs,
        n_waypoints=100, multi_start=20, trust_region=1e3, options=dict(NEVER_CONVERGE, time_limit_s=LIMIT)))
    assert res.status in ("time_limit", "trust_region_infeasible")
    # The predictable solve and all 21 starts share options["time_limit_s"] (docs/limits_and_errors.md):
    # the starts the budget had no time for are not run, and the message says so.
    assert elapsed < LIMIT + GUARD
    if res.status == "time_limit":
        assert "starts unrun" in res.message
        assert res.time_s < LIMIT + GUARD


def test_rrt_to_an_enclosed_goal_stops_with_no_solution():
    walls = lg.Scene()
    for size, centre in [((0.5, 0.05, 0.5), (0.7, 0.95, 0)), ((0.5, 0.05, 0.5), (0.7, 0.45, 0)),
                         ((0.05, 0.5, 0.5), (0.45, 0.7, 0)), ((0.05, 0.5, 0.5), (0.95, 0.7, 0))]:
        walls.add_box(size, position=centre)
    robot = lg.PointRobot(2, radius=0.05, bound=1.0)
    res, elapsed = timed(lambda: lg.plan_functional(robot, walls, np.array([-0.8, -0.8]), np.array([0.7, 0.7]),
                                                    time_limit=LIMIT))
    assert res.status == "no_solution" and not res.success
    assert elapsed < LIMIT + GUARD


def test_goal_region_with_many_samples_stops(clutter):
    centre = np.eye(4)
    centre[:3, 3] = [0.55, 0.0, 0.3]
    region = lg.GoalRegion(centre, np.array([[-0.05, 0.05]] * 3 + [[-np.pi, np.pi]] * 3))
    res, elapsed = timed(lambda: lg.plan_functional(clutter.robot, clutter.scene, clutter.start, region,
                                                    goal_samples=10000, time_limit=LIMIT))
    assert res.status in ("time_limit", "solved", "no_solution", "goal_unreachable")
    assert elapsed < LIMIT + GUARD


def test_ik_restarts_stop_at_the_time_limit_with_the_best_so_far():
    wam = lg.robots.wam7()
    res, elapsed = timed(lambda: wam.ik(np.array([3.0, 0.0, 0.0]), restarts=10000, time_limit=LIMIT))
    assert res.time_limit_reached and not res.success
    assert res.attempts < 10001
    wam.check_configuration(res.q)
    assert elapsed < LIMIT + GUARD
    assert wam.ik(np.array([0.5, 0.2, 0.3]), time_limit=5.0).success
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(lg.InvalidArgumentError, match="time_limit"):
            wam.ik(np.array([0.5, 0.2, 0.3]), time_limit=bad)
