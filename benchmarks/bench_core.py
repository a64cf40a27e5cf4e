"""Planning-core benchmarks (issue 10): CHOMP step control, per-iteration cost, property matrix.

Cases (one process; the compared variants run interleaved problem by problem):
- ``step_control``: the 32 grasp-in-clutter test problems (WAM, N = 100, the tuned eta = 5,
  alpha = 20), the thesis's fixed step vs the safeguarded step, both capped at 1000 iterations:
  status, iterations, time, final U, and how many accepted iterates raised U.
- ``pose_goals``: the same two step controls with a tip pose (4x4) as the goal, a curved
  constraint the projected step meets only to first order: the 8 low-clutter grasp test problems
  (WAM, N = 40) and, when the MotionBenchMaker data is present (``LEGIBLE_MBM_DIR``), problems 1
  and 2 of the 7 Panda scenarios (N = 100); cap 500 iterations.
- ``per_iteration``: microseconds per CHOMP iteration for the WAM at N = 100 on a high-clutter
  problem (tolerances 0, so every solve runs its 200 iterations; median of repeats), per step
  control; the safeguarded figure includes its rejected trials.
- ``threads``: two CHOMP solves (WAM, high clutter, N = 100) in two Python threads vs one after
  the other (the solves release the GIL); median wall-time ratio over repeats.
- ``matrix``: the property matrix of tests/python/test_property_matrix.py (4 robots x 3 observer
  spaces x 4 weights x 3 beta / C_pred), legibility gain over the predictable trajectory,
  C / beta, status and time per legible solve.

Writes ``<out>/core.json`` and ``<out>/core.md``. The machine is shared with other jobs: quote
the ratios, not the seconds.
"""

import argparse
import importlib.util
import json
import os
import statistics
import time

import numpy as np

import legible as lg

HERE = os.path.dirname(os.path.abspath(__file__))
TUNED = dict(eta=5.0, obstacle_weight=20.0, n_waypoints=100)


def step_control(max_iterations=1000):
    rows = []
    for p in lg.log.progress(lg.scenes.grasp_in_clutter(split="test"), desc="core: grasp problems"):
        row = {"problem": p.name}
        for control in ("fixed", "safeguarded"):
            t0 = time.perf_counter()
            r = lg.chomp(p.robot, p.scene, p.start, p.goal, step_control=control,
                         max_iterations=max_iterations, **TUNED)
            dt = time.perf_counter() - t0
            u = r.cost_history["total"]
            row[control] = {"status": r.status, "success": bool(r.success), "iterations": r.iterations,
                            "time_s": dt, "final_U": float(u[-1]), "U_increases": int(np.sum(np.diff(u) > 0)),
                            "rejected_steps": r.rejected_steps, "stationarity": r.stationarity}
        rows.append(row)
    summary = {}
    for control in ("fixed", "safeguarded"):
        cs = [r[control] for r in rows]
        summary[control] = {
            "converged": sum(c["status"] == "converged" for c in cs),
            "success": sum(c["success"] for c in cs),
            "median_iterations": statistics.median(c["iterations"] for c in cs),
            "total_time_s": sum(c["time_s"] for c in cs),
            "sum_final_U": sum(c["final_U"] for c in cs),
            "problems_with_U_increase": sum(c["U_increases"] > 0 for c in cs),
        }
    summary["time_ratio_safeguarded_over_fixed"] = (summary["safeguarded"]["total_time_s"]
                                                   / summary["fixed"]["total_time_s"])
    return rows, summary


MBM_SCENARIOS = ("bookshelf_small", "bookshelf_tall", "bookshelf_thin", "box", "cage", "table_pick",
                 "table_under_pick")


def pose_goals(max_iterations=500):
    cases = [(p.name, p, 40) for p in lg.scenes.grasp_in_clutter(split="test", levels=("low",))[:8]]
    for scenario in lg.log.progress(MBM_SCENARIOS, desc="core: MBM scenarios"):
        for index in (1, 2):
            try:
                p = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=index)
            except lg.FileError:
                continue
            cases.append((f"mbm-panda-{scenario}-{index}", p, 100))
    rows = []
    for name, p, n in cases:
        target = p.robot.fk(p.goal)
        row = {"problem": name}
        for control in ("fixed", "safeguarded"):
            r = lg.chomp(p.robot, p.scene, p.start, target, n_waypoints=n,
                         options=dict(step_control=control, max_iterations=max_iterations))
            u = r.cost_history["total"]
            row[control] = {"status": r.status, "success": bool(r.success), "iterations": r.iterations,
                            "rejected_steps": r.rejected_steps, "U_increases": int(np.sum(np.diff(u) > 0))}
        rows.append(row)
    return rows


