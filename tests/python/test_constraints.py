"""Constraints and goal sets from Python (thesis §4.2): objects from numpy, chomp(goal_set=,
constraints=), goal-set solutions inside their region (FK) and collision-free (FCL), bad input."""

import numpy as np
import pytest

import legible as lg

START = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])


@pytest.fixture(scope="module")
def wam():
    return lg.robots.wam7()


def test_objects_from_numpy(wam):
    region = lg.GoalRegion(np.eye(4), np.zeros((6, 2)))
    assert not region.empty
    assert region.contains(np.eye(4))
    bounds = np.array([[-0.1, 0.1]] * 3 + [[-np.pi, np.pi]] * 3)
    assert lg.GoalRegion(lg.pose_matrix((0.5, 0, 0.5)), bounds).contains(lg.pose_matrix((0.55, 0.05, 0.45)))
    c = lg.OrientationConstraint(wam, tip_axis=(0, 0, 1), world_axis=(0, 0, 1))
    traj = np.tile(START, (10, 1))
    assert c.size(10, 7) == 2 * 8
    assert c.value(traj).shape == (16,)
    assert c.jacobian(traj).shape == (16, 8 * 7)
    assert "orientation" in repr(c)
    lg.PlaneConstraint(wam, point=np.zeros(3), normal=[0, 0, 1])
    lg.LineConstraint(wam, point=[0, 0, 0.5], direction=(1, 0, 0), link="wam_link7")
    rel = lg.RelativeTransformConstraint.relative_at(wam, "wam_link3", "wam_hand", START)
    assert rel.shape == (4, 4)
    lg.RelativeTransformConstraint(wam, "wam_link3", "wam_hand", rel)
    lg.joint_limit_constraint(wam)
    lg.ConfigurationGoalConstraint.linear(np.eye(7)[:2], [0.1, 0.2])


def test_jacobian_matches_finite_differences(wam):
    rng = np.random.default_rng(0)
    traj = START + 0.3 * rng.standard_normal((6, 7))
    for c in [lg.OrientationConstraint(wam, (1, 0, 0), (0, 1, 1)),
              lg.PlaneConstraint(wam, (0.4, 0, 0.6), (0, 1, 1), tip_offset=(0, 0, 0.1))]:
        B = c.jacobian(traj)
        h = 1e-6
        for col in range(B.shape[1]):
            i, j = 1 + col // 7, col % 7
            tp, tm = traj.copy(), traj.copy()
            tp[i, j] += h
            tm[i, j] -= h
            fd = (c.value(tp) - c.value(tm)) / (2 * h)
            assert np.allclose(B[:, col], fd, atol=1e-6)


def test_chomp_goal_set_ends_in_region_and_is_collision_free(wam):
    start = np.array([-0.6, 0.3, 0.0, 1.8, 0.0, 0.0, 0.0])
    scene = lg.Scene()
    scene.add_box(size=(0.3, 0.3, 0.02), position=(0.55, 0.3, 0.37))  # table under the bottle
    scene.add_box(size=(0.05, 0.05, 0.25), position=(0.55, 0.15, 0.5))  # clutter
    region = lg.grasp_circle((0.55, 0.3, 0.5), 0.1)
    res = lg.chomp(wam, scene, start, goal_set=region, n_waypoints=40)
    assert res.success and res.collision_free
    assert region.contains(wam.fk(res.trajectory[-1]), 1e-6)
    assert res.constraint_violation < 1e-6
    checker = lg.CollisionChecker(wam, scene)
    assert not any(checker.in_collision(q) for q in res.trajectory)
    lower, upper = wam.joint_limits
    assert np.all(res.trajectory >= lower - 1e-9) and np.all(res.trajectory <= upper + 1e-9)


