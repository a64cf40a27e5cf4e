"""CHOMP-based pipelines on the MotionBenchMaker Panda problems (issue 11, "CHOMP on hard problems").

Every method of ``lg.pipelines.solve`` runs on the same problems in one process, interleaved
problem by problem (the method order rotates from problem to problem so that a burst of load
on the shared machine does not always hit the same method), under the same wall-time budget
(default 1 s, one thread):

- ``chomp_default``: one CHOMP run from the straight line with ``lg.ChompOptions()`` (the
  issue's "1 in 3" baseline);
- ``chomp``, ``restarts``, ``hmc``, ``goal_set``, ``rrt_init``, ``portfolio``: the pipelines
  of ``legible.pipelines`` with their default CHOMP settings (``pipelines.DEFAULT_OPTIONS``,
  chosen on problems 10 and 60 of each scenario, which the subset below leaves out);
- ``rrt_shortcut``: RRT-Connect with OMPL's shortcutting (``plan_functional(simplify=True)``,
  default range), the reference for path quality. It is the RRT-Connect call inside
  ``rrt_init`` (same seed, same budget), verified by the same check, so its success and its
  path are exactly those of a separate call.

Success: the pipeline's verified success (``PipelineResult.success``: FCL ``check_path`` at
0.0025 rad on the spherized Panda with its SRDF, endpoints and joint limits), and "within
0.5 s": the time to that solution (planning only; the verification is timed separately and
also reported). ``goal_set`` solves a relaxed problem (any IK solution of the goal's tip pose;
MBM requests are joint goals with tolerance 0), so it is reported but not counted for the goal.

Quality, on the problems both a method and ``rrt_shortcut`` solved: median ratios (method /
RRT) of joint path length, joint-space C (Eq. 3.7), the acceleration cost and the end-effector
observer's C (``lg.pipelines.trajectory_quality``); all trajectories have ``--waypoints`` rows.

Subset (default): ``--per-scenario 15`` problems of each of the 7 scenarios (105), indices
spread evenly over 1..100 and moved off the tuning indices 10 and 60. ``--quick``: 2 per
scenario; ``--full``: all 100 of each (the tuning indices included). Writes ``mbm_chomp.json`` (summary),
``mbm_chomp.json.raw`` (every run, not committed) and ``mbm_chomp.md`` to ``--out`` (default
benchmarks/results); needs ``make bench-data`` (or ``$LEGIBLE_MBM_DIR``).
"""

import argparse
import json
import os
import platform
import sys
import time

import numpy as np
from tqdm import tqdm

import legible as lg

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIOS = ["bookshelf_small", "bookshelf_tall", "bookshelf_thin", "box", "cage", "table_pick",
             "table_under_pick"]
TUNING_INDICES = (10, 60)
METHODS = ["chomp_default", "chomp", "restarts", "hmc", "goal_set", "rrt_init", "portfolio"]
QUALITY = ["path_length", "smoothness", "acceleration", "ee_smoothness"]
GOAL = {"solved": 0.90, "median_s": 0.5}


def problem_indices(n):
    """n problem numbers spread over 1..100, none of them a tuning index."""
    out = []
    for x in np.linspace(1, 100, n):
        i = int(round(x))
        while i in TUNING_INDICES or i in out:
            i += 1
        out.append(min(i, 100))
    return sorted(set(out))


def run_method(name, p, budget, seed, n_waypoints):
    method, options = (("chomp", lg.ChompOptions()) if name == "chomp_default" else (name, None))
    r = lg.pipelines.solve(p.robot, p.scene, p.start, p.goal, method=method, time_limit=budget, seed=seed,
                           n_waypoints=n_waypoints, options=options)
    row = {"status": r.status, "success": bool(r.success), "source": r.source,
           "time_to_solution_s": None if not r.success else float(r.time_to_solution_s),
           "time_s": float(r.time_s), "verify_s": float(r.timings["verify_s"]), "attempts": r.attempts,
           "refused": int(r.refused),
           "quality": r.quality}
    extra = None
    if name == "rrt_init":
        rrt = r.rrt_result
        ok = rrt is not None and bool(rrt.success) and r.rrt_verified
        extra = {"status": "not_run" if rrt is None else str(rrt.status), "success": ok,
                 "time_to_solution_s": float(rrt.time_s) if ok else None,
                 "time_to_first_s": float(rrt.time_to_first_feasible_s) if ok else None,
                 "time_s": float(rrt.time_s) if rrt is not None else 0.0, "verify_s": 0.0,
                 "quality": r.rrt_quality if ok else {}}
    return row, extra


def _median(v):
    return float(np.median(v)) if len(v) else None


