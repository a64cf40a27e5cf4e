"""The initial goal of a pose / GoalRegion goal is chosen once, in C++ (plan()'s prepare,
goal_region_choice.hpp): IK from the start and from seeded restarts, collision-free, nearest the
start. It replaced a Python policy (legible.goals.initial_goal); the reference below is that
policy, kept here only to show the results did not change: the same configuration, and
lg.chomp returns the same bits."""

import numpy as np
import pytest

import legible as lg


def _python_policy(robot, region, start, scene, seed=0, attempts=16):
    """The removed Python choice: numpy's default_rng(seed) restarts, nearest collision-free."""
    lower, upper = (np.clip(b, -np.pi, np.pi) for b in robot.joint_limits)
    rng = np.random.default_rng(seed)
    seeds = [np.asarray(start, dtype=float)] + [rng.uniform(lower, upper) for _ in range(attempts)]
    constraint = lg.GoalRegionConstraint(robot, region)
    checker = lg.CollisionChecker(robot, scene)
    solutions = []
    for s in seeds:
        q = constraint.ik(np.clip(s, *robot.joint_limits))
        if q is not None and not checker.in_collision(q):
            solutions.append(np.asarray(q, dtype=float))
    if not solutions:
        return None
    return min(solutions, key=lambda q: float(np.linalg.norm(q - start)))


@pytest.fixture(scope="module")
def problems():
    return lg.scenes.grasp_in_clutter(split="test")[:8]


def test_the_cpp_choice_is_the_removed_python_policy(problems):
    restarts_won = 0
    for p in problems:
        region = lg.pose_goal(p.robot.fk(p.goal))
        for seed in (0, 3):
            old = _python_policy(p.robot, region, p.start, p.scene, seed)
            new = lg.GoalRegionConstraint(p.robot, region).choose_configuration(p.start, p.scene, seed)
            assert old is not None and new is not None
            np.testing.assert_array_equal(new, old)
            np.testing.assert_array_equal(lg.goals.region_configuration(p.robot, region, p.start, p.scene, seed), old)
            from_start = lg.GoalRegionConstraint(p.robot, region).ik(p.start)
            restarts_won += from_start is None or not np.array_equal(from_start, old)
    # The restarts matter: on some of these problems a random restart's solution is kept.
    assert restarts_won > 0


def test_chomp_pose_goal_gives_the_same_bits_as_before(problems):
    for p in problems[:3]:
        target = p.robot.fk(p.goal)
        res = lg.chomp(p.robot, p.scene, p.start, target, n_waypoints=30, options=dict(max_iterations=40))
        q0 = _python_policy(p.robot, lg.pose_goal(target), p.start, p.scene)
        before = lg.chomp(p.robot, p.scene, p.start, q0, goal_set=lg.pose_goal(target), n_waypoints=30,
                          options=dict(max_iterations=40))
        np.testing.assert_array_equal(res.trajectory, before.trajectory)
        assert res.status == before.status


def test_an_unreachable_region_is_goal_unreachable(problems):
    p = problems[0]
    far = np.eye(4)
    far[:3, 3] = [5.0, 0.0, 0.0]
    res = lg.chomp(p.robot, p.scene, p.start, far, n_waypoints=20)
    assert res.status == "goal_unreachable" and not res.success
    assert "seeded restarts" in res.message
    assert lg.GoalRegionConstraint(p.robot, lg.pose_goal(far)).choose_configuration(p.start, p.scene) is None
    with pytest.raises(lg.PlanningError, match="no collision-free IK solution"):
        lg.goals.region_configuration(p.robot, far, p.start, p.scene, attempts=2)
