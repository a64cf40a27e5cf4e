"""CHOMP-based pipelines (legible.pipelines): verified success, time limits, determinism.

A built-in WAM problem that needs no data (grasp_in_clutter_hard test problem 7, where CHOMP
from the straight line ends in collision) always runs; MotionBenchMaker problems run when
`make bench-data` has fetched them and are skipped with the data folder's message otherwise.
"""

import numpy as np
import pytest

import legible as lg
from legible import pipelines

ALL = pipelines.pipeline_methods()
JOINT_GOAL = [m for m in ALL if m != "goal_set"]
#: A generous bound on a call's planning time over its budget (a loaded 2-core machine: the
#: last CHOMP iteration, the RRT's final check and the goal-set IK run past the clock).
SLACK_S = 1.5


@pytest.fixture(scope="module")
def wam_problem():
    return lg.scenes.grasp_in_clutter_hard(split="test")[7]


def _independent_check(problem, result, free_goal=False):
    xi = result.trajectory
    assert xi.shape == (50, problem.robot.dof)
    np.testing.assert_array_equal(xi[0], problem.start)
    if free_goal:
        T, G = problem.robot.fk(xi[-1]), problem.robot.fk(problem.goal)
        assert np.linalg.norm(T[:3, 3] - G[:3, 3]) <= 1e-3
    else:
        np.testing.assert_array_equal(xi[-1], problem.goal)
    lower, upper = problem.robot.joint_limits
    assert np.all(xi >= lower - 1e-9) and np.all(xi <= upper + 1e-9)
    report = lg.CollisionChecker(problem.robot, problem.scene).check_path(xi, 0.002)
    assert report["collision_free"], report


def test_the_builtin_problem_needs_more_than_one_chomp_run(wam_problem):
    p = wam_problem
    line = lg.straight_line(p.start, p.goal, 50)
    assert not lg.CollisionChecker(p.robot, p.scene).check_path(line, 0.01)["collision_free"]
    r = pipelines.solve(p.robot, p.scene, p.start, p.goal, method="chomp", time_limit=2.0)
    assert r.status == "failed" and not r.success and r.source == ""
    assert r.trajectory.shape == (50, 7)  # the last CHOMP iterate, reported as failed


@pytest.mark.parametrize("method", ALL)
def test_each_method_success_is_collision_free_and_within_its_budget(wam_problem, method):
    p = wam_problem
    budget = 1.0
    r = pipelines.solve(p.robot, p.scene, p.start, p.goal, method=method, time_limit=budget, seed=0)
    assert r.method == method and r.success == (r.status == "solved")
    assert r.time_to_solution_s <= budget + SLACK_S or not r.success
    assert r.time_s - r.timings["verify_s"] <= budget + SLACK_S
    assert sum(r.timings.values()) <= r.time_s + 1e-6
    if method != "chomp":  # every wrapper solves the problem the single run cannot
        assert r.success, r.message
    if r.success:
        _independent_check(p, r, free_goal=method == "goal_set")
        assert r.source in ("chomp", "rrt")
        assert r.quality["path_length"] > 0 and r.quality["ee_smoothness"] > 0
    else:
        assert r.quality == {}


@pytest.mark.parametrize("method", ["restarts", "hmc", "goal_set", "portfolio"])
def test_a_seed_gives_the_same_result(wam_problem, method):
    p = wam_problem
    a, b = (pipelines.solve(p.robot, p.scene, p.start, p.goal, method=method, time_limit=10.0, seed=3,
                            max_attempts=4) for _ in range(2))
    assert a.status == b.status and a.attempts == b.attempts and a.source == b.source
    np.testing.assert_array_equal(a.trajectory, b.trajectory)


def test_rrt_init_solves_what_rrt_connect_solves_and_chomp_smooths_it(wam_problem):
    p = wam_problem
    r = pipelines.solve(p.robot, p.scene, p.start, p.goal, method="rrt_init", time_limit=2.0, seed=1)
    rrt = lg.plan_functional(p.robot, p.scene, p.start, p.goal, time_limit=2.0, seed=1, n_waypoints=50)
    assert r.rrt_result is not None and bool(r.rrt_result.success) == bool(rrt.success) == r.success
    assert r.rrt_verified
    if r.source == "chomp":  # a smoothed path: not the RRT's, with fewer corners
        assert not np.array_equal(r.trajectory, r.rrt_result.trajectory)
        assert r.quality["acceleration"] < r.rrt_quality["acceleration"]
    else:
        np.testing.assert_array_equal(r.trajectory, r.rrt_result.trajectory)