def summarise(runs, names):
    out = {}
    for name in names:
        rows = [r[name] for r in runs]
        ok = [r for r in rows if r["success"]]
        t = [r["time_to_solution_s"] for r in ok]
        out[name] = {"n": len(rows), "solved": len(ok), "solved_pct": 100.0 * len(ok) / max(1, len(rows)),
                     "solved_within_0.5s_pct": 100.0 * sum(x <= 0.5 for x in t) / max(1, len(rows)),
                     "median_time_to_solution_s": _median(t),
                     "p90_time_to_solution_s": float(np.percentile(t, 90)) if t else None,
                     "median_time_with_verification_s": _median([r["time_s"] for r in ok]),
                     "median_verify_s": _median([r["verify_s"] for r in ok]),
                     "median_attempts": _median([r.get("attempts", 0) for r in rows]),
                     "from_chomp": sum(r.get("source") == "chomp" for r in ok),
                     "refused": sum(r.get("refused", 0) for r in rows),
                     "problems_with_refused": sum(r.get("refused", 0) > 0 for r in rows),
                     "statuses": {s: sum(r["status"] == s for r in rows) for s in sorted({r["status"] for r in rows})}}
        # Median over all problems with unsolved ones at +inf (the median time a user waits
        # for an answer that counts): finite only if more than half are solved.
        t_all = sorted(t + [np.inf] * (len(rows) - len(ok)))
        out[name]["median_time_unsolved_as_inf_s"] = float(np.median(t_all)) if t_all else None
        ratios = {}
        for q in QUALITY:
            vals = [r[name]["quality"][q] / r["rrt_shortcut"]["quality"][q] for r in runs
                    if r[name]["success"] and r["rrt_shortcut"]["success"] and r["rrt_shortcut"]["quality"].get(q)]
            ratios[q] = {"n": len(vals), "median_ratio": _median(vals),
                         "better_pct": 100.0 * sum(v < 1.0 for v in vals) / max(1, len(vals))}
        out[name]["vs_rrt_shortcut"] = ratios
        out[name]["median_quality"] = {q: _median([r["quality"][q] for r in ok if q in r["quality"]])
                                       for q in QUALITY}
    return out


def per_scenario(runs, names):
    table = {}
    for s in SCENARIOS:
        sel = [r for r in runs if r["scenario"] == s]
        if sel:
            table[s] = {name: 100.0 * sum(r[name]["success"] for r in sel) / len(sel) for name in names}
    return table


def _f(x, digits=2, suffix=""):
    if x is None:
        return "-"
    if isinstance(x, float) and not np.isfinite(x):
        return "inf"
    return f"{x:.{digits}f}{suffix}"


