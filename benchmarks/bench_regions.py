"""Continuous goal regions (issue 15, thesis Ch. 9): accuracy of the closed form against quadrature,
the cost of each, and legible planning into a grasp circle (where in the region the plan ends).

- ``accuracy``: |log M_closed - log M_quad| of an axis-aligned 2-D box against the tensor
  Gauss-Legendre rule of order n per axis, and of the circle's trapezoidal rule with M nodes
  against M = 1024, at tau = 1 - t in {0.9, 0.5, 0.1} (the integrand narrows as t -> 1).
- ``speed``: RegionObserver.goal_probabilities over a 60-waypoint trajectory, two box regions in
  closed form vs Gauss-Legendre order 16 (256 nodes each); medians of interleaved repeats and
  their ratio (the machine was shared with other jobs: ratios only).
- ``planning``: two grasp circles (object A left, B right); the robot reaches into B's circle.
  Predictable (argmin C, free end on the circle) vs legible (argmax LEGIBILITY over regions, free
  end on the circle) at trust ratios C <= rho C[pred]; the end's distance to A and the legibility.
  Point robot (2-D configuration observer) and the WAM (end-effector observer, circles of radius
  0.1 m around two bottles).

Writes ``<out>/regions.{json,md}`` and ``<out>/regions.png``.
"""

import argparse
import json
import os
import time

import numpy as np

import legible as lg
from legible import regions as rg

HERE = os.path.dirname(os.path.abspath(__file__))
WAM_START = np.array([0.0, -0.6, 0.0, 1.9, 0.0, 0.0, 0.0])


def accuracy():
    lo, hi, w = np.array([0.6, 0.2]), np.array([1.0, 0.7]), np.array([1.0, 3.0])
    y, s = np.array([0.3, 0.1]), np.zeros(2)
    closed = rg.box(lo, hi)
    rows = []
    for tau in (0.9, 0.5, 0.1):
        ref = closed.log_marginal(y, s, tau, w)[0]
        for n in (2, 4, 8, 16, 32):
            rows.append(dict(rule="gauss_legendre_box", nodes=n, tau=tau,
                             error=abs(rg.gauss_legendre_box(lo, hi, n).log_marginal(y, s, tau, w)[0] - ref)))
        cref = rg.circle([0.8, 0.5], 0.2, nodes=1024).log_marginal(y, s, tau, w)[0]
        for m in (8, 16, 32, 64):
            rows.append(dict(rule="circle_trapezoid", nodes=m, tau=tau,
                             error=abs(rg.circle([0.8, 0.5], 0.2, nodes=m).log_marginal(y, s, tau, w)[0] - cref)))
    return rows


def speed(repeats):
    regions_c = [rg.box([0.6, 0.2], [1.0, 0.7]), rg.box([-1.0, 0.2], [-0.6, 0.7])]
    regions_q = [rg.gauss_legendre_box([0.6, 0.2], [1.0, 0.7], 16), rg.gauss_legendre_box([-1.0, 0.2], [-0.6, 0.7], 16)]
    oc, oq = rg.region_observer(regions_c), rg.region_observer(regions_q)
    xi = np.linspace([0, 0], [0.8, 0.5], 60)
    tc, tq = [], []
    for _ in range(repeats):
        t = time.perf_counter(); oc.goal_probabilities(xi); tc.append(time.perf_counter() - t)
        t = time.perf_counter(); oq.goal_probabilities(xi); tq.append(time.perf_counter() - t)
    mc, mq = float(np.median(tc)), float(np.median(tq))
    return dict(closed_median_us=mc * 1e6, quadrature_median_us=mq * 1e6, ratio_quadrature_over_closed=mq / mc,
                repeats=repeats)


def _case(name, robot, start, ro, a, ratios, n, tip):
    pred = rg.plan_predictable_region(robot, start, ro, 1, n_waypoints=n)
    out = dict(setting=name, rows=[], trajectories={"predictable": pred.trajectory.tolist()})
    end = (lambda q: robot.fk(q)[:3, 3]) if tip else (lambda q: np.asarray(q))
    ep = end(pred.trajectory[-1])
    out["rows"].append(dict(setting=name, plan="predictable", trust_ratio=1.0, success=bool(pred.success),
                            status=str(pred.status), end_to_A=float(np.linalg.norm(ep - a)),
                            legibility=pred.scores["region_legibility"], cost=pred.scores["cost"],
                            confident_time=pred.scores["confident_time"]))
    for rho in ratios:
        leg = rg.plan_legible_region(robot, start, ro, 1, trust_ratio=rho, n_waypoints=n)
        el = end(leg.trajectory[-1])
        out["rows"].append(dict(setting=name, plan="legible", trust_ratio=rho, success=bool(leg.success),
                                status=str(leg.status), end_to_A=float(np.linalg.norm(el - a)),
                                legibility=leg.scores["region_legibility"], cost=leg.scores["cost"],
                                confident_time=leg.scores["confident_time"]))
        out["trajectories"][f"legible_{rho}"] = leg.trajectory.tolist()
    return out


