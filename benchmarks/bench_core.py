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
  control; the safeguarded figure includes its rejected trials. "Per iteration" is the whole
  solve time (``Result.time_s``; the SDF comes from the cache) over the accepted iterations.
  Through Python with ``defer_checks`` on and off (interleaved), and through the C++ bench
  ``build/bench_chomp_suite`` (the same problems, dumped to a text file) with the solver's stage
  timers (evaluations, steps and A^-1 solves, FCL path checks, prepare, finalise), wall and
  thread-CPU time, also on the whole 32-problem suite at the default tolerances. With
  ``--baseline-bench PATH`` (the same bench built from an earlier commit) before and after run
  interleaved in one process.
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
import shutil
import statistics
import subprocess
import tempfile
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
    out = {"problem": p.name, "load_average_1min_before": os.getloadavg()[0]}
    variants = {"fixed": dict(step_control="fixed"), "safeguarded": dict(step_control="safeguarded"),
                "safeguarded_checks_at_once": dict(step_control="safeguarded", defer_checks=False)}
    times = {v: [] for v in variants}
    info = {}
    for _ in lg.log.progress(range(repeats), desc="core: rounds"):
        for name, opts in variants.items():
            r = lg.chomp(p.robot, p.scene, p.start, p.goal, max_iterations=200, relative_tolerance=0.0,
                         absolute_tolerance=0.0, **opts, **TUNED)
            times[name].append(r.time_s / max(r.iterations, 1))
            info[name] = (r.iterations, r.rejected_steps, r.collision_checks, np.asarray(r.trajectory))
    for name, ts in times.items():
        out[name] = {"us_per_iteration": 1e6 * statistics.median(ts), "iterations": info[name][0],
                     "rejected_steps": info[name][1], "collision_checks": info[name][2]}
    out["deferred_same_trajectory"] = bool(np.array_equal(info["safeguarded"][3],
                                                          info["safeguarded_checks_at_once"][3]))
    out["ratio_safeguarded_over_fixed"] = (out["safeguarded"]["us_per_iteration"]
                                           / out["fixed"]["us_per_iteration"])
    out["load_average_1min_after"] = os.getloadavg()[0]
    return out


def dump_suite(problems, path):
    """The problems in the text format bench_chomp_suite reads (start, goal, primitives)."""
    with open(path, "w") as fh:
        for p in problems:
            fh.write(f"problem {p.name}\n")
            fh.write("start " + " ".join(repr(float(v)) for v in p.start) + "\n")
            fh.write("goal " + " ".join(repr(float(v)) for v in p.goal) + "\n")
            for o in p.scene.objects:
                pose = " ".join(repr(float(v)) for v in np.asarray(o["pose"])[:3, :].ravel())
                if o["type"] == "box":
                    dims = " ".join(repr(float(v)) for v in o["size"])
                elif o["type"] == "cylinder":
                    dims = f"{float(o['radius'])!r} {float(o['length'])!r}"
                elif o["type"] == "sphere":
                    dims = f"{float(o['radius'])!r}"
                else:
                    raise ValueError(f"bench_chomp_suite reads no {o['type']} objects")
                fh.write(f"{o['type']} {o['name']} {dims} {pose}\n")
            fh.write("end\n")


def _run_suite_bench(binary, path, control, repeats, cap, zero_tolerance, name=None):
    args = [binary, path, control, str(repeats), str(cap), "1" if zero_tolerance else "0"] + ([name] if name else [])
    rows = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    return rows[-1], rows[:-1]


