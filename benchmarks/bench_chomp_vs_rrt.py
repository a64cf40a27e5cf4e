"""CHOMP vs RRT-Connect vs RRT* on grasping in clutter (thesis §4.1.4, Table 4.1, Fig. 4.7).

What it measures, in one process (planners interleaved problem by problem):

* Tuning on the training split only: a small grid per planner (RRT range, RRT* range and goal
  bias), scored by success rate, then time (RRT-Connect) or path length (RRT*); CHOMP uses the
  settings ``bench_chomp.py`` tuned on the whole training split (its grid is scored here for
  the record). The chosen settings are used unchanged on the test split.
* Table 4.1 on the test split: success % and mean path length (rad) per planner per time
  budget. RRT-Connect and RRT* run once per seed per problem per budget; CHOMP (deterministic)
  once per problem per budget, and its randomized variant (restarts with a seed) per seed.
  The RRTs stop planning and shortcutting at the budget; CHOMP stops at its time limit, which
  includes its final FCL check (the thesis's rule).
* Time to first feasible (median, p90) per planner, from the runs with the largest budget.
* H2: for every successful RRT-Connect run, CHOMP on the same problem with the RRT's time to
  first solution as its budget: in what share is it feasible, and how much shorter is it
  (thesis: 78 %, 57 % shorter).
* The microwave-in-a-corner problem (Fig. 4.7, 8 start/goal pairs): success and time, for
  CHOMP also with seeded randomized restarts (one run per seed).
* Collision-check cost in the RRT runs (thesis: 444 µs per OpenRAVE check).

* Equal work, not only equal seconds: per RRT budget, the median number of collision checks a
  run made (planning, then path simplification until it stops shortening the path or the
  budget ends) and what that work would have cost at the thesis's 444 µs per OpenRAVE check.
* ``--suite hard`` runs all of it on ``scenes.grasp_in_clutter_hard`` (170 test problems at
  ``--full``, clutter around the target and across the reach) instead of the round-1 suite, and
  reports the suite's difficulty (``scenes.suite_difficulty``: straight-line penetration depth,
  share of problems and of waypoints where the straight line collides) next to the results.

Sizes: ``--quick`` (smoke), default (``make bench``, a few minutes on 2 cores: 12 of the 32
test problems spread over the clutter levels, 4 training problems, 8 seeds, budgets
0.01 s .. 5 s (not 10 and 20 s), RRT* at 0.1, 0.5 and 1 s, microwave with 5 seeds at 5 s),
``--full`` (the thesis size: every problem, 20 seeds, budgets 0.01 s .. 20 s), ``--all-test``
(every test problem at 0.01, 0.1 and 1 s, 4 seeds, planners only; writes ``<stem>_all_test.*``).
H2 compares CHOMP with the RRT-Connect path as returned (shortcut within its budget).
Writes ``chomp_vs_rrt.json``, ``chomp_vs_rrt.md``, ``chomp_vs_rrt.png`` (Table 4.1 against the
budget) and ``chomp_vs_rrt_h2.png`` (H2 path lengths) to ``--out``.
"""

import argparse
import json
import os
import sys
import time

import numpy as np
from legible.log import progress_bar as tqdm  # tqdm behind the package-wide switch (legible.log)

import legible as lg
from legible import scenes

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from bench_chomp import CANDIDATES as CHOMP_CANDIDATES, TUNED as CHOMP_TUNED  # noqa: E402
THESIS_BUDGETS = [1.0, 2.0, 3.0, 5.0, 10.0, 20.0]
FAST_BUDGETS = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5]
THESIS_US_PER_CHECK = 444.0
THESIS_TABLE_4_1 = {  # budget: (RRT success %, CHOMP success %, RRT length, CHOMP length)
    1.0: (16.5, 24.7, 4.37, 3.69), 2.0: (47.0, 68.2, 6.85, 4.89), 3.0: (57.1, 70.6, 6.64, 4.94),
    5.0: (66.3, 74.1, 6.69, 5.00), 10.0: (88.0, 74.7, 6.79, 5.03), 20.0: (90.2, 74.7, 6.58, 5.03),
}

SIZES = {
    "quick": dict(n_test=2, n_train=1, seeds=2, budgets=[0.05, 0.5], star_budgets=[0.2],
                  random_seeds=1, microwave_pairs=2, microwave_seeds=1, microwave_budget=1.0,
                  tune_seeds=1, tune_budget=0.5),
    "default": dict(n_test=12, n_train=4, seeds=8, budgets=FAST_BUDGETS + [1.0, 2.0, 5.0],
                    star_budgets=[0.1, 0.5, 1.0], random_seeds=2, microwave_pairs=8,
                    microwave_seeds=5, microwave_budget=5.0, tune_seeds=2, tune_budget=1.0),
    "full": dict(n_test=None, n_train=None, seeds=20, budgets=FAST_BUDGETS + THESIS_BUDGETS,
                 star_budgets=FAST_BUDGETS + THESIS_BUDGETS, random_seeds=20, microwave_pairs=8,
                 microwave_seeds=20, microwave_budget=20.0, tune_seeds=5, tune_budget=5.0),
    # Every test problem at the thesis's headline budget (1 s) and two smaller ones: planners
    # only, no Goal Set section (goal_set_<suite>.md covers every test problem) and no microwave.
    "all_test": dict(n_test=None, n_train=4, seeds=4, budgets=[0.01, 0.1, 1.0], star_budgets=[1.0],
                     random_seeds=2, microwave_pairs=0, microwave_seeds=0, microwave_budget=5.0,
                     tune_seeds=2, tune_budget=1.0, goal_sets=False),
}

