"""What users wrap around CHOMP to make it solve hard problems, as bounded pipelines.

CHOMP is local (thesis §4.1.4, "Limitations"): from the straight line it ends in whatever basin
the line starts in, and on MotionBenchMaker's shelves and cages that basin is often in
collision. Practitioners do not call it once; they wrap it. ``solve(robot, scene, start, goal,
method=...)`` runs one such wrapper under one wall-time budget and returns a
:class:`PipelineResult` whose ``success`` was decided by an independent exact check:

- ``"chomp"``: one CHOMP run from the straight line (the baseline).
- ``"restarts"``: seeded restarts. After a failed run the *initial* straight line is offset by
  a smooth random perturbation (Gaussian noise shaped by ``A^-1``, the metric of Eq. 4.7, so
  the offset vanishes at both ends and bends the whole line) with a peak joint offset drawn
  from ``perturbation``, and CHOMP runs again from it; at most ``max_attempts`` runs.
- ``"hmc"``: Hamiltonian-Monte-Carlo-style kicks (the "Hamiltonian" of CHOMP, thesis §4.1):
  when a run stops in collision, a momentum ``p ~ N(0, A)`` is drawn, so the velocity
  ``A^-1 p ~ N(0, A^-1)`` has kinetic energy ``1/2 p^T A^-1 p``, and the *stuck* iterate moves by
  ``tau_k A^-1 p`` (peak joint offset ``tau_k``); CHOMP's descent then plays the potential's
  part. A new momentum is drawn each time the chain is stuck, with a growing temperature
  ``tau_k`` (``perturbation[0]`` times 1, 1.5, 2, ...). Unlike exact HMC there is no leapfrog
  integration and no Metropolis test: the kick only moves the chain out of a basin.
- ``"goal_set"``: several collision-free IK solutions of the goal configuration's tip pose
  form a finite goal set (``lg.chomp(goal_set=(k, dof))``, thesis §4.2.3); CHOMP starts from
  the straight line to each member in turn (nearest ``start`` first, the given goal among them)
  until one run succeeds. This solves a *relaxed* problem (any arm configuration with the same
  tip pose): use it only where the request allows that, which MotionBenchMaker's joint-space
  goals (tolerance 0) strictly do not.
- ``"rrt_init"``: CHOMP as a smoother. RRT-Connect with shortcutting
  (``plan_functional(simplify=True)``) gives a collision-free path; CHOMP starts from it. When
  the smoothed path fails the check (or CHOMP ends in collision), the RRT path is returned
  (``source == "rrt"``), so the pipeline solves exactly what RRT-Connect solves.
- ``"portfolio"``: ``"restarts"`` for a share of the budget (``chomp_share``), then
  ``"rrt_init"`` with the rest: CHOMP's own answer where it finds one, the smoothed RRT path
  otherwise. Restarts, not momentum kicks, because on the MBM tuning problems (10 and 60 of
  each scenario) restarts solved 12 / 14 within 1 s and ``"hmc"`` 10-11 / 14.

Every loop is bounded by a count (``max_attempts``) and by the wall-time budget
``time_limit``: each CHOMP call gets the remaining time as its own ``time_limit_s``, the RRT
the remaining time, and the final verification runs after the budget check (its time is in
``timings["verify_s"]`` and in ``time_s``). The same inputs and ``seed`` give the same result
when no call is cut short by the clock (the perturbations come from ``numpy`` generators
seeded by ``seed``; CHOMP is deterministic; OMPL is seeded).

Verification: ``success`` means the returned trajectory starts at ``start``, ends at ``goal``
(or, for ``"goal_set"``, at a configuration whose tip pose is within ``pose_tolerance`` of the
goal's), stays within the joint limits, and passes ``CollisionChecker.check_path`` (FCL,
scene and self-collision) at ``verify_resolution`` rad between checked configurations, finer
than CHOMP's own check (0.03 rad under :data:`DEFAULT_OPTIONS`, 0.01 rad by default). A path a
planner reported collision-free that fails this check is never returned as solved: the
pipeline goes on as after a failed run, and when nothing else is found the status is
``"verification_failed"`` (``refused`` counts such paths).

The result also carries the quality measures the MBM benchmark compares: joint path length
(rad), the joint-space smoothness cost ``C = 1/2 integral |xi'|^2 dt`` of Eq. 3.7 (uniform
``t_i = i/(N-1)``), the acceleration cost ``1/2 integral |xi''|^2 dt`` (corners of a shortcut
path show up here, not in ``C``: for a path at constant speed ``C = L^2 / 2``), and the
end-effector observer's ``C`` (the tip position, ``lg.Observer(space="end_effector")``).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from . import _core
from .functional import plan_functional
from .optimization import ChompOptions, chomp, straight_line

__all__ = ["solve", "PipelineResult", "pipeline_methods", "trajectory_quality", "ik_goal_set",
           "smooth_perturbation", "momentum_kick", "verify_trajectory", "DEFAULT_OPTIONS"]

METHODS = ("chomp", "restarts", "hmc", "goal_set", "rrt_init", "portfolio")
#: CHOMP settings of every pipeline run unless ``options=`` says otherwise, against
#: ``ChompOptions()`` (eta 10, alpha 10, 200 iterations, FCL path check every 5 iterations at
#: 0.01 rad): a longer step regulariser and a heavier obstacle term, fewer iterations, and a
#: sparser, coarser internal check (the final iterate is always checked, and ``solve``
#: verifies every returned path itself at ``verify_resolution``). Chosen on MotionBenchMaker
#: Panda problems 10 and 60 of each scenario (not in the benchmark's subset): from the straight
#: line 10 / 14 solved (6 / 14 with the defaults) in a median 40 ms (250 ms with the internal
#: check of the defaults, which dominates the run); from a shortcut RRT-Connect path the
#: default step (1/eta = 10 % of the way to the straight line per iteration) pushes every
#: iterate into collision, so CHOMP returns the RRT path unchanged, while these settings
#: smooth all 14 (acceleration cost 0.16 x the RRT path's) in a median 63 ms.
DEFAULT_OPTIONS = {"eta": 30.0, "obstacle_weight": 100.0, "max_iterations": 60, "check_interval": 20,
                   "collision_check_resolution": 0.03}
#: Smallest time a CHOMP call is started with (s); below it the loop stops.
_MIN_CALL_S = 1e-3


def pipeline_methods():
    """Names accepted by ``solve(method=...)``."""
    return list(METHODS)


@dataclasses.dataclass
class PipelineResult:
    """What ``solve`` returns.

    ``status``: "solved", "failed" (budget or attempts used up without a verified path),
    "verification_failed" (a planner claimed success, the independent check refused its path
    and nothing else was found), "start_in_collision", "goal_in_collision" or
    "goal_unreachable" (no collision-free IK solution for ``"goal_set"``). ``success`` is
    ``status == "solved"``. ``source``: which planner produced ``trajectory`` ("chomp", "rrt",
    or "" when none did; then ``trajectory`` is the last CHOMP iterate, or empty).
    ``timings``: seconds per phase (``chomp_s``, ``rrt_s``, ``ik_s``, ``verify_s``).
    ``attempts``: CHOMP runs made. ``time_to_solution_s``: from the call's start to the end
    of the run that produced the returned path, without the time spent in the independent
    verification (``time_s`` includes it). ``rrt_result``: the
    RRT-Connect ``Result`` of "rrt_init" / "portfolio" (None otherwise), ``rrt_verified``
    whether its path passed the same check, ``rrt_quality`` its :func:`trajectory_quality`.
    ``refused``: paths a planner reported collision-free that the independent check refused
    (the pipeline then went on as after a failed run).
    """

    method: str
    status: str
    success: bool
    source: str
    trajectory: np.ndarray
    time_s: float
    time_to_solution_s: float
    attempts: int
    timings: dict
    message: str = ""
    goal: np.ndarray = None
    quality: dict = dataclasses.field(default_factory=dict)
    rrt_quality: dict = dataclasses.field(default_factory=dict)
    chomp_results: list = dataclasses.field(default_factory=list, repr=False)
    rrt_result: object = dataclasses.field(default=None, repr=False)
    rrt_verified: bool = False
    refused: int = 0

    def __repr__(self):
        return (f"PipelineResult(method={self.method!r}, status={self.status!r}, source={self.source!r}, "
                f"time_s={self.time_s:.3f}, attempts={self.attempts})")


# ----------------------------------------------------------------------------- measures
def trajectory_quality(robot, trajectory):
    """Path length (rad), joint-space C (Eq. 3.7), acceleration cost and the end-effector C of
    an (N, dof) trajectory with t_i = i/(N-1): ``C = (N-1)/2 sum |xi_{i+1} - xi_i|^2``,
    ``acceleration = (N-1)^3/2 sum |xi_{i+1} - 2 xi_i + xi_{i-1}|^2``; the end-effector C is
    that of the tip positions, as ``lg.Observer(space="end_effector").cost`` computes it."""
    xi = np.asarray(trajectory, dtype=float)
    if xi.ndim != 2 or xi.shape[0] < 3:
        return {}
    n = xi.shape[0]
    d = np.diff(xi, axis=0)
    dd = np.diff(xi, 2, axis=0)
    tip = np.array([robot.fk(q)[:3, 3] for q in xi])
    observer = _core.Observer(goals=tip[-1:], space="end_effector", robot=robot)
    return {"path_length": float(np.linalg.norm(d, axis=1).sum()),
            "smoothness": 0.5 * (n - 1) * float((d * d).sum()),
            "acceleration": 0.5 * (n - 1) ** 3 * float((dd * dd).sum()),
            "ee_smoothness": float(observer.cost(xi)),
            "ee_path_length": float(np.linalg.norm(np.diff(tip, axis=0), axis=1).sum())}


# ----------------------------------------------------------------------------- perturbations
def smooth_perturbation(rng, n_waypoints, dof, peak):
    """An (n_waypoints, dof) offset, zero at both ends: ``A^-1 z`` with ``z ~ N(0, I)`` on the
    interior rows (A of Eq. 4.7), scaled so that its largest joint offset is ``peak`` rad. The
    restart perturbation (the same shape as the C++ ``ChompOptions.restarts``)."""
    out = np.zeros((n_waypoints, dof))
    z = rng.standard_normal((n_waypoints - 2, dof))
    v = np.asarray(_core.Metric.velocity(n_waypoints - 2).solve(z))
    top = np.abs(v).max()
    if top > 0:
        out[1:-1] = (peak / top) * v
    return out


def momentum_kick(rng, n_waypoints, dof, peak):
    """An (n_waypoints, dof) HMC velocity, zero at both ends: momentum ``p = K^T z ~ N(0, K^T K)``
    (K the finite differencing of Eq. 4.7, ``z ~ N(0, I)``), velocity ``A^-1 p ~ N(0, A^-1)``,
    scaled so that its largest joint offset is ``peak`` rad. Rougher than
    :func:`smooth_perturbation` (a Brownian bridge per joint, not its integral)."""
    n_free = n_waypoints - 2
    z = rng.standard_normal((n_free + 1, dof))
    p = z[:-1] - z[1:]  # K^T z for K with rows e_0, e_1 - e_0, ..., -e_{n-1}
    v = np.asarray(_core.Metric.velocity(n_free).solve(p))
    out = np.zeros((n_waypoints, dof))
    top = np.abs(v).max()
    if top > 0:
        out[1:-1] = (peak / top) * v
    return out


def _clip(robot, xi):
    lower, upper = robot.joint_limits
    out = np.clip(xi, lower, upper)
    out[0], out[-1] = xi[0], xi[-1]
    return out


# ----------------------------------------------------------------------------- goal sets
def ik_goal_set(robot, scene, goal, start=None, k=8, attempts=32, seed=0, distinct=0.1):
    """Up to ``k`` collision-free configurations with the tip at ``robot.fk(goal)``: ``goal``
    itself, then 6-D IK (``GoalRegionConstraint.ik``) from ``attempts`` random seeds drawn
    with ``seed``; solutions closer than ``distinct`` rad (max-norm) to a kept one are
    dropped. Sorted by joint distance to ``start`` (if given), the given goal included."""
    goal = np.asarray(goal, dtype=float)
    region = _core.GoalRegion(robot.fk(goal), np.zeros((6, 2)))
    constraint = _core.GoalRegionConstraint(robot, region)
    checker = _core.CollisionChecker(robot, scene if scene is not None else _core.Scene())
    lower, upper = robot.joint_limits
    rng = np.random.default_rng(seed)
    kept = [goal] if not checker.in_collision(goal) else []
    for _ in range(int(attempts)):
        if len(kept) >= k:
            break
        q = constraint.ik(rng.uniform(np.maximum(lower, -np.pi), np.minimum(upper, np.pi)))
        if q is None:
            continue
        q = np.asarray(q, dtype=float)
        if np.any(q < lower) or np.any(q > upper) or checker.in_collision(q):
            continue
        if all(np.max(np.abs(q - other)) > distinct for other in kept):
            kept.append(q)
    if start is not None:
        kept.sort(key=lambda q: float(np.linalg.norm(q - np.asarray(start, dtype=float))))
    return np.array(kept).reshape(-1, robot.dof)


def _pose_error(robot, q, target):
    """(position error m, rotation angle rad) between the tip at q and the pose target."""
    T = robot.fk(q)
    dp = float(np.linalg.norm(T[:3, 3] - target[:3, 3]))
    c = 0.5 * (np.trace(target[:3, :3].T @ T[:3, :3]) - 1.0)
    return dp, float(np.arccos(np.clip(c, -1.0, 1.0)))


# ----------------------------------------------------------------------------- verification
def verify_trajectory(robot, scene, start, goal, trajectory, resolution=0.0025, free_goal=False,
                      pose_tolerance=1e-3, checker=None):
    """Whether ``trajectory`` solves the problem, decided independently of the planner: finite,
    first row ``start``, last row ``goal`` (``free_goal``: a configuration whose tip pose is
    within ``pose_tolerance`` m and rad of the goal's), inside the joint limits, and free of
    collision (scene and self) under FCL ``CollisionChecker.check_path`` with at most
    ``resolution`` rad between checked configurations. ``checker``: an existing
    ``CollisionChecker`` of the same robot and scene to reuse."""
    xi = np.asarray(trajectory, dtype=float)
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    if xi.ndim != 2 or xi.shape[0] < 2 or xi.shape[1] != robot.dof or not np.all(np.isfinite(xi)):
        return False
    if not np.allclose(xi[0], start, rtol=0.0, atol=1e-9):
        return False
    if free_goal:
        dp, dr = _pose_error(robot, xi[-1], robot.fk(goal))
        if dp > pose_tolerance or dr > pose_tolerance:
            return False
    elif not np.allclose(xi[-1], goal, rtol=0.0, atol=1e-9):
        return False
    lower, upper = robot.joint_limits
    if np.any(xi < lower - 1e-9) or np.any(xi > upper + 1e-9):
        return False
    if checker is None:
        checker = _core.CollisionChecker(robot, scene if scene is not None else _core.Scene())
    return bool(checker.check_path(xi, float(resolution))["collision_free"])


# ----------------------------------------------------------------------------- the pipeline
class _Run:
    """State of one ``solve`` call: the clock, the checker, the record of every CHOMP run."""

    def __init__(self, robot, scene, start, goal, method, time_limit, seed, n_waypoints, options,
                 verify_resolution, pose_tolerance):
        self.robot, self.scene, self.start, self.goal = robot, scene, start, goal
        self.method, self.time_limit, self.seed, self.n = method, time_limit, seed, n_waypoints
        self.options, self.verify_resolution, self.pose_tolerance = options, verify_resolution, pose_tolerance
        self.t0 = time.perf_counter()
        self.timings = {"chomp_s": 0.0, "rrt_s": 0.0, "ik_s": 0.0, "verify_s": 0.0}
        self.chomp_results, self.rrt_result = [], None
        self.checker = _core.CollisionChecker(robot, scene)
        self.refused = 0  # paths a planner called successful that the check refused
        self.rrt_verified = False
        self.last = None  # the last CHOMP iterate (for a failed result)
        self.mark = 0.0  # planning_time() at the end of the last CHOMP run

    def elapsed(self):
        return time.perf_counter() - self.t0

    def planning_time(self):
        """Time since the call's start without the independent verification so far."""
        return self.elapsed() - self.timings["verify_s"]

    def remaining(self):
        return self.time_limit - self.elapsed()

    def chomp(self, init=None, goal=None, goal_set=None):
        """One CHOMP run within the remaining time; returns (Result, verified) or None when
        no time is left."""
        left = self.remaining()
        if left < _MIN_CALL_S:
            return None
        goal = self.goal if goal is None else goal
        opts = self.options.copy()
        opts.time_limit_s = left
        t = time.perf_counter()
        res = chomp(self.robot, self.scene, self.start, goal, n_waypoints=self.n, init=init, options=opts,
                    goal_set=goal_set)
        self.timings["chomp_s"] += time.perf_counter() - t
        self.mark = self.planning_time()
        self.chomp_results.append(res)
        self.last = np.asarray(res.trajectory)
        ok = bool(res.success) and self.verify(res.trajectory, free_goal=goal_set is not None)
        if res.success and not ok:
            self.refused += 1
        return res, ok

    def verify(self, trajectory, free_goal=False):
        """The independent check of the module docs (timed into ``verify_s``)."""
        t = time.perf_counter()
        try:
            return verify_trajectory(self.robot, self.scene, self.start, self.goal, trajectory,
                                     self.verify_resolution, free_goal, self.pose_tolerance, self.checker)
        finally:
            self.timings["verify_s"] += time.perf_counter() - t

    def result(self, status, source="", trajectory=None, solved_at=None, message="", goal=None):
        if trajectory is None:
            trajectory = self.last if self.last is not None else np.zeros((0, self.robot.dof))
        if status != "solved" and self.refused and status == "failed":
            status = "verification_failed"
            message = (message + "; " if message else "") + f"{self.refused} planner path(s) refused by the check"
        traj = np.ascontiguousarray(trajectory, dtype=float)
        quality = trajectory_quality(self.robot, traj) if status == "solved" else {}
        rrt_quality = {}
        if self.rrt_result is not None and self.rrt_result.success:
            rrt_quality = trajectory_quality(self.robot, self.rrt_result.trajectory)
        return PipelineResult(method=self.method, status=status, success=status == "solved", source=source,
                              trajectory=traj, time_s=self.elapsed(),
                              time_to_solution_s=float("nan") if solved_at is None else solved_at,
                              attempts=len(self.chomp_results), timings=dict(self.timings), message=message,
                              goal=(traj[-1].copy() if len(traj) else goal), quality=quality,
                              rrt_quality=rrt_quality, chomp_results=self.chomp_results,
                              rrt_result=self.rrt_result, rrt_verified=self.rrt_verified,
                              refused=self.refused)


def _straight(run):
    out = run.chomp()
    if out is not None and out[1]:
        return run.result("solved", "chomp", out[0].trajectory, run.mark)
    return run.result("failed", message="CHOMP from the straight line ended in collision"
                      if out is not None else "no time left for a CHOMP run")


def _restarts(run, max_attempts, perturbation):
    rng = np.random.default_rng(run.seed)
    line = straight_line(run.start, run.goal, run.n)
    lo, hi = perturbation
    for attempt in range(max_attempts):
        init = line if attempt == 0 else _clip(run.robot, line + smooth_perturbation(
            rng, run.n, run.robot.dof, rng.uniform(lo, hi)))
        out = run.chomp(init=init)
        if out is None:
            break
        if out[1]:
            return run.result("solved", "chomp", out[0].trajectory, run.mark,
                              message=f"solved by run {attempt + 1}")
    return run.result("failed", message=f"{len(run.chomp_results)} CHOMP runs ended in collision")


def _hmc(run, max_attempts, perturbation):
    rng = np.random.default_rng(run.seed)
    init = None
    lo, _ = perturbation
    for attempt in range(max_attempts):
        out = run.chomp(init=init)
        if out is None:
            break
        if out[1]:
            return run.result("solved", "chomp", out[0].trajectory, run.mark,
                              message=f"solved after {attempt} momentum kicks")
        stuck = np.asarray(out[0].trajectory, dtype=float)
        temperature = lo * (1.0 + 0.5 * attempt)
        init = _clip(run.robot, stuck + momentum_kick(rng, stuck.shape[0], run.robot.dof, temperature))
    return run.result("failed", message=f"{len(run.chomp_results)} CHOMP runs (momentum kicks between) ended in collision")


def _goal_set(run, max_attempts, goal_set_size):
    t = time.perf_counter()
    members = ik_goal_set(run.robot, run.scene, run.goal, run.start, k=goal_set_size, seed=run.seed)
    run.timings["ik_s"] += time.perf_counter() - t
    if len(members) == 0:
        return run.result("goal_unreachable", message="no collision-free IK solution of the goal's tip pose")
    for member in members[:max_attempts]:
        out = run.chomp(goal=member, goal_set=members if len(members) > 1 else None)
        if out is None:
            break
        if out[1]:
            return run.result("solved", "chomp", out[0].trajectory, run.mark,
                              message=f"goal set of {len(members)} IK solutions")
    return run.result("failed", message=f"{len(run.chomp_results)} goal-set CHOMP runs over {len(members)} "
                      "IK solutions ended in collision")


def _rrt_init(run):
    left = run.remaining()
    if left < _MIN_CALL_S:
        return run.result("failed", message="no time left for RRT-Connect")
    t = time.perf_counter()
    rrt = plan_functional(run.robot, run.scene, run.start, run.goal, planner="rrt_connect",
                          time_limit=left, seed=run.seed, simplify=True, n_waypoints=run.n)
    run.timings["rrt_s"] += time.perf_counter() - t
    run.rrt_result = rrt
    if not rrt.success:
        return run.result("failed", message=f"RRT-Connect: {rrt.status}")
    rrt_at = run.planning_time()
    rrt_ok = run.verify(rrt.trajectory)
    run.rrt_verified = rrt_ok
    if not rrt_ok:
        run.refused += 1
    init = np.asarray(rrt.trajectory)
    out = run.chomp(init=init)
    if out is not None and out[1]:
        if np.array_equal(np.asarray(out[0].trajectory), init):
            return run.result("solved", "rrt", init, rrt_at, message="CHOMP found no collision-free iterate of "
                              "lower cost: the RRT path is returned")
        return run.result("solved", "chomp", out[0].trajectory, run.mark, message="CHOMP smoothed the RRT path")
    if rrt_ok:
        why = "no time left to smooth" if out is None else "CHOMP from the RRT path ended in collision"
        return run.result("solved", "rrt", rrt.trajectory, rrt_at, message=f"{why}: the RRT path is returned")
    return run.result("failed", message="the RRT path failed the check and CHOMP did not repair it")


def solve(robot, scene, start, goal, method="portfolio", time_limit=0.5, seed=0, n_waypoints=50,
          options=None, max_attempts=8, perturbation=(0.3, 1.5), goal_set_size=8, chomp_share=0.5,
          verify_resolution=0.0025, pose_tolerance=1e-3):
    """Solves one planning problem with a CHOMP-based pipeline; returns a :class:`PipelineResult`.

    Parameters
    ----------
    robot, scene : ``legible.Robot`` and ``legible.Scene`` (None: empty scene)
    start, goal : (dof,) joint configurations
    method : one of :func:`pipeline_methods` (module docs)
    time_limit : wall-time budget of the planning (s) for the whole pipeline; verification runs
        after it and is timed separately
    seed : seed of the perturbations, of the IK seeds and of OMPL
    n_waypoints : N of every CHOMP trajectory (and of the RRT path)
    options : ``ChompOptions`` or dict for every CHOMP run (``time_limit_s`` is overridden);
        None: :data:`DEFAULT_OPTIONS`
    max_attempts : most CHOMP runs of "restarts" (and its phase of "portfolio"), "hmc",
        goal-set members tried by "goal_set"
    perturbation : (low, high) peak joint offset in rad: restarts draw it uniformly; "hmc" uses
        ``low`` times 1, 1.5, 2, ... as its temperature
    goal_set_size : most IK solutions in the "goal_set" goal set
    chomp_share : share of ``time_limit`` that "portfolio" gives its "restarts" phase
    verify_resolution : joint step (rad) of the independent FCL check
    pose_tolerance : tip position (m) and angle (rad) tolerance of a "goal_set" endpoint
    """
    if method not in METHODS:
        raise _core.InvalidArgumentError(f"method must be one of {list(METHODS)}, got {method!r}")
    if not isinstance(robot, _core.Robot):
        raise TypeError(f"robot must be a legible.Robot, got {type(robot).__name__}")
    for name, value, low in (("time_limit", time_limit, 0.0), ("verify_resolution", verify_resolution, 0.0),
                             ("pose_tolerance", pose_tolerance, 0.0)):
        if not (np.isfinite(value) and value > low):
            raise _core.InvalidArgumentError(f"{name} must be finite and > 0, got {value}")
    for name, value in (("max_attempts", max_attempts), ("goal_set_size", goal_set_size)):
        if isinstance(value, bool) or int(value) != value or value < 1:
            raise _core.InvalidArgumentError(f"{name} must be an integer >= 1, got {value}")
    if int(n_waypoints) != n_waypoints or n_waypoints < 3:
        raise _core.InvalidArgumentError(f"n_waypoints must be an integer >= 3, got {n_waypoints}")
    if not (0.0 < chomp_share < 1.0):
        raise _core.InvalidArgumentError(f"chomp_share must be in (0, 1), got {chomp_share}")
    lo, hi = (float(x) for x in perturbation)
    if not (0.0 < lo <= hi and np.isfinite(hi)):
        raise _core.InvalidArgumentError(f"perturbation must be (low, high) with 0 < low <= high, got {perturbation}")
    scene = scene if scene is not None else _core.Scene()
    start = np.asarray(start, dtype=float)
    goal = np.asarray(goal, dtype=float)
    for name, q in (("start", start), ("goal", goal)):
        if q.shape != (robot.dof,) or not np.all(np.isfinite(q)):
            raise _core.InvalidArgumentError(f"{name} must be {robot.dof} finite joint values, got shape {q.shape}")
    if options is None:
        options = DEFAULT_OPTIONS
    opts = options.copy() if isinstance(options, ChompOptions) else ChompOptions(**options)
    run = _Run(robot, scene, start, goal, method, float(time_limit), int(seed), int(n_waypoints), opts,
               float(verify_resolution), float(pose_tolerance))
    if run.checker.in_collision(start):
        return run.result("start_in_collision", message="the start configuration is in collision")
    if method != "goal_set" and run.checker.in_collision(goal):
        return run.result("goal_in_collision", message="the goal configuration is in collision")
    attempts, bounds = int(max_attempts), (lo, hi)
    if method == "chomp":
        return _straight(run)
    if method == "restarts":
        return _restarts(run, attempts, bounds)
    if method == "hmc":
        return _hmc(run, attempts, bounds)
    if method == "goal_set":
        return _goal_set(run, attempts, int(goal_set_size))
    if method == "rrt_init":
        return _rrt_init(run)
    # portfolio: restarts within their share, then the smoothed RRT path.
    full = run.time_limit
    run.time_limit = chomp_share * full
    first = _restarts(run, attempts, bounds)
    if first.success:
        first.method = method
        return first
    run.time_limit = full
    out = _rrt_init(run)
    out.message = "restart phase failed; " + out.message
    return out
