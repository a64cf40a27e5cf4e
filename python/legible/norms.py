"""Trajectory norms for demonstration adaptation (thesis §5.2.1, Figs. 5.4-5.7).

A norm object here is a *recipe*: it knows its kind and parameters and builds the compiled
``legible._core.TrajectoryNorm`` for a given number of waypoints N (cached), so the same
``norms.velocity()`` serves demonstrations of any length. ``adapt``, ``DMP`` and ``learn_norm``
accept these objects (or a compiled ``TrajectoryNorm``), and so does CHOMP as its step metric
(``legible.chomp(..., metric=norms.jerk())``): it uses the norm's block over its free rows,
``TrajectoryNorm.metric(free_end)``, a :class:`legible.Metric` (time-only norms only).

Every norm measures trajectories with t_i = i/(N-1); the finite-difference norms are scaled so
that x^T M x is the discrete ∫|x^(k)|^2 dt. ``free_translations=True`` selects the domain of
Eqs. 5.6-5.8 (trajectories translated to start at 0; the matrix drops the start waypoint).
"""

from __future__ import annotations

import numbers

import numpy as np
import scipy.sparse as sp

from . import _core
from ._core import InvalidArgumentError

__all__ = ["Norm", "velocity", "acceleration", "jerk", "reweighted", "coupled", "custom"]


class Norm:
    """A trajectory norm recipe; ``build(n_waypoints, dof)`` gives the compiled norm."""

    def __init__(self, kind, builder, free_translations=False, fixed_waypoints=None,
                 fixed_dof=None, params=None):
        self.kind = kind
        self.free_translations = bool(free_translations)
        self._builder = builder
        self._fixed_waypoints = fixed_waypoints
        self._fixed_dof = fixed_dof
        self._params = params or {}
        self._cache = {}

    @property
    def n_waypoints(self):
        """Waypoint count the norm is tied to, or None if it adapts to any length."""
        return self._fixed_waypoints

    @property
    def dof(self):
        """Joint count of a joint-coupled norm, or None if it applies to any dof."""
        return self._fixed_dof

    def build(self, n_waypoints, dof=None):
        """The compiled ``_core.TrajectoryNorm`` for ``n_waypoints`` (and ``dof`` if coupled)."""
        n_waypoints = int(n_waypoints)
        if self._fixed_waypoints is not None and n_waypoints != self._fixed_waypoints:
            raise InvalidArgumentError(
                f"norm '{self.kind}' is defined for {self._fixed_waypoints} waypoints, "
                f"the trajectory has {n_waypoints}")
        if self._fixed_dof is not None and dof is not None and int(dof) != self._fixed_dof:
            raise InvalidArgumentError(
                f"norm '{self.kind}' couples {self._fixed_dof} joints, the trajectory has {dof}")
        key = (n_waypoints, None if self._fixed_dof is None else self._fixed_dof)
        if key not in self._cache:
            if n_waypoints < 3:
                raise InvalidArgumentError(
                    f"n_waypoints must be at least 3 (start, one free waypoint, goal), got "
                    f"{n_waypoints}")
            self._cache[key] = self._builder(n_waypoints)
        return self._cache[key]

    def matrix(self, n_waypoints, dof=None):
        """Dense norm matrix for N waypoints: (N, N), (N-1, N-1) with free translations, or
        over the waypoint-major (n * dof) space for joint-coupled norms."""
        return np.ascontiguousarray(self.build(n_waypoints, dof).matrix.toarray())

    def __repr__(self):
        extra = "".join(f", {k}={v!r}" for k, v in self._params.items())
        return f"Norm(kind={self.kind!r}, free_translations={self.free_translations}{extra})"


def _check_bool(value, name):
    if not isinstance(value, (bool, np.bool_)):
        raise InvalidArgumentError(f"{name} must be a bool, got {type(value).__name__}")
    return bool(value)


def velocity(free_translations=False):
    """Velocity norm A = (N-1) D1^T D1 of Eq. 4.7 (the norm DMPs use, Theorem 1)."""
    ft = _check_bool(free_translations, "free_translations")
    return Norm("velocity", lambda n: _core.TrajectoryNorm.velocity(n, ft), ft)


def acceleration(free_translations=False):
    """Acceleration norm (N-1)^3 D2^T D2 (endpoints held still outside [0, 1])."""
    ft = _check_bool(free_translations, "free_translations")
    return Norm("acceleration", lambda n: _core.TrajectoryNorm.acceleration(n, ft), ft)


def jerk(free_translations=False):
    """Jerk norm (N-1)^5 D3^T D3: minimum-jerk demonstrations adapt to minimum jerk (Fig. 5.4)."""
    ft = _check_bool(free_translations, "free_translations")
    return Norm("jerk", lambda n: _core.TrajectoryNorm.jerk(n, ft), ft)


