"""Legible motion under other constraints: the trust region C <= beta enters the constraint list
as a CostBoundConstraint and is projected with an upright constraint and the joint limits in
one KKT system per step (Eqs. 4.16, 6.12)."""

import numpy as np
import pytest

import legible as lg


def _setup():
    wam = lg.robots.wam7()
    start = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])
    # Turning about the vertical base axis keeps a vertical hand axis vertical: the start and the
    # robot's goal (goal 0) satisfy the upright constraint; the observer's other candidate goal
    # bends the arm, so legibility pulls the hand off the vertical.
    goals = np.array([start + [0.8, 0, 0, 0, 0, 0, 0], start + [0.4, 0.3, 0.0, -0.6, 0.0, 0.5, 0.0]])
    tip_axis = wam.fk(start)[:3, :3].T @ np.array([0.0, 0.0, 1.0])
    upright = lg.OrientationConstraint(wam, tip_axis=tip_axis, world_axis=(0, 0, 1))
    return wam, start, goals, tip_axis, upright


def test_legible_upright_and_trust_region_together():
    wam, start, goals, tip_axis, upright = _setup()
    obs = lg.Observer(goals, weights=[3.0] * 7)
    pred = lg.plan_predictable(wam, start, goals, 0, observer=obs, n_waypoints=30)
    beta = 1.5 * obs.cost(pred.trajectory)
    res = lg.plan_legible(wam, start, goals, 0, trust_region=beta, observer=obs, n_waypoints=30,
                          constraints=[upright], options=dict(max_iterations=60))
    assert res.success and res.constraint_violation <= 1e-6, res.message
    assert obs.cost(res.trajectory) <= beta * (1 + 1e-6)
    for q in res.trajectory:
        assert np.dot(wam.fk(q)[:3, :3] @ tip_axis, (0, 0, 1)) > 1 - 1e-6
    assert obs.legibility(res.trajectory, 0) > obs.legibility(pred.trajectory, 0) + 0.02
    # Without the upright constraint the legible motion tilts the hand.
    free = lg.plan_legible(wam, start, goals, 0, trust_region=beta, observer=obs, n_waypoints=30,
                           options=dict(max_iterations=60))
    tilt = min(np.dot(wam.fk(q)[:3, :3] @ tip_axis, (0, 0, 1)) for q in free.trajectory)
    assert tilt < 1 - 1e-4


def test_constraints_the_goal_violates_are_reported():
    wam, start, goals, tip_axis, _ = _setup()
    tilted = lg.OrientationConstraint(wam, tip_axis=tip_axis, world_axis=(0, 1, 0))
    res = lg.plan_legible(wam, start, goals, 0, observer=lg.Observer(goals), n_waypoints=20,
                          constraints=[tilted])
    assert res.status == "constraints_infeasible" and not res.success
    with pytest.raises(ValueError, match="constraints\\[0\\]"):
        lg.plan_legible(wam, start, goals, 0, n_waypoints=20, constraints=["upright"])