def test_goal_set_lowers_cost_from_the_same_start(wam):
    # §4.2.4: starting from the straight line to one goal of the set, the goal-set version ends
    # with a lower (or equal) smoothness cost than planning to that fixed goal.
    region = lg.grasp_circle((0.5, -0.3, 0.45), 0.1)
    goal = lg.GoalRegionConstraint(wam, region).ik(np.array([-1.2, 0.8, 0, 1.2, 0, 0.6, 0]))
    assert goal is not None
    fixed = lg.chomp(wam, None, START, goal, n_waypoints=30)
    free = lg.chomp(wam, None, START, goal, n_waypoints=30, goal_set=region)
    assert free.success
    assert free.scores["smoothness"] < fixed.scores["smoothness"] - 1e-6


def test_chomp_with_upright_path_constraint(wam):
    c0 = lg.GoalRegionConstraint(wam, lg.grasp_circle((0.55, 0.0, 0.5), 0.0))
    q0 = c0.ik(START)
    assert q0 is not None
    R = wam.fk(q0)[:3, :3]
    tip_axis = R.T @ np.array([0.0, 0.0, 1.0])  # the hand axis that is vertical at the start
    upright = lg.OrientationConstraint(wam, tip_axis=tip_axis, world_axis=(0, 0, 1))
    goal = lg.GoalRegionConstraint(wam, lg.grasp_circle((0.35, 0.3, 0.6), 0.0)).ik(q0)
    assert goal is not None
    res = lg.chomp(wam, None, q0, goal, n_waypoints=40, constraints=[upright], max_iterations=100)
    assert res.constraint_violation < 1e-6
    for q in res.trajectory:
        assert np.dot(wam.fk(q)[:3, :3] @ tip_axis, (0, 0, 1)) > 1 - 1e-6


def test_projection_rules_agree_on_goal_constraints():
    rng = np.random.default_rng(3)
    traj = rng.standard_normal((20, 3))
    grad = rng.standard_normal((20, 3))
    metric = lg.Metric.velocity(19, True)
    goal = lg.ConfigurationGoalConstraint.linear([[1.0, 1.0, 0.0]], [0.5])
    a = lg.KktProjectionStep([goal], free_goal=True).step(traj, grad, metric, 2.0, free_goal=True)
    b = lg.GoalSetStep([goal]).step(traj, grad, metric, 2.0)
    assert np.allclose(a, b, atol=1e-9)
    assert abs((traj + a)[-1, 0] + (traj + a)[-1, 1] - 0.5) < 1e-9


def test_python_goal_manifold(wam):
    # |q| = 1 on the last waypoint of a 2-D point robot, from a Python function.
    robot = lg.PointRobot(2)
    circle = lg.ConfigurationGoalConstraint(
        lambda q: (np.array([q @ q - 1.0]), 2.0 * q[None, :]), k=1, dof=2)
    res = lg.chomp(robot, None, np.array([0.0, 0.0]), np.array([2.0, 0.5]), n_waypoints=20,
                   goal_set=circle)
    assert abs(np.linalg.norm(res.trajectory[-1]) - 1.0) < 1e-6


