"""Tests of legible.plan_functional, the OMPL baseline (thesis §4.1.4, §7.3.3)."""

import threading
import time

import numpy as np
import pytest

import legible as lg


def maze():
    """Two walls in [-1, 1]^2 that force an S-shaped path (point robot in the plane z = 0)."""
    scene = lg.Scene()
    scene.add_box(size=(0.1, 1.6, 0.5), position=(-0.33, -0.2, 0.0), name="left_wall")
    scene.add_box(size=(0.1, 1.6, 0.5), position=(0.33, 0.2, 0.0), name="right_wall")
    return scene


@pytest.fixture(scope="module")
def point():
    return lg.PointRobot(2, radius=0.05, bound=1.0)


START, GOAL = np.array([-0.8, -0.8]), np.array([0.8, 0.8])


def test_rrt_connect_solves_maze(point):
    scene = maze()
    res = lg.plan_functional(point, scene, START, GOAL, time_limit=2.0, n_waypoints=40)
    assert res.success and res.collision_free, res.message
    assert res.status == "solved"
    traj = res.trajectory
    assert traj.shape == (40, 2) and traj.flags["C_CONTIGUOUS"] and traj.dtype == np.float64
    np.testing.assert_array_equal(traj[0], START)
    np.testing.assert_array_equal(traj[-1], GOAL)
    checker = lg.CollisionChecker(point, scene)
    # Independent re-check of every segment at 1 mm (planner validates at 1 cm).
    for a, b in zip(traj[:-1], traj[1:]):
        for s in np.linspace(0.0, 1.0, int(np.ceil(np.abs(b - a).max() / 1e-3)) + 1):
            assert not checker.in_collision((1 - s) * a + s * b)
    assert res.path_length > np.linalg.norm(GOAL - START) + 0.5  # the walls force a detour
    assert res.collision_checks > 0 and res.us_per_check > 0


def test_same_seed_same_path(point):
    scene = maze()
    a = lg.plan_functional(point, scene, START, GOAL, seed=3, n_waypoints=30)
    b = lg.plan_functional(point, scene, START, GOAL, seed=3, n_waypoints=30)
    c = lg.plan_functional(point, scene, START, GOAL, seed=4, n_waypoints=30)
    np.testing.assert_array_equal(a.trajectory, b.trajectory)
    assert not np.array_equal(a.trajectory, c.trajectory)


def test_goal_set_and_list_goals(point):
    goals = [[0.8, 0.8], [0.8, -0.8]]
    res = lg.plan_functional(point, maze(), START, goals, n_waypoints=20)
    assert res.success
    assert min(np.linalg.norm(res.trajectory[-1] - np.array(g)) for g in goals) < 1e-9


def test_enclosed_goal_is_a_status_within_the_budget(point):
    scene = lg.Scene()
    for size, pos in [((0.5, 0.05, 0.5), (0.7, 0.95, 0)), ((0.5, 0.05, 0.5), (0.7, 0.45, 0)),
                      ((0.05, 0.5, 0.5), (0.45, 0.7, 0)), ((0.05, 0.5, 0.5), (0.95, 0.7, 0))]:
        scene.add_box(size=size, position=pos)
    t0 = time.perf_counter()
    res = lg.plan_functional(point, scene, START, [0.7, 0.7], time_limit=0.2)
    assert time.perf_counter() - t0 < 2.0  # generous bound, not a timing measurement
    assert not res.success
    assert res.trajectory.shape == (0, 2)
    assert res.status == "no_solution"


def test_colliding_endpoints_are_statuses(point):
    scene = maze()
    s = lg.plan_functional(point, scene, [-0.33, 0.0], GOAL)
    g = lg.plan_functional(point, scene, START, [0.33, 0.0])
    assert not s.success and s.status == "start_in_collision"
    assert not g.success and g.status == "goal_in_collision"


