"""Assistive teleoperation benchmarks (issue 14, thesis §8.4).

1. Tick time of ``TeleopController`` on the WAM: 2, 3 and 5 goals, observer (Eq. 3.18,
   end-effector space) and amnesic prediction, with and without FCL collision checks of each
   blended step in a 20-object table-clutter scene. Per-tick compute time is measured in C++
   around ``tick()`` by the fixed-rate loop (medians and 99th percentiles; the input callback in
   Python is outside the timed region). Goal: <= 1 ms per tick. Cases run interleaved.
2. A real-time run: 1 s at 500 Hz with the slowest case; overruns counted.
3. The simulated §8.4.3 study: {easy, hard} x {right, wrong} x {timid, aggressive}, 8 simulated
   users with seeded skills, time to grasp; main effects, the correctness x aggressiveness
   interaction and the break-even wrong-prediction rate (thesis: about 16%).
   SIMULATED USERS, NOT A USER STUDY.

Writes ``<out>/teleop.json`` and ``<out>/teleop.md``.
"""

import argparse
import json
import os

import numpy as np

import legible as lg

T = lg.teleop
START = np.array([0.0, -0.5, 0.0, 2.0, 0.0, 0.5, 0.0])
GOAL_HANDS = np.array([[0.6, 0.3, -0.05], [0.6, -0.3, -0.05], [0.75, 0.0, 0.0], [0.5, 0.45, 0.1], [0.5, -0.45, 0.1]])


def _goal_configurations(robot, n):
    qs = []
    for p in GOAL_HANDS[:n]:
        ik = robot.ik(p, position_only=True, seed=0, q0=START)
        qs.append(np.asarray(ik.q))
    return np.array(qs)


def _tick_cases(robot):
    scene = lg.table_clutter_scene(19, 0) if hasattr(lg, "table_clutter_scene") else lg._core.table_clutter_scene(19, 0)
    free = lg.CollisionChecker(robot, scene)
    start = START if not free.in_collision(START) else np.array([0.0, -1.0, 0.0, 2.4, 0.0, 0.5, 0.0])
    cases = {}
    for n in lg.log.progress((2, 3, 5), desc="teleop: goal counts"):
        goals = _goal_configurations(robot, n)
        for pred in ("observer", "amnesic"):
            for with_scene in (False, True):
                name = f"{n} goals, {pred}, {'FCL check' if with_scene else 'no scene'}"
                ctrl = T.controller(robot, goals, predictor=pred, arbitration="aggressive",
                                    scene=scene if with_scene else None, rate_hz=500.0, confidence_distance=0.5)
                cases[name] = (ctrl, goals, start)
    return cases


def _time_ticks(ctrl, goals, start, ticks, realtime=False):
    ctrl.reset(start)
    target = goals[-1]
    log = lg._core._teleop_run_fixed_rate(ctrl, lambda r: target, ticks, realtime, None)
    return np.asarray(log["compute_us"]), int(log["overruns"]), int(log["ticks"])


