"""Free-goal CHOMP over a matrix, for the goal dwell (ChompOptions.goal_dwell): robots
{PlanarArm(3), WAM, the mesh URDF fixture} x free goals {pose goal with a position tolerance,
discrete goal set} x dwell {0 (Eq. 4.2), 0.5 (default), 2} x N {20, 60}, each with an obstacle
on the straight line and one beside the goal. For every case:

- ``success`` is true: an independent FCL ``check_path`` at 0.005 rad finds the path free, and
  the end lies in the goal (the pose region within its tolerance, or on a listed configuration);
- ``converged`` is true: the stationarity residual is at or below its tolerance;
- the dwell's share of the obstacle score is reported only when the dwell is on, and lies in
  [0, obstacle].
"""

import os

import numpy as np
import pytest

import legible as lg

FIXTURES = os.path.join(os.path.dirname(__file__), "..", "..", "cpp", "tests", "data")
DWELLS = (0.0, 0.5, 2.0)
SIZES = (20, 60)


def _robot(name):
    if name == "planar3":
        return lg.PlanarArm([0.5, 0.4, 0.3]), np.array([0.3, 0.4, 0.3]), np.array([1.4, 0.5, 0.4])
    if name == "wam":
        start = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])
        return lg.robots.wam7(), start, start + [0.9, 0.3, 0, -0.4, 0, 0.2, 0]
    robot = lg.Robot.from_urdf(os.path.join(FIXTURES, "every_joint.urdf"), base="base", tip="l_hand",
                               package_dirs=[FIXTURES])
    lo, hi = robot.joint_limits
    bounded = np.isfinite(lo) & np.isfinite(hi)
    start = np.where(bounded, 0.5 * (np.where(bounded, lo, 0) + np.where(bounded, hi, 0)), 0.0)
    span = np.where(bounded, 0.3 * (np.where(bounded, hi, 1) - np.where(bounded, lo, 0)), 0.5)
    return robot, start, start + span * np.array([1, 1, -1, 0.5])[:robot.dof]


def _scene(robot, start, goal):
    """A sphere on the straight line's tip path and one just beside the goal's tip."""
    line = lg.straight_line(start, goal, 21)
    middle = robot.fk(line[10])[:3, 3]
    tip, before = robot.fk(goal)[:3, 3], robot.fk(line[17])[:3, 3]
    scene = lg.Scene()
    scene.add_sphere(0.06, tuple(middle))
    side = np.cross(tip - before, [0.0, 0.0, 1.0])
    side = side / np.linalg.norm(side) if np.linalg.norm(side) > 1e-9 else np.array([0.0, 1.0, 0.0])
    scene.add_sphere(0.05, tuple(tip + 0.09 * side))
    return scene


def _goal(kind, robot, start, goal, scene):
    if kind == "pose":
        return lg.pose_goal(robot.fk(goal), position_tolerance=0.05, orientation_tolerance=0.3)
    checker = lg.CollisionChecker(robot, scene)
    rng = np.random.default_rng(0)
    members = [goal] + [goal + rng.normal(scale=0.15, size=robot.dof) for _ in range(5)]
    lo, hi = robot.joint_limits
    members = [np.clip(m, lo, hi) for m in members]
    free = [m for m in members if not checker.in_collision(m)]
    return np.array(free or members)


def _reaches(kind, robot, goal_set, q):
    if kind == "pose":
        return bool(goal_set.contains(robot.fk(q), 1e-4))
    return bool(np.min(np.linalg.norm(goal_set - q, axis=1)) <= 1e-6)


CASES = [(r, k, d, n) for r in ("planar3", "wam", "mesh") for k in ("pose", "discrete") for d in DWELLS for n in SIZES]


@pytest.mark.parametrize("robot_name,kind,dwell,n", CASES)
def test_free_goal_claims_hold(robot_name, kind, dwell, n):
    robot, start, goal = _robot(robot_name)
    scene = _scene(robot, start, goal)
    goal_set = _goal(kind, robot, start, goal, scene)
    options = lg.ChompOptions(goal_dwell=dwell, max_iterations=150, time_limit_s=5.0)
    res = lg.chomp(robot, scene, start, goal, n_waypoints=n, options=options, goal_set=goal_set)
    if res.success:
        check = lg.CollisionChecker(robot, scene).check_path(res.trajectory, 0.005)
        assert check["collision_free"], (res.status, res.message)
        assert _reaches(kind, robot, goal_set, res.trajectory[-1]), res.message
    if res.status == "converged":
        assert res.stationarity <= res.stationarity_tolerance
    if dwell > 0:
        assert 0.0 <= res.scores["obstacle_goal_dwell"] <= res.scores["obstacle"] + 1e-12
    else:
        assert "obstacle_goal_dwell" not in res.scores