RRT_GRID = [dict(range=None), dict(range=0.5), dict(range=1.0)]
STAR_GRID = [dict(range=None, goal_bias=0.05), dict(range=0.5, goal_bias=0.05),
             dict(range=0.5, goal_bias=0.2)]
# CHOMP uses the settings bench_chomp.py tuned on the whole training split (success rate, then
# time to first feasible). Re-tuning here on a few training problems, all of which every
# candidate solves, let the path-length tie-break pick the weakest obstacle weight, which stalls
# in collision on the narrow microwave problems (0/8 there against 5/8 in bench_chomp.py); the
# grid is still scored here, for the record only.
CHOMP_GRID = [dict(c) for c in CHOMP_CANDIDATES]
CHOMP_PARAMS = {k: v for k, v in CHOMP_TUNED.items() if k != "n_waypoints"}
#: Randomized CHOMP on the microwave pairs: restarts per run (one run per seed).
MICROWAVE_RESTARTS = 5
N_WAYPOINTS = 100


def _problems(split, limit, suite="easy"):
    """Grasp-in-clutter problems of one split (thesis §4.1.4); at most `limit`, evenly spaced
    over the suite's order so that every clutter level is represented."""
    problems = scenes.grasp_in_clutter(split=split) if suite == "easy" else scenes.grasp_in_clutter_hard(split=split)
    if limit is None or limit >= len(problems):
        return problems
    return [problems[i] for i in np.linspace(0, len(problems) - 1, limit).round().astype(int)]


def _microwave(limit):
    """The Fig. 4.7 microwave-in-a-corner start/goal pairs."""
    return list(scenes.microwave_in_corner())[:limit]


def run_rrt(problem, planner, budget, seed, params):
    res = lg.plan_functional(problem.robot, problem.scene, problem.start, problem.goal,
                             planner=planner, time_limit=budget, seed=seed,
                             n_waypoints=N_WAYPOINTS, range=params.get("range"),
                             goal_bias=params.get("goal_bias", 0.05))
    return dict(success=bool(res.success), path_length=float(res.path_length),
                raw_path_length=float(res.scores.get("raw_path_length", np.nan)),
                time_s=float(res.time_s), first_feasible_s=float(res.time_to_first_feasible_s),
                checks=int(res.collision_checks), us_per_check=float(res.us_per_check))


def run_chomp(problem, budget, params, restarts=0, seed=0):
    options = lg.ChompOptions()
    for key, value in params.items():
        setattr(options, key, value)
    options.time_limit_s = budget
    options.restarts = restarts
    options.seed = seed
    res = lg.chomp(problem.robot, problem.scene, problem.start, problem.goal,
                   n_waypoints=N_WAYPOINTS, options=options)
    return dict(success=bool(res.success), path_length=float(res.path_length),
                time_s=float(res.time_s), first_feasible_s=float(res.time_to_first_feasible_s))


def _total_cost(res, params):
    """The CHOMP objective U = C + alpha U_obs of a result (its final trajectory), U_obs as in
    Eq. 4.2: a free goal's dwell term (ChompOptions.goal_dwell) is left out, so that CHOMP to a
    fixed goal and Goal Set CHOMP are compared on one objective."""
    alpha = params.get("obstacle_weight", lg.ChompOptions().obstacle_weight)
    u_obs = res.scores.get("obstacle", 0.0) - res.scores.get("obstacle_goal_dwell", 0.0)
    return float(res.scores.get("smoothness", 0.0) + alpha * u_obs)


#: Dense check of a grasp circle when the planners' choice finds no collision-free grasp on it:
#: this many yaws over the whole circle, each its own one-yaw region, IK from the start and
#: from DENSE_ATTEMPTS seeded restarts per yaw (the C++ choice, choose_configuration).
DENSE_YAWS = 360
DENSE_ATTEMPTS = 16


def _dense_grasp(p, region):
    """The collision-free configuration on the grasp circle nearest the start found by the
    dense check (DENSE_YAWS fixed yaws, DENSE_ATTEMPTS + 1 IK starts each), or None."""
    best, best_distance = None, np.inf
    for i, yaw in enumerate(np.linspace(-np.pi, np.pi, DENSE_YAWS, endpoint=False)):
        bounds = np.array(region.bounds)
        bounds[5] = (yaw, yaw)
        one = lg.GoalRegionConstraint(p.robot, lg.GoalRegion(region.pose, bounds, region.offset))
        q = one.choose_configuration(p.start, p.scene, seed=i, attempts=DENSE_ATTEMPTS)
        if q is not None and np.linalg.norm(q - p.start) < best_distance:
            best, best_distance = np.asarray(q), float(np.linalg.norm(q - p.start))
    return best