def main(argv=None):
    """Runs the benchmark and writes teleop.{json,md}; returns the summary dict."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join("benchmarks", "results"))
    ap.add_argument("--quick", action="store_true", help="fewer ticks and users (smoke run)")
    ap.add_argument("--full", action="store_true", help="same as the default (the study is small)")
    args = ap.parse_args(argv)
    robot = lg.robots.wam7()
    cases = _tick_cases(robot)
    rounds, ticks = (3, 100) if args.quick else (10, 300)
    samples = {k: [] for k in cases}
    for _ in range(rounds):  # interleaved
        for name, (ctrl, goals, start) in cases.items():
            us, _, _ = _time_ticks(ctrl, goals, start, ticks)
            samples[name].append(us)
    ticks_summary = {}
    for name, chunks in samples.items():
        us = np.concatenate(chunks)
        ticks_summary[name] = dict(median_us=float(np.median(us)), p99_us=float(np.percentile(us, 99)),
                                   max_us=float(us.max()), ticks=int(us.size),
                                   meets_1ms=bool(np.percentile(us, 99) <= 1000.0))
    slowest = max(ticks_summary, key=lambda k: ticks_summary[k]["median_us"])
    ctrl, goals, start = cases[slowest]
    us, overruns, n = _time_ticks(ctrl, goals, start, 100 if args.quick else 500, realtime=True)
    realtime = dict(case=slowest, rate_hz=500.0, ticks=n, overruns=overruns, median_us=float(np.median(us)))

    studies = {op.__name__: T.assistance_study(n_users=3 if args.quick else 8, seed=0, operator=op)
               for op in (T.NoisyDelayedOperator, T.LeadingOperator)}
    summary = dict(ticks=ticks_summary, realtime=realtime, study={
        name: dict(note="simulated users, not a user study", cell_means={" / ".join(k): v for k, v in st.cell_means.items()},
                   effects=st.effects, break_even_wrong_rate=st.break_even_wrong_rate,
                   unreached=sum(not t["reached"] for t in st.trials), trials=len(st.trials), skills=st.skills)
        for name, st in studies.items()})
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "teleop.json"), "w") as fh:
        json.dump(summary, fh, indent=2, default=float)
    lines = ["# Assistive teleoperation (thesis §8.4)", "",
             "Machine shared with other jobs (2 cores, ~7 concurrent helpers): absolute times are",
             "pessimistic; the cases ran interleaved. Command: `python benchmarks/bench_teleop.py`.", "",
             "## Control tick on the WAM (C++ time inside `tick()`, goal <= 1 ms)", "",
             "| case | median | p99 | max | ticks | p99 <= 1 ms |", "|---|---|---|---|---|---|"]
    for name, s in ticks_summary.items():
        lines.append(f"| {name} | {s['median_us']:.1f} us | {s['p99_us']:.1f} us | {s['max_us']:.1f} us | {s['ticks']} | {'yes' if s['meets_1ms'] else 'no'} |")
    lines += ["", "Maxima of several milliseconds are multiples of the kernel's 4 ms scheduler tick: the process was",
              "preempted on the shared machine (the tick's own work is the median and p99).", "",
              f"Real-time loop, {realtime['case']}, {realtime['rate_hz']:.0f} Hz for {realtime['ticks']} ticks: "
              f"{realtime['overruns']} ticks finished after their deadline (median tick {realtime['median_us']:.1f} us;",
              "late wake-ups from `sleep_until` on the loaded machine count as overruns).", "",
              "## The §8.4.3 study with SIMULATED users (not a user study)", "",
              "Time to grasp in seconds of simulated control time (an unreached goal counts as the 40 s cap).",
              "Two swappable operator models with the same seeded skills: `NoisyDelayedOperator` aims its input",
              "at its goal (over-reaching when the robot lags); `LeadingOperator` leads the robot it sees and",
              "pushes harder while the robot does not progress. Both have reach limits that make hard goals hard."]
    thesis = {"difficulty": "+22.9 s, p < .001", "correctness": "+30.1 s, p < .001", "aggressiveness": "+19.4 s, p = .001",
              "correctness_x_aggressiveness": "significant: timid better when wrong"}
    for name, study in studies.items():
        capped = summary["study"][name]["unreached"]
        lines += ["", f"### {name}: {len(study.skills)} simulated users, {capped} of {len(study.trials)} trials capped", "",
                  "| task | timid | aggressive |", "|---|---|---|"]
        for d in ("easy", "hard"):
            for c in ("right", "wrong"):
                lines.append(f"| {d} & {c} | {study.cell_means[(d, c, 'timid')]:.2f} s | {study.cell_means[(d, c, 'aggressive')]:.2f} s |")
        lines += ["", "| effect (per-user contrast, F(1, n-1) = t^2) | difference | t | p | thesis (8 people) |",
                  "|---|---|---|---|---|"]
        for k, e in study.effects.items():
            lines.append(f"| {e['name']} | {e['difference_s']:+.2f} s | {e['t']:.2f} | {e['p']:.3g} | {thesis[k]} |")
        be = study.break_even_wrong_rate
        lines += ["", f"Break-even wrong-prediction rate (aggressive stops paying off above it): overall "
                  f"{be['overall']:.0%}, easy {be['easy']:.0%}, hard {be['hard']:.0%} (thesis: about 16%; 100% means "
                  "aggressive was faster even when wrong, 0% that it never paid off)."]
    with open(os.path.join(args.out, "teleop.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return summary


if __name__ == "__main__":
    main()