def test_verification_refuses_a_colliding_or_wrong_path(wam_problem):
    p = wam_problem
    line = lg.straight_line(p.start, p.goal, 50)
    assert not pipelines.verify_trajectory(p.robot, p.scene, p.start, p.goal, line)
    assert pipelines.verify_trajectory(p.robot, None, p.start, p.goal, line)  # no obstacles
    wrong_end = line.copy()
    wrong_end[-1] += 0.01
    assert not pipelines.verify_trajectory(p.robot, None, p.start, p.goal, wrong_end)
    outside = line.copy()
    outside[5, 0] = p.robot.joint_limits[1][0] + 0.1
    assert not pipelines.verify_trajectory(p.robot, None, p.start, p.goal, outside)
    nan = line.copy()
    nan[3, 2] = np.nan
    assert not pipelines.verify_trajectory(p.robot, None, p.start, p.goal, nan)


def test_ik_goal_set_members_share_the_goal_tip_pose(wam_problem):
    p = wam_problem
    members = pipelines.ik_goal_set(p.robot, p.scene, p.goal, p.start, k=4, seed=0)
    assert 1 <= len(members) <= 4
    assert any(np.array_equal(m, p.goal) for m in members)
    checker = lg.CollisionChecker(p.robot, p.scene)
    G = p.robot.fk(p.goal)
    for m in members:
        assert not checker.in_collision(m)
        np.testing.assert_allclose(p.robot.fk(m), G, atol=1e-5)
    d = np.linalg.norm(members - p.start, axis=1)
    assert np.all(np.diff(d) >= 0)  # nearest the start first


def test_perturbations_vanish_at_the_ends_and_reach_their_peak():
    rng = np.random.default_rng(0)
    for f in (pipelines.smooth_perturbation, pipelines.momentum_kick):
        v = f(rng, 40, 7, 0.7)
        assert v.shape == (40, 7)
        np.testing.assert_array_equal(v[[0, -1]], 0.0)
        assert np.isclose(np.abs(v).max(), 0.7)
    # The HMC velocity A^-1 p with p ~ N(0, A) is a Brownian bridge per joint: rougher than the
    # restart offset A^-1 z (its integral), measured by the mean squared second difference.
    rough = np.mean([np.mean(np.diff(pipelines.momentum_kick(rng, 60, 1, 1.0), 2, axis=0) ** 2) for _ in range(50)])
    smooth = np.mean([np.mean(np.diff(pipelines.smooth_perturbation(rng, 60, 1, 1.0), 2, axis=0) ** 2)
                      for _ in range(50)])
    assert rough > 10 * smooth


def test_momentum_kick_has_the_covariance_of_the_metric_inverse():
    # Without the peak scaling the kick is v = A^-1 K^T z with A = c K^T K (c = 1/dt), whose
    # covariance is A^-1 K^T K A^-1 = A^-1 / c: the sample covariance is proportional to A^-1.
    n_free, rng = 6, np.random.default_rng(2)
    metric = lg.Metric.velocity(n_free)
    A = metric.dense()
    samples = []
    for _ in range(20000):
        z = rng.standard_normal((n_free + 1, 1))
        samples.append(np.asarray(metric.solve(z[:-1] - z[1:]))[:, 0])
    cov = np.cov(np.array(samples).T)
    target = np.linalg.inv(A)
    target *= np.trace(cov) / np.trace(target)  # A = K^T K / dt: the scale does not matter here
    np.testing.assert_allclose(cov, target, atol=0.05 * np.abs(target).max())


