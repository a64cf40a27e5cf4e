"""Trajectory metrics; consistency of planners (thesis §3.1.2).

*Consistent motion is that where similar problems have similar trajectories* (Def. 3.1.2,
Eq. 3.2: P1 close to P2 implies xi1 close to xi2). ``consistency(planner, problem,
perturbations)`` plans the problem and each slightly changed copy of it (the start or the goal
moved, an obstacle moved) and measures how far the trajectory moved:

- ``a_norm``: ||xi2 - xi1||_A with A = K^T K of Eq. 4.7 over all N waypoints, scaled by
  1/dt = N - 1 as the smoothness cost C = 1/2 xi^T A xi is (DESIGN.md), i.e.
  sqrt((N - 1) sum_i ||d_{i+1} - d_i||^2) for d = xi2 - xi1. It weighs how the *shape* changes;
  moving the goal of a straight line by delta changes it by exactly |delta|.
- ``max_deviation``: max_i ||d_i|| (rad), the largest waypoint displacement.
- ``path_length_change``: |L(xi2) - L(xi1)| with L the configuration-space length (rad).

Planners: ``"chomp"`` (``lg.chomp``), ``"legible"`` (``lg.plan_legible``, needs ``problem.goals``
and ``problem.goal_index``), ``"rrt_connect"`` and ``"rrt_star"`` (``lg.plan_functional`` with a
fixed seed, so the difference is across problems, not across runs), or any callable
``problem -> Result | (N, dof) array``. Perturbations: :func:`move_start`, :func:`move_goal`,
:func:`move_obstacle`.
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Sequence

import numpy as np

from . import _core

__all__ = ["a_norm_distance", "path_length", "Perturbation", "move_start", "move_goal", "move_obstacle",
           "ConsistencyProblem", "consistency", "CONSISTENCY_PLANNERS"]


def _traj(x, name):
    t = np.asarray(x, dtype=float)
    if t.ndim != 2 or t.shape[0] < 2:
        raise _core.InvalidArgumentError(f"{name} must have shape (N >= 2, dof), got {t.shape}")
    if not np.all(np.isfinite(t)):
        raise _core.InvalidArgumentError(f"{name} contains NaN or inf")
    return t


def a_norm_distance(xi1, xi2) -> float:
    """||xi2 - xi1||_A, A = K^T K / dt over all waypoints (see the module docs)."""
    a, b = _traj(xi1, "xi1"), _traj(xi2, "xi2")
    if a.shape != b.shape:
        raise _core.InvalidArgumentError(f"xi1 and xi2 must have the same shape, got {a.shape} and {b.shape}")
    d = np.diff(b - a, axis=0)
    return float(np.sqrt((a.shape[0] - 1) * np.sum(d * d)))


def path_length(xi) -> float:
    """Configuration-space length sum_i ||xi_{i+1} - xi_i|| (rad)."""
    return float(np.sum(np.linalg.norm(np.diff(_traj(xi, "xi"), axis=0), axis=1)))


@dataclasses.dataclass(frozen=True)
class Perturbation:
    """A small change of a problem: ``kind`` "start", "goal" (``delta`` (dof,) rad) or
    "obstacle" (``name`` of a scene object, ``delta`` (3,) m); ``size`` is |delta|."""

    kind: str
    delta: np.ndarray
    name: str | None = None

    @property
    def size(self) -> float:
        return float(np.linalg.norm(self.delta))

    def label(self) -> str:
        unit = "m" if self.kind == "obstacle" else "rad"
        what = f"obstacle '{self.name}'" if self.kind == "obstacle" else self.kind
        return f"{what} moved by {self.size:.3g} {unit}"


def _direction(delta, dof, seed):
    if np.ndim(delta) == 0:
        v = np.random.default_rng(seed).normal(size=dof)
        return float(delta) * v / np.linalg.norm(v)
    return np.asarray(delta, dtype=float)


def move_start(delta, dof=7, seed=0) -> Perturbation:
    """Start moved by ``delta``: a (dof,) vector, or a number (a seeded random direction of that norm)."""
    return Perturbation("start", _direction(delta, dof, seed))


def move_goal(delta, dof=7, seed=0) -> Perturbation:
    """Goal moved by ``delta`` (as :func:`move_start`)."""
    return Perturbation("goal", _direction(delta, dof, seed))


def move_obstacle(name, delta=0.01, seed=0) -> Perturbation:
    """Scene object ``name`` translated by ``delta``: a (3,) vector (m) or a number (random direction)."""
    return Perturbation("obstacle", _direction(delta, 3, seed), str(name))


@dataclasses.dataclass
class ConsistencyProblem:
    """A planning problem for :func:`consistency` (``lg.scenes.Problem`` works too): robot,
    scene (or None), start, goal (dof,), and for the legible planner the candidate goal
    configurations ``goals`` with ``goal_index`` the one ``goal`` is."""

    robot: object
    scene: object
    start: np.ndarray
    goal: np.ndarray
    goals: np.ndarray | None = None
    goal_index: int | None = None
    n_waypoints: int = 100


def _planner(name, n_waypoints, time_limit, seed, trust_region):
    from .functional import plan_functional
    from .optimization import chomp
    from .planning import plan_legible

    if name == "chomp":
        return lambda p: chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=n_waypoints)
    if name in ("rrt_connect", "rrt_star"):
        return lambda p: plan_functional(p.robot, p.scene, p.start, p.goal, planner=name, time_limit=time_limit,
                                         seed=seed, n_waypoints=n_waypoints)
    if name == "legible":
        def legible(p):
            goals = getattr(p, "goals", None)
            index = getattr(p, "goal_index", None)
            if goals is None or index is None:
                raise _core.InvalidArgumentError("the legible planner needs problem.goals and problem.goal_index")
            goals = np.array(goals, dtype=float)
            goals[index] = p.goal
            return plan_legible(p.robot, p.start, goals, index, scene=p.scene, trust_region=trust_region,
                                n_waypoints=n_waypoints)
        return legible
    raise _core.InvalidArgumentError(f"planner must be one of {CONSISTENCY_PLANNERS} or a callable, got {name!r}")


#: Planner names accepted by :func:`consistency`.
CONSISTENCY_PLANNERS = ("chomp", "legible", "rrt_connect", "rrt_star")


def _solve(plan, problem):
    out = plan(problem)
    if hasattr(out, "trajectory"):
        return np.asarray(out.trajectory), bool(getattr(out, "success", True)), str(getattr(out, "status", ""))
    return _traj(out, "planner result"), True, ""


def _perturbed(problem, pert):
    fields = {f: getattr(problem, f) for f in ("robot", "scene", "start", "goal")}
    fields["goals"] = getattr(problem, "goals", None)
    fields["goal_index"] = getattr(problem, "goal_index", None)
    dof = np.asarray(problem.start).shape[0]
    if pert.kind in ("start", "goal"):
        if pert.delta.shape != (dof,):
            raise _core.InvalidArgumentError(f"a {pert.kind} perturbation needs delta of shape ({dof},), got {pert.delta.shape}")
        fields[pert.kind] = np.asarray(fields[pert.kind], dtype=float) + pert.delta
    elif pert.kind != "obstacle":
        raise _core.InvalidArgumentError(f"perturbation kind must be 'start', 'goal' or 'obstacle', got {pert.kind!r}")
    return ConsistencyProblem(**fields)


def consistency(planner, problem, perturbations: Sequence[Perturbation], *, n_waypoints=None,
                time_limit=1.0, seed=0, trust_region=None) -> list:
    """Plans ``problem`` and each perturbed copy; returns one dict per perturbation with
    ``perturbation`` (its label), ``size``, ``a_norm``, ``max_deviation``, ``path_length_change``,
    ``path_length``/``path_length_perturbed``, ``success`` (both plans succeeded) and
    ``ratio`` = a_norm / size (how much the trajectory moves per unit the problem moved).
    Obstacles are moved in the problem's scene and put back afterwards. ``planner``: a name of
    ``CONSISTENCY_PLANNERS`` or a callable; ``n_waypoints`` defaults to ``problem.n_waypoints``
    (or 100); ``time_limit`` and ``seed`` go to the sampling planners, ``trust_region`` to the
    legible one."""
    n = int(n_waypoints or getattr(problem, "n_waypoints", 100))
    plan = planner if callable(planner) else _planner(planner, n, time_limit, seed, trust_region)
    base, ok0, _ = _solve(plan, problem)
    rows = []
    for pert in perturbations:
        if not isinstance(pert, Perturbation):
            raise _core.InvalidArgumentError(f"perturbations must be legible.metrics.Perturbation objects, got {pert!r}")
        moved = _perturbed(problem, pert)
        restore = None
        if pert.kind == "obstacle":
            scene = problem.scene
            if scene is None or pert.name not in scene:
                raise _core.InvalidArgumentError(f"obstacle perturbation: no object named {pert.name!r} in the scene")
            if pert.delta.shape != (3,):
                raise _core.InvalidArgumentError(f"an obstacle perturbation needs delta of shape (3,), got {pert.delta.shape}")
            restore = np.asarray(scene.object(pert.name)["pose"])
            pose = restore.copy()
            pose[:3, 3] += pert.delta
            scene.set_pose(pert.name, pose=pose)
        try:
            xi, ok1, status = _solve(plan, moved)
        finally:
            if restore is not None:
                problem.scene.set_pose(pert.name, pose=restore)
        row = dict(perturbation=pert.label(), kind=pert.kind, size=pert.size, success=bool(ok0 and ok1), status=status)
        if xi.shape == base.shape and xi.shape[0] >= 2:
            a = a_norm_distance(base, xi)
            l0, l1 = path_length(base), path_length(xi)
            row.update(a_norm=a, max_deviation=float(np.max(np.linalg.norm(xi - base, axis=1))),
                       path_length=l0, path_length_perturbed=l1, path_length_change=abs(l1 - l0),
                       ratio=a / pert.size if pert.size > 0 else float("nan"))
        else:
            row.update(a_norm=float("nan"), max_deviation=float("nan"), path_length=float("nan"),
                       path_length_perturbed=float("nan"), path_length_change=float("nan"), ratio=float("nan"))
        rows.append(row)
    return rows