def initial_grasp(p, region):
    """(configuration, source) of a goal-set run's initial grasp on `region`: the choice every
    planner makes for a region goal (C++ ``chooseGoalRegionConfiguration`` via
    ``GoalRegionConstraint.choose_configuration``: IK from the start and 16 seeded restarts,
    colliding solutions dropped, nearest the start), source ``"choice"``; when it finds none,
    the dense check's configuration, source ``"dense"``; when neither does, ``(None,
    "no_free_ik")``: the circle has no collision-free IK at that resolution."""
    q = lg.GoalRegionConstraint(p.robot, region).choose_configuration(p.start, p.scene)
    if q is not None:
        return np.asarray(q), "choice"
    q = _dense_grasp(p, region)
    return (q, "dense") if q is not None else (None, "no_free_ik")


def goal_set_comparison(problems, params, budget, progress=None):
    """Goal Set CHOMP (thesis §4.2.3-4.2.4) against CHOMP to a fixed goal on the same problems:
    the goal set is the circle of grasps around the bottle (``lg.grasp_circle``, radius
    ``learning.GRASP_RADIUS``, yaw free, horizontal approach; the suite's own pre-grasp goal
    may approach tilted, off the circle); the fixed goal, which is also the goal-set run's
    initial goal, is ``initial_grasp``. Problems whose circle has no collision-free IK are
    skipped; those where only the dense check found a grasp run from it, and both are counted.
    The final objective U of both, paired; where Goal Set CHOMP fails, whether its end left the
    region or is in collision."""
    from legible.learning.situations import GRASP_RADIUS
    rows, skipped, sources = [], [], {"choice": 0, "dense": 0, "no_free_ik": 0}
    for p in problems:
        bottle = np.asarray(p.scene.object("bottle")["pose"])[:3, 3]
        region = lg.grasp_circle(bottle, GRASP_RADIUS, approach=(bottle[0], bottle[1], 0.0))
        goal, source = initial_grasp(p, region)
        sources[source] += 1
        if progress is not None:
            progress.update(1)
        if goal is None:
            rpy = region.displacement(p.robot.fk(p.goal))[3:]
            skipped.append(dict(problem=p.name, suite_goal_roll=float(rpy[0]), suite_goal_pitch=float(rpy[1])))
            continue
        options = lg.ChompOptions(**params, time_limit_s=budget)
        fixed = lg.chomp(p.robot, p.scene, p.start, goal, n_waypoints=N_WAYPOINTS, options=options)
        free = lg.chomp(p.robot, p.scene, p.start, goal, n_waypoints=N_WAYPOINTS, options=options,
                        goal_set=region)
        end = free.trajectory[-1]
        # The same goal set from the suite's own pre-grasp goal, which lies off the circle (tilted
        # or rolled): the first projections must bring the end onto it.
        off = lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=N_WAYPOINTS, options=options,
                       goal_set=region)
        rows.append(dict(problem=p.name, initial_goal=source,
                         chomp_cost=_total_cost(fixed, params), goal_set_cost=_total_cost(free, params),
                         chomp_success=bool(fixed.success), goal_set_success=bool(free.success),
                         chomp_status=str(fixed.status), goal_set_status=str(free.status),
                         goal_set_iterations=int(free.iterations),
                         in_region=bool(region.contains(p.robot.fk(end), 1e-4)),
                         end_in_collision=bool(lg.CollisionChecker(p.robot, p.scene).in_collision(end)),
                         end_moved_rad=float(np.linalg.norm(end - goal)),
                         suite_goal_off_region=float(region.distance(p.robot.fk(p.goal))),
                         from_suite_goal_success=bool(off.success), from_suite_goal_status=str(off.status),
                         from_suite_goal_in_region=bool(region.contains(p.robot.fk(off.trajectory[-1]), 1e-4))))

    def reduction(sel):
        if not sel:
            return dict(runs=0, chomp_mean=None, goal_set_mean=None, reduction_pct=None, median_paired_reduction_pct=None)
        a = np.array([r["chomp_cost"] for r in sel])
        b = np.array([r["goal_set_cost"] for r in sel])
        return dict(runs=len(sel), chomp_mean=float(a.mean()), goal_set_mean=float(b.mean()),
                    reduction_pct=float(100 * (1 - b.mean() / a.mean())),
                    median_paired_reduction_pct=float(100 * np.median(1 - b / a)))
    both = [r for r in rows if r["chomp_success"] and r["goal_set_success"]]
    failed = [r for r in rows if not r["goal_set_success"]]
    return dict(problems=len(problems), both_succeed=reduction(both), pooled=reduction(rows),
                chomp_success=sum(r["chomp_success"] for r in rows),
                goal_set_success=sum(r["goal_set_success"] for r in rows),
                goal_set_in_region=sum(r["in_region"] for r in rows),
                goal_set_failed_end_in_collision=sum(r["end_in_collision"] for r in failed),
                goal_set_failed_end_off_region=sum(not r["in_region"] for r in failed),
                from_suite_goal=dict(runs=sum(r["suite_goal_off_region"] > 1e-4 for r in rows),
                                     success=sum(r["from_suite_goal_success"] for r in rows
                                                 if r["suite_goal_off_region"] > 1e-4),
                                     in_region=sum(r["from_suite_goal_in_region"] for r in rows
                                                   if r["suite_goal_off_region"] > 1e-4),
                                     constraints_infeasible=sum(r["from_suite_goal_status"] == "constraints_infeasible"
                                                                for r in rows)),
                initial_goal=sources, skipped=sources["no_free_ik"], skipped_problems=skipped,
                dense=dict(yaws=DENSE_YAWS, attempts=DENSE_ATTEMPTS),
                goal_dwell=lg.ChompOptions(**params).goal_dwell, runs=rows)


