"""Trajectory attributes (thesis §4.3.1, Eq. 4.21) and the attribute-to-trajectory map.

Instead of predicting a whole trajectory, predict a few qualitative attributes that place the
optimiser in a good basin of attraction, then build any trajectory that has them:
``S -> A(Ξ, S) -> ζ ∈ Ξ_A -> ζ*`` (§4.3.1). Two kinds of attribute:

- :class:`GoalAttribute`: the goal choice, a constraint on the end point (a member of a
  discretised goal set);
- :class:`WaypointAttribute`: linear inequalities ``A q(t) <= b`` on the configuration at time
  ``t`` (0 < t < 1): "above X" is ``-q_z <= -h``, "left of Y" ``q_y <= y0`` and so on
  (:func:`above`, :func:`below`, :func:`left_of`, :func:`right_of` build single rows).

:func:`attributes_to_trajectory` maps attributes to the trajectory that keeps the smoothness
cost ``1/2 ∫ |ξ'|² dt`` smallest among those meeting them. With constraints only at the times
``t_1 < ... < t_M`` that minimiser is piecewise linear through via points ``p_j`` (between
constrained times nothing pulls it off a straight segment), so the problem is the small convex
QP ``min sum_j |p_{j+1} - p_j|² / (t_{j+1} - t_j)`` over the via points subject to the rows,
i.e. the shortest piecewise-linear trajectory in the metric of CHOMP's prior. It has
``M * dof`` variables (a few dozen), so it is solved densely with SciPy's SLSQP (analytic
gradient) rather than through the trajectory-wide sparse KKT projection, which pays off only
for constraints on every waypoint. Infeasible attributes raise InvalidArgumentError.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import _core

__all__ = ["GoalAttribute", "WaypointAttribute", "above", "below", "left_of", "right_of",
           "attributes_to_trajectory"]

_Invalid = _core.InvalidArgumentError


@dataclasses.dataclass
class GoalAttribute:
    """The goal choice: the trajectory ends at ``goal`` (dof,)."""

    goal: np.ndarray

    def __post_init__(self):
        self.goal = np.asarray(self.goal, dtype=float).ravel()
        if not np.all(np.isfinite(self.goal)):
            raise _Invalid("GoalAttribute goal must be finite")


@dataclasses.dataclass
class WaypointAttribute:
    """``A q(t) <= b`` at time ``t`` in (0, 1); ``A`` (rows, dof), ``b`` (rows,)."""

    t: float
    A: np.ndarray
    b: np.ndarray

    def __post_init__(self):
        self.A = np.atleast_2d(np.asarray(self.A, dtype=float))
        self.b = np.atleast_1d(np.asarray(self.b, dtype=float))
        if not 0.0 < float(self.t) < 1.0:
            raise _Invalid(f"WaypointAttribute t must lie in (0, 1), got {self.t}")
        if self.A.shape[0] != self.b.shape[0]:
            raise _Invalid(f"WaypointAttribute A has {self.A.shape[0]} rows but b has {self.b.shape[0]}")
        if not (np.all(np.isfinite(self.A)) and np.all(np.isfinite(self.b))):
            raise _Invalid("WaypointAttribute A and b must be finite")
        self.t = float(self.t)


def _row(dof, axis, sign):
    if not 0 <= int(axis) < dof:
        raise _Invalid(f"axis must be in [0, {dof}), got {axis}")
    a = np.zeros(dof)
    a[int(axis)] = sign
    return a


def above(t, value, axis, dof):
    """``q[axis] >= value`` at time t (e.g. above an obstacle's top along the vertical axis)."""
    return WaypointAttribute(t, -_row(dof, axis, 1.0)[None, :], [-float(value)])


def below(t, value, axis, dof):
    """``q[axis] <= value`` at time t."""
    return WaypointAttribute(t, _row(dof, axis, 1.0)[None, :], [float(value)])


def left_of(t, value, axis, dof):
    """``q[axis] >= value`` at time t, with ``axis`` pointing to the left (an alias of above)."""
    return above(t, value, axis, dof)


def right_of(t, value, axis, dof):
    """``q[axis] <= value`` at time t, with ``axis`` pointing to the left."""
    return below(t, value, axis, dof)


def attributes_to_trajectory(start, goal, attributes=(), n_waypoints=50, tolerance=1e-9):
    """The (n_waypoints, dof) trajectory of least smoothness cost meeting ``attributes``.

    start : (dof,); goal : (dof,) or None when a :class:`GoalAttribute` is among the attributes
    (a GoalAttribute overrides ``goal``). Waypoint attributes at equal times are merged. The
    result is piecewise linear through the via points, sampled at ``t_i = i / (N - 1)``.
    """
    start = np.asarray(start, dtype=float).ravel()
    dof = start.shape[0]
    if not np.all(np.isfinite(start)):
        raise _Invalid("start must be finite")
    rows = {}
    for a in attributes:
        if isinstance(a, GoalAttribute):
            goal = a.goal
        elif isinstance(a, WaypointAttribute):
            if a.A.shape[1] != dof:
                raise _Invalid(f"WaypointAttribute A must have {dof} columns, got {a.A.shape[1]}")
            A, b = rows.get(a.t, (np.zeros((0, dof)), np.zeros(0)))
            rows[a.t] = (np.vstack([A, a.A]), np.concatenate([b, a.b]))
        else:
            raise _Invalid(f"attributes must be GoalAttribute or WaypointAttribute, got {type(a).__name__}")
    if goal is None:
        raise _Invalid("goal is required unless a GoalAttribute is given")
    goal = np.asarray(goal, dtype=float).ravel()
    if goal.shape != (dof,) or not np.all(np.isfinite(goal)):
        raise _Invalid(f"goal must be a finite (dof={dof},) configuration")
    if int(n_waypoints) < 2:
        raise _Invalid(f"n_waypoints must be >= 2, got {n_waypoints}")
    times = np.array(sorted(rows))
    knots_t = np.concatenate([[0.0], times, [1.0]])
    if len(times):
        via = _solve_via_points(start, goal, knots_t, [rows[t] for t in times], tolerance)
        knots = np.vstack([start, via, goal])
    else:
        knots = np.vstack([start, goal])
    t = np.linspace(0.0, 1.0, int(n_waypoints))
    out = np.column_stack([np.interp(t, knots_t, knots[:, j]) for j in range(dof)])
    out[0], out[-1] = start, goal
    return np.ascontiguousarray(out)


def _solve_via_points(start, goal, knots_t, constraints, tolerance):
    from scipy.optimize import minimize

    m, dof = len(constraints), start.shape[0]
    dt = np.diff(knots_t)

    def unpack(x):
        return np.vstack([start, x.reshape(m, dof), goal])

    def energy(x):
        d = np.diff(unpack(x), axis=0)
        return float(np.sum(np.sum(d * d, axis=1) / dt))

    def gradient(x):
        d = np.diff(unpack(x), axis=0) / dt[:, None]
        return (2.0 * (d[:-1] - d[1:])).ravel()

    cons = []
    for j, (A, b) in enumerate(constraints):
        def fun(x, j=j, A=A, b=b):
            return b - A @ x[j * dof:(j + 1) * dof]

        def jac(x, j=j, A=A):
            J = np.zeros((A.shape[0], m * dof))
            J[:, j * dof:(j + 1) * dof] = -A
            return J

        cons.append({"type": "ineq", "fun": fun, "jac": jac})
    x0 = np.concatenate([(1 - t) * start + t * goal for t in knots_t[1:-1]])
    res = minimize(energy, x0, jac=gradient, constraints=cons, method="SLSQP",
                   options={"maxiter": 200, "ftol": 1e-12})
    worst = max(float(np.max(A @ res.x[j * dof:(j + 1) * dof] - b)) for j, (A, b) in enumerate(constraints))
    if worst > 1e-6:
        raise _Invalid(f"the waypoint attributes are infeasible (largest violation {worst:.3g}): {res.message}")
    return res.x.reshape(m, dof)
