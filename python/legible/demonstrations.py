"""Predictable motion from demonstrations (thesis §5.2).

- ``adapt``: Hilbert-norm adaptation of a demonstration to a new start and goal (Eq. 5.1; with
  free translations Eqs. 5.6-5.8), closed form, endpoints hit exactly.
- ``DMP``: a Dynamic Movement Primitive as a spring-damper tracking a moving target
  (Eqs. 5.9-5.14); its target adaptation is Eq. 5.8 with M = A (Theorem 1), and it can adapt the
  target under any norm instead (Aside 1).
- ``learn_norm``: learn the norm from example adaptations (Eqs. 5.16-5.19).
- ``adapt_with_obstacles``: CHOMP with ||xi - xi_D||_M^2 as the prior plus obstacles (§5.2.3).
"""

from __future__ import annotations

import numpy as np

from . import _core
from . import norms as _norms
from ._core import InvalidArgumentError
from .norm_learning import LearnedNorm, learn_norm, norm_error

__all__ = ["adapt", "DMP", "learn_norm", "LearnedNorm", "norm_error", "adapt_with_obstacles"]


def _trajectory(demo, name="demo"):
    arr = np.asarray(demo, dtype=float)
    if arr.ndim != 2:
        raise InvalidArgumentError(f"{name} must be a 2-D (N, dof) array, got shape {arr.shape}")
    if arr.shape[0] < 3:
        raise InvalidArgumentError(
            f"{name} must have at least 3 waypoints (start, one free waypoint, goal), got "
            f"{arr.shape[0]}")
    if arr.shape[1] < 1:
        raise InvalidArgumentError(f"{name} must have at least one joint column")
    if not np.all(np.isfinite(arr)):
        raise InvalidArgumentError(f"{name} contains NaN or inf")
    return np.ascontiguousarray(arr)


