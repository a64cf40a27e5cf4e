"""The trust region C[xi] <= beta (thesis Eqs. 6.12-6.20) for observers whose C is not the plain
velocity metric: observer weights C_W (Eq. 5.20) and end-effector / camera observers through FK.
Every recorded iterate stays inside the region, legibility never drops below the start's, and
the status is honest."""

import numpy as np
import pytest

import legible as lg

GOALS = np.array([[-0.4, 1.0], [0.4, 1.0]])


@pytest.mark.parametrize("w", [3.0, 5.0, 10.0])
def test_weighted_point_observer_keeps_the_region(w):
    obs = lg.Observer(GOALS, weights=[w, w])
    line = lg.straight_line([0, 0], GOALS[1], 100)
    beta = 1.5 * obs.cost(line)
    res = lg.plan_legible(lg.PointRobot(2), [0, 0], GOALS, 1, trust_region=beta, observer=obs)
    c = res.cost_history["predictability_cost"]
    assert np.max(c) <= beta * (1 + 1e-6)
    assert obs.cost(res.trajectory) <= beta * (1 + 1e-6)
    assert res.status == "converged" and res.success, res.message
    assert res.stationarity <= res.stationarity_tolerance
    assert obs.legibility(res.trajectory, 1) > obs.legibility(line, 1) + 0.05
    assert np.abs(res.trajectory - line).max() > 0.1


@pytest.mark.parametrize("space", ["end_effector", "camera"])
def test_wam_workspace_observers_keep_the_region(space):
    wam = lg.robots.wam7()
    start = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])
    goals = np.array([[0.55, 0.25, 0.3], [0.55, -0.25, 0.3]])
    kw = dict(space=space, robot=wam, weights=[10.0] * 3)
    if space == "camera":
        kw.update(camera=lg.Camera.look_at([2.0, 0.5, 1.0], [0.5, 0.0, 0.2]), weights=[10.0] * 2)
    obs = lg.Observer(goals, **kw)
    pred = lg.plan_predictable(wam, start, goals, 0, space="end_effector", n_waypoints=30)
    beta = 1.5 * obs.cost(pred.trajectory)
    res = lg.plan_legible(wam, start, goals, 0, trust_region=beta, observer=obs, n_waypoints=30,
                          initial=pred.trajectory, options=dict(max_iterations=60))
    assert np.max(res.cost_history["predictability_cost"]) <= beta * (1 + 1e-6)
    assert obs.legibility(res.trajectory, 0) >= obs.legibility(pred.trajectory, 0) - 1e-9
    assert np.all(np.diff(res.cost_history["legibility"]) <= 0)
    assert res.status in ("converged", "iteration_limit", "stalled")
    if res.status == "converged":
        assert res.stationarity <= res.stationarity_tolerance
    else:
        assert res.stationarity > res.stationarity_tolerance or res.status == "stalled"
