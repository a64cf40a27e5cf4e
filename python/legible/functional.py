"""Functional motion: the OMPL baseline of the thesis (§4.1.4, §7.3.3).

``plan_functional`` plans a collision-free joint-space path with one of OMPL's geometric
planners (bi-directional RRT-Connect by default, RRT*, ...), checked by the project's FCL
collision checker (the sphere checker for spherized robots, ``collision_checker=``), shortcut and smoothed within the time budget, and returned as a ``Result``
resampled to ``n_waypoints`` uniform in arc length. The heavy work runs in C++ without the GIL.
"""

import numpy as np

from . import _core
from .goals import as_goal_region

__all__ = ["plan_functional", "OmplPlanner", "FunctionalOptions", "functional_planners",
           "resample_uniform"]

OmplPlanner = _core.OmplPlanner
FunctionalOptions = _core.FunctionalOptions
resample_uniform = _core.resample_uniform


def functional_planners():
    """Names accepted by ``plan_functional(planner=...)``."""
    return list(_core.OmplPlanner.planner_names())


def _real(x, name):
    """x as a float array; complex input is a TypeError (a cast would drop the imaginary part)."""
    a = np.asarray(x)
    if np.iscomplexobj(a):
        raise TypeError(f"{name} must be real, got complex numbers")
    return np.asarray(a, dtype=float)


def _goal_rows(robot, goal):
    """Goal configurations as a C-contiguous (k, dof) float array."""
    rows = _real(goal, "goal")
    dof = robot.dof
    if rows.ndim == 1:
        rows = rows[None, :]
    if rows.ndim != 2 or rows.shape[1] != dof or rows.shape[0] < 1:
        raise _core.InvalidArgumentError(
            f"goal must have shape ({dof},) or (k >= 1, {dof}), got {np.shape(goal)}")
    return np.ascontiguousarray(rows)


