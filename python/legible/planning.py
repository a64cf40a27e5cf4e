"""Observer-aware planning (thesis §6.1-6.2, §8.2): predictable, legible and deceptive motion.

Every planner starts from the predictable trajectory (CHOMP on the smoothness prior C with the
scene's obstacles) and follows the natural gradient of U = -LEGIBILITY (Eq. 6.10; with a scene
U = -LEGIBILITY + alpha U_obs, Eq. 6.11) or of a deception functional (Eqs. 8.1-8.3), inside
the trust region C[xi] <= beta of the observer's cost when ``trust_region=beta`` is given
(Eqs. 6.12-6.20). A beta below the predictable trajectory's C returns the predictable
trajectory with ``status == "trust_region_infeasible"``. The returned CHOMP ``Result``
has ``scores`` (legibility, predictability, log_predictability, cost, smoothness,
confident_time = first t with P(correct goal) > 0.8, mean_p_goal) and ``cost_history`` with the
objective ("legibility" = -LEGIBILITY or "deception") and the observer's C
("predictability_cost") per iteration.
"""

import logging

import numpy as np

from . import _core
from .goals import as_goal_region, observer_goals, region_configuration
from .observer import Observer

__all__ = ["plan_predictable", "plan_legible", "plan_deceptive", "goal_configuration"]

_SPACES = ("configuration", "end_effector", "camera")


def _goals_array(goals):
    g = np.asarray(goals, dtype=float)
    if g.ndim == 1:
        g = g[None, :]
    if g.ndim != 2 or g.shape[0] == 0:
        raise _core.InvalidArgumentError(
            f"goals must be a non-empty array of shape (n_goals, dim), got shape {np.shape(goals)}")
    if not np.all(np.isfinite(g)):
        raise _core.InvalidArgumentError("goals contains NaN or inf")
    return g


def _check_index(goal_index, n_goals):
    if not isinstance(goal_index, (int, np.integer)) or not 0 <= int(goal_index) < n_goals:
        raise _core.InvalidArgumentError(
            f"goal_index must be an integer in [0, {n_goals}), got {goal_index!r}")
    return int(goal_index)


def goal_configuration(robot, goal, space="configuration", start=None, seed=0, scene=None):
    """The configuration a planner ends at for ``goal``: the goal itself in configuration
    space; for a tip position (end-effector or camera observer) a position-only IK solution
    seeded at ``start`` (``Robot.ik``); for a tip pose (4, 4) or GoalRegion, in any space, 6-D
    IK into it, collision-free in ``scene`` (``legible.goals.region_configuration``). Raises
    PlanningError if IK fails. The planners take the configuration of a non-region goal from
    ``Observer.goal_configuration(goal_index, start, seed)`` (C++, the one owner), which this uses too."""
    if as_goal_region(goal) is not None:
        return region_configuration(robot, goal, start, scene, seed)
    goal = np.asarray(goal, dtype=float)
    if space == "configuration":
        return goal
    if space not in _SPACES:
        raise _core.InvalidArgumentError(f"space must be one of {_SPACES}, got {space!r}")
    return Observer(goal[None, :3], space="end_effector", robot=robot).goal_configuration(0, start, seed)


def _options(options):
    if options is None:
        return None
    from .optimization import _resolve_options
    return _resolve_options(options, {})


def _observed_options(options, default, callback, name):
    """``_options(options)`` with the per-iteration callback attached (legible.log.attach_callback);
    None (the core's defaults) when there is nothing to attach."""
    from .log import attach_callback, logger
    if callback is None and not logger.isEnabledFor(logging.DEBUG):
        return _options(options)
    from .optimization import _resolve_options
    opts = _resolve_options(default() if options is None else options, {})
    attach_callback(opts, callback, name)
    return opts


