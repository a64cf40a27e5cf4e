"""Goal-inference benchmarks (issue 10, GoalInference): the cost of each inference per call.

Cases, interleaved in one process (medians over repeats; the machine is shared, so quote the
ratios to the closed form, not the seconds):
- ``point``: 2-D configuration observer, two goals, a bumpy N-waypoint trajectory:
  ``goal_probabilities`` and ``legibility_gradient`` for closed_form, laplace (no obstacle),
  laplace with one obstacle (C' = C + U_obs, Fig. 6.8), and soft_value_iteration (probabilities
  only; its first call per N builds the tables, reported separately).
- ``wam_ee``: the WAM with an end-effector observer (3-D), closed_form vs laplace with an obstacle.
- ``plan``: ``plan_legible`` for the point robot (N = 30, 60 iterations) with closed_form and
  with the obstacle-aware laplace observer.

Writes ``<out>/goal_inference.json`` and ``<out>/goal_inference.md``.
"""

import argparse
import json
import os
import statistics
import time

import numpy as np

import legible as lg

GOALS = np.array([[0.4, 1.0], [-0.4, 1.0]])
GRID = dict(lower=[-2.0, -1.6], upper=[2.0, 2.6], resolution=0.02)
WALL = [([0.3, 0.5], 0.2)]


def bumpy(goal, n, seed=0):
    rng = np.random.default_rng(seed)
    s = np.linspace(0, 1, n)[:, None]
    c1, c2 = rng.standard_normal((2, len(goal)))
    return s * np.asarray(goal) + 0.15 * (np.sin(np.pi * s) * c1 + 0.5 * np.sin(2 * np.pi * s) * c2)


def timed(f, repeats):
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        out.append(time.perf_counter() - t)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join("benchmarks", "results"))
    ap.add_argument("--n", type=int, default=50)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args(argv)
    n, reps = args.n, args.repeats
    xi = bumpy(GOALS[0], n)
    observers = {
        "closed_form": lg.Observer(GOALS),
        "laplace": lg.Observer(GOALS, inference="laplace"),
        "laplace_obstacle": lg.Observer(GOALS, obstacles=WALL, obstacle_weight=6.0),
        "soft_value_iteration": lg.Observer(GOALS, inference="soft_value_iteration", inference_options=GRID),
    }
    t0 = time.perf_counter()
    observers["soft_value_iteration"].goal_probabilities(xi)
    svi_build = time.perf_counter() - t0
    samples = {f"point/{k}/{what}": [] for k in observers for what in ("p", "grad")}
    wam = lg.robots.wam7()
    start = np.array([0.0, -0.5, 0.0, 2.0, 0.0, 0.5, 0.0])
    hand = np.array([[0.669, 0.251, 0.08], [0.669, -0.251, 0.08]])
    ee = {"closed_form": lg.Observer(hand, space="end_effector", robot=wam),
          "laplace_obstacle": lg.Observer(hand, space="end_effector", robot=wam,
                                          obstacles=[([0.6, 0.1, 0.3], 0.15)], obstacle_weight=2.0)}
    q_goal = ee["closed_form"].goal_configuration(0, start)
    wam_xi = np.linspace(start, q_goal, n)
    samples.update({f"wam_ee/{k}/{what}": [] for k in ee for what in ("p", "grad")})
    plan_obs = {"closed_form": observers["closed_form"], "laplace_obstacle": observers["laplace_obstacle"]}
    samples.update({f"plan/{k}": [] for k in plan_obs})
    robot = lg.PointRobot(2)
    for _ in range(reps):  # interleaved: every variant once per round
        for k, o in observers.items():
            samples[f"point/{k}/p"] += timed(lambda: o.goal_probabilities(xi), 1)
            if o.has_gradient:
                samples[f"point/{k}/grad"] += timed(lambda: o.legibility_gradient(xi, 0), 1)
        for k, o in ee.items():
            samples[f"wam_ee/{k}/p"] += timed(lambda: o.goal_probabilities(wam_xi), 1)
            samples[f"wam_ee/{k}/grad"] += timed(lambda: o.legibility_gradient(wam_xi, 0), 1)
    for _ in range(max(1, reps // 3)):
        for k, o in plan_obs.items():
            samples[f"plan/{k}"] += timed(lambda: lg.plan_legible(robot, [0.0, 0.0], GOALS, 0, observer=o,
                                                                  n_waypoints=30,
                                                                  options=dict(max_iterations=60)), 1)
    med = {k: statistics.median(v) for k, v in samples.items() if v}
    rows = []
    for k, v in med.items():
        group = k.split("/")[0]
        ref_key = k.replace(k.split("/")[1], "closed_form", 1)
        rows.append({"case": k, "median_s": v, "ratio_to_closed_form": v / med[ref_key] if ref_key in med else None})
    result = {"n_waypoints": n, "repeats": reps, "svi_table_build_s": svi_build, "rows": rows}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "goal_inference.json"), "w") as fh:
        json.dump(result, fh, indent=2)
    lines = ["# Goal inference cost (`python benchmarks/bench_goal_inference.py`)", "",
             f"N = {n} waypoints, medians of {reps} interleaved repeats on a shared, loaded 2-core machine: "
             "compare the ratios, not the seconds. `p` = goal_probabilities, `grad` = legibility_gradient.", "",
             "| case | median (ms) | x closed form |", "|---|---|---|"]
    for r in rows:
        ratio = "" if r["ratio_to_closed_form"] is None else f"{r['ratio_to_closed_form']:.0f}"
        lines.append(f"| {r['case']} | {1e3 * r['median_s']:.3f} | {ratio} |")
    lines += ["", f"Soft value iteration builds its tables once per N: {svi_build:.2f} s here (401 x 421 grid)."]
    with open(os.path.join(args.out, "goal_inference.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
