"""Several observers (thesis Ch. 9 open problem; docs/open_problems/observers.md).

Observers k = 1..K (each a :class:`legible.Observer` with its own viewpoint/space, occluders,
weights and goal set) with weights lambda_k give LEGIBILITY scores L_k (Eq. 3.19), combined as

- ``"expected"``: sum_k lambda_k L_k / sum_k lambda_k (lambda: who is watching, with what probability);
- ``"weighted"``: sum_k lambda_k L_k with lambda as given (the Pareto sweep);
- ``"worst"``: the soft-min -T log sum_k pi_k exp(-L_k / T), pi = lambda / sum lambda, in
  [min L, min L - T log pi_min], -> min L as T -> 0 (default T = 0.02).

:func:`plan_legible_multi` maximises the combination with CHOMP from the robot's predictable
trajectory, with a trust region per observer C_k <= trust_ratio C_k[predictable];
:func:`pareto_front` sweeps the weights of two observers.
"""

import numpy as np

from . import _core
from .observer import Observer

MultiObserverLegibility = _core.MultiObserverLegibility
MODES = ("expected", "weighted", "worst")

__all__ = ["MultiObserverLegibility", "MODES", "plan_legible_multi", "pareto_front"]


def _indices(goal_index, observers):
    idx = [goal_index] * len(observers) if isinstance(goal_index, (int, np.integer)) else list(goal_index)
    if len(idx) != len(observers):
        raise _core.InvalidArgumentError(f"goal_index must be an int or one index per observer ({len(observers)}), "
                                         f"got {goal_index!r}")
    for k, (i, o) in enumerate(zip(idx, observers)):
        if not isinstance(i, (int, np.integer)) or not 0 <= int(i) < o.n_goals:
            raise _core.InvalidArgumentError(f"goal_index[{k}] must be an integer in [0, {o.n_goals}), got {i!r}")
    return [int(i) for i in idx]


def _observers(observers):
    observers = list(observers)
    if not observers:
        raise _core.InvalidArgumentError("observers must contain at least one legible.Observer, got none")
    for k, o in enumerate(observers):
        if not isinstance(o, Observer):
            raise TypeError(f"observers[{k}] must be a legible.Observer, got {type(o).__name__}")
    return observers


def plan_legible_multi(robot, start, observers, goal_index, mode="expected", weights=None, temperature=0.02,
                       scene=None, trust_ratio=None, n_waypoints=60, goal=None, options=None,
                       predictable_options=None):
    """Legible motion for several observers. ``goal_index``: the robot's goal in each observer's
    goal list (one int for all, or a list). ``goal``: the end configuration (default: from
    ``observers[0]``'s goal as :func:`legible.goal_configuration` gives it). ``mode``/``weights``/
    ``temperature``: the combination (module doc). ``trust_ratio`` (>= 1): every observer's
    C_k <= trust_ratio x C_k of the predictable trajectory. The ``Result``'s ``scores`` hold
    legibility_k, cost_k, confident_time_k, min_legibility, combined and the predictable_*
    versions."""
    from .planning import _options, goal_configuration
    observers = _observers(observers)
    if mode not in MODES:
        raise _core.InvalidArgumentError(f"mode must be one of {MODES}, got {mode!r}")
    idx = _indices(goal_index, observers)
    start = np.asarray(start, float)
    if goal is None:
        goal = goal_configuration(robot, np.asarray(observers[0].goals)[idx[0]], observers[0].space, start,
                                  scene=scene)
    return _core._plan_legible_multi(robot, scene, start, np.asarray(goal, float), observers, idx, mode,
                                     None if weights is None else np.asarray(weights, float), float(temperature),
                                     int(n_waypoints), None if trust_ratio is None else float(trust_ratio),
                                     _options(options), _options(predictable_options))


def pareto_front(robot, start, observers, goal_index, n_points=7, **kwargs):
    """The Pareto front of two observers' legibility: ``plan_legible_multi`` with
    ``mode="weighted"`` and weights (w, 1 - w), w on ``n_points`` values in [0, 1]. Returns a
    list of dicts (w, legibility (2,), result), and marks each point ``dominated`` when another
    point is at least as legible to both observers and more legible to one."""
    observers = _observers(observers)
    if len(observers) != 2:
        raise _core.InvalidArgumentError(f"pareto_front needs exactly two observers, got {len(observers)}")
    if int(n_points) < 2:
        raise _core.InvalidArgumentError(f"n_points must be >= 2, got {n_points}")
    out = []
    for w in np.linspace(0.0, 1.0, int(n_points)):
        res = plan_legible_multi(robot, start, observers, goal_index, mode="weighted", weights=[w, 1.0 - w], **kwargs)
        out.append(dict(w=float(w), legibility=np.array([res.scores["legibility_0"], res.scores["legibility_1"]]),
                        result=res))
    for p in out:
        p["dominated"] = any(np.all(q["legibility"] >= p["legibility"]) and np.any(q["legibility"] > p["legibility"] + 1e-9)
                             for q in out if q is not p)
    return out