def _score(runs, by):
    """Tuning score: success rate first, then the median of `by` over successes (smaller wins)."""
    ok = [r for r in runs if r["success"]]
    rate = len(ok) / max(1, len(runs))
    return (-rate, float(np.median([r[by] for r in ok])) if ok else np.inf)


def tune(train, size, progress):
    """Picks each planner's parameters on the training split only."""
    budget, seeds = size["tune_budget"], range(size["tune_seeds"])
    chosen, report = {}, {}
    for name, grid, runner, by in [
        ("rrt_connect", RRT_GRID, lambda p, g, s: run_rrt(p, "rrt_connect", budget, 1000 + s, g), "time_s"),
        ("rrt_star", STAR_GRID, lambda p, g, s: run_rrt(p, "rrt_star", budget, 1000 + s, g), "path_length"),
        ("chomp", CHOMP_GRID, lambda p, g, s: run_chomp(p, budget, g), "path_length"),
    ]:
        scores = []
        for params in grid:
            runs = [runner(p, params, s) for p in train for s in (seeds if name != "chomp" else [0])]
            progress.update(len(runs))
            scores.append((_score(runs, by), params))
        best = min(scores, key=lambda x: x[0])
        chosen[name] = CHOMP_PARAMS if name == "chomp" else best[1]
        report[name] = [dict(params=p, success=-s[0], median=s[1]) for s, p in scores]
    return chosen, report


def _stats(values):
    if not values:
        return dict(n=0, median=None, p90=None, mean=None)
    v = np.asarray(values, dtype=float)
    return dict(n=int(v.size), median=float(np.median(v)), p90=float(np.percentile(v, 90)),
                mean=float(v.mean()))


