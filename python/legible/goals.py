"""Workspace goals: a tip pose (4x4) or a ``GoalRegion`` wherever a planner takes a goal.

A user who wants "the hand here, pointing there" should not have to run IK first. The rules,
shared by every planner:

- A (4, 4) pose is the goal region of that pose within MoveIt's default goal tolerances
  (1e-4 m per axis, 1e-3 rad per roll-pitch-yaw angle): ``pose_goal(T)``; ``pose_goal(T, 1e-3,
  1e-2)`` loosens them. Any other array is a joint configuration as before.
- ``chomp`` treats a region goal as a goal set (thesis §4.2.3): the last waypoint is free inside
  the region and starts at the configuration ``plan()`` chooses in C++ (``region_configuration``
  below is the same choice); when IK finds none, the call returns status ``goal_unreachable``.
- ``plan_functional`` (OMPL) draws goal configurations in the region by IK from seeded restarts
  and plans to any of them (``GoalRegion`` support of ``legible.functional``).
- The observer-aware planners (``plan_predictable/legible/deceptive``) need one goal
  configuration per goal: ``region_configuration`` solves 6-D IK into the region from ``start``
  and then from seeded random configurations, drops solutions in collision, and keeps the one
  nearest ``start``. A configuration observer watches those configurations; an end-effector
  observer watches the region centres' positions (orientation is not part of its model).
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._core import GoalRegion, GoalRegionConstraint

__all__ = ["pose_goal", "as_goal_region", "region_configuration", "observer_goals"]

#: MoveIt's default goal tolerances (position in m, orientation in rad).
POSITION_TOLERANCE, ORIENTATION_TOLERANCE = 1e-4, 1e-3


def pose_goal(pose, position_tolerance: float = POSITION_TOLERANCE,
              orientation_tolerance: float = ORIENTATION_TOLERANCE) -> GoalRegion:
    """The ``GoalRegion`` of a tip pose (4, 4) within the given tolerances (symmetric bounds on
    x, y, z in m and roll, pitch, yaw in rad, in the pose's frame)."""
    for name, value in (("position_tolerance", position_tolerance), ("orientation_tolerance", orientation_tolerance)):
        if not (np.isfinite(value) and value >= 0):
            raise _core.InvalidArgumentError(f"{name} must be finite and >= 0, got {value}")
    bounds = np.array([[-position_tolerance, position_tolerance]] * 3
                      + [[-orientation_tolerance, orientation_tolerance]] * 3)
    return GoalRegion(np.asarray(pose, dtype=float), bounds)


def as_goal_region(goal):
    """``goal`` as a GoalRegion if it is one or a (4, 4) pose, else None (a configuration)."""
    if isinstance(goal, GoalRegion):
        return goal
    if isinstance(goal, (list, tuple, np.ndarray)):
        try:
            arr = np.asarray(goal, dtype=float)
        except (TypeError, ValueError):
            return None
        if arr.shape == (4, 4):
            return pose_goal(arr)
    return None


def region_configuration(robot, region, start=None, scene=None, seed=0, attempts=16):
    """A configuration with the robot's first tip in ``region`` (a GoalRegion or a (4, 4)
    pose), collision-free in ``scene`` (and with itself), nearest ``start`` among the solutions
    of 6-D damped-least-squares IK from ``start`` and from ``attempts`` random configurations
    drawn with ``seed``: the choice ``plan()`` makes for a region goal (C++
    ``GoalRegionConstraint.choose_configuration``, the one owner). Raises PlanningError when
    none is found."""
    region = as_goal_region(region)
    if region is None:
        raise _core.InvalidArgumentError("region must be a GoalRegion or a (4, 4) pose")
    q = GoalRegionConstraint(robot, region).choose_configuration(start, scene, int(seed), int(attempts))
    if q is None:
        raise _core.PlanningError(
            f"no collision-free IK solution puts the tip in the goal region at "
            f"{np.round(region.pose[:3, 3], 4).tolist()} ({int(attempts) + (start is not None)} IK starts)")
    return np.asarray(q, dtype=float)


def observer_goals(robot, goals, space, start=None, seed=0, scene=None):
    """(goals the observer watches, planner targets) for a list of goals (or an (n, 4, 4)
    array) that may be poses or GoalRegions. Returns ``(goals, None)`` unchanged unless they
    are; else configurations (``space="configuration"``) or tip positions at the region
    centres, and the regions themselves as the planner's targets. A single (4, 4) array stays
    four 4-D goals: pass poses as a list."""
    if isinstance(goals, np.ndarray) and goals.ndim == 3:
        goals = list(goals)
    if not isinstance(goals, (list, tuple)):
        return goals, None
    regions = [as_goal_region(g) for g in goals]
    if all(r is None for r in regions):
        return goals, None
    if any(r is None for r in regions):
        raise _core.InvalidArgumentError("goals must be all configurations/positions or all poses/GoalRegions")
    if space == "configuration":
        watched = [region_configuration(robot, r, start, scene, seed) for r in regions]
    else:
        watched = [r.sample(np.full(6, 0.5))[:3, 3] for r in regions]
    return np.array(watched), regions
