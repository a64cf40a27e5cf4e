"""The property matrix of the planning core (issue 10): robots {PointRobot(2), PlanarArm(3), WAM,
the mesh URDF fixture} x observers {configuration, end effector, camera} x C_W weights
{1, 3, 10, 30} x beta / C_pred {1.05, 1.5, 3}. For every case:

- the predictable trajectory (argmin of the observer's C, Eq. 3.10) has C no higher than the
  straight joint line;
- the legible result keeps the trust region, C <= beta (1 + 1e-6) (Eq. 6.12);
- LEGIBILITY(result) >= LEGIBILITY(predictable) - 1e-9 (Eq. 3.19; the solve starts there and
  the safeguarded step never accepts a decrease);
- a result reported ``converged`` has its stationarity residual below its tolerance.
Small N and iteration caps keep it fast; the benchmark (benchmarks/bench_core.py) reports the
legibility gain and time per case.
"""

import os

import numpy as np
import pytest

import legible as lg

FIXTURES = os.path.join(os.path.dirname(__file__), "..", "..", "cpp", "tests", "data")
N = 15
WEIGHTS = (1.0, 3.0, 10.0, 30.0)
BETAS = (1.05, 1.5, 3.0)
SPACES = ("configuration", "end_effector", "camera")


def _robot(name):
    if name == "point":
        return lg.PointRobot(2), np.array([0.0, 0.0]), np.array([[0.4, 1.0], [-0.4, 1.0]])
    if name == "planar3":
        return (lg.PlanarArm([0.5, 0.4, 0.3]), np.array([0.3, 0.4, 0.3]),
                np.array([[1.0, 0.5, 0.4], [0.2, 1.2, 0.6]]))
    if name == "wam":
        start = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])
        return lg.robots.wam7(), start, np.array([start + [0.5, 0.2, 0, -0.3, 0, 0.2, 0],
                                                  start + [-0.5, 0.2, 0, -0.3, 0, 0.2, 0]])
    robot = lg.Robot.from_urdf(os.path.join(FIXTURES, "every_joint.urdf"), base="base", tip="l_hand",
                               package_dirs=[FIXTURES])
    lo, hi = robot.joint_limits
    bounded = np.isfinite(lo) & np.isfinite(hi)
    start = np.where(bounded, 0.5 * (np.where(bounded, lo, 0) + np.where(bounded, hi, 0)), 0.0)
    span = np.where(bounded, 0.25 * (np.where(bounded, hi, 1) - np.where(bounded, lo, 0)), 0.5)
    return robot, start, np.array([start + span * [1, 1, -1, 0.5][:robot.dof],
                                   start + span * [-1, 1, 1, 0.5][:robot.dof]])


CASES = [(r, s, w) for r in ("point", "planar3", "wam", "mesh") for s in SPACES for w in WEIGHTS]


def make_case(robot_name, space, w):
    """(robot, start, goals in the observer's space, observer, goal configuration of goal 0)."""
    robot, start, q_goals = _robot(robot_name)
    if space == "configuration":
        goals = q_goals
        obs = lg.Observer(goals, weights=[w] * robot.dof)
        return robot, start, goals, obs, q_goals[0]
    goals = np.array([robot.fk(q)[:3, 3] for q in q_goals])
    kw = dict(space=space, robot=robot, weights=[w] * 3)
    if space == "camera":
        centre = goals.mean(axis=0)
        kw.update(camera=lg.Camera.look_at(centre + [0.3, -2.0, 1.5], centre), weights=[w] * 2)
    obs = lg.Observer(goals, **kw)
    return robot, start, goals, obs, lg.planning.goal_configuration(robot, goals[0], space, start)


@pytest.mark.parametrize("robot_name,space,w", CASES)
def test_property_matrix(robot_name, space, w):
    robot, start, goals, obs, q_goal = make_case(robot_name, space, w)
    pred = lg.plan_predictable(robot, start, goals, 0, observer=obs, n_waypoints=N)
    c_pred, leg_pred = obs.cost(pred.trajectory), obs.legibility(pred.trajectory, 0)
    np.testing.assert_allclose(pred.trajectory[-1], q_goal, atol=1e-9)
    assert c_pred <= obs.cost(lg.straight_line(start, q_goal, N)) * (1 + 1e-9)
    for factor in BETAS:
        beta = factor * c_pred
        res = lg.plan_legible(robot, start, goals, 0, trust_region=beta, observer=obs, n_waypoints=N,
                              initial=pred.trajectory, options=dict(eta=1.0, max_iterations=40))
        c = obs.cost(res.trajectory)
        assert c <= beta * (1 + 1e-6), (factor, c / beta, res.message)
        assert obs.legibility(res.trajectory, 0) >= leg_pred - 1e-9, (factor, res.message)
        assert res.status in ("converged", "iteration_limit", "stalled", "time_limit"), res.status
        if res.status == "converged":
            assert 0.0 <= res.stationarity <= res.stationarity_tolerance
