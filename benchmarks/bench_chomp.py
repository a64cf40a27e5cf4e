"""CHOMP on the grasp-in-clutter suite (thesis §4.1.4): success rate, time to the first
feasible (FCL-verified) trajectory and path length on the test split, with options tuned on the
training split only. Also the narrow microwave-in-a-corner problems (Fig. 4.7) when the IK
finds their goals. Writes chomp.json and chomp.md to --out.

Thesis reference: deterministic CHOMP solved about 80% of its test problems, mean 0.34 s to a
feasible trajectory (excluding the 0.1 s SDF build; our SDF build is excluded the same way by
building it once per scene before timing).
"""

import argparse
import json
import os
import time

import numpy as np

import legible as lg

HERE = os.path.dirname(os.path.abspath(__file__))
#: Chosen on the training split (success rate, then median time to first feasible).
TUNED = {"eta": 5.0, "obstacle_weight": 20.0, "epsilon": 0.05, "n_waypoints": 100}
CANDIDATES = [{"eta": 10.0, "obstacle_weight": 10.0}, {"eta": 5.0, "obstacle_weight": 20.0},
              {"eta": 5.0, "obstacle_weight": 10.0}]
#: Randomized CHOMP on the microwave pairs: restarts per run and the seeds tried per pair.
MICROWAVE_RESTARTS = 5
MICROWAVE_SEEDS = 10
#: Restart perturbation sizes compared there (rad): the default of ChompOptions, and a larger one.
MICROWAVE_PERTURBATIONS = (0.3, 0.8)


def _warm_fields(problems, options):
    """Builds (and caches) each scene's SDF before timing, as the thesis excludes it."""
    for p in lg.log.progress(problems, desc="chomp: problems"):
        lg.chomp(p.robot, p.scene, p.start, p.start, n_waypoints=3, max_iterations=0, **options)


def run_suite(problems, options, n_waypoints):
    rows = []
    for p in lg.log.progress(problems, desc="chomp: problems"):
        r = lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=n_waypoints, **options)
        checker = lg.CollisionChecker(p.robot, p.scene)
        line = lg.straight_line(p.start, p.goal, n_waypoints)
        rows.append({"name": p.name, "clutter": p.features.get("clutter", ""), "success": bool(r.success),
                     "status": r.status, "iterations": r.iterations, "time_s": r.time_s,
                     "time_to_first_feasible_s": r.time_to_first_feasible,
                     "path_length": r.path_length, "min_clearance": r.min_clearance,
                     "straight_line_free": not any(checker.in_collision(q) for q in line)})
    return rows


def microwave_restarts(problems, options, n_waypoints, seeds, restarts, perturbations):
    """Per pair: deterministic CHOMP, then seeded randomized restarts (thesis §4.1.4: smooth
    random perturbations of the initial line after an infeasible run), one run per seed and
    perturbation size."""
    rows = []
    for p in lg.log.progress(problems, desc="chomp: problems"):
        plain = lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=n_waypoints, **options)
        row = {"name": p.name, "plain_success": bool(plain.success),
               "plain_min_clearance": plain.min_clearance, "randomized": {}}
        for size in perturbations:
            runs = [lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=n_waypoints,
                             restarts=restarts, seed=s, perturbation=size, **options) for s in seeds]
            ok = [r for r in runs if r.success]
            row["randomized"][str(size)] = {
                "runs": len(runs), "successes": len(ok),
                "median_time_to_first_feasible_s":
                    float(np.median([r.time_to_first_feasible for r in ok])) if ok else None,
                "median_total_time_s": float(np.median([r.time_s for r in runs]))}
        rows.append(row)
    return rows


