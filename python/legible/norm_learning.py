"""Learning the adaptation norm from example adaptations (thesis §5.2.3, Eqs. 5.16-5.19).

Given demonstrations xi_i with different endpoints, find M such that every xi_j is the
M-closest trajectory to xi_i between xi_j's endpoints (Eq. 5.16). Following Maximum Margin
Planning (Eq. 5.18, zero loss), minimise

    F(M) = sum_{i != j} ||xi_i - xi_j||_M^2 - min_{xi: endpoints of xi_j} ||xi_i - xi||_M^2

by the projected (sub)gradient of Eq. 5.19, G = sum d_ij d_ij^T - d*_ij d*_ij^T with
d*_ij = xi_i - xi*_ij, followed by a projection onto the positive-definite cone. F is
homogeneous in M (M -> 0 would be a trivial minimiser), so the scale is fixed by trace M = n:
the projection is onto {eigenvalues >= floor, trace n}, a convex set on which F is convex.

Every inner minimiser has the closed form xi*_ij - xi_i = W S^-1 E^T (xi_j - xi_i) with
W = M^-1 E, S = E^T W, E the constrained entries (the last waypoint with free translations,
the first and last otherwise). Hence sum d* d*^T = W S^-1 Q S^-1 W^T with Q = sum_ij of the
endpoint changes' outer products, so a step costs one factorisation of M whatever the number
of pairs, and F = tr(M G_D) - tr(S^-1 Q). The steps are accelerated (FISTA momentum with a
restart when F rises) with a backtracking step length; F = 0 exactly at a norm that explains
ideal data.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.linalg as sla

from . import _core
from .norms import Norm
from ._core import InvalidArgumentError

__all__ = ["learn_norm", "LearnedNorm", "norm_error"]


class LearnedNorm(Norm):
    """A norm learned by ``learn_norm``; usable wherever a ``legible.norms`` norm is.

    Attributes: ``matrix_`` (dense learned matrix), ``objective_history`` (F per iteration),
    ``iterations``, ``converged``, ``step_times_s`` (wall time of each subgradient step),
    ``evaluations`` (objective + gradient evaluations, including backtracking).
    """

    def __init__(self, matrix, n_waypoints, free_translations, dof, history, step_times,
                 converged, evaluations=0):
        self.matrix_ = matrix
        self.evaluations = evaluations
        self.objective_history = np.asarray(history)
        self.step_times_s = np.asarray(step_times)
        self.iterations = len(step_times)
        self.converged = converged
        sparse = _as_csc(matrix)
        if dof is None:
            compiled = _core.TrajectoryNorm.from_time_matrix(sparse, free_translations)
        else:
            compiled = _core.TrajectoryNorm.general(sparse, dof, free_translations)
        super().__init__("learned", lambda n: compiled, free_translations,
                         fixed_waypoints=n_waypoints, fixed_dof=dof)

    def __repr__(self):
        return (f"LearnedNorm(n_waypoints={self.n_waypoints}, dof={self.dof}, "
                f"free_translations={self.free_translations}, iterations={self.iterations}, "
                f"objective={self.objective_history[-1]:.3g}, converged={self.converged})")


def _as_csc(m):
    import scipy.sparse as sp
    return sp.csc_matrix(m)


def _setup(demos, free_translations, joint_coupling):
    if isinstance(demos, np.ndarray) and demos.ndim == 3:
        demos = list(demos)
    if not isinstance(demos, (list, tuple)) or len(demos) < 2:
        raise InvalidArgumentError("demos must be a sequence of at least 2 (N, dof) trajectories")
    arrs = [np.asarray(d, dtype=float) for d in demos]
    shape = arrs[0].shape
    for k, a in enumerate(arrs):
        if a.ndim != 2 or a.shape != shape:
            raise InvalidArgumentError(
                f"demos[{k}] must have the shape of demos[0] {shape}, got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise InvalidArgumentError(f"demos[{k}] contains NaN or inf")
    n_wp, dof = shape
    if n_wp < 3:
        raise InvalidArgumentError(f"demos must have at least 3 waypoints, got {n_wp}")
    samples = []
    for a in arrs:
        x = a[1:] - a[0] if free_translations else a
        samples.append(x.reshape(-1, 1) if joint_coupling else x)
    rows = samples[0].shape[0]
    block = dof if joint_coupling else 1
    last = np.arange(rows - block, rows)
    constrained = last if free_translations else np.concatenate([np.arange(block), last])
    return samples, rows, constrained, n_wp, dof


def _statistics(samples, constrained):
    """G_D = sum d d^T over ordered pairs, Q = sum of the endpoint changes' outer products."""
    x = np.stack(samples)                      # (D, rows, cols)
    count = x.shape[0]
    total = x.sum(axis=0)
    second = np.einsum("drc,dsc->rs", x, x)    # sum_d X_d X_d^T
    # sum_{i != j} (X_i - X_j)(X_i - X_j)^T = 2 D sum X X^T - 2 (sum X)(sum X)^T
    g_d = 2.0 * count * second - 2.0 * total @ total.T
    q = g_d[np.ix_(constrained, constrained)]
    return g_d, q