def per_iteration_cpp(binary, baseline=None, rounds=3):
    """Per-iteration cost through bench_chomp_suite: the 200-iteration case of per_iteration and
    the 32-problem suite at the default tolerances, per step control; `baseline` (a bench_chomp_suite
    built from an earlier commit) runs interleaved with `binary` when given."""
    problems = lg.scenes.grasp_in_clutter(split="test")
    forced = lg.scenes.grasp_in_clutter(split="test", levels=("high",))[0].name
    cases = {"forced_200": dict(repeats=5, cap=200, zero_tolerance=True, name=forced),
             "suite": dict(repeats=3, cap=1000, zero_tolerance=False)}
    binaries = {"after": binary} | ({"before": baseline} if baseline else {})
    out = {"load_average_1min_before": os.getloadavg()[0], "cpus": os.cpu_count(), "rounds": rounds,
           "uptime": subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "suite.txt")
        dump_suite(problems, path)
        samples = {}
        for _ in lg.log.progress(range(rounds), desc="core: C++ rounds"):
            for case, kw in cases.items():
                for control in ("fixed", "safeguarded"):
                    for which, b in binaries.items():
                        summary, rows = _run_suite_bench(b, path, control, **kw)
                        samples.setdefault((case, control, which), []).append((summary, rows))
        out["instructions"] = _instructions(binaries, path, cases)
    for (case, control, which), runs in samples.items():
        summaries = [r[0] for r in runs]
        mid = sorted(summaries, key=lambda x: x["us_per_iteration"])[len(summaries) // 2]
        out.setdefault(case, {}).setdefault(control, {})[which] = {
            "us_per_iteration": statistics.median(x["us_per_iteration"] for x in summaries),
            "cpu_us_per_iteration": statistics.median(x["cpu_us_per_iteration"] for x in summaries),
            "iterations": mid["iterations"], "rejected": mid["rejected"], "counts": mid["counts"],
            "us_per_iteration_by_stage": mid["us_per_iteration_by_stage"],
            "obstacle_value_and_gradient_us": mid["obstacle_value_and_gradient_us"],
            "results": [(r["problem"], r["status"], r["iterations"], r["final_U"]) for r in runs[0][1]]}
    if baseline:
        for case in cases:
            for control in ("fixed", "safeguarded"):
                a, b = out[case][control]["after"], out[case][control]["before"]
                a["same_results_as_before"] = a["results"] == b["results"]
                a["ratio_after_over_before"] = a["us_per_iteration"] / b["us_per_iteration"]
                a["cpu_ratio_after_over_before"] = a["cpu_us_per_iteration"] / b["cpu_us_per_iteration"]
    out["load_average_1min_after"] = os.getloadavg()[0]
    return out


def _instructions(binaries, path, cases):
    """Instructions executed inside legible::plan per accepted iteration, safeguarded step, counted
    by valgrind's callgrind (one run per binary and case): unlike the timings above this does not
    depend on the machine's load or clock. None without valgrind."""
    if shutil.which("valgrind") is None:
        return None
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for case, kw in cases.items():
            for which, b in binaries.items():
                trace = os.path.join(tmp, f"{case}-{which}.out")
                args = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={trace}", "--toggle-collect=legible::plan*",
                        b, path, "safeguarded", "1", str(kw["cap"]), "1" if kw["zero_tolerance"] else "0"]
                run = subprocess.run(args + ([kw["name"]] if kw.get("name") else []), check=True, capture_output=True,
                                     text=True)
                summary = json.loads(run.stdout)[-1]
                with open(trace) as fh:
                    total = next(int(line.split()[1]) for line in fh if line.startswith("totals:"))
                out.setdefault(case, {})[which] = {"instructions": total, "iterations": summary["iterations"],
                                                   "per_iteration": total / summary["iterations"]}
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


def _stage_line(st):
    return ", ".join(f"{k.replace('_', ' ')} {v:.1f}" for k, v in st.items())