def test_bad_input(wam):
    with pytest.raises(ValueError):
        lg.GoalRegion(np.eye(4), np.zeros((5, 2)))
    with pytest.raises(ValueError):
        lg.GoalRegion(np.eye(3), np.zeros((6, 2)))
    with pytest.raises(ValueError):
        lg.GoalRegion(np.eye(4), np.full((6, 2), np.nan))
    with pytest.raises(lg.ModelError):
        lg.OrientationConstraint(wam, link="no_such_link")
    with pytest.raises(ValueError):
        lg.OrientationConstraint(wam, tip_axis=(0, 0))
    # A constraint built for another robot.
    other = lg.robots.wam7()
    c = lg.OrientationConstraint(other)
    with pytest.raises(ValueError, match="built for robot"):
        lg.chomp(wam, None, START, START + 0.1, n_waypoints=10, constraints=[c])
    # Wrong dof.
    point = lg.PointRobot(3)
    with pytest.raises(ValueError):
        lg.chomp(point, None, np.zeros(3), np.ones(3), n_waypoints=10,
                 constraints=[lg.joint_limit_constraint(wam)])
    # More equality rows than free variables: 3 rows per waypoint on a 2-D robot.
    plane_robot = lg.PointRobot(2)
    too_many = lg.LinearConstraint(np.eye(3 * 8, 2 * 8), np.zeros(3 * 8))
    with pytest.raises(ValueError, match="free variables"):
        lg.chomp(plane_robot, None, np.zeros(2), np.ones(2), n_waypoints=10, constraints=[too_many])
    # Empty and unreachable regions are statuses, not exceptions.
    empty_bounds = np.zeros((6, 2))
    empty_bounds[0] = (0.1, -0.1)
    res = lg.chomp(wam, None, START, goal_set=lg.GoalRegion(np.eye(4), empty_bounds), n_waypoints=10)
    assert res.status == "goal_unreachable" and not res.success
    far = lg.grasp_circle((5.0, 0.0, 0.5), 0.1)
    res = lg.chomp(wam, None, START, goal_set=far, n_waypoints=10)
    assert res.status == "goal_unreachable" and not res.success
    with pytest.raises(ValueError):
        lg.chomp(wam, None, START, goal_set=[], n_waypoints=10)


def test_contradictory_constraints_give_status(wam):
    robot = lg.PointRobot(2)
    G = np.zeros((2, 2 * 8))
    G[0, 2 * 3] = G[1, 2 * 3] = 1.0
    bad = lg.LinearConstraint(G, [0.2, 0.8])
    res = lg.chomp(robot, None, np.zeros(2), np.ones(2), n_waypoints=10, constraints=[bad])
    assert res.status == "constraints_infeasible" and not res.success
    assert np.all(np.isfinite(res.trajectory))


def test_bimanual_box_keeps_the_relative_transform():
    # Two WAMs on a torso lift a box (§4.2.5): the right hand's pose in the left hand's frame
    # stays fixed at every waypoint while the left hand ends in a region 15 cm higher.
    robot = lg.robots.dual_wam()
    q0 = np.array([0.3, 0.8, 0, 1.6, 0, 0.4, 0, -0.3, 0.8, 0, 1.6, 0, 0.4, 0.0])
    rel = lg.RelativeTransformConstraint.relative_at(robot, "left_wam_hand", "right_wam_hand", q0)
    hold = lg.RelativeTransformConstraint(robot, "left_wam_hand", "right_wam_hand", rel)
    lift = lg.box_region(robot.link_pose(q0, "left_wam_hand")[:3, 3] + (0, 0, 0.15), (0.02, 0.02, 0.02))
    goal = lg.GoalRegionConstraint(robot, lift, link="left_wam_hand")
    res = lg.chomp(robot, None, q0, q0, n_waypoints=30, goal_set=goal, constraints=[hold])
    assert res.success and res.constraint_violation < 1e-6
    assert lift.contains(robot.link_pose(res.trajectory[-1], "left_wam_hand"), 1e-6)
    for q in res.trajectory:
        now = lg.RelativeTransformConstraint.relative_at(robot, "left_wam_hand", "right_wam_hand", q)
        assert np.abs(now - rel).max() < 1e-6


def test_endpoint_off_the_path_constraint_is_a_status(wam):
    tilted = START.copy()
    upright = lg.OrientationConstraint(wam, tip_axis=wam.fk(START)[:3, :3].T @ [0, 0, 1])
    tilted[5] += 0.5
    res = lg.chomp(wam, None, START, tilted, n_waypoints=10, constraints=[upright])
    assert res.status == "constraints_infeasible" and not res.success


# ---------------------------------------------------------------- finite goal sets (§4.2.3)
LINE_GOALS = np.column_stack([np.full(21, 2.0), np.linspace(-1.0, 1.0, 21)])


