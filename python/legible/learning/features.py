"""The goal features of thesis §4.3.2 and their domain adaptation.

:func:`goal_features` computes, in C++, six raw numbers per candidate goal (one row per goal):

====  =====================  ===========================================================
col   name                   definition (§4.3.2; c is Eq. 4.1's workspace cost, ξ̄ the
                             straight line from the start to the goal)
====  =====================  ===========================================================
0     ``distance``           ``|g - q0|`` in configuration space (rad)
1     ``goal_cost``          sum of c over the robot's body spheres at the goal
2     ``line_cost``          ``∫ sum_b c(x(ξ̄(t), b)) dt`` (trapezoid rule over N waypoints)
3     ``goal_radius``        collision-free IK neighbours of the goal along the region's free
                             direction: min(left count, right count), at most ``radius_steps``
4     ``elbow_room``         radius of the largest obstacle-free sphere at the elbow (SDF, m)
5     ``target_collision``   fraction of the last m waypoints of ξ̄ colliding with the target
====  =====================  ===========================================================

Domain adaptation (§4.3.2): distance and straight-line cost differ a lot between scenes, so
:func:`adapt_features` rescales columns 0 and 2 to [0, 1] within each situation and appends their
per-situation means (so the learner still sees how hard the scene is); :class:`FeatureScaler`
then standardises with statistics of the training set only.
"""

from __future__ import annotations

import numpy as np

from .. import _core

__all__ = ["FEATURE_NAMES", "ADAPTED_FEATURE_NAMES", "goal_features", "adapt_features", "FeatureScaler"]

#: Names of the six raw columns of :func:`goal_features`.
FEATURE_NAMES = ("distance", "goal_cost", "line_cost", "goal_radius", "elbow_room", "target_collision")
#: Names of the eight columns of :func:`adapt_features`.
ADAPTED_FEATURE_NAMES = FEATURE_NAMES + ("mean_distance", "mean_line_cost")
_NORMALISED = (0, 2)


def goal_features(problem, goals, *, n_waypoints=50, target_waypoints=10, epsilon=0.05,
                  sdf_resolution=0.02, radius_steps=8, radius_step=0.0, free_axis=-1,
                  elbow_link="", tip_link=""):
    """The raw (n_goals, 6) features of §4.3.2 for the candidate ``goals`` of ``problem``.

    Parameters
    ----------
    problem
        Any object with ``robot``, ``scene``, ``start`` (dof,), ``region`` (the
        :class:`legible.GoalRegion` the goals belong to, whose free direction the goal radius
        steps along) and ``target`` (name of the target object in the scene), e.g. a
        :class:`legible.learning.GoalSetProblem`.
    goals
        (n_goals, dof) goal configurations, one per row.
    n_waypoints, target_waypoints
        N samples of the straight line (columns 2 and 5), and m.
    epsilon, sdf_resolution
        Eq. 4.1's band and the SDF voxel size (CHOMP's defaults).
    radius_steps, radius_step, free_axis
        The goal radius search (column 3): at most ``radius_steps`` neighbours per side,
        ``radius_step`` apart (0: the free axis's span / (2 radius_steps)), along region axis
        ``free_axis`` (-1: the free rotation, yaw first).
    elbow_link
        Link whose origin is the elbow ('': the child link of joint dof/2, the middle of the
        chain: ``wam_link4`` for the WAM).

    Raises
    ------
    InvalidArgumentError
        (a ValueError) for an empty goal set, goals of the wrong width, non-finite values, an
        unknown target object or invalid options.
    ModelError
        For unknown links.
    """
    for attr in ("robot", "scene", "start", "region", "target"):
        if not hasattr(problem, attr):
            raise _core.InvalidArgumentError(f"problem must have a {attr!r} attribute")
    robot = problem.robot
    try:
        g = np.asarray(goals, dtype=float)
    except (TypeError, ValueError):
        raise _core.InvalidArgumentError(f"goals must be a (n_goals, {robot.dof}) array of numbers")
    if g.ndim == 1 and g.size == 0:
        g = g.reshape(0, robot.dof)
    if g.ndim != 2 or g.shape[0] == 0:
        raise _core.InvalidArgumentError(
            f"goals must be a non-empty (n_goals, {robot.dof}) array, got shape {g.shape}")
    return _core._goal_features(robot, problem.scene, problem.start, g, problem.region,
                                str(problem.target), int(n_waypoints), int(target_waypoints),
                                float(epsilon), float(sdf_resolution), int(radius_steps),
                                float(radius_step), int(free_axis), elbow_link, tip_link)


def _check_raw(raw, name="features"):
    f = np.asarray(raw, dtype=float)
    if f.ndim != 2 or f.shape[0] == 0 or f.shape[1] != len(FEATURE_NAMES):
        raise _core.InvalidArgumentError(
            f"{name} must be a non-empty (n_goals, {len(FEATURE_NAMES)}) array of raw goal features, "
            f"got shape {f.shape}")
    if not np.all(np.isfinite(f)):
        raise _core.InvalidArgumentError(f"{name} must be finite (it contains NaN or inf)")
    return f


def adapt_features(raw):
    """Per-situation domain adaptation of §4.3.2: (n_goals, 6) raw features of one situation ->
    (n_goals, 8). Columns 0 (distance) and 2 (line cost) are rescaled to [0, 1] within the
    situation (a column that is constant becomes 0); the situation's means of those two raw
    columns are appended as columns 6 and 7."""
    f = _check_raw(raw)
    out = np.empty((f.shape[0], len(ADAPTED_FEATURE_NAMES)))
    out[:, :6] = f
    for j, col in enumerate(_NORMALISED):
        lo, hi = f[:, col].min(), f[:, col].max()
        out[:, col] = (f[:, col] - lo) / (hi - lo) if hi > lo else 0.0
        out[:, 6 + j] = f[:, col].mean()
    return out


class FeatureScaler:
    """Standardisation after :func:`adapt_features`, fitted on training situations only: each
    column minus its training mean, over its training standard deviation (1 for a constant
    column). ``columns`` selects adapted columns (e.g. ``(0, 1, 2, 6, 7)``; None: all 8)."""

    def __init__(self, columns=None):
        self.columns = None if columns is None else tuple(int(c) for c in columns)
        self.mean_ = None
        self.scale_ = None

    def _select(self, adapted):
        return adapted if self.columns is None else adapted[:, self.columns]

    def fit(self, raw_list):
        """Fits on a list of (n_goals, 6) raw feature arrays, one per situation."""
        if len(raw_list) == 0:
            raise _core.InvalidArgumentError("FeatureScaler.fit needs at least one situation")
        x = np.vstack([self._select(adapt_features(r)) for r in raw_list])
        self.mean_ = x.mean(axis=0)
        std = x.std(axis=0)
        self.scale_ = np.where(std > 1e-12, std, 1.0)
        return self

    def transform(self, raw):
        """(n_goals, 6) raw features of one situation -> standardised adapted features."""
        if self.mean_ is None:
            raise RuntimeError("FeatureScaler is not fitted")
        return (self._select(adapt_features(raw)) - self.mean_) / self.scale_
