"""Several observers (issue 15, thesis Ch. 9): two people on opposite sides of a table.

Each person sees the robot's target and the distractor on their own side (the other distractor is
hidden from them by a centrepiece); in the 2-D case person A also cannot see the hand once it is
beyond y = 0.75 (an occluder). Plans: legible for A alone, for B alone (plan_legible with the
trust region C <= rho C[pred]), the expected combination and the soft-min worst case
(plan_legible_multi, T = 0.02, C_k <= rho C_k[pred] for each observer); and the Pareto front of
the weighted combination (w, 1 - w). The question: does the worst-case plan give the less-served
person more legibility than either single-person plan gives theirs? Point robot (configuration
observers) and the WAM (end-effector observers, bottles on the table).

Writes ``<out>/observers.{json,md}`` and ``<out>/observers.png``.
"""

import argparse
import json
import os
import time

import numpy as np

import legible as lg
from legible import observers as mo

HERE = os.path.dirname(os.path.abspath(__file__))
WAM_START = np.array([0.0, -0.6, 0.0, 1.9, 0.0, 0.0, 0.0])
RHO = 1.6


def scenarios():
    a = lg.Observer([[0.0, 1.0], [-0.3, 1.0]], occluders=[([-5, 0.75], [5, 5])])
    b = lg.Observer([[0.0, 1.0], [0.45, 0.9]])
    wam = lg.robots.wam7()
    t, l, r = [0.75, 0.0, -0.2], [0.75, -0.25, -0.2], [0.8, 0.25, -0.2]
    wa = lg.Observer([t, l], space="end_effector", robot=wam)
    wb = lg.Observer([t, r], space="end_effector", robot=wam)
    # Variant: both see the same two goals, A only the first half of the motion, B only the second.
    goals = [[0.0, 1.0], [-0.35, 1.0]]
    ha = lg.Observer(goals, occluders=[([-5, 0.5], [5, 5])])
    hb = lg.Observer(goals, occluders=[([-5, -5], [5, 0.5])])
    return [("point_2d", lg.PointRobot(2), np.zeros(2), [a, b], 40),
            ("wam_end_effector", wam, WAM_START, [wa, wb], 40),
            ("point_2d_halves", lg.PointRobot(2), np.zeros(2), [ha, hb], 40)]


def run_case(name, robot, start, obs, n, n_pareto):
    goal = lg.goal_configuration(robot, np.asarray(obs[0].goals)[0], obs[0].space, start)
    plans = {}
    for k, o in enumerate(obs):
        pred = lg.plan_predictable(robot, start, np.asarray(o.goals), 0, n_waypoints=n, observer=o)
        plans[f"single_{'AB'[k]}"] = lg.plan_legible(robot, start, np.asarray(o.goals), 0, observer=o, n_waypoints=n,
                                                     trust_region=RHO * o.cost(pred.trajectory))
    for mode in ("expected", "worst"):
        plans[mode] = mo.plan_legible_multi(robot, start, obs, 0, mode=mode, trust_ratio=RHO, n_waypoints=n, goal=goal)
    plans["worst_T0.002"] = mo.plan_legible_multi(robot, start, obs, 0, mode="worst", temperature=0.002,
                                                  trust_ratio=RHO, n_waypoints=n, goal=goal)
    score = mo.MultiObserverLegibility(obs, [0, 0])
    w = plans["worst"].scores
    rows = [dict(setting=name, plan="predictable", success=True, status="-", legibility_A=w["predictable_legibility_0"],
                 legibility_B=w["predictable_legibility_1"], min=w["predictable_min_legibility"])]
    for key, res in plans.items():
        l = np.asarray(score.legibilities(res.trajectory))
        rows.append(dict(setting=name, plan=key, success=bool(res.success), status=str(res.status),
                         legibility_A=float(l[0]), legibility_B=float(l[1]), min=float(l.min())))
    front = mo.pareto_front(robot, start, obs, 0, n_points=n_pareto, trust_ratio=RHO, n_waypoints=n, goal=goal)
    pareto = [dict(w=p["w"], legibility_A=float(p["legibility"][0]), legibility_B=float(p["legibility"][1]),
                   dominated=bool(p["dominated"]), success=bool(p["result"].success)) for p in front]
    best_single = max(r["min"] for r in rows if r["plan"].startswith("single"))
    worst = next(r for r in rows if r["plan"] == "worst")
    return dict(setting=name, rows=rows, pareto=pareto, worst_min_minus_best_single_min=worst["min"] - best_single,
                worst_min_minus_predictable_min=worst["min"] - rows[0]["min"],
                trajectories={k: np.asarray(v.trajectory).tolist() for k, v in plans.items()})