def planning(quick):
    ratios = (1.4,) if quick else (1.2, 1.4, 1.8)
    a, b = np.array([-0.4, 1.0]), np.array([0.4, 1.0])
    ro = rg.region_observer([rg.circle(a, 0.25), rg.circle(b, 0.25)])
    cases = [_case("point_2d", lg.PointRobot(2), np.zeros(2), ro, a, ratios, 40, False)]
    wam = lg.robots.wam7()
    wa, wb = np.array([0.75, -0.25, -0.2]), np.array([0.75, 0.2, -0.2])
    wro = rg.region_observer([rg.circle(wa, 0.1), rg.circle(wb, 0.1)], space="end_effector", robot=wam)
    cases.append(_case("wam_end_effector", wam, WAM_START, wro, wa, ratios, 40, True))
    return cases


def _figure(out, cases):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    c = cases[0]
    t = np.linspace(0, 2 * np.pi, 200)
    ax = axes[0]
    for centre, name in (((-0.4, 1.0), "A"), ((0.4, 1.0), "B")):
        ax.plot(centre[0] + 0.25 * np.cos(t), centre[1] + 0.25 * np.sin(t), "k-", lw=0.8)
        ax.text(centre[0], centre[1], name, ha="center", va="center")
    ro = rg.region_observer([rg.circle((-0.4, 1.0), 0.25), rg.circle((0.4, 1.0), 0.25)])
    for key, color in (("predictable", "0.4"), ("legible_1.4", "tab:red"), ("legible_1.8", "tab:orange")):
        if key not in c["trajectories"]:
            continue
        xi = np.array(c["trajectories"][key])
        ax.plot(xi[:, 0], xi[:, 1], color=color, label=key)
        ax.plot(*xi[-1], "o", color=color)
        axes[1].plot(np.linspace(0, 1, len(xi)), ro.goal_probabilities(xi)[:, 1], color=color, label=key)
    ax.set_aspect("equal")
    ax.set_title("reach into B's grasp circle: the legible end moves away from A")
    ax.legend(fontsize=8)
    axes[1].set_xlabel("t")
    axes[1].set_ylabel("P(region B | snippet)")
    axes[1].axhline(0.8, color="k", lw=0.5)
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "regions.png"), dpi=110)
    plt.close(fig)


def _fmt(v):
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--full", action="store_true", help="same as the default run")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    t0 = time.perf_counter()
    acc = accuracy()
    spd = speed(20 if args.quick else 200)
    cases = planning(args.quick)
    _figure(args.out, cases)
    elapsed = time.perf_counter() - t0
    rows = [r for c in cases for r in c["rows"]]
    with open(os.path.join(args.out, "regions.json"), "w") as f:
        json.dump(dict(accuracy=acc, speed=spd, planning=rows, elapsed_s=elapsed, quick=args.quick), f, indent=1)
    lines = ["# Continuous goal regions (issue 15)", "",
             f"`python benchmarks/bench_regions.py{' --quick' if args.quick else ''}`; {elapsed:.0f} s on a shared "
             "2-core machine (speed as a ratio of interleaved medians only).", "",
             "## Closed form vs quadrature: |log M| error", "",
             "| rule | nodes | tau = 0.9 | tau = 0.5 | tau = 0.1 |", "|---|---|---|---|---|"]
    for rule in ("gauss_legendre_box", "circle_trapezoid"):
        for n in sorted({r["nodes"] for r in acc if r["rule"] == rule}):
            e = {r["tau"]: r["error"] for r in acc if r["rule"] == rule and r["nodes"] == n}
            lines.append(f"| {rule} | {n} | {e[0.9]:.1e} | {e[0.5]:.1e} | {e[0.1]:.1e} |")
    lines += ["", "Box: against the closed form. Circle: against the same rule with 1024 nodes.", "",
              "## Speed (goal_probabilities, 60 waypoints, two regions)", "",
              f"Quadrature (Gauss-Legendre 16x16 per region) / closed form: **{spd['ratio_quadrature_over_closed']:.1f}x** "
              f"(median of {spd['repeats']} interleaved repeats).", "",
              "## Legible planning into a grasp circle (robot reaches into B's circle)", "",
              "| setting | plan | trust ratio | success | status | end to A | LEGIBILITY (regions) | C | confident t |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| " + " | ".join(_fmt(r[k]) for k in ("setting", "plan", "trust_ratio", "success", "status",
                                                             "end_to_A", "legibility", "cost", "confident_time")) + " |")
    lines += ["", "![regions](regions.png)", ""]
    with open(os.path.join(args.out, "regions.md"), "w") as f:
        f.write("\n".join(lines))
    return dict(accuracy=acc, speed=spd, planning=rows)


if __name__ == "__main__":
    main()