def summarise(rows):
    ok = [r for r in rows if r["success"]]
    t = np.array([r["time_to_first_feasible_s"] for r in ok]) if ok else np.array([np.nan])
    hard = [r for r in rows if not r["straight_line_free"]]
    return {"problems": len(rows), "success_rate": len(ok) / max(len(rows), 1),
            "success_rate_line_blocked": (sum(r["success"] for r in hard) / len(hard)) if hard else None,
            "line_blocked": len(hard),
            "median_time_to_first_feasible_s": float(np.median(t)),
            "p90_time_to_first_feasible_s": float(np.percentile(t, 90)),
            "mean_time_to_first_feasible_s": float(np.mean(t)),
            "median_total_time_s": float(np.median([r["time_s"] for r in rows])) if rows else None,
            "median_path_length_rad": float(np.median([r["path_length"] for r in ok])) if ok else None,
            "median_iterations": float(np.median([r["iterations"] for r in rows])) if rows else None}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--quick", action="store_true", help="a few problems only")
    parser.add_argument("--full", action="store_true", help="three clutter layouts per problem")
    parser.add_argument("--tune", action="store_true", help="re-run the training-split comparison")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    layouts = 3 if args.full else 1
    train = lg.scenes.grasp_in_clutter("train", layouts=layouts)
    test = lg.scenes.grasp_in_clutter("test", layouts=layouts)
    if args.quick:
        train, test = train[::8], test[::4]
    n = TUNED["n_waypoints"]
    options = {k: v for k, v in TUNED.items() if k != "n_waypoints"}
    _warm_fields(train + test, options)
    tuning = []
    if args.tune:
        for cand in CANDIDATES:
            tuning.append({"options": cand, **summarise(run_suite(train, cand, n))})
    start = time.perf_counter()
    test_rows = run_suite(test, options, n)
    summary = {"split": "test", "options": TUNED, **summarise(test_rows)}
    by_level = {level: summarise([r for r in test_rows if r["clutter"] == level])
                for level in lg.scenes.CLUTTER_LEVELS}
    microwave = lg.scenes.microwave_in_corner()
    mw = summarise(run_suite(microwave, options, n)) if microwave else None
    seeds = range(2 if args.quick else MICROWAVE_SEEDS)
    mw_pairs = microwave_restarts(microwave, options, n, seeds, MICROWAVE_RESTARTS, MICROWAVE_PERTURBATIONS)
    out = {"test": summary, "test_by_clutter": by_level, "training_tuning": tuning,
           "microwave": mw,
           "microwave_restarts": {"restarts": MICROWAVE_RESTARTS, "seeds": len(seeds),
                                  "perturbations": list(MICROWAVE_PERTURBATIONS), "pairs": mw_pairs},
           "wall_time_s": time.perf_counter() - start,
           "thesis": {"success_rate": 0.8, "mean_time_to_first_feasible_s": 0.34},
           "problems": test_rows}
    with open(os.path.join(args.out, "chomp.json"), "w") as f:
        json.dump(out, f, indent=2, default=float)
    lines = ["# CHOMP on the grasp-in-clutter suite (test split)", "",
             f"Options (tuned on the training split): `{TUNED}`. SDF build excluded (cached per scene).", "",
             "| set | problems | success | success (line blocked) | median / p90 time to first feasible (ms) | median path length (rad) |",
             "|---|---|---|---|---|---|"]

    def row(name, s):
        if s is None or not s["problems"]:
            return f"| {name} | 0 | - | - | - | - |"
        blocked = "-" if s["success_rate_line_blocked"] is None else f"{100 * s['success_rate_line_blocked']:.0f}% of {s['line_blocked']}"
        length = "-" if s["median_path_length_rad"] is None else f"{s['median_path_length_rad']:.2f}"
        return (f"| {name} | {s['problems']} | {100 * s['success_rate']:.0f}% | {blocked} | "
                f"{1e3 * s['median_time_to_first_feasible_s']:.1f} / {1e3 * s['p90_time_to_first_feasible_s']:.1f} | {length} |")
    lines.append(row("test (all)", summary))
    for level, s in by_level.items():
        lines.append(row(f"test, {level} clutter", s))
    lines.append(row("microwave in a corner", mw))
    lines += ["", "Thesis (§4.1.4): about 80% success, mean 0.34 s to first feasible."]
    lines += ["", f"Microwave pairs, deterministic CHOMP vs randomized restarts ({MICROWAVE_RESTARTS} "
              f"restarts after an infeasible run, {len(seeds)} seeds per pair): successful seeds per "
              "restart perturbation size (rad), median time to first feasible (ms) in brackets.", "",
              "| pair | deterministic | " + " | ".join(f"perturbation {x}" for x in MICROWAVE_PERTURBATIONS) + " |",
              "|---|---|" + "---|" * len(MICROWAVE_PERTURBATIONS)]
    for r in lg.log.progress(mw_pairs, desc="chomp: microwave pairs"):
        cells = []
        for x in MICROWAVE_PERTURBATIONS:
            c = r["randomized"][str(x)]
            t = c["median_time_to_first_feasible_s"]
            cells.append(f"{c['successes']}/{c['runs']} ({'-' if t is None else f'{1e3 * t:.0f}'})")
        lines.append(f"| {r['name']} | {'yes' if r['plain_success'] else 'no'} | " + " | ".join(cells) + " |")
    if tuning:
        lines += ["", "Training-split tuning:", "", "| options | success | median time to first feasible (ms) |", "|---|---|---|"]
        lines += [f"| `{t['options']}` | {100 * t['success_rate']:.0f}% | {1e3 * t['median_time_to_first_feasible_s']:.1f} |" for t in tuning]
    with open(os.path.join(args.out, "chomp.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return out


if __name__ == "__main__":
    main()
