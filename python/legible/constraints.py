"""Trajectory-wide constraints and goal sets (thesis §4.2).

Path constraints act on every free waypoint: :class:`OrientationConstraint` (keep an object
upright, Fig. 4.13), :class:`PlaneConstraint`, :class:`LineConstraint`,
:class:`RelativeTransformConstraint` (two hands holding a box), :class:`JointLimitConstraint`,
:class:`LinearConstraint`. Goal sets free the last waypoint: a :class:`GoalRegion` (TSR-like tip
region: pose, bounds on x y z roll pitch yaw, tip offset), a configuration-space manifold
(:class:`ConfigurationGoalConstraint`) or a finite list of goal configurations
(:class:`DiscreteGoalSet`, see :func:`discrete_goal_set`). ``legible.chomp(..., goal_set=, constraints=)`` projects
every CHOMP step onto all of them at once with one sparse KKT solve (Eq. 4.16), inequalities
and joint limits by an active set.
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._core import (
    Constraint,
    ConstraintKind,
    ConfigurationGoalConstraint,
    DiscreteGoalSet,
    GoalRegion,
    GoalRegionConstraint,
    GoalSetStep,
    JointLimitConstraint,
    KktProjectionStep,
    LinearConstraint,
    LineConstraint,
    OrientationConstraint,
    PlaneConstraint,
    RelativeTransformConstraint,
)

__all__ = [
    "Constraint", "ConstraintKind", "ConfigurationGoalConstraint", "DiscreteGoalSet",
    "discrete_goal_set", "GoalRegion",
    "GoalRegionConstraint", "GoalSetStep", "JointLimitConstraint", "KktProjectionStep",
    "LinearConstraint", "LineConstraint", "OrientationConstraint", "PlaneConstraint",
    "RelativeTransformConstraint", "joint_limit_constraint", "grasp_circle", "box_region",
    "pose_matrix", "goal_constraints", "goal_configurations", "chomp_with_constraints",
]


def pose_matrix(position=(0.0, 0.0, 0.0), rotation=None):
    """A (4, 4) homogeneous transform from a position and an optional (3, 3) rotation."""
    T = np.eye(4)
    if rotation is not None:
        T[:3, :3] = np.asarray(rotation, dtype=float)
    T[:3, 3] = np.asarray(position, dtype=float)
    return T


def joint_limit_constraint(robot):
    """The robot's joint limits as a hard inequality constraint on every free waypoint."""
    lower, upper = robot.joint_limits
    return JointLimitConstraint(lower, upper)