def _member_distance(q, goals):
    return float(np.min(np.linalg.norm(np.asarray(goals) - q, axis=1)))


def test_discrete_goal_set_object_from_numpy(wam):
    s = lg.discrete_goal_set(wam, np.tile(START, (3, 1)).tolist())
    assert isinstance(s, lg.DiscreteGoalSet) and isinstance(s, lg.Constraint)
    assert len(s) == 3 and s.dof == 7 and s.goals.shape == (3, 7) and s.goals.flags.c_contiguous
    assert s.nearest(START + 0.1) == 0 and abs(s.distance(START)) < 1e-15
    assert "DiscreteGoalSet(k=3, dof=7)" in repr(s)
    assert lg.discrete_goal_set(wam, START).goals.shape == (1, 7)
    # Outside a step the constraint is the offset to the nearest member (violation = distance).
    traj = np.tile(START, (5, 1))
    traj[-1] += 0.2
    assert np.isclose(s.violation(traj, free_goal=True), 0.2)


def test_discrete_goal_set_moves_to_a_cheaper_goal():
    # From the straight line to (2, 1) the endpoint walks down the listed goals towards (2, 0):
    # every step puts it on the member nearest the end of the unconstrained step.
    robot = lg.PointRobot(2)
    start = np.zeros(2)
    fixed = lg.chomp(robot, None, start, LINE_GOALS[-1], n_waypoints=30)
    ends = []
    for projection in ("kkt", "goal_set"):
        res = lg.chomp(robot, None, start, LINE_GOALS[-1], n_waypoints=30, goal_set=LINE_GOALS,
                       projection=projection)
        assert res.success and res.constraint_violation < 1e-12
        assert _member_distance(res.trajectory[-1], LINE_GOALS) < 1e-12
        # Smoothness alone moves the trial endpoint 1/eta (eta = 10) of the way to the start;
        # the walk stops once that is under half the 0.1 spacing: at y = 0.5.
        assert abs(res.trajectory[-1, 1] - 0.5) < 1e-9
        assert res.scores["smoothness"] < fixed.scores["smoothness"]
        ends.append(res.trajectory)
    assert np.allclose(ends[0], ends[1], atol=1e-6)
    # goal=None starts from the member nearest the start: (2, 0), already the cheapest.
    res = lg.chomp(robot, None, start, n_waypoints=30, goal_set=LINE_GOALS)
    assert np.allclose(res.trajectory[-1], (2.0, 0.0), atol=1e-12)


def test_one_listed_goal_equals_fixed_goal_chomp():
    robot = lg.PointRobot(2)
    scene = lg.Scene()
    scene.add_sphere(0.2, (1.0, 0.08, 0.0))
    goal = np.array([2.0, 0.0])
    opts = dict(n_waypoints=40, max_iterations=50, relative_tolerance=0.0)
    fixed = lg.chomp(robot, scene, np.zeros(2), goal, **opts)
    assert fixed.success
    for projection in ("kkt", "goal_set"):
        res = lg.chomp(robot, scene, np.zeros(2), goal, goal_set=[goal], projection=projection, **opts)
        assert res.iterations == fixed.iterations
        assert np.abs(res.trajectory - fixed.trajectory).max() < 1e-8