def _project(m, floor):
    """Euclidean projection onto {M = M^T, eigenvalues >= floor, trace M = rows}: the
    eigenvalues go onto that capped simplex (lambda_i = max(mu_i - theta, floor), theta
    from the sorted eigenvalues). The set is convex, so projected steps on the convex F converge."""
    m = 0.5 * (m + m.T)
    mu, v = np.linalg.eigh(m)
    rows = m.shape[0]
    # With the k largest eigenvalues above the floor, theta = (sum top-k - (rows - (rows-k)
    # floor)) / k; take the k whose theta is consistent (exact, O(rows log rows)).
    desc = mu[::-1]
    k = np.arange(1, rows + 1)
    theta = (np.cumsum(desc) - (rows - (rows - k) * floor)) / k
    valid = desc - theta > floor
    kk = int(np.max(np.nonzero(valid)[0])) if np.any(valid) else 0
    lam = np.maximum(mu - theta[kk], floor)
    lam *= rows / lam.sum()
    m = (v * lam) @ v.T
    return 0.5 * (m + m.T)


def learn_norm(demos, free_translations=True, joint_coupling=False, max_iterations=500,
               tolerance=1e-14, initial=None, eigenvalue_floor=1e-8):
    """Learn the adaptation norm M from demonstrations with different endpoints (Eq. 5.19).

    Parameters
    ----------
    demos : sequence of (N, dof) arrays, at least 2 (ideal data needs 2 with free
        translations, 3 in general, §5.2.4).
    free_translations : learn M~ over waypoints 1..N-1 of start-translated trajectories
        (Eqs. 5.6-5.8, as in §5.2.4); False learns M over all N waypoints (Eq. 5.1).
    joint_coupling : learn a general matrix over the (n * dof) space instead of one time
        matrix shared by all joints.
    max_iterations, tolerance : stop after that many steps or when F <= tolerance * F(M_0).
    initial : optional starting matrix (default: the identity).
    eigenvalue_floor : smallest eigenvalue kept by the PD projection (the mean is 1).

    Returns
    -------
    LearnedNorm, usable in ``adapt``, ``DMP(norm=...)`` and ``adapt_with_obstacles``.
    """
    samples, rows, constrained, n_wp, dof = _setup(demos, bool(free_translations),
                                                   bool(joint_coupling))
    g_d, q = _statistics(samples, constrained)
    if initial is None:
        # The identity (every waypoint adapts on its own) keeps the first steps away from the
        # PD boundary; starting at the velocity norm A, close to singular, converged slower.
        m = np.eye(rows)
    else:
        m = np.asarray(initial, dtype=float)
        if m.shape != (rows, rows):
            raise InvalidArgumentError(f"initial must have shape {(rows, rows)}, got {m.shape}")
        m = _project(m, eigenvalue_floor)
    e = np.zeros((rows, len(constrained)))
    e[constrained, np.arange(len(constrained))] = 1.0

    def objective(mat):
        chol = sla.cho_factor(mat)
        w = sla.cho_solve(chol, e)
        s = e.T @ w
        s_inv_q = np.linalg.solve(s, q)
        value = float(np.sum(mat * g_d) - np.trace(s_inv_q))
        grad = g_d - w @ np.linalg.solve(s, s_inv_q.T).T @ w.T   # W S^-1 Q S^-1 W^T (Eq. 5.19)
        return value, 0.5 * (grad + grad.T)

    # Accelerated projected gradient (FISTA) with backtracking on the quadratic upper bound
    # and a function-value restart of the momentum; F is convex on the projection's set.
    f, grad = objective(m)
    f0 = max(abs(f), 1e-300)
    step = 1.0 / max(np.linalg.norm(grad), 1e-300)
    y, f_y, g_y, momentum = m, f, grad, 1.0
    history, times, converged = [f], [], f <= tolerance * f0
    evaluations = 1
    for _ in range(max_iterations):
        if converged or step < 1e-30:
            break
        t0 = time.perf_counter()
        while True:
            candidate = _project(y - step * g_y, eigenvalue_floor)
            f_new, g_new = objective(candidate)
            evaluations += 1
            diff = candidate - y
            bound = f_y + float(np.sum(g_y * diff)) + float(np.sum(diff * diff)) / (2.0 * step)
            if f_new <= bound + 1e-12 * abs(f_y) or step < 1e-30:
                break
            step *= 0.5
        if f_new > f:
            # Momentum overshot: restart from the best iterate.
            y, f_y, g_y, momentum = m, f, grad, 1.0
            times.append(time.perf_counter() - t0)
            continue
        next_momentum = 0.5 * (1.0 + np.sqrt(1.0 + 4.0 * momentum * momentum))
        extrapolated = _project(candidate + ((momentum - 1.0) / next_momentum) * (candidate - m),
                                eigenvalue_floor)
        m, f, grad, momentum = candidate, f_new, g_new, next_momentum
        y = extrapolated
        f_y, g_y = objective(y)
        evaluations += 1
        step *= 1.5
        history.append(f)
        times.append(time.perf_counter() - t0)
        converged = f <= tolerance * f0
    return LearnedNorm(m, n_wp, bool(free_translations), dof if joint_coupling else None,
                       history, times, converged, evaluations)