def test_trajectory_quality_of_a_constant_speed_line():
    robot = lg.robots.wam7()
    start, goal = np.zeros(7), np.full(7, 0.3)
    line = lg.straight_line(start, goal, 21)
    q = pipelines.trajectory_quality(robot, line)
    L = np.linalg.norm(goal - start)
    assert np.isclose(q["path_length"], L)
    assert np.isclose(q["smoothness"], 0.5 * L ** 2)  # C = L^2 / 2 at constant speed (Eq. 3.7)
    assert q["acceleration"] < 1e-20
    tip = np.array([robot.fk(x)[:3, 3] for x in line])
    assert np.isclose(q["ee_smoothness"], 0.5 * 20 * np.sum(np.diff(tip, axis=0) ** 2))


def test_bad_input_is_rejected_and_collisions_are_statuses(wam_problem):
    p = wam_problem
    with pytest.raises(lg.InvalidArgumentError, match="method"):
        pipelines.solve(p.robot, p.scene, p.start, p.goal, method="magic")
    with pytest.raises(lg.InvalidArgumentError, match="time_limit"):
        pipelines.solve(p.robot, p.scene, p.start, p.goal, time_limit=0.0)
    with pytest.raises(lg.InvalidArgumentError, match="max_attempts"):
        pipelines.solve(p.robot, p.scene, p.start, p.goal, max_attempts=0)
    with pytest.raises(lg.InvalidArgumentError, match="perturbation"):
        pipelines.solve(p.robot, p.scene, p.start, p.goal, perturbation=(1.0, 0.5))
    with pytest.raises(lg.InvalidArgumentError, match="goal"):
        pipelines.solve(p.robot, p.scene, p.start, p.goal[:3])
    with pytest.raises(TypeError):
        pipelines.solve("robot", p.scene, p.start, p.goal)
    scene = lg.Scene()
    tip = p.robot.fk(p.start)[:3, 3]
    scene.add_sphere(radius=0.1, position=tuple(tip))
    r = pipelines.solve(p.robot, scene, p.start, p.goal, method="hmc", time_limit=0.5)
    assert r.status == "start_in_collision" and not r.success and r.attempts == 0


# ----------------------------------------------------------------------------- MotionBenchMaker
MBM = [("bookshelf_small", 5), ("cage", 25), ("table_under_pick", 40)]


@pytest.fixture(scope="module")
def mbm_problems():
    try:
        lg.motion_bench_maker.motion_bench_maker_dir()
    except lg.FileError as e:
        pytest.skip(str(e))
    return [lg.scenes.motion_bench_maker(robot="panda", scenario=s, index=i) for s, i in MBM]


@pytest.mark.parametrize("method", ["restarts", "hmc", "rrt_init", "portfolio"])
def test_mbm_success_is_verified_and_budgets_hold(mbm_problems, method):
    solved = 0
    for p in mbm_problems:
        r = pipelines.solve(p.robot, p.scene, p.start, p.goal, method=method, time_limit=1.0, seed=0)
        assert r.time_s - r.timings["verify_s"] <= 1.0 + SLACK_S
        if r.success:
            solved += 1
            _independent_check(p, r)
    if method in ("rrt_init", "portfolio"):
        assert solved >= 2  # RRT-Connect solves these three problems within 1 s


@pytest.mark.parametrize("method", ALL)
def test_every_method_on_the_point_robot_of_fig_4_15(method):
    p, _ = lg.scenes.two_basins()
    r = pipelines.solve(p.robot, p.scene, p.start, p.goal, method=method, time_limit=1.0, seed=0)
    assert r.success, r.message
    assert pipelines.verify_trajectory(p.robot, p.scene, p.start, p.goal, r.trajectory, 0.001)


@pytest.mark.parametrize("method", ALL)
def test_a_tiny_budget_stops_every_method_early_with_an_honest_status(wam_problem, method):
    p = wam_problem
    r = pipelines.solve(p.robot, p.scene, p.start, p.goal, method=method, time_limit=0.02, seed=0)
    assert r.time_s - r.timings["verify_s"] <= 0.02 + SLACK_S
    assert r.status in ("solved", "failed", "verification_failed")
    if r.success:
        _independent_check(p, r, free_goal=method == "goal_set")
    else:
        assert r.quality == {} and r.source == ""