def _figure(out, cases):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    c = cases[0]
    colors = dict(predictable="0.3", single_A="tab:blue", single_B="tab:green", expected="tab:purple", worst="tab:red")
    colors["worst_T0.002"] = "tab:orange"
    for key, xi in c["trajectories"].items():
        xi = np.array(xi)
        axes[0].plot(xi[:, 0], xi[:, 1], color=colors[key], label=key)
    for g, lab in (((0.0, 1.0), "G"), ((-0.3, 1.0), "A's H"), ((0.45, 0.9), "B's H")):
        axes[0].plot(*g, "ks")
        axes[0].annotate(lab, g, textcoords="offset points", xytext=(4, 4))
    axes[0].axhspan(0.75, 1.1, color="0.9", label="hidden from A")
    axes[0].set_aspect("equal")
    axes[0].legend(fontsize=7)
    axes[0].set_title("2-D: two people, different distractors")
    for ax, case in zip(axes[1:], cases[:2]):
        pa = np.array([[p["legibility_A"], p["legibility_B"]] for p in case["pareto"]])
        ax.plot(pa[:, 0], pa[:, 1], "o-", color="0.5", label="weighted (w, 1-w)")
        for r in case["rows"]:
            ax.plot(r["legibility_A"], r["legibility_B"], "*", ms=9, color=colors[r["plan"]], label=r["plan"])
        pts = np.vstack([pa, [[r["legibility_A"], r["legibility_B"]] for r in case["rows"]]])
        lo, hi = pts.min() - 0.01, pts.max() + 0.01
        ax.plot([lo, hi], [lo, hi], "k:", lw=0.5)
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_xlabel("LEGIBILITY to A")
        ax.set_ylabel("LEGIBILITY to B")
        ax.set_title(f"{case['setting']}: Pareto front")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "observers.png"), dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--full", action="store_true", help="same as the default run")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    t0 = time.perf_counter()
    cases = [run_case(*s, n_pareto=3 if args.quick else 7) for s in scenarios()]
    _figure(args.out, cases)
    elapsed = time.perf_counter() - t0
    with open(os.path.join(args.out, "observers.json"), "w") as f:
        json.dump(dict(cases=[{k: v for k, v in c.items() if k != "trajectories"} for c in cases], trust_ratio=RHO,
                       elapsed_s=elapsed, quick=args.quick), f, indent=1)
    lines = ["# Several observers (issue 15)", "",
             f"`python benchmarks/bench_observers.py{' --quick' if args.quick else ''}`; {elapsed:.0f} s on a shared "
             f"2-core machine. Trust region rho = {RHO} in each observer's own C. Worst = soft-min, T = 0.02 "
             "(and T = 0.002). `point_2d_halves`: both see the same goals, A only the first half of the motion, B "
             "only the second.", "",
             "| setting | plan | success | status | LEG to A | LEG to B | min |", "|---|---|---|---|---|---|---|"]
    for c in cases:
        for r in c["rows"]:
            lines.append(f"| {r['setting']} | {r['plan']} | {r['success']} | {r['status']} | {r['legibility_A']:.3f} "
                         f"| {r['legibility_B']:.3f} | {r['min']:.3f} |")
    lines += ["", "min(worst plan) - max over single plans of their min: " +
              ", ".join(f"{c['setting']} {c['worst_min_minus_best_single_min']:+.3f}" for c in cases) +
              "; min(worst plan) - min(predictable): " +
              ", ".join(f"{c['setting']} {c['worst_min_minus_predictable_min']:+.4f}" for c in cases), "",
              "## Pareto front (weighted, w on A)", "", "| setting | w | LEG to A | LEG to B | dominated |",
              "|---|---|---|---|---|"]
    for c in cases:
        for p in c["pareto"]:
            lines.append(f"| {c['setting']} | {p['w']:.2f} | {p['legibility_A']:.3f} | {p['legibility_B']:.3f} "
                         f"| {p['dominated']} |")
    lines += ["", "![observers](observers.png)", ""]
    with open(os.path.join(args.out, "observers.md"), "w") as f:
        f.write("\n".join(lines))
    return cases


if __name__ == "__main__":
    main()