def _per_iteration_markdown(per_it, cpp):
    lines = ["", "## Per-iteration cost, WAM, N = 100", "",
             "Per iteration = whole solve time (`Result.time_s`: prepare, iterations, FCL checks, "
             "finalise; the SDF comes from the cache) / accepted iterations. Target (issue 10): <= 100 us "
             "with the default (safeguarded) step.", "",
             f"### Through Python ({per_it['problem']}, 200 iterations forced by tolerances 0; 1-min load "
             f"{per_it['load_average_1min_before']:.1f} -> {per_it['load_average_1min_after']:.1f} on "
             f"{os.cpu_count()} CPUs)", "",
             "| step | us / iteration (median, wall) | iterations | rejected trials | FCL configurations checked |",
             "|---|---|---|---|---|"]
    for c, label in (("fixed", "fixed"), ("safeguarded", "safeguarded (default: deferred checks)"),
                     ("safeguarded_checks_at_once", "safeguarded, defer_checks=False")):
        x = per_it[c]
        lines.append(f"| {label} | {x['us_per_iteration']:.0f} | {x['iterations']} | {x['rejected_steps']} | "
                     f"{x['collision_checks']} |")
    lines += ["", f"Deferred and immediate checks return the same trajectory: {per_it['deferred_same_trajectory']}."]
    if not cpp:
        return lines + ["", "(build/bench_chomp_suite not built: no C++ break-down.)"]
    lines += ["", f"### Through the C++ bench `build/bench_chomp_suite` ({cpp['rounds']} interleaved rounds; "
              f"`uptime` at the start: {cpp['uptime']}; 1-min load after: {cpp['load_average_1min_after']:.1f})", "",
              "Wall time counts the time the solve waits for a core, which on this loaded machine is much of "
              "it; thread CPU time leaves that out (still inflated by the other jobs sharing the caches). "
              f"'before' is {cpp.get('baseline_label', 'the same bench built from commit 35a808d (stage timers only, no speed change)')}.", "",
              "| case | step | build | us / it (wall) | us / it (CPU) | iterations | rejected | "
              "U_obs value+gradient, every sphere exact / with lower bounds (us) | same results as before |",
              "|---|---|---|---|---|---|---|---|---|"]
    for case, label in (("forced_200", "1 problem, 200 it"), ("suite", "32 problems, defaults")):
        for control in ("fixed", "safeguarded"):
            for which, x in cpp[case][control].items():
                ob = x["obstacle_value_and_gradient_us"]
                ob_text = (f"{ob['every_sphere_exact']:.0f} / {ob['with_lower_bounds']:.0f}"
                           if ob["every_sphere_exact"] >= 0 else "(not in that build)")
                same = x.get("same_results_as_before", "")
                lines.append(f"| {label} | {control} | {which} | {x['us_per_iteration']:.0f} | "
                             f"{x['cpu_us_per_iteration']:.0f} | {x['iterations']} | {x['rejected']} | "
                             f"{ob_text} | {same} |")
    lines += ["", "Break-down of the 'after' runs, us per iteration (wall; stage timers of the solver):", ""]
    for case in ("forced_200", "suite"):
        for control in ("fixed", "safeguarded"):
            x = cpp[case][control]["after"]
            lines.append(f"- {case}, {control}: {_stage_line(x['us_per_iteration_by_stage'])} "
                         f"(evaluations {x['counts']['evaluations']}, path checks "
                         f"{x['counts']['path_checks']})")
    split = [(case, control, cpp[case][control]["after"]["obstacle_value_and_gradient_us"])
             for case in ("forced_200", "suite") for control in ("fixed", "safeguarded")]
    if all("distance_queries" in ob for _, _, ob in split):
        lines += ["", "U_obs value+gradient at the final trajectories (with lower bounds), split (us, median of "
                  "20; the cost's own timers): forward kinematics of the 100 waypoints alone / kinematics, "
                  "sphere placement and the J^T f pass / SDF queries:", ""]
        for case, control, ob in split:
            lines.append(f"- {case}, {control}: {ob['forward_kinematics_alone']:.1f} / "
                         f"{ob['kinematics_placement_and_gradient_pass']:.1f} / {ob['distance_queries']:.1f}")
    lines += ["", "Target <= 100 us per iteration with the safeguarded step (this run, this load):", ""]
    for case, label in (("forced_200", "1 problem, 200 iterations"), ("suite", "32 problems, default tolerances")):
        x = cpp[case]["safeguarded"]["after"]
        met = x["us_per_iteration"] <= 100.0 and x["cpu_us_per_iteration"] <= 100.0
        lines.append(f"- {label}: {x['us_per_iteration']:.0f} us wall, {x['cpu_us_per_iteration']:.0f} us CPU: "
                     f"target {'met' if met else 'not met'}")
    lines += ["", "The iteration loop alone (evaluations, steps and solves, the loop's FCL path checks; not the "
              "once-per-solve prepare and finalise), us per iteration (wall):", ""]
    for case, label in (("forced_200", "1 problem, 200 iterations"), ("suite", "32 problems, default tolerances")):
        st = cpp[case]["safeguarded"]["after"]["us_per_iteration_by_stage"]
        loop = sum(v for k, v in st.items() if k not in ("prepare", "finalise"))
        lines.append(f"- {label}: {loop:.0f} us (prepare and finalise add {st['prepare'] + st['finalise']:.0f})")
    ins = cpp.get("instructions")
    if ins:
        lines += ["", "Instructions inside `plan()` per accepted iteration, safeguarded step (valgrind callgrind, one "
                  "run each; independent of load and clock):", ""]
        for case, label in (("forced_200", "1 problem, 200 iterations"), ("suite", "32 problems, default tolerances")):
            row = ins[case]
            text = ", ".join(f"{w} {row[w]['per_iteration'] / 1e6:.2f} M ({row[w]['iterations']} iterations)" for w in row)
            if "before" in row:
                text += f"; after / before = {row['after']['per_iteration'] / row['before']['per_iteration']:.2f}"
            lines.append(f"- {label}: {text}")
    lines.append("")
    for case in ("forced_200", "suite"):
        x = cpp[case]["safeguarded"]["after"]
        if "ratio_after_over_before" in x:
            lines.append(f"- {case}, safeguarded: after / before = {x['ratio_after_over_before']:.2f} (wall), "
                         f"{x['cpu_ratio_after_over_before']:.2f} (CPU)")
    return lines