def _segment_weights(weights, n):
    if callable(weights):
        mid = (np.arange(n - 1) + 0.5) / (n - 1)
        w = np.asarray([weights(t) for t in mid], dtype=float)
    else:
        w = np.asarray(weights, dtype=float)
    if w.ndim != 1 or w.shape[0] != n - 1:
        raise InvalidArgumentError(
            f"weights must have N-1 = {n - 1} entries (one per segment), got shape {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise InvalidArgumentError("weights must be finite and positive")
    return w


def reweighted(weights, free_translations=False):
    """Velocity norm with reweighted rows, (N-1) D1^T diag(w) D1 (Fig. 5.5).

    ``weights`` is an array of N-1 positive segment weights, or a callable w(t) evaluated at
    the segment midpoints (then any N works). Low weight in the middle lets the adaptation keep
    a demonstration's fast middle and slow ends.
    """
    ft = _check_bool(free_translations, "free_translations")
    fixed = None
    if not callable(weights):
        arr = np.asarray(weights, dtype=float)
        if arr.ndim != 1:
            raise InvalidArgumentError(f"weights must be 1-D, got shape {arr.shape}")
        fixed = arr.shape[0] + 1
    return Norm("reweighted",
                lambda n: _core.TrajectoryNorm.reweighted(_segment_weights(weights, n), ft),
                ft, fixed_waypoints=fixed)


def _waypoint_index(value, n, name):
    if isinstance(value, (numbers.Integral, np.integer)) and not isinstance(value, bool):
        index = int(value)
    elif isinstance(value, numbers.Real) and 0.0 <= float(value) <= 1.0:
        index = int(round(float(value) * (n - 1)))
    else:
        raise InvalidArgumentError(
            f"{name} must be a waypoint index (int) or a time in [0, 1] (float), got {value!r}")
    if not 0 <= index < n:
        raise InvalidArgumentError(f"{name} = {index} is outside [0, {n})")
    return index


def coupled(pairs=(), weight=1.0, base=None, joint_coupling=None, free_translations=False):
    """A norm with coupled time points and/or coupled joints (Fig. 5.6).

    ``pairs``: (i, j) or (i, j, weight) entries adding weight * |x_i - x_j|^2, with i, j waypoint
    indices (int) or times in [0, 1] (float), e.g. the two ends of a loop. ``base`` is the time
    norm they are added to (default velocity). ``joint_coupling`` is a dof x dof SPD matrix J:
    the norm becomes M ⊗ J, which couples joints in the adaptation.
    """
    ft = _check_bool(free_translations, "free_translations")
    if base is None:
        base = velocity(ft)
    if not isinstance(base, Norm) or base.dof is not None:
        raise InvalidArgumentError("base must be a time-only legible.norms norm")
    if base.free_translations != ft:
        raise InvalidArgumentError("base.free_translations must equal free_translations")
    entries = []
    for p in pairs:
        if len(p) not in (2, 3):
            raise InvalidArgumentError(f"each pair must be (i, j) or (i, j, weight), got {p!r}")
        w = float(p[2]) if len(p) == 3 else float(weight)
        if not np.isfinite(w) or w <= 0:
            raise InvalidArgumentError(f"coupling weight must be positive, got {w}")
        entries.append((p[0], p[1], w))
    joints = None
    if joint_coupling is not None:
        joints = np.asarray(joint_coupling, dtype=float)
        if joints.ndim != 2 or joints.shape[0] != joints.shape[1]:
            raise InvalidArgumentError(
                f"joint_coupling must be a square dof x dof matrix, got shape {joints.shape}")

    def build(n):
        norm = base.build(n)
        for i, j, w in entries:
            norm = norm.with_coupled_waypoints(_waypoint_index(i, n, "pair index"),
                                               _waypoint_index(j, n, "pair index"), w)
        if joints is not None:
            norm = norm.with_joint_coupling(joints)
        return norm

    return Norm("coupled", build, ft, fixed_waypoints=base.n_waypoints,
                fixed_dof=None if joints is None else joints.shape[0],
                params={"pairs": [(i, j) for i, j, _ in entries]})


def custom(matrix, free_translations=False, dof=None):
    """A user SPD norm matrix.

    Time-only (``dof=None``): (N, N), or (N-1, N-1) with free translations, applied to every
    joint. General (``dof`` given): over the waypoint-major (n * dof) space, coupling joints.
    Accepts a dense array-like or a scipy.sparse matrix; checks symmetry and definiteness.
    """
    ft = _check_bool(free_translations, "free_translations")
    m = sp.csc_matrix(matrix, dtype=float) if sp.issparse(matrix) else None
    if m is None:
        dense = np.asarray(matrix, dtype=float)
        if dense.ndim != 2 or dense.shape[0] != dense.shape[1]:
            raise InvalidArgumentError(f"matrix must be square, got shape {dense.shape}")
        if not np.all(np.isfinite(dense)):
            raise InvalidArgumentError("matrix contains NaN or inf")
        m = sp.csc_matrix(dense)
    size = m.shape[0]
    if dof is None:
        n_fixed = size + (1 if ft else 0)
        compiled = _core.TrajectoryNorm.from_time_matrix(m, ft)
    else:
        dof = int(dof)
        if dof < 1 or size % dof:
            raise InvalidArgumentError(f"matrix size {size} must be a positive multiple of dof={dof}")
        n_fixed = size // dof + (1 if ft else 0)
        compiled = _core.TrajectoryNorm.general(m, dof, ft)
    return Norm("custom", lambda n: compiled, ft, fixed_waypoints=n_fixed, fixed_dof=dof)


def resolve(norm, n_waypoints, dof):
    """The compiled norm for a trajectory of ``n_waypoints`` x ``dof`` (default velocity)."""
    if norm is None:
        norm = velocity()
    if isinstance(norm, _core.TrajectoryNorm):
        return norm
    if isinstance(norm, Norm):
        return norm.build(n_waypoints, dof)
    raise InvalidArgumentError(
        f"norm must be a legible.norms norm or a TrajectoryNorm, got {type(norm).__name__}")
