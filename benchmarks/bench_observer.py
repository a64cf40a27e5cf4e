"""Observer benchmarks (issue 5): legible planning under a trust region and goal inference.

Cases, run interleaved in one process (medians over repeats):
- ``legible_point``: ``plan_legible`` for the point robot, two goals, N = 100, beta = 1.3 C_pred
  (the whole call: predictable CHOMP solve + trust-region legibility solve to convergence);
  goal <= 5 ms.
- ``legible_wam_ee``: the WAM reaching for one of two hand goals with an end-effector observer,
  N = 100, same trust region (goal configuration from IK outside the timed region); goal <= 50 ms.
- ``goal_probabilities``: ``Observer.goal_probabilities`` for N = 1000 waypoints and 10 goals
  (2-D); goal <= 100 us.

Writes ``<out>/observer.json`` and ``<out>/observer.md``.
"""

import argparse
import json
import os
import statistics
import time

import numpy as np

import legible as lg

WAM_START = np.array([0.0, -0.5, 0.0, 2.0, 0.0, 0.5, 0.0])
HAND_GOALS = np.array([[0.669, 0.251, 0.08], [0.669, -0.251, 0.08]])


def _setup():
    robot2 = lg.PointRobot(2)
    goals2 = np.array([[0.4, 1.0], [-0.4, 1.0]])
    beta2 = 1.3 * lg.Observer(goals2).cost(lg.straight_line([0, 0], goals2[0], 100))
    wam = lg.wam7()
    obs_ee = lg.Observer(HAND_GOALS, space="end_effector", robot=wam)
    q_goal = lg.goal_configuration(wam, HAND_GOALS[0], "end_effector", WAM_START)
    pred = lg.plan_predictable(wam, WAM_START, HAND_GOALS, 0, n_waypoints=100, space="end_effector")
    beta_ee = 1.3 * obs_ee.cost(pred.trajectory)
    rng = np.random.default_rng(0)
    goals10 = rng.uniform(-1, 1, size=(10, 2)) + [0, 2]
    obs10 = lg.Observer(goals10)
    xi1000 = lg.straight_line([0, 0], goals10[0], 1000) + 0.05 * np.sin(np.linspace(0, np.pi, 1000))[:, None]
    # The WAM case plans from the goal configuration given as the only goal "configuration":
    # it times the planner, not IK.
    cases = {
        "legible_point": lambda: lg.plan_legible(robot2, [0, 0], goals2, 0, trust_region=beta2, n_waypoints=100),
        "legible_wam_ee": lambda: _wam_case(wam, obs_ee, q_goal, beta_ee),
        "goal_probabilities": lambda: obs10.goal_probabilities(xi1000),
    }
    goals_s = {"legible_point": 5e-3, "legible_wam_ee": 50e-3, "goal_probabilities": 100e-6}
    return cases, goals_s


def _wam_case(wam, obs, q_goal, beta):
    return lg._core._plan_observer(wam, None, WAM_START, q_goal, obs, 0, "legible", -1, 100, beta, 0, 0, 0.2,
                                   None, None, None)


def main(argv=None):
    """Runs the cases and writes observer.{json,md}; returns the summary dict."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join("benchmarks", "results"))
    ap.add_argument("--quick", action="store_true", help="few repeats (smoke run)")
    args = ap.parse_args(argv)

    cases, goals_s = _setup()
    repeats = {"legible_point": 5 if args.quick else 40, "legible_wam_ee": 2 if args.quick else 10,
               "goal_probabilities": 20 if args.quick else 300}
    times = {k: [] for k in cases}
    info = {}
    for k, f in cases.items():  # warm-up, and record what the planner did
        r = f()
        if hasattr(r, "scores"):
            info[k] = dict(iterations=r.iterations, status=str(r.status), success=bool(r.success),
                           legibility=r.scores["legibility"], cost=r.scores["cost"])
    rounds = max(repeats.values())
    for i in lg.log.progress(range(rounds), desc="observer bench", progress=False if args.quick else None):
        for k, f in cases.items():  # interleaved
            if i < repeats[k]:
                t0 = time.perf_counter()
                f()
                times[k].append(time.perf_counter() - t0)
    summary = {}
    for k, ts in times.items():
        med = statistics.median(ts)
        summary[k] = dict(median_s=med, min_s=min(ts), repeats=len(ts), goal_s=goals_s[k],
                          ratio_to_goal=med / goals_s[k], meets_goal=med <= goals_s[k], **info.get(k, {}))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "observer.json"), "w") as fh:
        json.dump(summary, fh, indent=2)
    lines = ["# Observer benchmarks", "", "| case | median | goal | median / goal | notes |", "|---|---|---|---|---|"]
    for k, s in summary.items():
        note = f"{s['iterations']} iterations, {s['status']}" if "iterations" in s else ""
        lines.append(f"| {k} | {s['median_s'] * 1e3:.3f} ms | {s['goal_s'] * 1e3:.3f} ms | {s['ratio_to_goal']:.2f} | {note} |")
    with open(os.path.join(args.out, "observer.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return summary


if __name__ == "__main__":
    main()
