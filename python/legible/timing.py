"""Executable trajectories: time parameterisation under joint velocity and acceleration limits.

A planner returns a path: ``(N, dof)`` waypoints at the normalised times ``t_i = i/(N-1)``.
A robot needs positions, velocities and accelerations in seconds, starting and ending at
rest, within its joint limits. :func:`time_parameterize` gives one of two timings, both on the
same path (a C2 cubic spline through every waypoint):

- ``method="topp"``: time-optimal path parameterisation (TOPP-RA, the ``toppra`` package):
  the fastest traversal of the path whose velocities and accelerations stay within the
  limits. It speeds up where the limits allow and slows down where they bind, so the
  distribution of the motion over time changes.
- ``method="planned"``: the planner's own timing profile kept and scaled uniformly in time,
  ``q(t) = xi(sigma(t / T))``, where the phase ``sigma`` is the identity sped up by
  ``1/(1 - ramp)`` except for short linear ramps of its rate at both ends (a planned
  trajectory moves at its first waypoint; a robot starts at rest). ``T`` is the shortest
  duration at which the limits hold: velocities scale as 1/T and accelerations as 1/T^2, so
  ``T = max(max_j |q'_j| / v_j, sqrt(max_j |q''_j| / a_j))`` over the unit-time motion.

Why it matters for legible motion: the observer of thesis §3.2 watches the trajectory in time
(Eqs. 3.11-3.18 read a snippet xi_{S->Q} at time t), and LEGIBILITY (Eq. 3.19) integrates
P(G* | snippet) over time. The planner optimises it for the planned timing. Retiming with
TOPP changes which part of the path the observer has seen at time t; ``method="planned"``
keeps what the observer sees at every fraction of the duration. :meth:`TimedTrajectory.observed`
returns the waypoints an observer sees at uniform times, to score either with
``Observer.legibility`` (``benchmarks/bench_timing.py`` measures the difference).

Limits: ``robot.velocity_limits`` (from the URDF) by default. A URDF has no acceleration
limits, so the default is ``velocity_limits / DEFAULT_ACCELERATION_TIME`` (full speed in
0.5 s); pass ``acceleration_limits`` for the robot's real ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional, Sequence

import numpy as np
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from . import _core

__all__ = ["TimedTrajectory", "time_parameterize", "DEFAULT_ACCELERATION_TIME"]

DEFAULT_ACCELERATION_TIME = 0.5
"""Seconds to reach full speed that define the default acceleration limits (v_max / 0.5 s)."""

@dataclass
class TimedTrajectory:
    """A time-parameterised trajectory: samples of position, velocity and acceleration.

    ``times`` (M,) seconds from the start, strictly increasing; ``positions``, ``velocities``
    and ``accelerations`` (M, dof). Between samples, positions and velocities are cubic
    Hermite interpolated (:meth:`at`). ``method`` says where the timing came from
    ("topp", "planned" or "imported"). ``planned_times`` maps the input waypoints to the time
    the retimed trajectory passes them (None for imported ones).
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    joint_names: List[str] = field(default_factory=list)
    method: str = "imported"
    planned_times: Optional[np.ndarray] = None

    def __post_init__(self):
        self.times = np.ascontiguousarray(self.times, dtype=float)
        self.positions = np.ascontiguousarray(self.positions, dtype=float)
        m = self.times.shape[0]
        if self.times.ndim != 1 or m < 1:
            raise _core.InvalidArgumentError(f"times must be a non-empty 1-D array, got shape {self.times.shape}")
        if self.positions.ndim != 2 or self.positions.shape[0] != m:
            raise _core.InvalidArgumentError(
                f"positions must have shape ({m}, dof) to match times, got {self.positions.shape}")
        dof = self.positions.shape[1]
        for name in ("velocities", "accelerations"):
            arr = np.ascontiguousarray(getattr(self, name), dtype=float)
            if arr.shape != (m, dof):
                raise _core.InvalidArgumentError(f"{name} must have shape {(m, dof)}, got {arr.shape}")
            setattr(self, name, arr)
        for name in ("times", "positions", "velocities", "accelerations"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise _core.InvalidArgumentError(f"{name} contains NaN or inf")
        if m > 1 and not np.all(np.diff(self.times) > 0):
            raise _core.InvalidArgumentError("times must be strictly increasing")
        self.joint_names = list(self.joint_names) or [f"joint{i + 1}" for i in range(dof)]
        if len(self.joint_names) != dof:
            raise _core.InvalidArgumentError(
                f"joint_names has {len(self.joint_names)} names for {dof} joints")

    @property
    def dof(self) -> int:
        return int(self.positions.shape[1])

    @property
    def duration(self) -> float:
        """Seconds from the first sample to the last."""
        return float(self.times[-1] - self.times[0])

    def at(self, t) -> np.ndarray:
        """Positions at time(s) ``t`` (clipped to [0, duration]): (dof,) or (len(t), dof)."""
        t = np.clip(np.asarray(t, dtype=float), self.times[0], self.times[-1])
        if self.times.shape[0] == 1:
            return np.broadcast_to(self.positions[0], t.shape + (self.dof,)).copy()
        spline = CubicHermiteSpline(self.times, self.positions, self.velocities, axis=0)
        return np.asarray(spline(t))

    def observed(self, n_waypoints: int) -> np.ndarray:
        """The ``(n_waypoints, dof)`` positions at uniform times over the duration: the
        trajectory as an observer watching in real time sees it, in the planner's convention
        t_i = i/(n-1) (feed it to ``Observer.legibility``)."""
        n = int(n_waypoints)
        if n < 2:
            raise _core.InvalidArgumentError(f"n_waypoints must be >= 2, got {n_waypoints}")
        return self.at(self.times[0] + np.linspace(0.0, self.duration, n))

    def max_velocity_ratio(self, velocity_limits) -> float:
        """max over samples and joints of |v_j| / v_max_j."""
        return float(np.max(np.abs(self.velocities) / np.asarray(velocity_limits, dtype=float)))

    def max_acceleration_ratio(self, acceleration_limits) -> float:
        """max over samples and joints of |a_j| / a_max_j."""
        return float(np.max(np.abs(self.accelerations) / np.asarray(acceleration_limits, dtype=float)))

    def __repr__(self):
        return (f"TimedTrajectory(method={self.method!r}, dof={self.dof}, samples={self.times.shape[0]}, "
                f"duration={self.duration:.3f} s)")


def _limits(value, default, name, dof):
    if value is None:
        value = default
    arr = np.broadcast_to(np.asarray(value, dtype=float), (dof,)).copy() if np.ndim(value) == 0 else \
        np.asarray(value, dtype=float)
    if arr.shape != (dof,):
        raise _core.InvalidArgumentError(f"{name} must be a scalar or {dof} values, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or not np.all(arr > 0):
        raise _core.InvalidArgumentError(
            f"{name} must be finite and > 0 for every joint, got {arr.tolist()}"
            + (" (the URDF gives no velocity limit for some joint: pass velocity_limits=)"
               if name == "velocity_limits" and not np.all(np.isfinite(arr)) else ""))
    return arr


def _path_of(path_or_result):
    traj = getattr(path_or_result, "trajectory", path_or_result)
    xi = np.asarray(traj, dtype=float)
    if xi.ndim != 2 or xi.shape[0] < 2:
        raise _core.InvalidArgumentError(f"trajectory must have shape (N >= 2, dof), got {xi.shape}")
    if not np.all(np.isfinite(xi)):
        raise _core.InvalidArgumentError("trajectory contains NaN or inf")
    return xi


def time_parameterize(path, robot=None, method: str = "topp", velocity_limits=None, acceleration_limits=None,
                      velocity_scaling: float = 1.0, acceleration_scaling: float = 1.0, dt: float = 0.01,
                      joint_names: Optional[Sequence[str]] = None, ramp: float = 0.1) -> TimedTrajectory:
    """Time-parameterises ``path`` (a planner ``Result`` or an ``(N, dof)`` array) so that it
    starts and ends at rest within the joint limits, keeping the path (see the module doc).

    ``robot`` supplies ``velocity_limits`` (URDF) and joint names; without a robot pass the
    limits. ``velocity_scaling`` and ``acceleration_scaling`` in (0, 1] scale them (as
    MoveIt's scaling factors). ``method`` is ``"topp"`` (time-optimal, TOPP-RA) or
    ``"planned"`` (the planned profile uniformly scaled). Samples are ``dt`` seconds apart
    (the last one at the exact duration). ``ramp`` (``"planned"`` only, in (0, 0.5]) is the
    fraction of the duration spent accelerating from rest and decelerating to rest.
    """
    xi = _path_of(path)
    n, dof = xi.shape
    if method not in ("topp", "planned"):
        raise _core.InvalidArgumentError(f"method must be 'topp' or 'planned', got {method!r}")
    for name, s in (("velocity_scaling", velocity_scaling), ("acceleration_scaling", acceleration_scaling)):
        if not (0.0 < float(s) <= 1.0):
            raise _core.InvalidArgumentError(f"{name} must be in (0, 1], got {s}")
    if not (0.0 < float(ramp) <= 0.5):
        raise _core.InvalidArgumentError(f"ramp must be in (0, 0.5], got {ramp}")
    if not (np.isfinite(dt) and dt > 0):
        raise _core.InvalidArgumentError(f"dt must be > 0, got {dt}")
    if robot is not None and robot.dof != dof:
        raise _core.InvalidArgumentError(f"trajectory has {dof} columns but the robot has {robot.dof} joints")
    vdefault = robot.velocity_limits if robot is not None else None
    if velocity_limits is None and vdefault is None:
        raise _core.InvalidArgumentError("velocity_limits is required when no robot is given")
    vmax = _limits(velocity_limits, vdefault, "velocity_limits", dof)
    amax = _limits(acceleration_limits, vmax / DEFAULT_ACCELERATION_TIME, "acceleration_limits", dof)
    vmax = vmax * float(velocity_scaling)
    amax = amax * float(acceleration_scaling)
    names = list(joint_names) if joint_names is not None else (list(robot.joint_names) if robot is not None else [])

    # Consecutive repeated waypoints carry no path; a path that never moves is a single sample.
    keep = np.r_[True, np.linalg.norm(np.diff(xi, axis=0), axis=1) > 1e-12]
    if not np.any(keep[1:]):
        z = np.zeros((1, dof))
        return TimedTrajectory(np.zeros(1), xi[:1], z, z.copy(), names, method, np.zeros(n))
    if method == "topp":
        return _topp(xi, keep, vmax, amax, dt, names)
    return _planned(xi, vmax, amax, dt, names, ramp)


def _slowdown(v, a, vmax, amax):
    """The uniform time stretch k >= 1 that brings sampled velocities (scaled 1/k) and
    accelerations (1/k^2) within the limits: TOPP-RA meets them at its grid points and
    between them only to ~1e-3."""
    return max(1.0, float(np.max(np.abs(v) / vmax)), float(np.sqrt(np.max(np.abs(a) / amax))))


def _topp(xi, keep, vmax, amax, dt, names):
    import toppra
    import toppra.algorithm
    import toppra.constraint

    pts = xi[keep]
    # Path parameter: normalised chord length, so unevenly spaced waypoints (legible motion
    # lingers and rushes) give a well-conditioned spline through every one of them.
    ss = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))]
    ss /= ss[-1]
    geometric = toppra.SplineInterpolator(ss, pts)
    constraints = [toppra.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1)),
                   toppra.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1))]
    solver = toppra.algorithm.TOPPRA(constraints, geometric, parametrizer="ParametrizeConstAccel")
    timed = solver.compute_trajectory(0.0, 0.0)
    if timed is None:
        raise _core.PlanningError("TOPP-RA found no feasible time parameterisation of the path")
    duration = float(timed.duration)
    m = max(2, int(np.ceil(duration / dt)) + 1)
    t = np.linspace(0.0, duration, m)
    q, v, a = timed(t), timed(t, 1), timed(t, 2)
    k = _slowdown(v, a, vmax, amax)
    v, a = v / k, a / k ** 2
    q[0], q[-1] = xi[0], xi[-1]
    v[0] = v[-1] = 0.0
    # When the retimed trajectory passes each input waypoint: s(t) on TOPP-RA's grid, where
    # constant path acceleration between grid points gives dt = 2 ds / (sd_i + sd_{i+1}).
    data = solver.problem_data
    grid, sd = np.asarray(data.gridpoints), np.sqrt(np.maximum(np.asarray(data.sd_vec) ** 2, 0.0))
    t_grid = np.r_[0.0, np.cumsum(2.0 * np.diff(grid) / np.maximum(sd[1:] + sd[:-1], 1e-300))]
    passes = np.interp(ss, grid, t_grid * duration / t_grid[-1]) * k
    planned_times = np.interp(np.cumsum(keep) - 1, np.arange(pts.shape[0]), passes)
    return TimedTrajectory(t * k, q, v, a, names, "topp", planned_times)