def _summary(runs):
    ok = [r for r in runs if r["success"]]
    return dict(runs=len(runs), success_pct=100.0 * len(ok) / max(1, len(runs)),
                mean_path_length=float(np.mean([r["path_length"] for r in ok])) if ok else None)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--quick", action="store_true", help="smoke-test size")
    parser.add_argument("--full", action="store_true", help="thesis size (hours)")
    parser.add_argument("--all-test", action="store_true",
                        help="every test problem, budgets 0.01, 0.1 and 1 s, 4 seeds, no Goal Set or microwave "
                             "sections (about 15 minutes for the hard suite); writes <stem>_all_test.*")
    parser.add_argument("--suite", choices=("easy", "hard"), default="easy",
                        help="round-1 grasp suite (easy) or grasp_in_clutter_hard (hard)")
    parser.add_argument("--goal-set-only", action="store_true",
                        help="run only the Goal Set CHOMP section (no tuning, no RRT/CHOMP comparison); writes "
                             "goal_set_<suite>.{json,md} and regenerates that section of chomp_vs_rrt_<suite>.*")
    parser.add_argument("--goal-set-problems", type=int, default=None, metavar="K",
                        help="test problems of the Goal Set section, spread over the split (default: the size's)")
    args = parser.parse_args(argv)
    size_name = "quick" if args.quick else ("full" if args.full else ("all_test" if args.all_test else "default"))
    size = SIZES[size_name]
    if args.goal_set_problems is not None and args.goal_set_problems < 1:
        parser.error(f"--goal-set-problems must be >= 1, got {args.goal_set_problems}")
    os.makedirs(args.out, exist_ok=True)
    started = time.perf_counter()
    goal_set_test = (None if args.goal_set_problems is None
                     else _problems("test", args.goal_set_problems, args.suite))
    if args.goal_set_only:
        return goal_set_main(args, size_name, size, goal_set_test, started)

    train = _problems("train", size["n_train"], args.suite)
    test = _problems("test", size["n_test"], args.suite)
    difficulty = scenes.suite_difficulty(test)
    microwave = _microwave(size["microwave_pairs"])
    if not train or not test:
        raise RuntimeError(f"the grasp-in-clutter suite gave {len(train)} training and {len(test)} "
                           "test problems; both splits are needed")
    seeds, budgets, star_budgets = list(range(size["seeds"])), size["budgets"], size["star_budgets"]
    random_seeds = list(range(size["random_seeds"]))
    n_tune = (len(RRT_GRID) + len(STAR_GRID)) * len(train) * size["tune_seeds"] + len(CHOMP_GRID) * len(train)
    n_runs = len(test) * (len(budgets) * (len(seeds) + 1 + len(random_seeds)) + len(star_budgets) * len(seeds))
    n_h2 = len(test) * len(seeds)
    n_micro = len(microwave) * (2 * size["microwave_seeds"] + 1)
    progress = tqdm(total=n_tune + n_runs + n_h2 + n_micro, desc="chomp_vs_rrt", unit="run",
                    file=sys.stderr)

    params, tuning = tune(train, size, progress)
    runs = {"rrt_connect": {b: [] for b in budgets}, "rrt_star": {b: [] for b in star_budgets},
            "chomp": {b: [] for b in budgets}, "chomp_randomized": {b: [] for b in budgets}}
    h2 = []
    for problem in test:
        for b in budgets:
            for s in seeds:
                runs["rrt_connect"][b].append(run_rrt(problem, "rrt_connect", b, s, params["rrt_connect"]))
            runs["chomp"][b].append(run_chomp(problem, b, params["chomp"]))
            for s in random_seeds:
                runs["chomp_randomized"][b].append(run_chomp(problem, b, params["chomp"], restarts=3, seed=s))
            progress.update(len(seeds) + 1 + len(random_seeds))
        for b in star_budgets:
            for s in seeds:
                runs["rrt_star"][b].append(run_rrt(problem, "rrt_star", b, s, params["rrt_star"]))
            progress.update(len(seeds))
        # H2: CHOMP given exactly the time RRT-Connect took to its first solution.
        for r in runs["rrt_connect"][budgets[-1]][-len(seeds):]:
            if r["success"]:
                c = run_chomp(problem, max(r["first_feasible_s"], 1e-3), params["chomp"])
                h2.append(dict(rrt_length=r["path_length"], rrt_raw_length=r["raw_path_length"],
                               chomp_feasible=c["success"],
                               chomp_length=c["path_length"], budget=r["first_feasible_s"]))
            progress.update(1)

    goal_sets = (goal_set_comparison(goal_set_test or test, params["chomp"], budgets[-1])
                 if size.get("goal_sets", True) else None)

    micro = {"rrt_connect": [], "chomp": [], "chomp_randomized": []}
    for problem in microwave:
        for s in range(size["microwave_seeds"]):
            micro["rrt_connect"].append(run_rrt(problem, "rrt_connect", size["microwave_budget"], s,
                                                params["rrt_connect"]))
            micro["chomp_randomized"].append(run_chomp(problem, size["microwave_budget"], params["chomp"],
                                                       restarts=MICROWAVE_RESTARTS, seed=s))
        micro["chomp"].append(run_chomp(problem, size["microwave_budget"], params["chomp"]))
        progress.update(2 * size["microwave_seeds"] + 1)
    progress.close()

    table = {name: {str(b): _summary(v) for b, v in per.items()} for name, per in runs.items()}
    first = {name: _stats([r["first_feasible_s"] for r in per[max(per)] if r["success"]])
             for name, per in runs.items()}
    rrt_runs = [r for name in ("rrt_connect", "rrt_star") for per in runs[name].values() for r in per]
    total_checks = sum(r["checks"] for r in rrt_runs)
    check_us = (sum(r["checks"] * r["us_per_check"] for r in rrt_runs) / total_checks) if total_checks else None
    equal_work = {name: {str(b): dict(success_pct=_summary(per)["success_pct"],
                                      median_checks=float(np.median([r["checks"] for r in per])),
                                      thesis_equivalent_s=float(np.median([r["checks"] for r in per]))
                                      * THESIS_US_PER_CHECK * 1e-6)
                         for b, per in runs[name].items()}
                  for name in ("rrt_connect", "rrt_star")}
    feasible = [h for h in h2 if h["chomp_feasible"]]
    shorter = [1.0 - h["chomp_length"] / h["rrt_length"] for h in feasible if h["rrt_length"] > 0]
    shorter_raw = [1.0 - h["chomp_length"] / h["rrt_raw_length"] for h in feasible
                   if h["rrt_raw_length"] > 0]
    result = dict(
        size=size_name, size_settings=size, n_test_problems=len(test), n_train_problems=len(train),
        tuned_parameters=params, tuning=tuning, table_4_1=table, time_to_first_feasible=first,
        h2=dict(rrt_successes=len(h2), chomp_feasible_pct=100.0 * len(feasible) / max(1, len(h2)),
                chomp_shorter_pct_mean=100.0 * float(np.mean(shorter)) if shorter else None,
                chomp_shorter_than_unshortcut_pct_mean=(100.0 * float(np.mean(shorter_raw))
                                                        if shorter_raw else None),
                thesis=dict(chomp_feasible_pct=78.0, chomp_shorter_pct_mean=57.0), pairs=h2),
        microwave={name: dict(**_summary(v), time=_stats([r["time_s"] for r in v if r["success"]]))
                   for name, v in micro.items()},
        collision_checks=dict(total=total_checks, us_per_check=check_us, thesis_us_per_check=THESIS_US_PER_CHECK),
        equal_work=equal_work, suite=args.suite, goal_sets=goal_sets,
        difficulty={k: v for k, v in difficulty.items() if not isinstance(v, list)},
        thesis_table_4_1={str(k): v for k, v in THESIS_TABLE_4_1.items()},
        wall_time_s=time.perf_counter() - started,
        load=", ".join(f"{x:.1f}" for x in os.getloadavg()),
    )
    stem = ("chomp_vs_rrt" if args.suite == "easy" else "chomp_vs_rrt_hard") + ("_all_test" if args.all_test else "")
    with open(os.path.join(args.out, f"{stem}.json"), "w") as f:
        json.dump(result, f, indent=2, default=float)
    with open(os.path.join(args.out, f"{stem}.md"), "w") as f:
        f.write(_markdown(result, budgets, star_budgets))
    _plot(result, budgets, star_budgets, args.out, stem)
    return result


