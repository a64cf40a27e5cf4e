"""Time parameterisation (legible.timing): limits hold, the path is kept, analytic durations."""

import numpy as np
import pytest

import legible as lg
from legible import timing

pytest.importorskip("toppra")


def _polyline_distance(points, polyline):
    """Largest distance from any of `points` to the piecewise-linear `polyline`."""
    a, b = polyline[:-1], polyline[1:]
    d = b - a
    worst = 0.0
    for p in points:
        t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300), 0, 1)
        worst = max(worst, float(np.min(np.linalg.norm(a + t[:, None] * d - p, axis=1))))
    return worst


def _problems():
    point = lg.PointRobot(2)
    goals = np.array([[0.4, 1.0], [-0.4, 1.0]])
    pred = lg.plan_predictable(point, [0.0, 0.0], goals, 0)
    leg = lg.plan_legible(point, [0.0, 0.0], goals, 0, trust_region=1.3 * pred.scores["cost"])
    arm = lg.PlanarArm([0.5, 0.4, 0.3])
    arm_traj = lg.straight_line([0.0, 0.2, -0.3], [1.2, -0.8, 0.9], 60)
    wam = lg.robots.wam7()
    rng = np.random.default_rng(3)
    lo, hi = wam.joint_limits
    q0, q1 = lo + (hi - lo) * rng.uniform(0.3, 0.7, 7), lo + (hi - lo) * rng.uniform(0.3, 0.7, 7)
    bend = np.sin(np.linspace(0, np.pi, 80))[:, None] * rng.normal(0, 0.3, 7)
    wam_traj = lg.straight_line(q0, q1, 80) + bend
    return [("point_legible", point, leg), ("planar_arm", arm, arm_traj), ("wam_bent", wam, wam_traj)]


PROBLEMS = _problems()


@pytest.mark.parametrize("name,robot,path", PROBLEMS, ids=[p[0] for p in PROBLEMS])
@pytest.mark.parametrize("method", ["topp", "planned"])
@pytest.mark.parametrize("scaling", [1.0, 0.3])
def test_limits_hold_and_path_is_kept(name, robot, path, method, scaling):
    xi = getattr(path, "trajectory", path)
    vmax = robot.velocity_limits * scaling
    amax = robot.velocity_limits / timing.DEFAULT_ACCELERATION_TIME * scaling
    tt = timing.time_parameterize(path, robot, method=method, velocity_scaling=scaling, acceleration_scaling=scaling)
    assert tt.method == method and tt.joint_names == list(robot.joint_names)
    assert tt.max_velocity_ratio(vmax) <= 1.0 + 1e-9
    assert tt.max_acceleration_ratio(amax) <= 1.0 + 1e-9
    # Tight: some joint runs at a limit somewhere (a time-optimal or minimal-duration timing).
    assert max(tt.max_velocity_ratio(vmax), tt.max_acceleration_ratio(amax)) > 0.95
    np.testing.assert_allclose(tt.positions[0], xi[0], atol=1e-12)
    np.testing.assert_allclose(tt.positions[-1], xi[-1], atol=1e-12)
    np.testing.assert_allclose(tt.velocities[[0, -1]], 0.0, atol=1e-9)
    assert np.all(np.diff(tt.times) > 0)
    # The path is kept: the retimed motion passes every waypoint (at planned_times) and never
    # leaves the polyline through them by more than the spline's sag.
    assert np.all(np.diff(tt.planned_times) >= -1e-9)
    np.testing.assert_allclose(tt.at(tt.planned_times), xi, atol=5e-3)
    step = np.max(np.linalg.norm(np.diff(xi, axis=0), axis=1))
    assert _polyline_distance(tt.at(np.linspace(0, tt.duration, 400)), xi) < 0.05 * step + 1e-6


def test_topp_straight_line_matches_bang_coast_bang():
    # One joint, length L = 2, v = 1, a = 2: accelerate for v/a, coast, brake: T = L/v + v/a.
    xi = np.linspace(0.0, 2.0, 50)[:, None]
    tt = timing.time_parameterize(xi, velocity_limits=[1.0], acceleration_limits=[2.0], method="topp")
    assert tt.duration == pytest.approx(2.5, rel=0.02)