def markdown(result):
    s, names = result["summary"], result["names"]
    lines = [
        "# CHOMP-based pipelines on MotionBenchMaker (Panda)", "",
        f"`PYTHONPATH=python:build/python python3 benchmarks/bench_mbm_chomp.py{' --quick' if result['quick'] else ''}`"
        f" (after `make bench-data`). {result['n_problems']} problems: {result['per_scenario']} per scenario x "
        f"{len(result['scenarios'])} scenarios, indices {'1-100' if len(result['indices']) == 100 else result['indices']} (tuning indices "
        f"{list(TUNING_INDICES)}{' included' if result['per_scenario'] == 100 else ' left out'}); budget {result['time_limit']} s per method and problem, one thread, "
        f"seed {result['seed']}, N = {result['waypoints']} waypoints. All methods in one process, interleaved "
        f"problem by problem with a rotating order; wall time {result['wall_time_s']:.0f} s. Machine: "
        f"{result['machine']}, 2 CPUs shared with other jobs (load average {result['load']} at the end): times "
        "are pessimistic, compare them within this table.", "",
        "Success is verified independently: FCL `CollisionChecker.check_path` at 0.0025 rad (scene and "
        "self-collision, spherized Panda + SRDF), start and goal rows, joint limits. Time to solution: from "
        "the call's start to the end of the run that produced the path (CHOMP's own collision checks "
        "included, the independent verification not; its median is its own column).", "",
        "| method | solved | solved within 0.5 s | median time to solution (s) | p90 (s) | median with verification (s) "
        "| median over all, unsolved = inf (s) | median CHOMP runs | path from CHOMP | planner paths refused by the check |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name in names:
        r = s[name]
        lines.append(f"| {name} | {r['solved']} / {r['n']} ({r['solved_pct']:.0f} %) | {r['solved_within_0.5s_pct']:.0f} % | "
                     f"{_f(r['median_time_to_solution_s'], 3)} | {_f(r['p90_time_to_solution_s'], 3)} | "
                     f"{_f(r['median_time_with_verification_s'], 3)} | {_f(r['median_time_unsolved_as_inf_s'], 3)} | "
                     f"{_f(r['median_attempts'], 0)} | {r['from_chomp'] if name != 'rrt_shortcut' else '-'} | "
                     f"{r['refused']} on {r['problems_with_refused']} problems |")
    g = result["goal"]
    lines += ["", f"Goal of issue 11: >= {100 * GOAL['solved']:.0f} % of MBM solved by a CHOMP-based pipeline "
              f"within {GOAL['median_s']} s median. Best joint-goal pipeline: **{g['best']}**, "
              f"{g['solved_pct']:.0f} % solved, median time to solution {_f(g['median_s'], 3)} s: "
              f"**{'met' if g['met'] else 'not met'}**. {g['note']}", "",
              "## Per scenario (solved %)", "",
              "| scenario | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for scen, row in result["per_scenario_solved"].items():
        lines.append(f"| {scen} | " + " | ".join(f"{row[n]:.0f}" for n in names) + " |")
    lines += ["", "## Path quality against RRT-Connect + shortcutting", "",
              "Median of per-problem ratios (method / `rrt_shortcut`) on the problems both solved, and the share "
              "where the method is better (ratio < 1). Joint C = 1/2 ∫|ξ'|² dt (Eq. 3.7); for a path at constant "
              "speed C = L²/2, so C mostly follows the length; the acceleration cost 1/2 ∫|ξ''|² dt measures "
              "corners; end-effector C is the end-effector observer's C of the tip position.", "",
              "| method | n | length | joint C | acceleration | end-effector C |", "|---|---|---|---|---|---|"]
    for name in names:
        if name == "rrt_shortcut":
            continue
        v = s[name]["vs_rrt_shortcut"]
        n = v["path_length"]["n"]
        lines.append(f"| {name} | {n} | " + " | ".join(
            f"{_f(v[q]['median_ratio'], 3)} ({v[q]['better_pct']:.0f} % better)" for q in QUALITY) + " |")
    lines += ["", "Median quality of each method's own solved paths (not paired):", "",
              "| method | length (rad) | joint C | acceleration | end-effector C |", "|---|---|---|---|---|"]
    for name in names:
        m = s[name]["median_quality"]
        lines.append(f"| {name} | " + " | ".join(_f(m[q], 2) for q in QUALITY) + " |")
    ri = result["rrt_init"]
    lines += ["", "## CHOMP as a smoother (`rrt_init`)", "",
              f"RRT-Connect + shortcutting solved {ri['rrt_solved']} problems (verified), `rrt_init` {ri['solved']}: "
              f"{'the same' if ri['same_success'] else 'NOT the same'} problems. On {ri['from_chomp']} of them the "
              f"returned path is CHOMP's (collision-free, lower U), on {ri['kept_rrt']} CHOMP found no "
              "collision-free iterate of lower cost and the RRT path is returned unchanged.", "",
              "## What differs from the thesis and from VAMP / peers", "",
              "- Thesis §4.1.4 ran CHOMP once from the straight line on its own grasp-in-clutter suite (WAM, "
              "OpenRAVE, 20 s budgets, 444 µs per check) and reported 80 % solved, 0.34 s mean; MBM's shelves, "
              "boxes and cages are harder for a local method (`chomp_default` row). The pipelines here "
              "(restarts, momentum kicks, goal sets, RRT initialisation) are what practitioners add; the "
              "thesis reports \"the deterministic version of CHOMP\" (so a randomized one exists) and, in §4.3, "
              "learning the initial goal, but benchmarks neither wrapper on its suite.",
              "- The HMC variant is HMC-style: momentum drawn from the metric (velocity ~ N(0, A^-1)) and "
              "resampled when the chain is stuck, without leapfrog integration or a Metropolis test.",
              "- VAMP (`mbm_rrt.md`) solves all 699 valid problems with RRT-Connect in about 0.1 ms; nothing here "
              "approaches that. Our RRT-Connect is OMPL's with FCL/sphere checks; its solved share and time "
              "carry into `rrt_init` and `portfolio`. Peer CHOMP numbers on MBM (e.g. MoveIt's CHOMP) were not "
              "run here.",
              "- `goal_set` changes the problem (any IK solution of the goal's tip pose) and is not counted for the "
              "goal; MBM's requests fix the joint goal.",
              "- Learned initialisation (`legible.learning`, thesis §4.3) is not run: it learns which goal of a "
              "goal set to start Goal Set CHOMP at, and MBM's requests fix one joint goal, so there is no choice "
              "to learn for them. Even for the relaxed `goal_set` problem its features (§4.3.2) do not transfer: "
              "the goal radius steps along the region's free direction, which an exact pose goal does not have "
              "(`learning.goal_features` on an MBM pose goal raises InvalidArgumentError: the goal region has no "
              "bounded axis with a positive span), and the target-collision feature needs a target object, which "
              "MBM scenes do not name; it would also need MBM training runs that do not exist yet.",
              ""]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--quick", action="store_true", help="2 problems per scenario")
    parser.add_argument("--full", action="store_true", help="all 100 problems of every scenario (about 2 h)")
    parser.add_argument("--per-scenario", type=int, default=15)
    parser.add_argument("--time-limit", type=float, default=1.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--waypoints", type=int, default=50)
    parser.add_argument("--scenarios", default=",".join(SCENARIOS))
    args = parser.parse_args(argv)
    try:
        lg.motion_bench_maker.motion_bench_maker_dir()
    except lg.FileError as e:
        print(f"bench_mbm_chomp: {e}", file=sys.stderr)
        return None
    per = 2 if args.quick else (100 if args.full else args.per_scenario)
    scenarios = [s for s in args.scenarios.split(",") if s]
    indices = list(range(1, 101)) if args.full else problem_indices(per)
    started = time.perf_counter()
    runs, skipped = [], []
    names = METHODS + ["rrt_shortcut"]
    progress = tqdm(total=len(scenarios) * len(indices), desc="mbm_chomp", unit="problem", file=sys.stderr)
    k = 0
    for scenario in scenarios:
        for index in indices:
            p = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=index)
            checker = lg.CollisionChecker(p.robot, p.scene)
            if checker.in_collision(p.start) or checker.in_collision(p.goal):
                skipped.append(f"{scenario}/{index}")
                progress.update(1)
                continue
            row = {"scenario": scenario, "index": index}
            order = METHODS[k % len(METHODS):] + METHODS[:k % len(METHODS)]
            k += 1
            for name in order:
                row[name], extra = run_method(name, p, args.time_limit, args.seed, args.waypoints)
                if extra is not None:
                    row["rrt_shortcut"] = extra
            runs.append(row)
            progress.update(1)
    progress.close()
    summary = summarise(runs, names)
    joint = [n for n in names if n not in ("goal_set", "rrt_shortcut")]
    best = max(joint, key=lambda n: (summary[n]["solved_pct"], -(summary[n]["median_time_to_solution_s"] or np.inf)))
    b = summary[best]
    met = b["solved_pct"] >= 100 * GOAL["solved"] and (b["median_time_to_solution_s"] or np.inf) <= GOAL["median_s"]
    chomp_only = max(["chomp_default", "chomp", "restarts", "hmc"], key=lambda n: summary[n]["solved_pct"])
    meeting = [n for n in joint if summary[n]["solved_pct"] >= 100 * GOAL["solved"]
               and (summary[n]["median_time_to_solution_s"] or np.inf) <= GOAL["median_s"]]
    note = (f"Joint-goal pipelines that meet it: {', '.join(meeting) if meeting else 'none'}. Of the pipelines "
            f"whose every path is CHOMP's own from the straight line (no RRT), the best is {chomp_only}: "
            f"{summary[chomp_only]['solved_pct']:.0f} % solved, median "
            f"{_f(summary[chomp_only]['median_time_to_solution_s'], 3)} s.")
    ri = summary["rrt_init"]
    rrt_solved = {(r["scenario"], r["index"]) for r in runs if r["rrt_shortcut"]["success"]}
    init_solved = {(r["scenario"], r["index"]) for r in runs if r["rrt_init"]["success"]}
    result = {
        "quick": args.quick, "per_scenario": per, "indices": indices, "scenarios": scenarios,
        "time_limit": args.time_limit, "seed": args.seed, "waypoints": args.waypoints,
        "n_problems": len(runs), "skipped_invalid": skipped, "names": names,
        "summary": summary, "per_scenario_solved": per_scenario(runs, names),
        "goal": {"best": best, "solved_pct": b["solved_pct"], "median_s": b["median_time_to_solution_s"],
                 "met": bool(met), "note": note},
        "rrt_init": {"rrt_solved": len(rrt_solved), "solved": len(init_solved),
                     "same_success": rrt_solved == init_solved, "from_chomp": ri["from_chomp"],
                     "kept_rrt": ri["solved"] - ri["from_chomp"]},
        "pipeline_defaults": lg.pipelines.DEFAULT_OPTIONS,
        "machine": platform.platform(), "load": ", ".join(f"{x:.1f}" for x in os.getloadavg()),
        "wall_time_s": time.perf_counter() - started, "runs": runs,
    }
    os.makedirs(args.out, exist_ok=True)
    # Per-run rows go to the uncommitted mbm_chomp.json.raw; the summary to mbm_chomp.json.
    with open(os.path.join(args.out, "mbm_chomp.json.raw"), "w") as f:
        json.dump(result, f, default=float)
    with open(os.path.join(args.out, "mbm_chomp.json"), "w") as f:
        json.dump({k: v for k, v in result.items() if k != "runs"}, f, indent=1, default=float)
    md = markdown(result)
    with open(os.path.join(args.out, "mbm_chomp.md"), "w") as f:
        f.write(md)
    print(md)
    return result


if __name__ == "__main__":
    main()