def plan_predictable(robot, start, goals, goal_index=0, scene=None, n_waypoints=100, space="configuration",
                     options=None, observer=None, callback=None, verbose=False):
    """The trajectory the observer expects (Eq. 3.10): CHOMP from ``start`` to goal
    ``goal_index`` on the observer's own cost C in its observed space (for an end-effector or
    camera observer C(T(xi)) through FK), with the scene's obstacles. ``observer`` (a
    :class:`legible.Observer`, e.g. with ``weights``) overrides ``space``; otherwise one is built
    over ``goals`` per ``space``. Goals may be tip poses or GoalRegions (``legible.goals``).
    Returns a ``Result`` whose ``scores`` hold the observer's view of it;
    ``cost_history["predictability_cost"]`` is C per iteration. ``callback``/``verbose`` as in
    :func:`legible.chomp` (called at each iteration of the predictable solve)."""
    if callback is not None and not callable(callback):
        raise TypeError(f"callback must be callable or None, got {type(callback).__name__}")
    from .log import verbose_scope
    with verbose_scope(verbose):
        return _plan_predictable(robot, start, goals, goal_index, scene, n_waypoints, space, options, observer,
                                 callback)


def _plan_predictable(robot, start, goals, goal_index, scene, n_waypoints, space, options, observer, callback):
    start = np.asarray(start, dtype=float)
    if observer is not None and not isinstance(observer, _core.Observer):
        raise TypeError("observer must be a legible.Observer or None")
    if observer is None and space not in _SPACES:
        raise _core.InvalidArgumentError(f"space must be one of {_SPACES}, got {space!r}")
    goals, targets = observer_goals(robot, goals, space if observer is None else observer.space, start, 0, scene)
    goals = _goals_array(goals)
    goal_index = _check_index(goal_index, goals.shape[0])
    if observer is None:
        observer = Observer(goals, space=space, robot=None if space == "configuration" else robot)
    q_goal = (observer.goal_configuration(goal_index, start) if targets is None
              else goal_configuration(robot, targets[goal_index], observer.space, start, scene=scene))
    options = _observed_options(options, _core._default_predictable_options, callback, "plan_predictable")
    res = _core._plan_predictable(robot, scene, start, q_goal, int(n_waypoints), options, observer)
    _score(res, observer, goal_index)
    return res


def _score(res, obs, goal_index, threshold=0.8):
    xi = res.trajectory
    p = obs.goal_probabilities(xi)
    scores = dict(res.scores)
    scores.update(legibility=obs.legibility(xi, goal_index), predictability=obs.predictability(xi),
                  log_predictability=obs.log_predictability(xi), cost=obs.cost(xi),
                  confident_time=obs.first_confident_time(xi, goal_index, threshold),
                  mean_p_goal=float(np.mean(p[:, goal_index])))
    res.scores = scores


def _plan(strategy, robot, start, goals, goal_index, scene, trust_region, n_waypoints, observer, space,
          weighting, multi_start, seed, decoy_index, perturbation, initial, options, predictable_options,
          constraints=None, callback=None, verbose=False):
    if callback is not None and not callable(callback):
        raise TypeError(f"callback must be callable or None, got {type(callback).__name__}")
    from .log import verbose_scope
    with verbose_scope(verbose):
        options = _observed_options(options, _core._default_observer_optimizer, callback, f"plan_{strategy}")
        return _plan_observer(strategy, robot, start, goals, goal_index, scene, trust_region, n_waypoints,
                              observer, space, weighting, multi_start, seed, decoy_index, perturbation, initial,
                              options, predictable_options, constraints)