def test_planned_straight_line_duration_is_analytic():
    # xi(tau) = L tau, phase rate c = 1/(1-r), ramps of r: peak v = L c / T, peak a = L c / (r T^2).
    L, r, v, a = 2.0, 0.1, 1.0, 2.0
    xi = np.linspace(0.0, L, 40)[:, None]
    tt = timing.time_parameterize(xi, velocity_limits=[v], acceleration_limits=[a], method="planned", ramp=r)
    c = 1.0 / (1.0 - r)
    assert tt.duration == pytest.approx(max(L * c / v, np.sqrt(L * c / (r * a))), rel=1e-3)


def test_planned_keeps_observed_legibility_as_the_ramp_shrinks():
    name, robot, leg = PROBLEMS[0]
    obs = lg.Observer(goals=np.array([[0.4, 1.0], [-0.4, 1.0]]))
    planned = obs.legibility(leg.trajectory, 0)
    errors = []
    for ramp in (0.3, 0.1, 0.02):
        tt = timing.time_parameterize(leg, robot, method="planned", ramp=ramp)
        errors.append(abs(obs.legibility(tt.observed(leg.trajectory.shape[0]), 0) - planned))
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.01 * planned


def test_standing_still_is_one_sample():
    tt = timing.time_parameterize(np.zeros((10, 2)), lg.PointRobot(2))
    assert tt.duration == 0.0 and tt.positions.shape == (1, 2)


def test_bad_input_names_the_argument():
    point = lg.PointRobot(2)
    xi = lg.straight_line([0, 0], [1, 1], 10)
    with pytest.raises(lg.InvalidArgumentError, match="method"):
        timing.time_parameterize(xi, point, method="fast")
    with pytest.raises(lg.InvalidArgumentError, match="velocity_limits"):
        timing.time_parameterize(xi)
    with pytest.raises(lg.InvalidArgumentError, match="velocity_limits"):
        timing.time_parameterize(xi, velocity_limits=[1.0, np.inf])
    with pytest.raises(lg.InvalidArgumentError, match="acceleration_limits"):
        timing.time_parameterize(xi, point, acceleration_limits=[1.0, -1.0])
    with pytest.raises(lg.InvalidArgumentError, match="velocity_scaling"):
        timing.time_parameterize(xi, point, velocity_scaling=0.0)
    with pytest.raises(lg.InvalidArgumentError, match="joints"):
        timing.time_parameterize(xi, lg.robots.wam7())
    with pytest.raises(lg.InvalidArgumentError, match="trajectory"):
        timing.time_parameterize(np.array([[0.0, np.nan], [1.0, 1.0]]), point)


def test_urdf_velocity_and_effort_limits():
    wam = lg.robots.wam7()
    np.testing.assert_allclose(wam.velocity_limits, 2.0)
    np.testing.assert_allclose(wam.effort_limits, 30.0)
    xml = lg._core.planar_arm_urdf([0.5, 0.4]).replace('velocity="1"', 'velocity="0"', 1)
    arm = lg.Robot.from_urdf(xml, base="base", tip="tip")
    assert np.isinf(arm.velocity_limits[0]) and arm.velocity_limits[1] == 1.0


def test_retiming_costs_legibility_and_the_planned_profile_keeps_more():
    # What the observer sees in real time (Eq. 3.19 on uniformly timed samples): TOPP-RA's
    # time-optimal timing moves faster where the limits allow and so changes how much of the
    # exaggerated part of legible motion the observer has seen at each moment; the planned
    # profile, uniformly scaled, keeps that distribution except in its short ramps.
    name, robot, leg = PROBLEMS[0]
    obs = lg.Observer(goals=np.array([[0.4, 1.0], [-0.4, 1.0]]))
    n = leg.trajectory.shape[0]
    planned = obs.legibility(leg.trajectory, 0)
    topp = obs.legibility(timing.time_parameterize(leg, robot, method="topp").observed(n), 0)
    profile = obs.legibility(timing.time_parameterize(leg, robot, method="planned").observed(n), 0)
    assert topp < profile < planned
    assert abs(profile - planned) < abs(topp - planned)