def _endpoint(x, dof, name):
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 1 or arr.shape[0] != dof:
        raise InvalidArgumentError(f"{name} must have shape ({dof},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidArgumentError(f"{name} contains NaN or inf")
    return arr


def adapt(demo, start, goal, norm=None):
    """Adapt a demonstration to new endpoints by Hilbert-norm minimisation (Eq. 5.1).

    Parameters
    ----------
    demo : (N, dof) array-like, N >= 3
        The demonstrated trajectory xi_D (t_i = i/(N-1)).
    start, goal : (dof,) array-like
        The new endpoints; the result hits them exactly.
    norm : legible.norms norm or TrajectoryNorm, optional
        The inner product M; default ``norms.velocity()`` (the norm DMPs use, Theorem 1).

    Returns
    -------
    (N, dof) ndarray: argmin ||xi_D - xi||_M^2 subject to xi(0) = start, xi(1) = goal.
    """
    d = _trajectory(demo)
    s = _endpoint(start, d.shape[1], "start")
    g = _endpoint(goal, d.shape[1], "goal")
    compiled = _norms.resolve(norm, d.shape[0], d.shape[1])
    return _core._adapt(d, s, g, compiled)


class DMP:
    """Dynamic Movement Primitive (Eqs. 5.9-5.14) as a spring-damper tracking a moving target.

    ``tau**2 y'' = K (T(z) - y) - D tau y'`` with ``K = alpha * beta``, ``D = alpha``, phase
    ``u = exp(-alpha_phase t / tau)`` (Eq. 5.10) normalised to z in [0, 1], target
    ``T(z) = s + z (g - s) + f(z)`` (Eq. 5.12) whose deviation f is fitted with ``n_basis``
    Gaussian basis functions. ``norm`` (optional) adapts the target under that norm instead of
    Eq. 5.14 (Aside 1); the default reproduces the classic DMP, which is Eq. 5.8 with the
    velocity norm in z (Theorem 1).
    """

    def __init__(self, n_basis=30, alpha=25.0, beta=6.25, tau=1.0, alpha_phase=4.0, norm=None,
                 regularization=1e-8):
        self.n_basis = int(n_basis)
        self.alpha = float(alpha)
        self.beta = float(beta)
        self.tau = float(tau)
        self.alpha_phase = float(alpha_phase)
        self.norm = norm
        self.regularization = float(regularization)
        if self.n_basis < 1:
            raise InvalidArgumentError(f"n_basis must be >= 1, got {n_basis}")
        for name in ("alpha", "beta", "tau", "alpha_phase"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise InvalidArgumentError(f"{name} must be positive and finite, got {value}")
        self._core = None

    def fit(self, demo):
        """Fit the forcing term to a demonstration (N, dof), N >= 3, lasting tau; returns self."""
        d = _trajectory(demo)
        self._core = _core.Dmp.fit(d, self.n_basis, self.alpha, self.beta, self.alpha_phase,
                                   self.tau, self.regularization)
        return self

    def _fitted(self):
        if self._core is None:
            raise InvalidArgumentError("DMP is not fitted: call fit(demo) first")
        return self._core

    def _samples(self, n_waypoints, tau):
        tau = self.tau if tau is None else float(tau)
        if not np.isfinite(tau) or tau <= 0:
            raise InvalidArgumentError(f"tau must be positive and finite, got {tau}")
        if n_waypoints is None:
            # Keep the demonstration's sample rate: a longer movement gets more samples.
            n_waypoints = int(round((self._fitted().demo_waypoints - 1) * tau / self.tau)) + 1
        n_waypoints = int(n_waypoints)
        if n_waypoints < 3:
            raise InvalidArgumentError(f"n_waypoints must be at least 3, got {n_waypoints}")
        return n_waypoints, tau

    def target(self, start, goal, n_waypoints=None, tau=None):
        """The adapted moving target T^ (Eq. 5.14, or norm-adapted with ``norm``), (n, dof)."""
        core = self._fitted()
        n, _ = self._samples(n_waypoints, tau)
        s = _endpoint(start, core.dof, "start")
        g = _endpoint(goal, core.dof, "goal")
        if self.norm is None:
            return core.target(s, g, n)
        return core.target(s, g, _norms.resolve(self.norm, n, core.dof))

    def rollout(self, start, goal, n_waypoints=None, tau=None, return_times=False):
        """Roll the DMP out from rest at ``start`` towards ``goal``.

        ``tau`` scales the duration (default the DMP's tau); ``n_waypoints`` defaults to the
        demonstration's sample rate over that duration. Returns the (n, dof) trajectory, and
        the (n,) time stamps in seconds when ``return_times``.
        """
        core = self._fitted()
        n, tau = self._samples(n_waypoints, tau)
        traj = core.track(self.target(start, goal, n, tau))
        if return_times:
            return traj, core.times(n, tau)
        return traj

    @property
    def weights(self):
        """Basis weights theta, (n_basis, dof)."""
        return self._fitted().weights

    def __repr__(self):
        state = "fitted" if self._core is not None else "unfitted"
        return (f"DMP(n_basis={self.n_basis}, alpha={self.alpha}, beta={self.beta}, "
                f"tau={self.tau}, alpha_phase={self.alpha_phase}, norm={self.norm!r}, {state})")


def adapt_with_obstacles(robot, scene, demo, start, goal, norm=None, options=None,
                         obstacle_weight=None, **option_overrides):
    """Adapt a demonstration among obstacles (§5.2.3): CHOMP on ||xi - xi_D||_M^2 + alpha U_obs.

    Starts from the obstacle-free adaptation ``adapt(demo, start, goal, norm)``; the prior's
    minimiser is that adaptation, so without obstacles the result is the adaptation itself.
    ``options`` / keyword overrides are ``legible.ChompOptions`` fields. Returns a ``Result``.
    """
    from .optimization import _resolve_options  # CHOMP's option handling, shared

    d = _trajectory(demo)
    dof = d.shape[1]  # the C++ call checks it against the robot's
    s = _endpoint(start, dof, "start")
    g = _endpoint(goal, dof, "goal")
    if obstacle_weight is not None:
        option_overrides["obstacle_weight"] = obstacle_weight
    opts = _resolve_options(options, option_overrides)
    compiled = _norms.resolve(norm, d.shape[0], dof)
    return _core._adapt_with_obstacles(robot, scene, d, s, g, compiled, opts)