def _plan_observer(strategy, robot, start, goals, goal_index, scene, trust_region, n_waypoints, observer, space,
                   weighting, multi_start, seed, decoy_index, perturbation, initial, options, predictable_options,
                   constraints):
    goals, targets = observer_goals(robot, goals, space if observer is None else observer.space,
                                    np.asarray(start, dtype=float), seed, scene)
    goals = _goals_array(goals)
    goal_index = _check_index(goal_index, goals.shape[0])
    if observer is None:
        if space not in _SPACES:
            raise _core.InvalidArgumentError(f"space must be one of {_SPACES}, got {space!r}")
        observer = Observer(goals, space=space, robot=None if space == "configuration" else robot,
                            weighting=weighting)
    elif not isinstance(observer, _core.Observer):
        raise TypeError("observer must be a legible.Observer or None")
    if trust_region is not None:
        trust_region = float(trust_region)  # checked in C++ (observer_planning.cpp)
    start = np.asarray(start, dtype=float)
    q_goal = (observer.goal_configuration(goal_index, start, seed) if targets is None
              else goal_configuration(robot, targets[goal_index], observer.space, start, seed, scene))
    if initial is not None:
        initial = np.asarray(initial, dtype=float)
    constraints = list(constraints or [])
    for i, c in enumerate(constraints):
        if not isinstance(c, _core.Constraint):
            raise _core.InvalidArgumentError(
                f"constraints[{i}] must be a legible Constraint, got {type(c).__name__}")
    return _core._plan_observer(robot, scene, start, q_goal, observer, goal_index, strategy,
                                -1 if decoy_index is None else int(decoy_index), int(n_waypoints), trust_region,
                                int(multi_start), int(seed), float(perturbation), initial,
                                _options(predictable_options), options, constraints)


def plan_legible(robot, start, goals, goal_index, scene=None, trust_region=None, n_waypoints=100, observer=None,
                 space="configuration", weighting="linear", multi_start=0, seed=0, perturbation=0.2, initial=None,
                 options=None, predictable_options=None, constraints=None, callback=None, verbose=False):
    """Legible motion toward ``goals[goal_index]`` (Eq. 6.10; with ``scene`` Eq. 6.11).

    ``observer`` (a :class:`legible.Observer`) overrides ``space``/``weighting``; otherwise one is
    built over ``goals`` (configurations, or tip positions for ``space="end_effector"`` whose
    goal configuration comes from IK). ``trust_region`` is beta of C[xi] <= beta in the
    observer's cost. ``multi_start`` extra starts from seeded smooth perturbations (peak
    ``perturbation`` x |goal - start|) keep the most legible feasible result (Fig. 6.9).
    ``initial`` replaces the predictable trajectory as the starting point; ``options`` are the
    CHOMP settings of the legibility solve (default: eta 1, 300 iterations, relative stationarity
    tolerance 1e-3),
    ``predictable_options`` those of the predictable solve. ``constraints`` (a list of legible
    Constraints, e.g. ``OrientationConstraint``) are projected with the joint limits and the
    trust region (as a ``CostBoundConstraint``) in one sparse KKT system per step (Eq. 4.16);
    status ``constraints_infeasible`` when they end violated. ``callback``/``verbose`` as in
    :func:`legible.chomp`, at each iteration of the legibility solve (not of the predictable
    one); a stop ends the multi-start loop too.
    """
    return _plan("legible", robot, start, goals, goal_index, scene, trust_region, n_waypoints, observer, space,
                 weighting, multi_start, seed, None, perturbation, initial, options, predictable_options,
                 constraints, callback, verbose)


def plan_deceptive(robot, start, goals, goal_index, scene=None, strategy="decoy", decoy_index=None,
                   trust_region=None, n_waypoints=100, observer=None, space="configuration", weighting="linear",
                   multi_start=0, seed=0, perturbation=0.2, initial=None, options=None, predictable_options=None,
                   constraints=None, callback=None, verbose=False):
    """Deceptive motion toward ``goals[goal_index]`` (§8.2). ``strategy``: ``"decoy"`` (Eq. 8.1,
    convey ``decoy_index``), ``"switching"`` (Eq. 8.2, alternate other/actual over t in
    [0,.25), [.25,.5), [.5,.75), [.75,1]), ``"ambiguity"`` (Eq. 8.3, keep the two goals equally
    likely) or ``"max_entropy"``. ``decoy_index=None`` uses the goal nearest the actual one.
    Other arguments as :func:`plan_legible`."""
    if strategy not in ("decoy", "switching", "ambiguity", "max_entropy"):
        raise _core.InvalidArgumentError(
            f"strategy must be 'decoy', 'switching', 'ambiguity' or 'max_entropy', got {strategy!r}")
    return _plan(strategy, robot, start, goals, goal_index, scene, trust_region, n_waypoints, observer, space,
                 weighting, multi_start, seed, decoy_index, perturbation, initial, options, predictable_options,
                 constraints, callback, verbose)
