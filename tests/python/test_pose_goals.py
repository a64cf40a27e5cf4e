"""Tip poses (4x4) and GoalRegions as the goal of chomp, plan_functional and plan_* (legible.goals)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import legible as lg


def _pose_error(robot, q, target):
    T = robot.fk(q)
    position = np.linalg.norm(T[:3, 3] - target[:3, 3])
    angle = Rotation.from_matrix(target[:3, :3].T @ T[:3, :3]).magnitude()
    return position, angle


# The box bounds of pose_goal, 1e-4 m per axis and 1e-3 rad per roll-pitch-yaw angle, bound the
# position error by sqrt(3) 1e-4 m and the rotation angle by the sum of the three, 3e-3 rad
# (plus a constraint slack of 1e-6 per bound, the projection's tolerance).
POS_TOL, ANGLE_TOL = np.sqrt(3) * (1e-4 + 1e-6), 3e-3 + 3e-6


@pytest.fixture(scope="module")
def grasp():
    return lg.scenes.grasp_in_clutter(split="test", levels=("low",))[0]


def test_chomp_reaches_a_pose_goal_with_its_orientation(grasp):
    robot = grasp.robot
    target = robot.fk(grasp.goal)
    res = lg.chomp(robot, grasp.scene, grasp.start, target, n_waypoints=40)
    assert res.success and res.collision_free
    position, angle = _pose_error(robot, res.trajectory[-1], target)
    assert position <= POS_TOL and angle <= ANGLE_TOL
    # The same as giving the region as a goal set, starting from region_configuration's goal.
    q0 = lg.goals.region_configuration(robot, target, grasp.start, grasp.scene)
    same = lg.chomp(robot, grasp.scene, grasp.start, q0, goal_set=lg.pose_goal(target), n_waypoints=40)
    np.testing.assert_array_equal(res.trajectory, same.trajectory)
    with pytest.raises(ValueError, match="not both"):
        lg.chomp(robot, grasp.scene, grasp.start, target, goal_set=lg.pose_goal(target))


def test_plan_functional_reaches_a_pose_goal(grasp):
    robot = grasp.robot
    target = robot.fk(grasp.goal)
    res = lg.plan_functional(robot, grasp.scene, grasp.start, target, time_limit=2.0, seed=1)
    assert res.success
    position, angle = _pose_error(robot, res.trajectory[-1], target)
    assert position <= POS_TOL and angle <= ANGLE_TOL
    assert lg.CollisionChecker(robot, grasp.scene).check_path(res.trajectory, 0.01) is not False


def test_mbm_panda_pose_goal(tmp_path):
    try:
        p = lg.scenes.motion_bench_maker(robot="panda", scenario="bookshelf_small", index=1)
    except lg.FileError as e:
        pytest.skip(str(e))
    # One IK from the start alone does not reach this shelf pose; the seeded restarts do.
    target = p.robot.fk(p.goal)
    # With the safeguarded step's second-order correction this takes ~33 iterations (the fixed
    # step 32; ~270 without the correction), well inside the default cap.
    res = lg.chomp(p.robot, p.scene, p.start, target)
    assert res.success and res.status == "converged"
    assert res.iterations <= 60
    position, angle = _pose_error(p.robot, res.trajectory[-1], target)
    assert position <= POS_TOL and angle <= ANGLE_TOL


def test_looser_tolerances_and_goal_regions():
    robot = lg.robots.wam7()
    q = np.array([0.3, 0.9, 0.1, 1.5, 0.2, 0.4, 0.1])
    target = robot.fk(q)
    loose = lg.pose_goal(target, position_tolerance=0.01, orientation_tolerance=0.1)
    res = lg.chomp(robot, None, np.zeros(7), loose, n_waypoints=30)
    assert res.success
    position, angle = _pose_error(robot, res.trajectory[-1], target)
    assert position <= np.sqrt(3) * 0.01 + 1e-9 and angle <= 0.3 + 1e-9
    with pytest.raises(ValueError, match="position_tolerance"):
        lg.pose_goal(target, position_tolerance=-1.0)


def test_planar_arm_pose_goal_any_robot():
    arm = lg.PlanarArm([0.5, 0.4, 0.3])
    target = arm.fk(np.array([0.4, -0.7, 0.9]))
    res = lg.chomp(arm, None, np.zeros(3), target, n_waypoints=30)
    assert res.success
    position, angle = _pose_error(arm, res.trajectory[-1], target)
    assert position <= POS_TOL and angle <= ANGLE_TOL


def test_unreachable_pose_is_a_status_or_a_planning_error():
    robot = lg.robots.wam7()
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.0]
    res = lg.chomp(robot, None, np.zeros(7), far, n_waypoints=20)
    assert not res.success and res.status == "goal_unreachable"
    res = lg.plan_functional(robot, None, np.zeros(7), far, time_limit=0.5)
    assert not res.success
    with pytest.raises(lg.PlanningError, match="no collision-free IK solution"):
        lg.goals.region_configuration(robot, far, np.zeros(7), attempts=2)


def test_region_configuration_avoids_collisions_and_stays_near_start(grasp):
    robot = grasp.robot
    target = robot.fk(grasp.goal)
    q = lg.goals.region_configuration(robot, target, grasp.start, grasp.scene, seed=3)
    assert not lg.CollisionChecker(robot, grasp.scene).in_collision(q)
    position, angle = _pose_error(robot, q, target)
    assert position <= POS_TOL and angle <= ANGLE_TOL


def test_observer_planners_take_pose_goals(grasp):
    robot = grasp.robot
    targets = [robot.fk(grasp.goal), robot.fk(grasp.start + np.array([0.4, 0.0, 0.0, -0.3, 0.0, 0.0, 0.0]))]
    for space in ("configuration", "end_effector"):
        res = lg.plan_predictable(robot, grasp.start, targets, 0, scene=grasp.scene, n_waypoints=30, space=space)
        position, angle = _pose_error(robot, res.trajectory[-1], targets[0])
        # The observer may watch positions only, but the goal configuration keeps the orientation.
        assert position <= POS_TOL and angle <= ANGLE_TOL
    leg = lg.plan_legible(robot, grasp.start, targets, 0, scene=grasp.scene, n_waypoints=30, space="end_effector")
    assert _pose_error(robot, leg.trajectory[-1], targets[0])[1] <= ANGLE_TOL
    with pytest.raises(ValueError, match="all poses"):
        lg.plan_predictable(robot, grasp.start, [targets[0], grasp.goal], 0)


def test_four_dof_square_arrays_stay_goal_sets():
    arm = lg.PlanarArm([0.4, 0.3, 0.3, 0.2])
    goals = np.array([[0.5, 0.2, 0.1, 0.0], [0.4, 0.3, -0.1, 0.2], [-0.5, 0.2, 0.1, 0.0], [0.6, -0.2, 0.1, 0.3]])
    res = lg.plan_functional(arm, None, np.zeros(4), goals, time_limit=1.0)
    assert res.success and any(np.allclose(res.trajectory[-1], g) for g in goals)
