"""RRT-Connect step size ("range"): OMPL's default against a shorter step, on two robots.

OMPL's RRT-Connect extends its trees by at most ``range``; left unset, OMPL takes 20 % of the
state space's maximum extent (for a bounded real vector space, the diagonal of the joint-limit
box: 2.7 rad on the Panda and 2.6 rad on the WAM). A long step reaches far in open space but, in a cluttered one, most
long extensions end in collision and the trees grow slowly (issue 11: 47 % of the MBM ``cage``
problems solved in 1 s). This script runs ``plan_functional(planner="rrt_connect")`` with each
range below on the same problems with the same seeds (``--seeds``, default 2 per MBM problem;
``--wam-seeds``, default 6 per WAM problem), interleaved problem by problem (the two
variants alternate which goes first):

* ``ompl_default``: 0.2 x the joint-space diagonal (OMPL's own rule, passed explicitly so the
  comparison stays valid whatever the product default is);
* ``diag_0075``: 0.075 x the joint-space diagonal (about 1 rad on the Panda and on the WAM,
  VAMP's Panda range).

Problems (the robots' suites interleaved too, round robin):

* MotionBenchMaker Panda (``lg.scenes.motion_bench_maker``, data in ``$LEGIBLE_MBM_DIR`` or
  ``data/mbm``): ``--mbm-problems`` problems per scenario (default 30, spread evenly over the
  100 of each of the 7 scenarios); the spherized Panda, so the sphere checker validates;
* the WAM grasp suites ``lg.scenes.grasp_in_clutter(split="test")`` (32 problems) and
  ``lg.scenes.grasp_in_clutter_hard("test", n_problems=40)``; FCL validates.

Per suite and variant: success within 0.1 s and within the budget (default 1 s; success = a
collision-free path whose first solution came within that time), median time to the first
solution (over solved problems), and the median path length (rad) of the planner's raw path and
of the returned (simplified) path over the runs both variants solved. Simplification is on
(the product's default).

Usage: bench_rrt_range.py [--mbm-problems N] [--time-limit 1.0] [--quick] [--out DIR]
Writes ``rrt_range.json`` and ``rrt_range.md`` to ``--out`` (default benchmarks/results).
"""

import argparse
import json
import os
import platform
import sys

import numpy as np

import legible as lg

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_mbm_rrt import SCENARIOS, load_problem, problem_indices  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VARIANTS = {"ompl_default": 0.2, "diag_0075": 0.075}
QUICK_BUDGET = 0.1


def joint_diagonal(robot):
    """OMPL's maximum extent of a bounded RealVectorStateSpace: the joint-limit box diagonal."""
    lo, hi = (np.asarray(b, float) for b in robot.joint_limits)
    return float(np.linalg.norm(hi - lo))


def run(problem, share, budget, seed):
    robot, scene, start, goal = problem
    rng = share * joint_diagonal(robot)
    res = lg.plan_functional(robot, scene, start, goal, planner="rrt_connect", time_limit=budget,
                             seed=seed, range=rng)
    first = res.time_to_first_feasible_s if res.success else None
    return {"range": rng, "success": bool(res.success), "first_s": first, "call_s": res.time_s,
            "path_length": res.path_length if res.success else None,
            "raw_path_length": res.scores.get("raw_path_length") if res.success else None,
            "checks": int(res.collision_checks), "status": str(res.status)}


def tasks(mbm_problems, quick):
    """(suite, label, loader) per problem, the three suites interleaved round robin."""
    suites = {"mbm_panda": [], "wam_grasp_test": [], "wam_grasp_hard_test": []}
    try:
        lg.scenes.motion_bench_maker_scenarios("panda")
        scenarios = SCENARIOS[:2] if quick else SCENARIOS
        for scenario in scenarios:
            for index in problem_indices(2 if quick else mbm_problems):
                suites["mbm_panda"].append((f"{scenario}-{index}",
                                            lambda s=scenario, i=index: load_problem(s, i)))
    except (lg.FileError, ValueError) as e:
        print(f"MotionBenchMaker data not available ({e}): Panda suite skipped", file=sys.stderr)
    easy = lg.scenes.grasp_in_clutter(split="test")
    hard = lg.scenes.grasp_in_clutter_hard("test", n_problems=4 if quick else 40)
    for name, probs in (("wam_grasp_test", easy[:4] if quick else easy), ("wam_grasp_hard_test", hard)):
        for p in probs:
            suites[name].append((p.name, lambda p=p: (p.robot, p.scene, np.asarray(p.start, float),
                                                      np.asarray(p.goal, float))))
    queues = {k: list(v) for k, v in suites.items()}
    out = []
    while any(queues.values()):
        for name, q in queues.items():
            if q:
                label, loader = q.pop(0)
                out.append((name, label, loader))
    return out