def plan_functional(robot, scene, start, goal, planner="rrt_connect", time_limit=1.0, seed=0,
                    simplify=True, n_waypoints=100, resolution=None, verbose=False, *,
                    workspace_resolution=0.02, verify_resolution=None, range=None,
                    goal_bias=0.05, goal_tolerance=1e-6, goal_samples=8,
                    select_least_legible=None, observer=None, goal_index=None,
                    collision_checker="auto", motion_check="auto", sweep_step=None, direct_first=True):
    """Plans functional (merely collision-free) motion with OMPL; returns a ``Result``.

    Parameters
    ----------
    robot, scene : the robot (``legible.Robot`` / built-in) and the world (``legible.Scene``;
        ``None`` for an empty scene).
    start : (dof,) start configuration, inside the joint limits.
    goal : (dof,) goal configuration, or (k, dof) goal set (the planner may reach any of
        them), or a ``legible.GoalRegion`` (a workspace tip region: IK on sampled region poses
        gives up to ``goal_samples`` goal configurations; IK time counts against the budget),
        or a tip pose (4, 4), the GoalRegion ``legible.pose_goal(pose)`` (for a 4-DOF robot a
        (4, 4) array stays a goal set of 4 configurations: pass ``pose_goal(pose)``).
    planner : "rrt_connect" (bi-directional RRT, thesis §4.1.4), "rrt_star", ... see
        ``functional_planners()``; an unknown name raises ``InvalidArgumentError``.
    time_limit : wall-time budget (s) of planning plus simplification; RRT* uses all of it.
    seed : OMPL seed; the same seed and inputs give the same path.
    simplify : shortcut and B-spline-smooth the path within the remaining budget.
    n_waypoints : rows of the returned trajectory, uniform in arc length.
    resolution : motion-validation step in joint space (rad, max-norm); ``None`` derives it
        from ``workspace_resolution`` (m, thesis: 2 cm) with a bound on the robot's lever arms.
    verbose : print OMPL's log.
    workspace_resolution, verify_resolution, goal_bias, goal_tolerance : see
        ``FunctionalOptions`` (``None`` / 0 derive the value).
    range : the planner's step (rad, longest tree extension). ``None``: for "rrt_connect"
        0.075 x the joint-space extent (the diagonal of the joint-limit box: 1.0 rad on the
        Panda, 0.99 rad on the WAM): against OMPL's default 0.2 x it found first paths sooner
        and shorter on MotionBenchMaker and the WAM grasp suites, solved more MBM problems and
        as many WAM ones (``benchmarks/results/rrt_range.md``). Other planners: OMPL's default.
    goal_samples : goal configurations drawn from a ``GoalRegion``.
    collision_checker : "auto" (the ``SphereCollisionChecker`` when every collision shape of
        the robot is a sphere, e.g. a spherized URDF, and the scene has no mesh; FCL
        otherwise), "fcl", or "spheres" (covering spheres for other robots: conservative).
        The final verification uses the exact model either way.
    motion_check : "auto" ("swept" whenever the sphere checker plans), "swept" (every motion,
        shortcut and the final verification proven free for every configuration on it: spheres
        grown by a bound on their travel, by conservative advancement over boxes of up to
        ``sweep_step`` rad sized by the clearance; needs the sphere checker) or "sampled"
        (states at ``resolution``, final check at ``verify_resolution``).
    sweep_step : largest box (rad) of the swept test; ``None``: 1/8 rad (longer boxes gain
        little on MotionBenchMaker Panda, ``benchmarks/bench_mbm_rrt.py``).
    direct_first : check the straight joint motion to each goal (nearest first) before growing
        a tree and return the first free one, as MoveIt's and VAMP's RRT-Connect do
        (``scores["direct_motion"]`` says which happened). ``select_least_legible`` turns it off:
        its k paths are meant to differ.
    select_least_legible : k >= 1 plans k paths (seeds ``seed .. seed+k-1``) and keeps the
        successful one with the smallest legibility for ``observer`` and ``goal_index`` (the
        §7.3.3 selection rule, which emphasises functional paths that mislead an observer).

    Returns
    -------
    Result with ``status`` (Solved / NoSolution / StartInCollision / GoalInCollision),
    ``trajectory`` (n_waypoints, dof) or (0, dof), ``success``, ``collision_free``,
    ``time_s``, ``time_to_first_feasible_s``, ``path_length`` (rad), ``collision_checks``,
    ``us_per_check``.
    """
    if scene is None:
        scene = _core.Scene()
    options = _core.FunctionalOptions()
    options.planner = str(planner)
    options.time_limit = float(time_limit)
    options.seed = int(seed)
    options.simplify = bool(simplify)
    options.n_waypoints = int(n_waypoints)
    options.resolution = 0.0 if resolution is None else float(resolution)
    options.workspace_resolution = float(workspace_resolution)
    options.verify_resolution = 0.0 if verify_resolution is None else float(verify_resolution)
    options.range = 0.0 if range is None else float(range)
    options.goal_bias = float(goal_bias)
    options.goal_tolerance = float(goal_tolerance)
    options.verbose = bool(verbose)
    options.collision_checker = str(collision_checker)
    options.motion_check = str(motion_check)
    options.sweep_step = 0.0 if sweep_step is None else float(sweep_step)
    options.direct_first = bool(direct_first) and select_least_legible is None
    start = np.ascontiguousarray(_real(start, "start"))
    if start.ndim != 1:
        raise _core.InvalidArgumentError(f"start must have shape ({robot.dof},), got {start.shape}")
    engine = _core.OmplPlanner(robot, scene)
    if robot.dof != 4:  # a tip pose (4, 4) is a tight GoalRegion; for 4 DOF it is a goal set of 4
        goal = as_goal_region(goal) or goal
    if isinstance(goal, _core.GoalRegion):
        def plan(opts):
            return engine.plan_to_region(start, goal, opts, samples=int(goal_samples),
                                         attempts=8 * int(goal_samples))
    else:
        goals = _goal_rows(robot, goal)

        def plan(opts):
            return engine.plan_to_any(start, goals, opts)
    if select_least_legible is None:
        return plan(options)
    return _select_least_legible(plan, options, int(select_least_legible), observer, goal_index)


def _select_least_legible(plan, options, k, observer, goal_index):
    """§7.3.3: plan k functional paths and keep the least legible successful one."""
    if k < 1:
        raise _core.InvalidArgumentError(f"select_least_legible must be >= 1, got {k}")
    if observer is None or goal_index is None:
        raise _core.InvalidArgumentError(
            "select_least_legible needs observer= (a legible.Observer) and goal_index=")
    best, best_score, first = None, np.inf, None
    base_seed = options.seed
    for i in range(k):
        options.seed = base_seed + i
        result = plan(options)
        first = first or result
        if not result.success:
            continue
        score = float(observer.legibility(result.trajectory, goal_index))
        if score < best_score:
            best, best_score = result, score
    options.seed = base_seed
    if best is None:
        return first
    best.scores = dict(best.scores, legibility=best_score, selected_from=float(k))
    return best
