"""Predictable motion is the argmin of the observer's own C in its observed space (Eq. 3.10):
for an end-effector observer C(T(xi)) through FK, so the WAM's predictable trajectory beats the
straight joint line and matches the IK-followed straight hand line (the global minimum of the
discrete workspace C, up to the IK's accuracy)."""

import numpy as np
import pytest

import legible as lg

START = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])
GOALS = np.array([[0.55, 0.25, 0.3], [0.55, -0.25, 0.3]])
N = 30


def _workspace_line(wam, q0, q1, n):
    p0, p1 = wam.fk(q0)[:3, 3], wam.fk(q1)[:3, 3]
    out = [q0]
    for i in range(1, n):
        ik = wam.ik(p0 + i / (n - 1) * (p1 - p0), position_only=True, q0=out[-1])
        assert ik.success
        out.append(np.array(ik.q))
    return np.array(out)


@pytest.mark.parametrize("w", [1.0, 10.0])
def test_end_effector_predictable_minimises_the_workspace_cost(w):
    wam = lg.robots.wam7()
    obs = lg.Observer(GOALS, space="end_effector", robot=wam, weights=[w] * 3)
    pred = lg.plan_predictable(wam, START, GOALS, 0, observer=obs, n_waypoints=N)
    assert pred.status == "converged", pred.message
    q_goal = pred.trajectory[-1]
    joint_line = lg.straight_line(START, q_goal, N)
    hand_line = _workspace_line(wam, START, q_goal, N)
    c = obs.cost(pred.trajectory)
    assert c < obs.cost(joint_line) * (1 - 1e-3)
    assert c <= obs.cost(hand_line) * (1 + 1e-4)
    np.testing.assert_allclose(pred.cost_history["predictability_cost"][-1], c, rtol=1e-12)


def test_camera_predictable_beats_the_joint_line_and_plans_around_obstacles():
    wam = lg.robots.wam7()
    cam = lg.Camera.look_at([2.0, 0.5, 1.0], [0.5, 0.0, 0.2])
    obs = lg.Observer(GOALS, space="camera", robot=wam, camera=cam)
    pred = lg.plan_predictable(wam, START, GOALS, 0, observer=obs, n_waypoints=N)
    line = lg.straight_line(START, pred.trajectory[-1], N)
    assert obs.cost(pred.trajectory) < obs.cost(line)
    # With an obstacle on the hand's straight path the predictable motion stays collision-free.
    scene = lg.Scene()
    mid = 0.5 * (wam.fk(START)[:3, 3] + GOALS[0])
    scene.add_sphere(0.05, mid)
    ee = lg.Observer(GOALS, space="end_effector", robot=wam)
    res = lg.plan_predictable(wam, START, GOALS, 0, observer=ee, scene=scene, n_waypoints=N)
    assert res.success and res.collision_free, res.message
    assert lg.CollisionChecker(wam, scene).distance(res.trajectory[N // 2]) > 0.0


def test_initial_must_join_start_and_goal():
    robot = lg.PointRobot(2)
    bad = lg.straight_line([0.1, 0.0], [0.4, 1.0], 20)
    with pytest.raises(ValueError, match="initial must start at start"):
        lg.plan_legible(robot, [0, 0], [[0.4, 1.0], [-0.4, 1.0]], 0, initial=bad, n_waypoints=20)
    bad = lg.straight_line([0.0, 0.0], [0.3, 1.0], 20)
    with pytest.raises(ValueError, match="end at the goal"):
        lg.plan_deceptive(robot, [0, 0], [[0.4, 1.0], [-0.4, 1.0]], 0, initial=bad, n_waypoints=20)