def per_iteration(repeats=5):
    p = lg.scenes.grasp_in_clutter(split="test", levels=("high",))[0]
    out = {"problem": p.name}
    times = {"fixed": [], "safeguarded": []}
    iters = {}
    for _ in lg.log.progress(range(repeats), desc="core: rounds"):
        for control in times:
            r = lg.chomp(p.robot, p.scene, p.start, p.goal, step_control=control, max_iterations=200,
                         relative_tolerance=0.0, absolute_tolerance=0.0, **TUNED)
            times[control].append(r.time_s / max(r.iterations, 1))
            iters[control] = (r.iterations, r.rejected_steps)
    for control, ts in times.items():
        out[control] = {"us_per_iteration": 1e6 * statistics.median(ts), "iterations": iters[control][0],
                        "rejected_steps": iters[control][1]}
    out["ratio_safeguarded_over_fixed"] = (out["safeguarded"]["us_per_iteration"]
                                           / out["fixed"]["us_per_iteration"])
    return out


def threads(repeats=5):
    from concurrent.futures import ThreadPoolExecutor
    problems = lg.scenes.grasp_in_clutter(split="test", levels=("high",))[:2]
    solve = [lambda p=p: lg.chomp(p.robot, p.scene, p.start, p.goal, max_iterations=200,
                                  relative_tolerance=0.0, absolute_tolerance=0.0, **TUNED) for p in problems]
    serial, parallel = [], []
    with ThreadPoolExecutor(max_workers=2) as pool:
        for _ in range(repeats):
            t0 = time.perf_counter()
            for f in solve:
                f()
            serial.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            list(pool.map(lambda f: f(), solve))
            parallel.append(time.perf_counter() - t0)
    return {"load_average_1min": os.getloadavg()[0], "cpus": os.cpu_count(),
            "serial_s": statistics.median(serial), "two_threads_s": statistics.median(parallel),
            "ratio_two_threads_over_serial": statistics.median(parallel) / statistics.median(serial)}


def matrix():
    spec = importlib.util.spec_from_file_location(
        "property_matrix", os.path.join(HERE, "..", "tests", "python", "test_property_matrix.py"))
    pm = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pm)
    rows = []
    for robot_name, space, w in lg.log.progress(pm.CASES, desc="core: cases"):
        robot, start, goals, obs, _ = pm.make_case(robot_name, space, w)
        pred = lg.plan_predictable(robot, start, goals, 0, observer=obs, n_waypoints=pm.N)
        c_pred, leg_pred = obs.cost(pred.trajectory), obs.legibility(pred.trajectory, 0)
        for factor in pm.BETAS:
            beta = factor * c_pred
            t0 = time.perf_counter()
            r = lg.plan_legible(robot, start, goals, 0, trust_region=beta, observer=obs, n_waypoints=pm.N,
                                initial=pred.trajectory, options=dict(eta=1.0, max_iterations=40))
            dt = time.perf_counter() - t0
            rows.append({"robot": robot_name, "space": space, "weight": w, "beta_factor": factor,
                         "legibility_predictable": leg_pred, "legibility": obs.legibility(r.trajectory, 0),
                         "gain": obs.legibility(r.trajectory, 0) - leg_pred,
                         "C_over_beta": obs.cost(r.trajectory) / beta, "status": r.status,
                         "iterations": r.iterations, "time_ms": 1e3 * dt})
    return rows


def _pose_markdown(rows):
    lines = ["", "## CHOMP step control with pose goals (cap 500 iterations)", "",
             "| problem | fixed: status, success, it, U rose | safeguarded: status, success, it, rejected |",
             "|---|---|---|"]
    for r in rows:
        f, s = r["fixed"], r["safeguarded"]
        lines.append(f"| {r['problem']} | {f['status']}, {f['success']}, {f['iterations']}, {f['U_increases']} | "
                     f"{s['status']}, {s['success']}, {s['iterations']}, {s['rejected_steps']} |")
    for c in ("fixed", "safeguarded"):
        cs = [r[c] for r in rows]
        lines.append("")
        lines.append(f"{c}: converged {sum(x['status'] == 'converged' for x in cs)}/{len(cs)}, success "
                     f"{sum(x['success'] for x in cs)}/{len(cs)}, median iterations "
                     f"{statistics.median(x['iterations'] for x in cs):.0f}, problems where U rose "
                     f"{sum(x['U_increases'] > 0 for x in cs)}.")
    return lines