def test_wam_discrete_grasps_in_clutter(wam):
    start = np.array([-0.6, 0.3, 0.0, 1.8, 0.0, 0.0, 0.0])
    scene = lg.Scene()
    scene.add_box(size=(0.3, 0.3, 0.02), position=(0.55, 0.3, 0.37))
    scene.add_box(size=(0.05, 0.05, 0.25), position=(0.55, 0.15, 0.5))
    checker = lg.CollisionChecker(wam, scene)
    circle = lg.grasp_circle((0.55, 0.3, 0.5), 0.1)
    goals, seed = [], start
    for yaw in np.linspace(-np.pi, np.pi, 64, endpoint=False):  # fine enough to walk along
        bounds = np.zeros((6, 2))
        bounds[5] = yaw
        q = lg.GoalRegionConstraint(wam, lg.GoalRegion(circle.pose, bounds, circle.offset)).ik(seed)
        if q is not None and not checker.in_collision(q):
            goals.append(q)
            seed = q
    goals = np.array(goals)
    assert len(goals) >= 4
    far = int(np.argmax(np.linalg.norm(goals - start, axis=1)))
    weight = lg.ChompOptions().obstacle_weight
    total = lambda r: r.scores["smoothness"] + weight * r.scores.get("obstacle", 0.0)
    fixed = lg.chomp(wam, scene, start, goals[far], n_waypoints=40)
    res = lg.chomp(wam, scene, start, goals[far], n_waypoints=40, goal_set=goals)
    assert res.success and res.collision_free
    assert _member_distance(res.trajectory[-1], goals) < 1e-9
    assert np.linalg.norm(res.trajectory[-1] - goals[far]) > 1e-3
    assert not any(checker.in_collision(q) for q in res.trajectory)
    if fixed.success:
        assert total(res) < total(fixed)


def test_discrete_goal_set_with_upright_path_constraint(wam):
    side = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    ik = lambda p, seed: lg.GoalRegionConstraint(wam, lg.GoalRegion(lg.pose_matrix(p, side), np.zeros((6, 2)))).ik(seed)
    q0 = ik((0.6, -0.1, 0.45), np.array([0, 0.9, 0, 1.6, 0, -0.9, 0.0]))
    goals, seed = [], q0
    for y in (0.15, 0.21, 0.27, 0.33):
        q = ik((0.35, y, 0.5), seed)
        if q is not None:
            goals.append(q)
            seed = q
    assert len(goals) >= 3
    upright = lg.OrientationConstraint(wam, tip_axis=(-1, 0, 0), world_axis=(0, 0, 1))
    res = lg.chomp(wam, None, q0, goals[-1], n_waypoints=40, goal_set=np.array(goals), constraints=[upright])
    assert res.success and res.constraint_violation < 1e-6
    assert _member_distance(res.trajectory[-1], goals) < 1e-9
    assert np.abs(upright.value(res.trajectory)).max() < 1e-6
    for q in res.trajectory:
        assert np.dot(wam.fk(q)[:3, :3] @ (-1, 0, 0), (0, 0, 1)) > 1 - 1e-6
    # A listed goal that breaks the path constraint can never be reached: a status.
    tilted = np.array(goals)
    tilted[0, 5] += 0.5
    res = lg.chomp(wam, None, q0, goals[-1], n_waypoints=20, goal_set=tilted, constraints=[upright])
    assert res.status == "constraints_infeasible" and "goal_set[0]" in res.message


def test_discrete_goal_set_bad_input(wam):
    with pytest.raises(ValueError, match="goal_set"):
        lg.chomp(wam, None, START, goal_set=np.zeros((0, 7)), n_waypoints=10)
    with pytest.raises(ValueError, match=r"goal_set.*7"):
        lg.chomp(wam, None, START, goal_set=np.zeros((3, 2)), n_waypoints=10)
    bad = np.tile(START, (2, 1))
    bad[1, 3] = np.nan
    with pytest.raises(ValueError, match="goal_set"):
        lg.chomp(wam, None, START, goal_set=bad, n_waypoints=10)
    with pytest.raises(ValueError, match="goal_set"):
        lg.DiscreteGoalSet(np.zeros((0, 7)))
    with pytest.raises(ValueError, match="goal_set"):
        lg.discrete_goal_set(wam, [["a"] * 7])
    with pytest.raises(ValueError):
        lg.chomp(lg.PointRobot(3), None, np.zeros(3), goal_set=lg.DiscreteGoalSet(np.zeros((2, 7))),
                 n_waypoints=10)
