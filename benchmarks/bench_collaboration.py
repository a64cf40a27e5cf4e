"""The collaboration study of thesis Ch. 7 with SIMULATED people (issue 14). Not a user study.

Seeded two-cup (and, as a harder variant, three-cup) scenes on a table (the ambiguous situation
of the thesis's order #3), the WAM
reaching for one cup with functional (RRT-Connect, least legible of 4 seeded runs, §7.3.3),
predictable and legible motion of the same 4 s duration; seeded simulated people of two models
that are not the planner's observer (distance-Boltzmann, heading). Measures per motion type:
coordination time, task time, wrong starts, near misses and collisions of the person's arm
capsule with the robot's body spheres; means with 95% cluster-bootstrap CIs (over scenes), and
paired differences.

Writes ``<out>/collaboration.json`` and ``<out>/collaboration.md``.
"""

import argparse
import json
import os

import numpy as np

import legible as lg

C = lg.collaboration
MEASURES = [("coordination_time", "coordination time", "{:.2f} s"), ("task_time", "task time", "{:.2f} s"),
            ("wrong_starts", "wrong starts / trial", "{:.2f}"), ("near_miss", "near-miss rate", "{:.0%}"),
            ("collision", "collision rate", "{:.0%}"), ("min_distance", "min arm distance", "{:.3f} m")]


def _fmt(f, triple):
    mean, lo, hi = triple
    return f"{f.format(mean)} [{f.format(lo)}, {f.format(hi)}]"


def main(argv=None):
    """Runs the simulated study and writes collaboration.{json,md}; returns the summary."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join("benchmarks", "results"))
    ap.add_argument("--quick", action="store_true", help="3 scenes, 2 people per model")
    ap.add_argument("--full", action="store_true", help="40 scenes, 8 people per model (default 20 and 6)")
    args = ap.parse_args(argv)
    n_scenes, per_model = (3, 2) if args.quick else ((40, 8) if args.full else (20, 6))
    people = C.sample_people(per_model, seed=0)
    runs = {2: C.study(n_scenes=n_scenes, people=people, seed=0, n_cups=2, progress=False if args.quick else None),
            3: C.study(n_scenes=max(2, n_scenes // 2), people=people, seed=1, n_cups=3, progress=False if args.quick else None)}
    summary = dict(note="simulated people, not a user study", people=len(people), runs={})
    lines = ["# Collaboration study (thesis Ch. 7) with SIMULATED people — not a user study", "",
             f"{len(people)} simulated people ({per_model} distance-Boltzmann, {per_model} heading), 3 motions of 4 s,",
             "seeded scenes (cups far from the robot and close together, as the thesis's ambiguous order #3).",
             "Mean [95% CI, cluster bootstrap over scenes] of scene x person trials.",
             "Command: `python benchmarks/bench_collaboration.py`."]
    for n_cups, result in runs.items():
        by_model = {}
        for model in sorted({t["model"] for t in result.trials}):
            by_model[model] = {}
            for m in C.MOTION_TYPES:
                rows = [t for t in result.trials if t["model"] == model and t["motion"] == m]
                by_model[model][m] = C.bootstrap_ci([t["coordination_time"] for t in rows],
                                                    groups=[t["scene"] for t in rows])
        scenes = len({t["scene"] for t in result.trials})
        summary["runs"][f"{n_cups}_cups"] = dict(n_scenes=scenes, summary=result.summary, differences=result.differences,
                                                 by_model=by_model, failures=result.failures, n_trials=len(result.trials))
        lines += ["", f"## {n_cups} cups: {scenes} scenes ({len(result.failures)} skipped because a planner failed)", "",
                  "| measure | " + " | ".join(C.MOTION_TYPES) + " |", "|---|" + "---|" * len(C.MOTION_TYPES)]
        for key, label, f in MEASURES:
            lines.append(f"| {label} | " + " | ".join(_fmt(f, result.summary[m][key]) for m in C.MOTION_TYPES) + " |")
        lines += ["", "Paired differences in coordination time (same scene and person):", "",
                  "| comparison | mean [95% CI] | share of pairs where the first is strictly faster |", "|---|---|---|"]
        for name, (mean, lo, hi, share) in result.differences.items():
            lines.append(f"| {name} | {mean:+.2f} s [{lo:+.2f}, {hi:+.2f}] | {share:.0%} |")
        lines += ["", "Coordination time by person model:", "", "| model | " + " | ".join(C.MOTION_TYPES) + " |",
                  "|---|" + "---|" * len(C.MOTION_TYPES)]
        for model, cells in by_model.items():
            lines.append(f"| {model} | " + " | ".join(_fmt("{:.2f} s", cells[m]) for m in C.MOTION_TYPES) + " |")
    lines += ["", "Thesis (18 people, the ambiguous order #3, §7.4.1): legible motion had lower coordination",
              "time than predictable, which was lower than functional; legible vs predictable was the subtler",
              "difference. A simulated person never hesitates or looks back at the robot (thesis participants",
              "did, which made their legible task times longer than the coordination times suggest), so task",
              "times follow coordination times here."]
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "collaboration.json"), "w") as fh:
        json.dump(summary, fh, indent=2, default=float)
    with open(os.path.join(args.out, "collaboration.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return summary


if __name__ == "__main__":
    main()