def _constrained_columns(norm_matrix, free_translations, dof):
    rows = norm_matrix.shape[0]
    block = 1 if dof is None else dof
    last = np.arange(rows - block, rows)
    idx = last if free_translations else np.concatenate([np.arange(block), last])
    e = np.zeros((rows, len(idx)))
    e[idx, np.arange(len(idx))] = 1.0
    return np.linalg.solve(norm_matrix, e)


def norm_error(learned, true, n_waypoints=None):
    """Norm error of §5.2.4: the part of the learned M^-1 E (normalised) orthogonal to the
    true one; with free translations and no joint coupling, the component of the normalised
    last row of M~^-1 orthogonal to the true normalised row. 0 when the norms adapt alike.

    ``learned`` and ``true`` are norms (legible.norms / LearnedNorm) or matrices of equal shape.
    """
    def dense(x):
        if isinstance(x, Norm):
            n = x.n_waypoints if x.n_waypoints is not None else n_waypoints
            if n is None:
                raise InvalidArgumentError("n_waypoints is needed for a norm of any length")
            return x.matrix(n), x.free_translations, x.dof
        return np.asarray(x, dtype=float), None, None

    ml, ft_l, dof_l = dense(learned)
    mt, ft_t, dof_t = dense(true)
    if ml.shape != mt.shape:
        raise InvalidArgumentError(f"norm shapes differ: {ml.shape} vs {mt.shape}")
    ft = ft_l if ft_l is not None else (ft_t if ft_t is not None else True)
    dof = dof_l if dof_l is not None else dof_t
    ql, _ = np.linalg.qr(_constrained_columns(ml, ft, dof))
    qt, _ = np.linalg.qr(_constrained_columns(mt, ft, dof))
    residual = ql - qt @ (qt.T @ ql)
    return float(np.linalg.norm(residual) / np.sqrt(ql.shape[1]))