def median(values):
    values = [v for v in values if v is not None]
    return float(np.median(values)) if values else None


def summarise(runs):
    row = {"runs": len(runs)}
    for v in VARIANTS:
        rs = [r[v] for r in runs]
        row[v] = {
            "range_rad": median([r["range"] for r in rs]),
            "success_quick": float(np.mean([r["success"] and r["first_s"] <= QUICK_BUDGET for r in rs])),
            "success": float(np.mean([r["success"] for r in rs])),
            "first_median_s": median([r["first_s"] for r in rs]),
            "checks_median": median([r["checks"] for r in rs]),
            "solved_not_verified": int(sum(r["status"] == "solved" and not r["success"] for r in rs)),
            "stopped_before_planning": int(sum(r["status"] == "time_limit" for r in rs)),
        }
    both = [r for r in runs if all(r[v]["success"] for v in VARIANTS)]
    row["both_solved"] = len(both)
    for v in VARIANTS:
        row[v]["raw_length_median_both"] = median([r[v]["raw_path_length"] for r in both])
        row[v]["length_median_both"] = median([r[v]["path_length"] for r in both])
    a, b = VARIANTS
    row["first_ratio_median"] = median([r[b]["first_s"] / r[a]["first_s"] for r in both
                                        if r[a]["first_s"] > 0])
    return row


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--mbm-problems", type=int, default=30, help="MBM problems per scenario")
    parser.add_argument("--time-limit", type=float, default=1.0)
    parser.add_argument("--seeds", type=int, default=2, help="runs per MBM problem (seeds k, k + 1000, ...)")
    parser.add_argument("--wam-seeds", type=int, default=6, help="runs per WAM problem (they are fast)")
    parser.add_argument("--suites", default="mbm_panda,wam_grasp_test,wam_grasp_hard_test")
    parser.add_argument("--quick", action="store_true", help="2 problems of 2 MBM scenarios, 4 of each WAM suite")
    parser.add_argument("--full", action="store_true", help="accepted for run_all.py: the default set")
    parser.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "results"))
    args = parser.parse_args(argv)
    runs = {}
    todo = [t for t in tasks(args.mbm_problems, args.quick) if t[0] in args.suites.split(",")]
    for k, (suite, label, loader) in lg.log.progress(enumerate(todo), desc="rrt_range: suites"):
        problem = loader()
        for j in range(args.seeds if suite == "mbm_panda" else args.wam_seeds):
            order = list(VARIANTS) if (k + j) % 2 == 0 else list(reversed(VARIANTS))
            record = {"problem": label, "seed": k + 1000 * j}
            for v in order:
                record[v] = run(problem, VARIANTS[v], args.time_limit, seed=record["seed"])
            runs.setdefault(suite, []).append(record)
            for v in VARIANTS:
                if not record[v]["success"]:
                    print(f"  {suite} {label} seed {record['seed']}: {v} {record[v]['status']}", flush=True)
        if k % 20 == 0:
            print(f"[{k + 1}/{len(todo)}] {suite} {label}: "
                  + ", ".join(f"{v} {record[v]['status']} {record[v]['first_s']}" for v in VARIANTS),
                  flush=True)
    suites = {name: summarise(rs) for name, rs in runs.items()}
    if "mbm_panda" in runs:
        for scenario in (SCENARIOS[:2] if args.quick else SCENARIOS):
            rs = [r for r in runs["mbm_panda"] if r["problem"].startswith(scenario + "-")]
            suites[f"mbm_panda/{scenario}"] = summarise(rs)
    result = {
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count(),
                    "load_average": os.getloadavg()},
        "time_limit_s": args.time_limit, "quick_budget_s": QUICK_BUDGET,
        "mbm_problems_per_scenario": 2 if args.quick else args.mbm_problems,
        "variants": {v: f"{share} x joint-space diagonal" for v, share in VARIANTS.items()},
        "seeds_per_problem": {"mbm_panda": args.seeds, "wam": args.wam_seeds},
        "suites": suites,
    }
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "rrt_range.json"), "w") as f:
        json.dump(result, f, indent=1, default=float)
    with open(os.path.join(args.out, "rrt_range.md"), "w") as f:
        f.write(markdown(result))
    print(markdown(result))
    return 0