def test_bad_input(point):
    scene = maze()
    with pytest.raises(ValueError, match="rrt_connect.*rrt_star|rrt_star.*rrt_connect"):
        lg.plan_functional(point, scene, START, GOAL, planner="rrt_magic")
    for t in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="time_limit"):
            lg.plan_functional(point, scene, START, GOAL, time_limit=t)
    with pytest.raises(ValueError, match="start"):
        lg.plan_functional(point, scene, [2.0, 0.0], GOAL)
    with pytest.raises(ValueError, match="goal"):
        lg.plan_functional(point, scene, START, [0.0, 5.0])
    with pytest.raises(ValueError, match="goal"):
        lg.plan_functional(point, scene, START, [0.0, 0.5, 0.1])
    with pytest.raises(ValueError):
        lg.plan_functional(point, scene, START, np.zeros((2, 2, 2)))
    with pytest.raises(ValueError, match="n_waypoints"):
        lg.plan_functional(point, scene, START, GOAL, n_waypoints=1)
    with pytest.raises(lg.InvalidArgumentError):
        lg.plan_functional(point, scene, START, [np.nan, 0.0])


def test_gil_is_released_during_planning(point):
    """A Python thread keeps running while RRT* spends its whole budget in C++."""
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    thread = threading.Thread(target=tick)
    thread.start()
    try:
        res = lg.plan_functional(point, maze(), START, GOAL, planner="rrt_star", time_limit=0.3)
    finally:
        done.set()
        thread.join()
    assert res.success
    assert len(ticks) > 10


def test_wam_simple_problem():
    robot = lg.robots.wam7()
    scene = lg.Scene()
    scene.add_box(size=(0.1, 0.1, 1.0), position=(0.55, 0.0, 0.5), name="post")
    lo, hi = robot.joint_limits
    start = np.clip([-0.8, 0.9, 0.0, 1.2, 0.0, 0.3, 0.0], lo, hi)
    goal = np.clip([0.8, 0.9, 0.0, 1.2, 0.0, 0.3, 0.0], lo, hi)
    res = lg.plan_functional(robot, scene, start, goal, time_limit=5.0, n_waypoints=60)
    assert res.success and res.collision_free, res.message
    assert res.trajectory.shape == (60, 7)
    checker = lg.CollisionChecker(robot, scene)
    assert not any(checker.in_collision(q) for q in res.trajectory)


def test_planner_names_and_resolution(point):
    names = lg.functional_planners()
    assert {"rrt_connect", "rrt_star"} <= set(names)
    engine = lg.OmplPlanner(point, lg.Scene())
    assert engine.joint_resolution(0.02) == pytest.approx(0.01)
    assert "OmplPlanner" in repr(engine)


def test_select_least_legible_keeps_the_most_misleading_path(point):
    """§7.3.3: of k functional paths, the one with the smallest legibility score is kept."""
    scene = lg.Scene()
    scene.add_box(size=(0.3, 0.6, 0.5), position=(0.0, 0.0, 0.0), name="block")
    start, goals = np.array([-0.8, 0.0]), np.array([[0.8, 0.4], [0.8, -0.4]])
    observer = lg.Observer(goals=goals)
    k = 5
    chosen = lg.plan_functional(point, scene, start, goals[0], seed=10, n_waypoints=40,
                                select_least_legible=k, observer=observer, goal_index=0)
    assert chosen.success
    scores = []
    for seed in range(10, 10 + k):
        res = lg.plan_functional(point, scene, start, goals[0], seed=seed, n_waypoints=40)
        scores.append(observer.legibility(res.trajectory, 0))
    assert chosen.scores["legibility"] == pytest.approx(min(scores))
    assert observer.legibility(chosen.trajectory, 0) == pytest.approx(min(scores))
    assert max(scores) > min(scores)  # the k paths differ: the rule has something to choose
    with pytest.raises(ValueError, match="observer"):
        lg.plan_functional(point, scene, start, goals[0], select_least_legible=3)


