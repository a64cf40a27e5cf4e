"""What executing a legible trajectory does to its LEGIBILITY (issue 16).

The observer (thesis §3.2) reads the motion in time; LEGIBILITY (Eq. 3.19) integrates
P(G* | xi_{S->xi(t)}) f(t) over t on the planner's uniform timing. A robot executes a
time-parameterised version (legible.timing): TOPP-RA's time-optimal timing under the joint
limits, or the planned profile uniformly scaled with short ramps from and to rest. This
script plans predictable and legible motion for

- ``point``: the 2-D point robot, two goals, configuration observer (Fig. 6.1), limits 1 m/s
  and 2 m/s^2 (the built-in URDF's velocity, the default acceleration);
- ``wam``: the WAM reaching for one of two bottles on a table, end-effector observer (the
  ``make demo`` scene), URDF velocity limits 2 rad/s, accelerations 4 rad/s^2;

retimes each with both methods, and scores what an observer watching in real time sees (the
retimed motion sampled at N uniform times, ``TimedTrajectory.observed``): LEGIBILITY, the
time at which P(correct goal) first exceeds 0.8 (as a fraction of the duration), and the
duration. Writes ``<out>/timing.json`` and ``<out>/timing.md``.
"""

import argparse
import json
import os

import numpy as np

import legible as lg
from legible import timing


def _cases():
    from legible.demos import legibility as demo

    point = lg.PointRobot(2)
    goals2 = np.array([[0.4, 1.0], [-0.4, 1.0]])
    obs2 = lg.Observer(goals2)
    pred2 = lg.plan_predictable(point, [0, 0], goals2, 0)
    leg2 = lg.plan_legible(point, [0, 0], goals2, 0, trust_region=1.3 * pred2.scores["cost"], initial=pred2.trajectory)
    wam = lg.wam7()
    scene = demo.table_scene()
    goals = demo.hand_goals()
    obs = lg.Observer(goals, space="end_effector", robot=wam)
    pred = lg.plan_predictable(wam, demo.WAM_START, goals, 0, scene=scene, space="end_effector")
    leg = lg.plan_legible(wam, demo.WAM_START, goals, 0, scene=scene, trust_region=1.3 * obs.cost(pred.trajectory),
                          space="end_effector", initial=pred.trajectory)
    return [("point", point, obs2, {"predictable": pred2, "legible": leg2}),
            ("wam", wam, obs, {"predictable": pred, "legible": leg})]


def _score(obs, xi, duration):
    t = obs.first_confident_time(xi, 0, 0.8)
    return {"legibility": float(obs.legibility(xi, 0)), "confident_fraction": None if t is None or t < 0 else float(t),
            "duration_s": duration}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "results"))
    ap.add_argument("--quick", action="store_true", help="accepted for run_all.py; the cases are already small")
    ap.add_argument("--full", action="store_true", help="accepted for run_all.py; the cases are already small")
    args = ap.parse_args(argv)
    rows = []
    for case, robot, obs, results in lg.log.progress(_cases(), desc="timing: cases"):
        for name, res in results.items():
            xi = res.trajectory
            row = {"case": case, "trajectory": name, "as_planned": _score(obs, xi, None)}
            for key, method in (("topp", "topp"), ("profile", "planned")):
                tt = timing.time_parameterize(res, robot, method=method)
                row[key] = _score(obs, tt.observed(xi.shape[0]), tt.duration)
            rows.append(row)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "timing.json"), "w") as f:
        json.dump(rows, f, indent=2)
    lines = ["# Retiming and legibility (`benchmarks/bench_timing.py`)", "",
             "LEGIBILITY (Eq. 3.19) of what an observer sees in real time, and the fraction of the",
             "duration after which P(correct goal) > 0.8, for the planned timing and two executable",
             "timings (`legible.timing`). Durations in seconds under the URDF velocity limits and",
             "the default accelerations (v_max / 0.5 s). Deterministic (no timing of code).", "",
             "| case | trajectory | LEGIBILITY planned | TOPP-RA | planned profile | P>0.8 at (planned / TOPP / profile) | duration TOPP / profile |",
             "|---|---|---|---|---|---|---|"]

    def frac(s):
        return "-" if s["confident_fraction"] is None else f"{s['confident_fraction']:.2f}"

    for r in rows:
        a, t, p = r["as_planned"], r["topp"], r["profile"]
        lines.append(f"| {r['case']} | {r['trajectory']} | {a['legibility']:.4f} | {t['legibility']:.4f} | "
                     f"{p['legibility']:.4f} | {frac(a)} / {frac(t)} / {frac(p)} | "
                     f"{t['duration_s']:.2f} / {p['duration_s']:.2f} |")
    with open(os.path.join(args.out, "timing.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return rows


if __name__ == "__main__":
    main()
