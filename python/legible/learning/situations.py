"""Situations with goal sets for learning from experience (thesis §4.3.3).

A :class:`GoalSetProblem` is one situation: a robot, a scene, a start, a goal region with a free
direction (the circle of grasps around a bottle), the name of the target object, and the
candidate goals, a discretisation of the region into collision-free IK solutions ordered along
its free axis. :func:`grasp_situations` builds them from the grasp-in-clutter suite of
:func:`legible.scenes.grasp_in_clutter` (its train/test split shares no start, target or
clutter layout), :func:`discretize_region` turns any region into candidate goals.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import _core
from ..constraints import GoalRegion, GoalRegionConstraint, grasp_circle

__all__ = ["GoalSetProblem", "discretize_region", "grasp_situations", "GRASP_RADIUS"]

#: Distance of the hand from the bottle's axis on the grasp circle (the suite's pre-grasp offset).
GRASP_RADIUS = 0.12


@dataclasses.dataclass
class GoalSetProblem:
    """One situation: plan from ``start`` to any goal of ``region``; ``goals`` (k, dof) are the
    candidate goals (collision-free IK solutions), ``goal_params`` their coordinate along the
    region's free axis (yaw for a grasp circle), ``target`` the target object's name,
    ``descriptor`` a vector describing the situation (start, target position, clutter) for the
    nearest-neighbour baseline, ``info`` the suite's labels."""

    robot: object
    scene: object
    start: np.ndarray
    region: GoalRegion
    goals: np.ndarray
    goal_params: np.ndarray
    target: str = "bottle"
    name: str = ""
    descriptor: np.ndarray = None
    info: dict = dataclasses.field(default_factory=dict)

    def __repr__(self):
        return f"GoalSetProblem({self.name!r}, goals={len(self.goals)}, info={self.info})"


def discretize_region(robot, scene, region, n_goals, seeds, free_axis=-1, link=""):
    """Collision-free IK solutions at ``n_goals`` evenly spaced values of the region's free axis.

    The values are visited outwards from the middle of the axis, each IK seeded with the
    solution of its already-solved neighbour and then with each row of ``seeds``; values
    without a collision-free solution are dropped. Returns (goals (k, dof), params (k,)) sorted
    by the axis value; k may be 0.
    """
    if int(n_goals) < 1:
        raise _core.InvalidArgumentError(f"n_goals must be >= 1, got {n_goals}")
    axis = _core._goal_region_free_axis(region, int(free_axis))
    bounds = np.asarray(region.bounds)
    circular = axis >= 3 and bounds[axis, 1] - bounds[axis, 0] >= 2 * np.pi - 1e-9
    if circular:
        values = -np.pi + 2 * np.pi * np.arange(n_goals) / n_goals
    else:
        values = np.linspace(bounds[axis, 0], bounds[axis, 1], int(n_goals))
    checker = _core.CollisionChecker(robot, scene)
    seeds = np.atleast_2d(np.asarray(seeds, dtype=float))
    middle = int(np.argmin(np.abs(values - (0.0 if circular else values.mean()))))
    order = [middle]
    for k in range(1, len(values)):
        for j in (middle - k, middle + k):
            if 0 <= j < len(values) and j not in order:
                order.append(j)
    solved = {}
    for j in order:
        pinned_bounds = bounds.copy()
        pinned_bounds[axis] = values[j]
        c = GoalRegionConstraint(robot, GoalRegion(region.pose, pinned_bounds, region.offset), link=link)
        near = [solved[i] for i in (j - 1, j + 1) if i in solved]
        for seed in near + list(seeds):
            q = c.ik(seed)
            if q is not None and not checker.in_collision(q):
                solved[j] = np.asarray(q)
                break
    keep = sorted(solved)
    goals = np.array([solved[j] for j in keep]).reshape(len(keep), robot.dof)
    return np.ascontiguousarray(goals), values[keep]


def grasp_situations(split="train", levels=("low", "medium", "high"), layouts=1, n_goals=16, seed=0,
                     limit=None, ik_seeds=16):
    """Grasp-in-clutter situations with the circle of grasps around the bottle as goal set.

    Each problem of :func:`legible.scenes.grasp_in_clutter` (WAM, bottle on a table among
    clutter) becomes a :class:`GoalSetProblem` whose region is the grasp circle of radius
    :data:`GRASP_RADIUS` (yaw free, yaw 0 approaching along the line from the robot's base) and
    whose candidate goals are ``n_goals`` yaws solved by :func:`discretize_region` (IK seeded by
    the suite's pre-grasp goal, the start and ``ik_seeds`` configurations drawn uniformly within
    the joint limits by a generator seeded with ``seed``; the far side of the circle is often
    out of reach and drops out). Situations with fewer than 2 candidate goals are dropped.
    ``limit`` keeps the first ``limit`` problems. Deterministic.
    """
    from .. import scenes

    out = []
    for p in scenes.grasp_in_clutter(split=split, levels=levels, layouts=layouts, seed=seed)[:limit]:
        bottle = np.asarray(p.scene.object("bottle")["pose"])[:3, 3]
        region = grasp_circle(bottle, GRASP_RADIUS, approach=(bottle[0], bottle[1], 0.0))
        lo, hi = p.robot.joint_limits
        extra = np.random.default_rng(seed).uniform(lo, hi, size=(int(ik_seeds), p.robot.dof))
        goals, params = discretize_region(p.robot, p.scene, region, n_goals,
                                          seeds=np.vstack([p.goal, p.start, extra]))
        if len(goals) < 2:
            continue
        f = p.features
        descriptor = np.concatenate([p.start, bottle[:2], [f["n_clutter"]]])
        out.append(GoalSetProblem(robot=p.robot, scene=p.scene, start=np.asarray(p.start), region=region,
                                  goals=goals, goal_params=params, target="bottle", name=p.name,
                                  descriptor=descriptor, info=dict(f, split=p.split)))
    return out