def test_goal_region_with_ik():
    """A workspace goal region (grasp circle: yaw free) is reached through IK goal samples."""
    robot = lg.robots.wam7()
    scene = lg.Scene()
    scene.add_box(size=(0.1, 0.1, 1.0), position=(0.55, 0.0, 0.5), name="post")
    start = np.array([-0.8, 0.9, 0.0, 1.2, 0.0, 0.3, 0.0])
    pose = robot.fk(np.array([0.8, 0.9, 0.0, 1.2, 0.0, 0.3, 0.0]))
    bounds = np.zeros((6, 2))
    bounds[2] = (-0.02, 0.02)
    bounds[5] = (-np.pi, np.pi)
    region = lg._core.GoalRegion(pose, bounds)  # exported as lg.GoalRegion by the constraints room
    res = lg.plan_functional(robot, scene, start, region, time_limit=5.0, goal_samples=4)
    assert res.success, res.message
    tip = robot.fk(res.trajectory[-1])
    assert region.contains(tip, 1e-4)
    assert res.scores["goal_samples"] >= 1


@pytest.mark.parametrize("mode", ["auto", "swept", "sampled"])
def test_motion_check_modes_give_paths_free_between_samples(point, mode):
    # Shortcutting (simplify=True) re-checks every shortcut: continuously ("swept", the default
    # for robots of spheres) or at the fine verification step ("sampled"); either way the
    # returned path is free under an independent FCL check at 1 mm.
    scene = maze()
    res = lg.plan_functional(point, scene, START, GOAL, time_limit=2.0, seed=2, simplify=True,
                             motion_check=mode, sweep_step=0.05 if mode == "swept" else None)
    assert res.success, res.message
    assert res.scores["swept_motion_check"] == (0.0 if mode == "sampled" else 1.0)
    fcl = lg.CollisionChecker(point, scene)
    assert fcl.check_path(res.trajectory, resolution=1e-3)["collision_free"]
    if mode != "sampled":
        assert lg.SphereCollisionChecker(point, scene).check_path_swept(res.trajectory)["collision_free"]


def test_motion_check_errors(point):
    wam = lg.robots.wam7()
    q = np.zeros(7)
    with pytest.raises(ValueError, match="motion_check"):
        lg.plan_functional(point, maze(), START, GOAL, motion_check="continuous")
    with pytest.raises(ValueError, match="sweep_step"):
        lg.plan_functional(point, maze(), START, GOAL, sweep_step=-1.0)
    with pytest.raises(ValueError, match="swept"):
        lg.plan_functional(wam, lg.Scene(), q, q + 0.1, motion_check="swept")
    res = lg.plan_functional(wam, lg.Scene(), q, q + 0.1, motion_check="swept", collision_checker="spheres")
    assert res.success and res.scores["swept_motion_check"] == 1.0


def test_direct_motion_first(point):
    # A free straight motion is returned without growing a tree; a blocked one is planned around;
    # the nearest free goal of a goal set wins; direct_first=False always grows a tree.
    empty = lg.Scene()
    direct = lg.plan_functional(point, empty, START, GOAL, n_waypoints=20)
    assert direct.success and direct.scores["direct_motion"] == 1.0
    np.testing.assert_allclose(direct.trajectory, lg.straight_line(START, GOAL, 20), atol=1e-12)
    tree = lg.plan_functional(point, empty, START, GOAL, n_waypoints=20, direct_first=False, simplify=False)
    assert tree.success and tree.scores["direct_motion"] == 0.0
    blocked = lg.plan_functional(point, maze(), START, GOAL, n_waypoints=20)
    assert blocked.success and blocked.scores["direct_motion"] == 0.0
    goals = np.array([[0.8, 0.8], [-0.6, -0.8]])
    nearest = lg.plan_functional(point, empty, START, goals, n_waypoints=20)
    assert nearest.scores["direct_motion"] == 1.0
    np.testing.assert_allclose(nearest.trajectory[-1], goals[1], atol=1e-12)
    # Early returns report which checkers ran, too.
    colliding = lg.plan_functional(point, maze(), START, np.array([0.33, 0.2]))
    assert colliding.status == "goal_in_collision" and "sphere_checker" in colliding.scores