def goal_set_main(args, size_name, size, problems, started):
    """--goal-set-only: the Goal Set section alone, with the CHOMP settings the full run uses
    (bench_chomp.py's, which tune() keeps) at the full run's largest budget. Writes
    goal_set_<suite>.{json,md}; when run on the size's own test problems (no
    --goal-set-problems), also regenerates the section (and the JSON's goal_sets) of
    chomp_vs_rrt_<suite>.{md,json} if they exist, leaving the rest of them as they are."""
    if problems is None:
        problems = _problems("test", size["n_test"], args.suite)
    budget = size["budgets"][-1]
    progress = tqdm(total=len(problems), desc="goal_set", unit="problem", file=sys.stderr)
    goal_sets = goal_set_comparison(problems, CHOMP_PARAMS, budget, progress)
    progress.close()
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    result = dict(size=size_name, suite=args.suite, budget_s=budget, chomp_parameters=CHOMP_PARAMS,
                  goal_sets=goal_sets, wall_time_s=time.perf_counter() - started, load=load)
    suffix = "" if args.suite == "easy" else f"_{args.suite}"
    with open(os.path.join(args.out, f"goal_set{suffix}.json"), "w") as f:
        json.dump(result, f, indent=2, default=float)
    command = ("benchmarks/bench_chomp_vs_rrt.py --goal-set-only"
               + (f" --suite {args.suite}" if args.suite != "easy" else "")
               + (f" --goal-set-problems {args.goal_set_problems}" if args.goal_set_problems else "")
               + (f" --{size_name}" if size_name != "default" else ""))
    note = (f"Written by `{command}` in {result['wall_time_s']:.0f} s (load average {load} at the end, "
            "2 CPUs shared with other jobs).")
    lines = _goal_set_markdown(goal_sets, budget, note)
    lines[0] = lines[0].replace("## ", "# ", 1) + f" on `{args.suite}` test problems"
    with open(os.path.join(args.out, f"goal_set{suffix}.md"), "w") as f:
        f.write("\n".join(lines))
    stem = os.path.join(args.out, "chomp_vs_rrt" + suffix)
    if args.goal_set_problems is None and os.path.exists(stem + ".md") and os.path.exists(stem + ".json"):
        with open(stem + ".json") as f:
            full = json.load(f)
        full["goal_sets"] = goal_sets
        with open(stem + ".json", "w") as f:
            json.dump(full, f, indent=2, default=float)
        with open(stem + ".md") as f:
            text = f.read()
        head, _, rest = text.partition("## Goal Set CHOMP")
        tail = rest[rest.index("\n## "):] if "\n## " in rest else ""
        section = _goal_set_markdown(goal_sets, budget, note.replace("Written by", "This section regenerated by"))
        with open(stem + ".md", "w") as f:
            f.write(head + "\n".join(section) + ("\n" + tail.lstrip("\n") if tail else ""))
    return result


