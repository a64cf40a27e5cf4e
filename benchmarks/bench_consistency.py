"""Consistency of planners (thesis §3.1.2, Eq. 3.2; issue 14).

For WAM grasp-in-clutter problems, each planner solves the problem and copies with the goal or
the start moved by 0.01 rad (seeded random directions) or the clutter object nearest the
robot's path moved by 1 cm; ``lg.metrics.consistency`` reports how far the trajectory moved in
the A-norm (K of Eq. 4.7 over all waypoints), the largest waypoint displacement and the change
of path length. Planners: CHOMP, legible (configuration observer over the goal and a mirrored
second goal, trust region 1.3 x the predictable C), RRT-Connect and RRT* (OMPL, fixed seed, so
the change is across problems, not across runs), and a control that re-plans the same problem.

Writes ``<out>/consistency.json`` and ``<out>/consistency.md``.
"""

import argparse
import json
import os

import numpy as np

import legible as lg

M = lg.metrics
PLANNERS = ("chomp", "legible", "rrt_connect", "rrt_star")


def _problems(n):
    probs = lg.scenes.grasp_in_clutter(split="train", levels=("low", "medium"))
    picked = [probs[i] for i in np.linspace(0, len(probs) - 1, n).astype(int)]
    out = []
    for p in picked:
        other = np.array(p.goal, dtype=float)
        other[0] = -other[0]  # the mirrored reach as the second candidate goal of the legible planner
        lo, hi = p.robot.joint_limits
        other = np.clip(other, lo, hi)
        out.append((p.name, M.ConsistencyProblem(p.robot, p.scene, np.asarray(p.start), np.asarray(p.goal),
                                                 goals=np.array([p.goal, other]), goal_index=0, n_waypoints=60)))
    return out


def _nearest_object(problem):
    """The non-table object closest to the tip path of the CHOMP solution."""
    res = lg.chomp(problem.robot, problem.scene, problem.start, problem.goal, n_waypoints=problem.n_waypoints)
    tips = np.array([problem.robot.fk(q)[:3, 3] for q in res.trajectory])
    names = [n for n in problem.scene.names if n != "table"]
    dist = {n: np.min(np.linalg.norm(tips - np.asarray(problem.scene.object(n)["pose"])[:3, 3], axis=1)) for n in names}
    return min(dist, key=dist.get)


def main(argv=None):
    """Runs the comparison and writes consistency.{json,md}; returns the summary."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join("benchmarks", "results"))
    ap.add_argument("--quick", action="store_true", help="1 problem, short RRT* budget")
    ap.add_argument("--full", action="store_true", help="6 problems")
    args = ap.parse_args(argv)
    n, budget = (1, 0.3) if args.quick else ((8, 1.0) if args.full else (4, 1.0))
    rows = []
    for name, problem in lg.log.progress(_problems(n), desc="consistency: problems"):
        pred = lg.chomp(problem.robot, problem.scene, problem.start, problem.goal, n_waypoints=problem.n_waypoints)
        beta = 1.3 * lg.Observer(problem.goals).cost(pred.trajectory)
        perts = [M.move_goal(0.01, seed=s) for s in range(2)] + [M.move_start(0.01, seed=s) for s in range(2)]
        perts.append(M.move_obstacle(_nearest_object(problem), 0.01, seed=0))
        perts.append(M.move_goal(np.zeros(7)))  # control: the same problem again (repeatability)
        for planner in PLANNERS:  # interleaved per problem
            for r in M.consistency(planner, problem, perts, time_limit=budget, seed=0, trust_region=beta):
                if r["size"] == 0.0:
                    r["kind"] = "repeat"
                rows.append(dict(problem=name, planner=planner, **r))
    summary = {}
    for planner in PLANNERS:
        mine = [r for r in rows if r["planner"] == planner]
        summary[planner] = {}
        for kind in ("goal", "start", "obstacle", "repeat"):
            sel = [r for r in mine if r["kind"] == kind and r["success"] and np.isfinite(r["a_norm"])]
            summary[planner][kind] = dict(
                median_a_norm=float(np.median([r["a_norm"] for r in sel])) if sel else float("nan"),
                median_max_deviation=float(np.median([r["max_deviation"] for r in sel])) if sel else float("nan"),
                median_path_length_change=float(np.median([r["path_length_change"] for r in sel])) if sel else float("nan"),
                success=float(np.mean([r["success"] for r in mine if r["kind"] == kind])), n=len(sel))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "consistency.json"), "w") as fh:
        json.dump(dict(summary=summary, rows=rows), fh, indent=2, default=float)
    lines = ["# Consistency (thesis §3.1.2): how far the trajectory moves when the problem moves a little", "",
             f"{n} WAM grasp-in-clutter problems (N = 60 waypoints); goal and start moved by 0.01 rad (2 seeded",
             "directions each), the clutter object nearest the path moved by 1 cm. Medians over problems and",
             f"directions. RRT* had a {budget:.1f} s budget. Command: `python benchmarks/bench_consistency.py`.", "",
             "| planner | perturbation | A-norm change | max waypoint change | path length change | both plans succeeded |",
             "|---|---|---|---|---|---|"]
    labels = {"goal": "goal 0.01 rad", "start": "start 0.01 rad", "obstacle": "obstacle 1 cm",
              "repeat": "none (same problem again)"}
    for planner, kinds in summary.items():
        for kind, s in kinds.items():
            lines.append(f"| {planner} | {labels[kind]} | {s['median_a_norm']:.4f} | {s['median_max_deviation']:.4f} rad | "
                         f"{s['median_path_length_change']:.4f} rad | {s['success']:.0%} |")
    lines += ["", "A consistent planner (Eq. 3.2) moves its trajectory by about as much as the problem moved:",
              "for a straight line the A-norm change equals the goal's move. Sampling planners re-sample",
              "the whole path when the problem changes even with a fixed seed. Medians are over the runs in",
              "which both plans succeeded. The control row re-plans the same problem; where it is 0 the",
              "changes above are across problems, not run-to-run noise (RRT* is time-bound, so on a loaded",
              "machine its control row need not be 0). The machine was shared with other jobs."]
    with open(os.path.join(args.out, "consistency.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return summary


if __name__ == "__main__":
    main()
