"""CHOMP trajectory optimisation (thesis §4.1), the problem/pipeline pair ``TrajectoryProblem``
and ``plan`` every CHOMP-based planner runs, and the shared result types.

``chomp`` runs natural-gradient descent (Eq. 4.12) on ``U = U_prior + alpha * U_obs`` where the
prior is the smoothness cost ``C = 1/2 * integral |xi'|^2 dt`` discretised with the finite
differencing matrix of Eq. 4.7 (``dt = 1/(N-1)``, so ``Metric.velocity`` is that cost's Hessian)
and ``U_obs`` the arc-length weighted obstacle functional of Eqs. 4.1-4.2 over the robot's body
spheres. Feasibility is decided by FCL over the whole path; the best feasible iterate is kept.

A problem is data (:class:`TrajectoryProblem`); :func:`plan` solves it, and every decision
(validation, the initial goal of a goal set, the step rule, the status) is made once in C++
(``legible/chomp/plan.hpp``). :func:`chomp` builds such a problem from its arguments.
"""

from __future__ import annotations

import numpy as np

from . import _core
from . import norms as _norms
from ._core import Cost, IterationInfo, Metric, PlanStatus, Result, path_length
from .goals import as_goal_region

__all__ = ["chomp", "plan", "TrajectoryProblem", "Cost", "ChompOptions", "Result", "Metric", "PlanStatus",
           "IterationInfo", "path_length", "straight_line"]


class ChompOptions(_core.ChompOptions):
    """CHOMP settings. Keyword arguments set any of these (defaults in brackets):

    - ``max_iterations`` [200]: iteration cap.
    - ``eta`` [10.0]: step regulariser; the step is ``-(1/eta) A^-1 grad U`` (Eq. 4.12). With the
      discretisation above ``eta = 1`` is a full Newton step on the smoothness prior.
    - ``obstacle_weight`` [10.0]: alpha, the weight of the obstacle term.
    - ``epsilon`` [0.05]: clearance band of the workspace cost, Eq. 4.1 (m).
    - ``goal_dwell`` [0.5]: with a free goal (``goal_set=``, goal regions, pose goals) the
      obstacle cost of the last waypoint, where the robot rests, also counts this length (m);
      0 is Eq. 4.2 as printed. ``Result.scores['obstacle_goal_dwell']`` is its share.
    - ``relative_tolerance`` [1e-2], ``absolute_tolerance`` [1e-9]: ``converged`` means the
      stationarity residual r = ||A^-1 grad U||_A (projected onto the joint limits and the
      constraints) fell to ``max(absolute_tolerance, relative_tolerance * r_0)``, r_0 its value at
      the initial trajectory; ``Result.stationarity`` reports r.
    - ``step_control`` ['safeguarded']: 'safeguarded' takes ``1/eta`` as the largest step and
      backtracks (eta doubles) until U decreases (Armijo), so U never rises between accepted
      iterates; 'fixed' takes every step ``1/eta`` as in the thesis (U may oscillate).
    - ``max_backtracks`` [30]: rejected trials in one iteration before status 'stalled'.
    - ``time_limit_s`` [10.0]: wall-time budget of the whole call (s).
    - ``collision_check_resolution`` [0.01]: largest joint step between FCL checks (rad).
    - ``check_interval`` [5]: after the first feasible iterate, FCL-check every k iterations.
    - ``defer_checks`` [True]: safeguarded solves without constraints keep those checks until the
      end and run them newest first (same trajectory and status; fewer FCL checks).
    - ``stop_when_feasible`` [False]: return the first collision-free iterate at once.
    - ``restarts`` [0]: randomized restarts (smooth perturbations) after an infeasible run.
    - ``seed`` [0]: seed of those perturbations (the default run is deterministic).
    - ``perturbation`` [0.3]: largest joint offset of a restart perturbation (rad).
    - ``verify_with_fcl`` [True]: False judges feasibility by the SDF body spheres alone.
    - ``sdf_resolution`` [0.02]: voxel size of the scene's signed distance field (m).
    - ``joint_limit_iterations`` [10]: smoothed joint-limit corrections per step.
    """

    def __init__(self, **kwargs):
        super().__init__()
        self.update(**kwargs)

    def update(self, **kwargs):
        """Sets the given options (unknown names raise TypeError); returns self."""
        for name, value in kwargs.items():
            if name.startswith("_") or not hasattr(_core.ChompOptions, name) or name == "validate":
                raise TypeError(f"unknown CHOMP option {name!r}")
            setattr(self, name, value)
        return self

    def copy(self):
        """An independent copy."""
        out = ChompOptions()
        for name in _option_names():
            setattr(out, name, getattr(self, name))
        return out

    def __copy__(self):
        return self.copy()

    def __deepcopy__(self, memo):
        return self.copy()