def _f(x, scale=1.0, digits=2, unit=""):
    return "-" if x is None else f"{x * scale:.{digits}f}{unit}"


def markdown(r):
    a, b = VARIANTS
    lines = [
        "# RRT-Connect range: OMPL's default (0.2 x joint-space diagonal) vs 0.075 x diagonal",
        "",
        f"`PYTHONPATH=python:build/python LEGIBLE_MBM_DIR=/work/main/data/mbm python3 "
        f"benchmarks/bench_rrt_range.py` (MBM: {r['mbm_problems_per_scenario']} problems per "
        "scenario spread evenly over its 100; WAM: `grasp_in_clutter(split='test')` and "
        "`grasp_in_clutter_hard('test', n_problems=40)`). One run, both ranges on each problem "
        f"with the same seed, interleaved (alternating first), budget {r['time_limit_s']} s, "
        f"simplification on, {r['seeds_per_problem']['mbm_panda']} seeds per MBM problem and "
        f"{r['seeds_per_problem']['wam']} per WAM problem (n counts runs). "
        f"Machine: {r['machine']['platform']}, {r['machine']['cpus']} CPUs shared with other jobs "
        f"(load average {', '.join(f'{x:.1f}' for x in r['machine']['load_average'])} at the end): "
        "absolute times are pessimistic; compare the variants within a row.",
        "",
        f"| suite | n | range (rad) {a} / {b} | solved in {r['quick_budget_s']} s | "
        f"solved in {r['time_limit_s']} s | median first solution | {b}/{a} first solution "
        "(median of ratios, both solved) | raw path length (both solved) | returned path length | "
        "checks per plan | solved, not verified free | stopped before planning |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, row in r["suites"].items():
        x, y = row[a], row[b]
        lines.append(
            f"| {name} | {row['runs']} | {_f(x['range_rad'])} / {_f(y['range_rad'])} | "
            f"{_f(x['success_quick'], 100, 0, '%')} / {_f(y['success_quick'], 100, 0, '%')} | "
            f"{_f(x['success'], 100, 0, '%')} / {_f(y['success'], 100, 0, '%')} | "
            f"{_f(x['first_median_s'], 1e3, 1)} / {_f(y['first_median_s'], 1e3, 1)} ms | "
            f"{_f(row['first_ratio_median'], 1, 2)} | "
            f"{_f(x['raw_length_median_both'])} / {_f(y['raw_length_median_both'])} | "
            f"{_f(x['length_median_both'])} / {_f(y['length_median_both'])} | "
            f"{_f(x['checks_median'], 1, 0)} / {_f(y['checks_median'], 1, 0)} | "
            f"{x['solved_not_verified']} / {y['solved_not_verified']} | "
            f"{x['stopped_before_planning']} / {y['stopped_before_planning']} |")
    lines += [
        "",
        "Cells are `ompl_default / diag_0075`. Success = a collision-free path (re-verified at the "
        "fine resolution) whose first solution came within the stated time; the first-solution "
        "time counts from the start of the call. Path lengths (rad, joint space) are medians over "
        "the runs both variants solved. 'Solved, not verified free': the planner's path, "
        "validated at the motion-check step, failed the final check at half that step (counted "
        "as a failure). 'Stopped before planning': status TimeLimit from OmplPlanner's estimate of "
        "the final verification's cost, made from one timed check before the planner exists; a "
        "check slowed by the loaded machine pushes it over the budget. It does not depend on the "
        "range (counted as a failure).",
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