def _phase(u, ramp):
    """The time warp sigma(u) on [0, 1] and its first two derivatives: sigma' rises linearly
    from 0 to c over [0, ramp], stays c = 1/(1 - ramp), and falls back to 0 over [1 - ramp, 1]
    (a trapezoidal profile in phase), so the motion starts and ends at rest and follows the
    planned timing, sped up by c, in between."""
    c = 1.0 / (1.0 - ramp)
    u = np.asarray(u, dtype=float)
    d1 = c * np.minimum(1.0, np.minimum(u, 1.0 - u) / ramp)
    d2 = np.where(u < ramp, c / ramp, np.where(u > 1.0 - ramp, -c / ramp, 0.0))
    head = 0.5 * c * u ** 2 / ramp
    tail = 1.0 - 0.5 * c * (1.0 - u) ** 2 / ramp
    mid = c * (u - 0.5 * ramp)
    sigma = np.where(u < ramp, head, np.where(u > 1.0 - ramp, tail, mid))
    return np.clip(sigma, 0.0, 1.0), d1, d2


def _planned(xi, vmax, amax, dt, names, ramp):
    n = xi.shape[0]
    tau = np.linspace(0.0, 1.0, n)
    unit = CubicSpline(tau, xi, axis=0)

    def kinematics(u):
        sigma, d1, d2 = _phase(u, ramp)
        return unit(sigma), unit(sigma, 1) * d1[:, None], unit(sigma, 2) * d1[:, None] ** 2 + unit(sigma, 1) * d2[:, None]

    # Velocities scale as 1/T, accelerations as 1/T^2: the duration from the unit-time peaks.
    fine = np.linspace(0.0, 1.0, 20 * n + 1)
    _, v1, a1 = kinematics(fine)
    duration = max(float(np.max(np.abs(v1) / vmax)), float(np.sqrt(np.max(np.abs(a1) / amax))), 1e-9)
    m = max(2, int(np.ceil(duration / dt)) + 1)
    u = np.linspace(0.0, 1.0, m)
    q, v, a = kinematics(u)
    k = _slowdown(v / duration, a / duration ** 2, vmax, amax)
    duration *= k
    q[0], q[-1] = xi[0], xi[-1]
    v, a = v / duration, a / duration ** 2
    v[0] = v[-1] = 0.0
    planned_times = np.interp(tau, _phase(fine, ramp)[0], fine) * duration
    return TimedTrajectory(u * duration, q, v, a, names, "planned", planned_times)