def _option_names():
    return [n for n, v in vars(_core.ChompOptions).items()
            if not n.startswith("_") and isinstance(v, property)]


def _vector(x, name, dof):
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 1 or arr.shape[0] != dof:
        raise _core.InvalidArgumentError(
            f"{name} must be a 1-D array of {dof} joint values, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise _core.InvalidArgumentError(f"{name} contains NaN or inf")
    return arr


def straight_line(start, goal, n_waypoints=100):
    """The (n_waypoints, dof) straight line at constant speed from start to goal."""
    start = np.asarray(start, dtype=float)
    goal = _vector(goal, "goal", start.shape[0] if start.ndim == 1 else -1)
    start = _vector(start, "start", goal.shape[0])
    if int(n_waypoints) < 2:
        raise _core.InvalidArgumentError(f"n_waypoints must be >= 2, got {n_waypoints}")
    t = np.linspace(0.0, 1.0, int(n_waypoints))[:, None]
    return np.ascontiguousarray((1.0 - t) * start + t * goal)


def _resolve_options(options, overrides):
    if options is None:
        opts = ChompOptions()
    elif isinstance(options, _core.ChompOptions):
        opts = ChompOptions()
        for name in _option_names():
            setattr(opts, name, getattr(options, name))
    elif isinstance(options, dict):
        opts = ChompOptions(**options)
    else:
        raise TypeError("options must be a ChompOptions, a dict or None")
    opts.update(**overrides)
    opts.validate()
    return opts


def _waypoints(n_waypoints):
    if isinstance(n_waypoints, bool) or int(n_waypoints) != n_waypoints or n_waypoints < 3:
        raise _core.InvalidArgumentError(f"n_waypoints must be an integer >= 3, got {n_waypoints}")
    return int(n_waypoints)


def _compiled_norm(norm, initial, n_waypoints, dof):
    """The compiled norm for a problem of N waypoints: a ``legible.norms`` recipe is built for
    N (or for the N it is tied to, which plan() then checks against the problem's); a compiled
    ``TrajectoryNorm`` is taken as it is. plan() derives the Metric and checks the norm."""
    if isinstance(norm, _core.TrajectoryNorm):
        return norm
    n = norm.n_waypoints
    if n is None:
        n = initial.shape[0] if initial is not None and initial.size > 0 else n_waypoints
    try:
        return norm.build(n, dof)
    except _core.InvalidArgumentError as e:
        raise _core.InvalidArgumentError(f"metric (a legible.norms norm): {e}") from None


class TrajectoryProblem(_core.TrajectoryProblem):
    """One trajectory-optimisation problem, solved by :func:`plan`.

    - ``robot`` (legible.Robot), ``scene`` (legible.Scene or None; a snapshot is taken now);
    - ``start`` (dof,); the goal is one of: ``goal`` (dof,), a configuration; or ``goal_set``
      (a GoalRegion, a goal Constraint, a list of them, or a (k, dof) array of goal
      configurations): the last waypoint is free and ends in the set, with ``goal`` (if given)
      as the initial goal, else the member nearest ``start`` or an IK solution into the region;
    - ``n_waypoints`` (N >= 3) of the straight-line initial trajectory, or ``initial`` (N, dof);
    - ``metric``: a :class:`legible.Metric` over the free waypoints; a trajectory norm (a
      :mod:`legible.norms` norm, compiled for the problem's N, or a compiled
      ``TrajectoryNorm``), kept as ``norm``, whose block over the free rows plan() takes; or
      ``dof`` positive joint weights C_W (Eq. 5.20) on the velocity metric; works with goal
      sets and constraints;
    - ``costs``: ``[(cost, weight), ...]`` added to U, e.g. Python :class:`legible.Cost` terms;
    - ``constraints``: path constraints on every free waypoint and cost bounds
      (``CostBoundConstraint``: a trust region C <= beta);
    - ``projection``: 'kkt' (Eq. 4.16, default) or 'goal_set' (Eq. 4.19) for goal sets;
      ``joint_limits``: project the joint limits with the other constraints (KKT).
    """

    def __init__(self, robot, scene=None, start=None, goal=None, goal_set=None, n_waypoints=100, initial=None,
                 metric=None, costs=None, constraints=None, projection="kkt", joint_limits=True):
        super().__init__()
        if not isinstance(robot, _core.Robot):
            raise TypeError(f"robot must be a legible.Robot, got {type(robot).__name__}")
        self.robot = robot
        self.scene = scene
        self.start = start
        self.goal = goal
        if goal_set is not None:
            from .constraints import goal_constraints
            self.goal_set = goal_constraints(robot, goal_set)
        self.n_waypoints = _waypoints(n_waypoints)
        self.initial = initial
        if isinstance(metric, Metric):
            self.metric = metric
        elif isinstance(metric, (_core.TrajectoryNorm, _norms.Norm)):
            self.norm = _compiled_norm(metric, self.initial, self.n_waypoints, robot.dof)
        elif metric is not None:
            self.joint_weights = np.atleast_1d(np.asarray(metric, dtype=float))
        terms = []
        for i, item in enumerate(costs or []):
            if not (isinstance(item, (tuple, list)) and len(item) == 2 and isinstance(item[0], Cost)):
                raise _core.InvalidArgumentError(f"costs[{i}] must be a (legible.Cost, weight) pair")
            terms.append((item[0], float(item[1])))
        self.costs = terms
        self._python_terms = [c for c, _ in terms]  # a Python Cost lives as long as the problem
        path = list(constraints or [])
        for i, c in enumerate(path):
            if not isinstance(c, _core.Constraint):
                raise _core.InvalidArgumentError(
                    f"constraints[{i}] must be a legible Constraint, got {type(c).__name__}")
        self.constraints = path
        self.projection = projection
        self.joint_limits = bool(joint_limits)


def plan(problem, options=None, callback=None, verbose=False, **option_overrides):
    """Solves a :class:`TrajectoryProblem` with CHOMP (the pipeline of ``legible/chomp/plan.hpp``):
    the step rule follows from the problem (natural gradient; the trust-region step for a lone
    cost bound; the goal-set step of Eq. 4.19; else one KKT projection of every constraint and
    the joint limits, Eq. 4.16). ``options``, ``callback``, ``verbose`` and the option overrides
    as in :func:`chomp`. Returns a ``Result``; the GIL is released during the solve."""
    if not isinstance(problem, _core.TrajectoryProblem):
        raise TypeError(f"problem must be a legible.TrajectoryProblem, got {type(problem).__name__}")
    opts = _resolve_options(options, option_overrides)
    from .log import attach_callback, verbose_scope
    with verbose_scope(verbose):
        attach_callback(opts, callback, "plan")
        return _core._plan(problem, opts)


def chomp(robot, scene, start, goal=None, n_waypoints=100, init=None, options=None, goal_set=None,
          constraints=None, projection="kkt", metric=None, callback=None, verbose=False, costs=None,
          **option_overrides):
    """Plans a smooth collision-free trajectory from ``start`` to ``goal`` with CHOMP.

    Parameters
    ----------
    robot : legible.Robot
    scene : legible.Scene or None (None: no obstacles; self-collision is still checked)
    start, goal : array-like (dof,); ``goal`` may also be a tip pose (4, 4) or a GoalRegion,
        planned to as a goal set (see :mod:`legible.goals`)
    n_waypoints : int, N >= 3 rows of the trajectory including both endpoints
    init : optional (N, dof) initial trajectory (default: the straight line); its first and
        last rows must be ``start`` and ``goal``
    options : ChompOptions, dict or None; ``option_overrides`` (e.g. ``eta=5``) are applied on top
    goal_set : optional GoalRegion, goal Constraint, or list of them (thesis §4.2.3): the last
        waypoint becomes free and must end in the set; ``goal`` is then the initial goal (None:
        found by IK into the region). Empty/unreachable regions give status 'goal_unreachable'.
        A (k, dof) array-like of goal configurations is a finite goal set
        (:class:`legible.DiscreteGoalSet`): every step puts the endpoint exactly on the member
        nearest the end of the unconstrained step, so it may move from goal to goal; ``goal=None``
        starts from the member nearest ``start``, and a given ``goal`` need not be a member (the
        first step moves the endpoint onto the set).
    constraints : optional list of Constraints on every waypoint (OrientationConstraint, ...),
        projected with joint limits by one sparse KKT solve per step (Eq. 4.16); unmet
        constraints give status 'constraints_infeasible'.
    projection : 'kkt' (default, general) or 'goal_set' (Eq. 4.19, goal constraints only)
    metric : optional step metric and smoothness prior: a :class:`legible.Metric` over the N - 2
        interior waypoints; a trajectory norm over all N waypoints (a :mod:`legible.norms` norm
        such as ``norms.jerk()``, or a compiled ``TrajectoryNorm``), of which CHOMP uses the
        block over its free rows (``TrajectoryNorm.metric``; ``norms.jerk()`` gives
        ``Metric.jerk(N - 2)``, joint-coupled norms are rejected); or a 1-D array of ``dof``
        positive joint weights C_W (Eq. 5.20), which gives
        ``Metric.velocity(n_free).with_joint_weights(w)``: the prior becomes
        ``1/2 integral |xi'|_W^2 dt`` and the step ``-(1/eta) (A W)^-1 grad U``, with every step
        rule (goal sets and constraints too; for a goal set a Metric is over the N - 1 free
        rows, and a norm's block is taken with the free last waypoint).
    callback : optional callable ``callback(info)`` called after each accepted iteration with a
        :class:`legible.IterationInfo` (``iteration``, ``cost`` = U, ``terms``, ``stationarity``,
        ``eta``, ``rejected_trials``); returning a falsy value other than None stops the solve
        with ``status == 'stopped'`` (``success`` then says whether the returned iterate, the best
        collision-free one so far, is usable). Exceptions it raises propagate out of ``chomp``.
        It runs with the GIL, so it costs the solve a Python call per iteration.
    verbose : True logs every iteration at DEBUG on the ``legible`` logger and shows the records
        on stderr for this call (:func:`legible.log.verbose_scope`).
    costs : optional list of ``(legible.Cost, weight)`` terms added to U (e.g. a Python subclass
        of :class:`legible.Cost`; such a term takes the GIL at every evaluation, so it is slow).

    Returns
    -------
    Result with ``trajectory`` (N, dof), ``status``, ``success``, ``collision_free``,
    ``iterations``, ``time_s``, ``time_to_first_feasible``, ``min_clearance``, ``path_length``
    (rad), ``cost_history`` (dict of arrays per term: smoothness, obstacle, total) and ``message``.
    Bad input raises InvalidArgumentError (a ValueError) naming the argument; a start in collision
    is reported as ``status == 'start_in_collision'``. The GIL is released during the solve.
    """
    if not isinstance(robot, _core.Robot):
        raise TypeError(f"robot must be a legible.Robot, got {type(robot).__name__}")
    opts = _resolve_options(options, option_overrides)
    from .log import attach_callback, verbose_scope
    with verbose_scope(verbose):
        attach_callback(opts, callback, "chomp")
        return _chomp(robot, scene, start, goal, n_waypoints, init, opts, goal_set, constraints, projection,
                      metric, costs)


def _chomp(robot, scene, start, goal, n_waypoints, init, opts, goal_set, constraints, projection, metric, costs):
    region = as_goal_region(goal)
    if region is not None:  # a tip pose or GoalRegion as the goal is a goal set (legible.goals)
        if goal_set is not None:
            raise _core.InvalidArgumentError("goal is a pose or GoalRegion: give it as goal or as goal_set, not both")
        start = _vector(start, "start", robot.dof)
        goal, goal_set = None, region  # plan() chooses the initial goal in the region (C++)
    problem = TrajectoryProblem(robot, scene, start=start, goal=goal, goal_set=goal_set,
                                n_waypoints=100 if init is not None else n_waypoints, initial=init, metric=metric,
                                costs=costs, constraints=constraints, projection=projection)
    return _core._plan(problem, opts)