def _fmt(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def _goal_set_markdown(g, budget, note=""):
    """The Goal Set CHOMP section (markdown lines, ending with a blank line)."""
    src = g["initial_goal"]
    pitches = sorted({round(abs(k["suite_goal_pitch"]), 2) for k in g["skipped_problems"]
                      if abs(k["suite_goal_pitch"]) > 1e-3})
    n_tilted = sum(abs(k["suite_goal_pitch"]) > 1e-3 for k in g["skipped_problems"])
    off = g["from_suite_goal"]
    lines = ["## Goal Set CHOMP vs CHOMP (thesis §4.2.4: 43 % lower cost)", "",
             f"On {g['problems']} test problems: CHOMP to a fixed grasp against Goal Set CHOMP over the circle of "
             "grasps around the bottle (yaw free, horizontal approach), both from the straight line to that grasp, "
             f"budget {budget:g} s; final objective U = C + alpha U_obs"
             + (f", U_obs as in Eq. 4.2 for both (Goal Set CHOMP minimises it plus its goal dwell term, "
                f"goal_dwell = {g['goal_dwell']:g} m, obstacle_cost.hpp, which is left out here)"
                if g.get("goal_dwell") else "")
             + ". The grasp is the one every planner chooses "
             "for a region goal (IK from the start and 16 seeded restarts, colliding solutions dropped, nearest the "
             f"start: `GoalRegionConstraint.choose_configuration`) on {src['choice']} problems; on {src['dense']} only "
             f"the dense check ({g['dense']['yaws']} fixed yaws, IK from the start and {g['dense']['attempts']} seeded "
             f"restarts each) found one, and the run starts from it; {src['no_free_ik']} problems are skipped because "
             "the dense check finds no collision-free IK on the circle at all (every IK solution it finds there "
             "collides; the suite's own collision-free pre-grasp goal approaches tilted down, off the circle, on "
             f"{n_tilted} of them: pitch {', '.join(f'{x:g}' for x in pitches) or '-'} rad). "
             f"Goal Set CHOMP succeeded on {g['goal_set_success']} / {len(g['runs'])}, CHOMP on "
             f"{g['chomp_success']} / {len(g['runs'])}; of the {len(g['runs']) - g['goal_set_success']} Goal Set "
             f"failures, {g['goal_set_failed_end_in_collision']} end in collision and "
             f"{g['goal_set_failed_end_off_region']} off the region. Goal Set CHOMP started instead from the "
             "suite's own pre-grasp goal, which lies off the circle (tilted or rolled), on the "
             f"{off['runs']} problems where it does: ends on the circle in {off['in_region']}, succeeds in "
             f"{off['success']}, status constraints_infeasible in {off['constraints_infeasible']}."
             + (f" {note}" if note else ""), "",
             "| runs | n | CHOMP mean U | Goal Set mean U | reduction of the mean | median paired reduction |",
             "|---|---|---|---|---|---|"]
    for label, key in (("both succeed", "both_succeed"), ("pooled (all runs)", "pooled")):
        s = g[key]
        lines.append(f"| {label} | {s['runs']} | {_fmt(s['chomp_mean'], 3)} | {_fmt(s['goal_set_mean'], 3)} | "
                     f"{_fmt(s['reduction_pct'], 1)} % | {_fmt(s['median_paired_reduction_pct'], 1)} % |")
    lines += ["", "| problem | initial grasp | CHOMP | Goal Set CHOMP | end in region | end in collision | "
              "CHOMP U | Goal Set U | from the suite's goal (off by, rad) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in g["runs"]:
        verdict = {True: "success", False: "failure"}
        lines.append(f"| {r['problem']} | {r['initial_goal']} | {verdict[r['chomp_success']]} ({r['chomp_status']}) | "
                     f"{verdict[r['goal_set_success']]} ({r['goal_set_status']}) | "
                     f"{'yes' if r['in_region'] else 'no'} | {'yes' if r['end_in_collision'] else 'no'} | "
                     f"{r['chomp_cost']:.3f} | {r['goal_set_cost']:.3f} | "
                     f"{verdict[r['from_suite_goal_success']]} ({r['from_suite_goal_status']}, "
                     f"{r['suite_goal_off_region']:.2f}) |")
    lines.append("")
    return lines


def _markdown(r, budgets, star_budgets):
    t = r["table_4_1"]
    lines = [
        "# CHOMP vs RRT-Connect vs RRT* (thesis §4.1.4, Table 4.1)"
        + (", every test problem" if r["size"] == "all_test" else ""), "",
        f"Size `{r['size']}`: {r['n_test_problems']} test problems (parameters tuned on "
        f"{r['n_train_problems']} training problems), {r['size_settings']['seeds']} seeds per RRT "
        f"run; wall time {r['wall_time_s']:.0f} s. Written by `benchmarks/bench_chomp_vs_rrt.py"
        f"{' --suite hard' if r['suite'] == 'hard' else ''}{' --all-test' if r['size'] == 'all_test' else ''}`."
        + (f" Machine: 2 CPUs shared with other jobs (load average {r['load']} at the end): small budgets "
           "are pessimistic." if r.get("load") else ""), "",
        "Suite: " + ("`scenes.grasp_in_clutter_hard`" if r["suite"] == "hard" else "`scenes.grasp_in_clutter`")
        + f"; its difficulty on the test problems: the straight joint line collides in "
        f"{100 * r['difficulty']['fraction_colliding']:.0f} % of problems, median "
        f"{100 * r['difficulty']['waypoints_in_collision_median']:.0f} % of its waypoints in collision, "
        f"penetration depth median {100 * r['difficulty']['depth_median']:.1f} cm, p90 "
        f"{100 * r['difficulty']['depth_p90']:.1f} cm, max {100 * r['difficulty']['depth_max']:.1f} cm. "
        "The thesis's suite is not public, so its difficulty cannot be measured the same way; its "
        "checker took 444 µs per check on 2011 hardware (see the equal-work table).", "",
        f"Tuned parameters: `{json.dumps(r['tuned_parameters'])}` (CHOMP: as tuned by "
        "`bench_chomp.py` on the whole training split).", "",
        "| budget (s) | RRT-Connect success % | CHOMP success % | CHOMP randomized success % | "
        "RRT* success % | RRT-Connect length (rad) | CHOMP length (rad) | RRT* length (rad) | "
        "thesis RRT / CHOMP success % | thesis RRT / CHOMP length |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for b in sorted(set(budgets) | set(star_budgets)):
        k = str(b)
        rc, ch = t["rrt_connect"].get(k), t["chomp"].get(k)
        cr, st = t["chomp_randomized"].get(k), t["rrt_star"].get(k)
        thesis = THESIS_TABLE_4_1.get(b)
        lines.append("| " + " | ".join([
            f"{b:g}",
            _fmt(rc and rc["success_pct"], 1), _fmt(ch and ch["success_pct"], 1),
            _fmt(cr and cr["success_pct"], 1), _fmt(st and st["success_pct"], 1),
            _fmt(rc and rc["mean_path_length"]), _fmt(ch and ch["mean_path_length"]),
            _fmt(st and st["mean_path_length"]),
            f"{thesis[0]} / {thesis[1]}" if thesis else "",
            f"{thesis[2]} / {thesis[3]}" if thesis else ""]) + " |")
    lines += ["", "## Time to first feasible (s), runs at the largest budget", "",
              "| planner | n | median | p90 |", "|---|---|---|---|"]
    for name, s in r["time_to_first_feasible"].items():
        lines.append(f"| {name} | {s['n']} | {_fmt(s['median'], 4)} | {_fmt(s['p90'], 4)} |")
    h = r["h2"]
    lines += ["", "## H2: CHOMP at the time RRT-Connect returns its first solution", "",
              f"Over {h['rrt_successes']} successful RRT-Connect runs: CHOMP feasible in "
              f"{_fmt(h['chomp_feasible_pct'], 1)} % (thesis 78 %), on average "
              f"{_fmt(h['chomp_shorter_pct_mean'], 1)} % shorter where feasible (thesis 57 %) than the "
              "RRT path as returned (shortcut within its budget), and "
              f"{_fmt(h['chomp_shorter_than_unshortcut_pct_mean'], 1)} % shorter than the RRT's "
              "first solution before shortcutting.", ""]
    if r["goal_sets"] is not None:
        lines += _goal_set_markdown(r["goal_sets"], budgets[-1])
    if any(m["runs"] for m in r["microwave"].values()):
        lines += ["## Microwave in a corner (Fig. 4.7)", "",
                  f"CHOMP randomized: {MICROWAVE_RESTARTS} seeded restarts per run, one run per seed.", "",
                  "| planner | runs | success % | median time (s) |", "|---|---|---|---|"]
        for name, m in r["microwave"].items():
            lines.append(f"| {name} | {m['runs']} | {_fmt(m['success_pct'], 1)} | {_fmt(m['time']['median'], 3)} |")
    c = r["collision_checks"]
    lines += ["", "## Collision checks in the RRT runs", "",
              f"{c['total']} checks, {_fmt(c['us_per_check'], 1)} µs per check (FCL; thesis: 444 µs "
              "per OpenRAVE check).", "",
              "## Equal work: collision checks per RRT run, at the thesis's 444 µs per check", "",
              "Median checks of a run at each budget (planning, then OMPL's path simplification until it "
              "stops shortening the path or the budget ends), "
              "and the time that work would have taken on the thesis's checker. Success at a budget "
              "here corresponds to the thesis's success at the equivalent time, not at the budget.", "",
              "| planner | budget (s) | success % | median checks | thesis-equivalent time (s) |",
              "|---|---|---|---|---|"]
    for name, per in r["equal_work"].items():
        for b, e in sorted(per.items(), key=lambda kv: float(kv[0])):
            lines.append(f"| {name} | {float(b):g} | {_fmt(e['success_pct'], 1)} | {e['median_checks']:.0f} | "
                         f"{_fmt(e['thesis_equivalent_s'], 2)} |")
    lines.append("")
    return "\n".join(lines)


def _plot(r, budgets, star_budgets, out, stem="chomp_vs_rrt"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = r["table_4_1"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for name, label, bs in [("rrt_connect", "RRT-Connect", budgets), ("chomp", "CHOMP", budgets),
                            ("chomp_randomized", "CHOMP randomized", budgets),
                            ("rrt_star", "RRT*", star_budgets)]:
        xs = sorted(bs)
        axes[0].plot(xs, [t[name][str(b)]["success_pct"] for b in xs], "o-", label=label)
        lengths = [t[name][str(b)]["mean_path_length"] for b in xs]
        axes[1].plot(xs, [np.nan if v is None else v for v in lengths], "o-", label=label)
    tb = sorted(THESIS_TABLE_4_1)
    axes[0].plot(tb, [THESIS_TABLE_4_1[b][0] for b in tb], "k--", lw=1, label="thesis RRT")
    axes[0].plot(tb, [THESIS_TABLE_4_1[b][1] for b in tb], "k:", lw=1, label="thesis CHOMP")
    for ax, ylabel in zip(axes, ["success (%)", "mean path length (rad)"]):
        ax.set_xscale("log")
        ax.set_xlabel("time budget (s)")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Grasping in clutter ({r['suite']} suite), test split (thesis Table 4.1)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{stem}.png"), dpi=120)
    plt.close(fig)

    # H2: path lengths of CHOMP (given the RRT's time to first solution) against RRT-Connect.
    pairs = r["h2"]["pairs"]
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    for feasible, style, label in [(True, "C2o", "CHOMP feasible"), (False, "C3x", "CHOMP infeasible")]:
        pts = np.array([(p["rrt_length"], p["chomp_length"]) for p in pairs
                        if p["chomp_feasible"] == feasible]).reshape(-1, 2)
        ax.plot(pts[:, 0], pts[:, 1], style, ms=4, label=f"{label} ({len(pts)})")
    top = max([1.0] + [max(p["rrt_length"], p["chomp_length"]) for p in pairs])
    ax.plot([0, top], [0, top], "k--", lw=1)
    ax.set_xlabel("RRT-Connect path length (rad)")
    ax.set_ylabel("CHOMP path length at the RRT's time (rad)")
    ax.set_title("H2 (thesis §4.1.4)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{stem}_h2.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