def _markdown(step_rows, step_summary, per_it, mrows, thr, pose_rows=()):
    lines = ["# Planning core (issue 10)", "",
             "Machine shared with other jobs while this ran: compare ratios, not seconds.",
             "Command: `PYTHONPATH=python:build/python python3 benchmarks/bench_core.py`.", "",
             "## CHOMP step control on the 32 grasp-in-clutter test problems",
             "WAM, N = 100, eta = 5, alpha = 20, cap 1000 iterations; 'converged' = stationarity "
             "residual ||A^-1 grad U||_A <= 1e-2 of its initial value.", "",
             "| step | converged | success | median iterations | total time (s) | sum of final U | problems where U rose |",
             "|---|---|---|---|---|---|---|"]
    for c in ("fixed", "safeguarded"):
        s = step_summary[c]
        lines.append(f"| {c} | {s['converged']}/32 | {s['success']}/32 | {s['median_iterations']:.0f} | "
                     f"{s['total_time_s']:.2f} | {s['sum_final_U']:.3f} | {s['problems_with_U_increase']} |")
    lines += ["", f"Time ratio safeguarded / fixed over the suite: "
                  f"{step_summary['time_ratio_safeguarded_over_fixed']:.2f}.", "",
              "| problem | fixed: status, it, U | safeguarded: status, it, rejected, U |", "|---|---|---|"]
    for r in step_rows:
        f, s = r["fixed"], r["safeguarded"]
        lines.append(f"| {r['problem']} | {f['status']}, {f['iterations']}, {f['final_U']:.4f} | "
                     f"{s['status']}, {s['iterations']}, {s['rejected_steps']}, {s['final_U']:.4f} |")
    if pose_rows:
        lines += _pose_markdown(pose_rows)
    lines += ["", "## Per-iteration cost, WAM, N = 100 (" + per_it["problem"] + ")", "",
              "| step | us / accepted iteration (median) | iterations | rejected trials |", "|---|---|---|---|"]
    for c in ("fixed", "safeguarded"):
        lines.append(f"| {c} | {per_it[c]['us_per_iteration']:.0f} | {per_it[c]['iterations']} | "
                     f"{per_it[c]['rejected_steps']} |")
    lines += ["", f"Ratio safeguarded / fixed: {per_it['ratio_safeguarded_over_fixed']:.2f} (tolerances 0 "
              "force 200 iterations, most of them past convergence, where the SDF's gradient kinks make "
              "the safeguard backtrack; time_s includes the FCL checks).", "",
              "## Two solves in two threads vs in a row (WAM, high clutter, N = 100, 200 iterations)", "",
              f"Median wall time: in a row {thr['serial_s']:.3f} s, two threads {thr['two_threads_s']:.3f} s, "
              f"ratio {thr['ratio_two_threads_over_serial']:.2f}, at a 1-minute load average of "
              f"{thr['load_average_1min']:.1f} on {thr['cpus']} CPUs: a ratio near 1 under such load says "
              "nothing about parallelism; rerun on an idle machine.", "",
              "## Property matrix: legible solves (N = 15, eta 1, cap 40 iterations)", "",
              "| robot | space | w | beta/C_pred | LEG pred | LEG result | gain | C/beta | status | it | ms |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in mrows:
        lines.append(f"| {r['robot']} | {r['space']} | {r['weight']:g} | {r['beta_factor']:g} | "
                     f"{r['legibility_predictable']:.4f} | {r['legibility']:.4f} | {r['gain']:+.4f} | "
                     f"{r['C_over_beta']:.6f} | {r['status']} | {r['iterations']} | {r['time_ms']:.1f} |")
    st = {}
    for r in mrows:
        st[r["status"]] = st.get(r["status"], 0) + 1
    lines += ["", f"{len(mrows)} cases; statuses: " + ", ".join(f"{k} {v}" for k, v in sorted(st.items()))
              + f"; max C/beta {max(r['C_over_beta'] for r in mrows):.9f}; "
              f"min gain {min(r['gain'] for r in mrows):+.2e}; median time "
              f"{statistics.median(r['time_ms'] for r in mrows):.1f} ms.", ""]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    ap.add_argument("--full", action="store_true", help="(same as the default)")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    step_rows, step_summary = step_control()
    pose_rows = pose_goals()
    per_it = per_iteration(2 if args.quick else 5)
    thr = threads(2 if args.quick else 5)
    mrows = matrix()
    summary = {"step_control": {"summary": step_summary, "problems": step_rows}, "per_iteration": per_it,
               "threads": thr, "matrix": mrows, "pose_goals": pose_rows}
    with open(os.path.join(args.out, "core.json"), "w") as fh:
        json.dump(summary, fh, indent=2)
    with open(os.path.join(args.out, "core.md"), "w") as fh:
        fh.write(_markdown(step_rows, step_summary, per_it, mrows, thr, pose_rows))
    print(json.dumps({"step_control": step_summary, "per_iteration": per_it, "threads": thr}, indent=2))
    return summary


if __name__ == "__main__":
    main()