def _markdown(step_rows, step_summary, per_it, mrows, thr, pose_rows=(), cpp=None):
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
    lines += _per_iteration_markdown(per_it, cpp)
    lines += ["", "## Two solves in two threads vs in a row (WAM, high clutter, N = 100, 200 iterations)", "",
              f"Median wall time: in a row {thr['serial_s']:.3f} s, two threads {thr['two_threads_s']:.3f} s, "
              f"ratio {thr['ratio_two_threads_over_serial']:.2f}, at a 1-minute load average of "
              f"{thr['load_average_1min']:.1f} on {thr['cpus']} CPUs"
              + (": a ratio near 1 under such load says nothing about parallelism; rerun on an idle machine."
                 if thr["ratio_two_threads_over_serial"] >= 0.75 else
                 " (the solves release the GIL; 0.5 would be perfect scaling on two cores)."), "",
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


def _write(out, summary):
    with open(os.path.join(out, "core.json"), "w") as fh:
        json.dump(summary, fh, indent=2)
    sc = summary["step_control"]
    with open(os.path.join(out, "core.md"), "w") as fh:
        fh.write(_markdown(sc["problems"], sc["summary"], summary["per_iteration"], summary["matrix"],
                           summary["threads"], summary.get("pose_goals", ()), summary["per_iteration_cpp"]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    ap.add_argument("--full", action="store_true", help="(same as the default)")
    ap.add_argument("--bench-binary", default=os.path.join(HERE, "..", "build", "bench_chomp_suite"),
                    help="the C++ per-iteration bench (skipped when missing)")
    ap.add_argument("--baseline-bench", default=None,
                    help="bench_chomp_suite built from an earlier commit, run interleaved as 'before'")
    ap.add_argument("--baseline-label", default=None,
                    help="what the --baseline-bench binary is, for the table")
    ap.add_argument("--per-iteration-cpp-only", action="store_true",
                    help="rerun only the C++ per-iteration section, keeping the rest of core.json")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    if args.per_iteration_cpp_only:
        with open(os.path.join(args.out, "core.json")) as fh:
            summary = json.load(fh)
        summary["per_iteration_cpp"] = per_iteration_cpp(args.bench_binary, args.baseline_bench,
                                                         1 if args.quick else 3)
        if args.baseline_label:
            summary["per_iteration_cpp"]["baseline_label"] = args.baseline_label
        _write(args.out, summary)
        return summary
    step_rows, step_summary = step_control()
    pose_rows = pose_goals()
    per_it = per_iteration(2 if args.quick else 5)
    cpp = (per_iteration_cpp(args.bench_binary, args.baseline_bench, 1 if args.quick else 3)
           if os.path.exists(args.bench_binary) else None)
    thr = threads(2 if args.quick else 5)
    mrows = matrix()
    summary = {"step_control": {"summary": step_summary, "problems": step_rows}, "per_iteration": per_it,
               "per_iteration_cpp": cpp, "threads": thr, "matrix": mrows, "pose_goals": pose_rows}
    if cpp is not None and args.baseline_label:
        cpp["baseline_label"] = args.baseline_label
    _write(args.out, summary)
    print(json.dumps({"step_control": step_summary, "per_iteration": per_it, "threads": thr}, indent=2))
    return summary


if __name__ == "__main__":
    main()