def grasp_circle(center, radius, height=0.0, approach=(1.0, 0.0, 0.0), axis_up=True):
    """The circle of grasps around an upright, rotationally symmetric object (a bottle).

    The tip sits ``radius`` metres from the vertical axis through ``center`` (optionally within
    +-``height``/2 of it), its z axis pointing horizontally at the axis; yaw about the axis is
    free (thesis Fig. 4.11). ``approach`` picks which horizontal direction yaw 0 comes from.
    """
    center = np.asarray(center, dtype=float)
    a = np.asarray(approach, dtype=float)
    a = a - a[2] * np.array([0.0, 0.0, 1.0])
    if np.linalg.norm(a) < 1e-9 or radius < 0:
        raise _core.InvalidArgumentError("approach must have a horizontal part; radius must be >= 0")
    a /= np.linalg.norm(a)
    yaw0 = np.arctan2(a[1], a[0])
    c, s = np.cos(yaw0), np.sin(yaw0)
    frame = pose_matrix(center, [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    # Tip at -radius along the region x axis, z axis (approach) along +x, x axis down.
    offset = pose_matrix((-radius, 0.0, 0.0), [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    bounds = np.zeros((6, 2))
    bounds[2] = (-height / 2.0, height / 2.0)
    bounds[5] = (-np.pi, np.pi)
    return GoalRegion(frame, bounds, offset)


def box_region(center, half_extents, free_orientation=True, rotation=None):
    """A rectangular prism of tip positions (e.g. over a recycling bin), orientation free."""
    h = np.asarray(half_extents, dtype=float)
    if h.shape != (3,) or np.any(h < 0):
        raise _core.InvalidArgumentError("half_extents must be 3 non-negative numbers")
    bounds = np.zeros((6, 2))
    bounds[:3, 0], bounds[:3, 1] = -h, h
    if free_orientation:
        bounds[3:] = (-np.pi, np.pi)
        bounds[4] = (-np.pi / 2 + 1e-3, np.pi / 2 - 1e-3)
    return GoalRegion(pose_matrix(center, rotation), bounds)


def discrete_goal_set(robot, goals):
    """A finite configuration-space goal set for ``robot``: ``goals`` is a (k, dof) array-like,
    one goal configuration per row (a single (dof,) configuration counts as k = 1).

    In Goal Set CHOMP each step puts the free endpoint exactly on the member nearest the end of
    the unconstrained step (the Euclidean projection of Eq. 4.19 onto a finite set), with either
    projection rule. Raises InvalidArgumentError for an empty set, a column count other than the
    robot's dof, or non-finite entries.
    """
    dof = robot.dof
    try:
        g = np.array(goals, dtype=float)
    except (TypeError, ValueError):
        raise _core.InvalidArgumentError(
            f"goal_set must be a (k, {dof}) array of goal configurations for the robot's {dof} joints")
    if g.ndim == 1 and g.shape[0] == dof:
        g = g[None, :]
    if g.ndim != 2 or g.shape[0] == 0 or g.shape[1] != dof:
        raise _core.InvalidArgumentError(
            f"goal_set must be a (k >= 1, {dof}) array of goal configurations for the robot's "
            f"{dof} joints, got shape {g.shape}")
    if not np.all(np.isfinite(g)):
        raise _core.InvalidArgumentError("goal_set must be finite (it contains NaN or inf)")
    return DiscreteGoalSet(np.ascontiguousarray(g))


def _is_configuration_list(goal_set):
    """Whether a ``goal_set`` argument is an array-like of configurations (not regions or
    constraints)."""
    if isinstance(goal_set, np.ndarray):
        return True
    if isinstance(goal_set, (list, tuple)):
        return len(goal_set) > 0 and not any(isinstance(i, (GoalRegion, Constraint)) for i in goal_set)
    return False


def goal_constraints(robot, goal_set, link=""):
    """The list of goal Constraints a ``goal_set`` argument stands for: a GoalRegion (for the
    robot's tip, or ``link``), a Constraint, a list of them, or a (k, dof) array-like of goal
    configurations (one :class:`DiscreteGoalSet`)."""
    if _is_configuration_list(goal_set):
        return [discrete_goal_set(robot, goal_set)]
    items = goal_set if isinstance(goal_set, (list, tuple)) else [goal_set]
    if len(items) == 0:
        raise _core.InvalidArgumentError("goal_set must not be empty")
    out = []
    for item in items:
        if isinstance(item, GoalRegion):
            out.append(GoalRegionConstraint(robot, item, link=link or ""))
        elif isinstance(item, Constraint):
            out.append(item)
        else:
            raise _core.InvalidArgumentError(
                f"goal_set entries must be GoalRegion or Constraint, got {type(item).__name__}")
    return out


def goal_configurations(robot, region, seeds, link="", tolerance=1e-8):
    """Configurations whose tip lies in ``region``, one per seed that converges (IK by damped
    least squares within the joint limits); shape (k, dof), possibly k = 0."""
    c = GoalRegionConstraint(robot, region, link=link or "")
    out = []
    for seed in np.atleast_2d(np.asarray(seeds, dtype=float)):
        q = c.ik(seed, tolerance=tolerance)
        if q is not None:
            out.append(q)
    return np.ascontiguousarray(np.array(out).reshape(len(out), robot.dof))


def chomp_with_constraints(robot, scene, start, goal, n_waypoints, init, options, goal_set,
                           constraints, projection, straight_line=None):
    """The goal-set / constrained call of ``legible.chomp`` (see its docstring); kept for callers
    of this name. ``straight_line`` is unused (the initial trajectory is built in C++)."""
    from .optimization import TrajectoryProblem
    problem = TrajectoryProblem(robot, scene, start=start, goal=goal, goal_set=goal_set,
                                n_waypoints=100 if init is not None else n_waypoints, initial=init,
                                constraints=constraints, projection=projection)
    return _core._plan(problem, options)
