"""Robot kinematics benchmark: the WAM's FK, Jacobians, body spheres and IK through the Python
bindings, beside the C++ micro-benchmark ``bench_robot`` (FK + all body-point Jacobians) when
its executable is found. Medians over interleaved repetitions; writes robot.json and robot.md.

    python benchmarks/bench_robot.py [--out DIR] [--quick] [--cpp-bench PATH]
"""

import argparse
import glob
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np

import legible as lg

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def _find_cpp_bench(explicit):
    if explicit:
        return explicit
    if os.environ.get("LEGIBLE_BENCH_ROBOT"):
        return os.environ["LEGIBLE_BENCH_ROBOT"]
    found = sorted(glob.glob(os.path.join(ROOT, "build", "**", "bench_robot"), recursive=True),
                   key=os.path.getmtime)
    return found[-1] if found else None


def _run_cpp(path, quick):
    if not path or not os.access(path, os.X_OK):
        return None
    out = subprocess.run([path] + (["--quick"] if quick else []), check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def main(argv=None):
    """Runs the benchmark and writes ``robot.json`` and ``robot.md`` to ``--out``."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--quick", action="store_true", help="fewer repetitions (smoke run)")
    parser.add_argument("--full", action="store_true", help="accepted for run_all.py; same as default")
    parser.add_argument("--cpp-bench", default=None, help="path of the bench_robot executable")
    args = parser.parse_args(argv)

    from legible import robots

    wam = robots.wam7()
    rng = np.random.default_rng(0)
    lo, hi = wam.joint_limits
    qs = rng.uniform(lo, hi, size=(64, wam.dof))
    targets = [wam.fk(q) for q in rng.uniform(lo, hi, size=(20 if args.quick else 100, wam.dof))]
    rounds, reps = (15, 50) if args.quick else (60, 200)

    calls = {
        "fk (tip pose)": lambda q: wam.fk(q),
        "link_poses (all links)": lambda q: wam.link_poses(q),
        "jacobian (tip, 6 x dof)": lambda q: wam.jacobian(q),
        "body_spheres(q)": lambda q: wam.body_spheres(q),
    }
    times = {name: [] for name in calls}
    for _ in lg.log.progress(range(rounds), desc="robot: rounds"):  # interleaved: every call sees the same machine load
        for name, call in calls.items():
            start = time.perf_counter()
            for r in range(reps):
                call(qs[r % len(qs)])
            times[name].append((time.perf_counter() - start) / reps * 1e6)
    ik_us, ik_ok = [], 0
    for k, target in enumerate(targets):
        start = time.perf_counter()
        res = wam.ik(target, seed=k)
        ik_us.append((time.perf_counter() - start) * 1e6)
        ik_ok += bool(res.success)

    cpp = _run_cpp(_find_cpp_bench(args.cpp_bench), args.quick)
    result = {
        "robot": "wam7",
        "body_spheres": int(wam.body_spheres().shape[0]),
        "python_median_us": {name: statistics.median(v) for name, v in times.items()},
        "python_ik_median_us": statistics.median(ik_us),
        "python_ik_success_rate": ik_ok / len(targets),
        "cpp": cpp,
    }
    if cpp:
        result["ratio_python_fk_over_cpp_fk"] = result["python_median_us"]["fk (tip pose)"] / cpp["fk_all_links_us"]

    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "robot.json"), "w") as f:
        json.dump(result, f, indent=2)
    lines = ["# Robot kinematics (WAM, 7 DOF)", "",
             f"Medians on this machine; {rounds} interleaved rounds of {reps} calls (Python), "
             f"{len(targets)} IK targets (FK of random configurations, 20 restarts).", "",
             "| what | median (µs) |", "|---|---|"]
    if cpp:
        lines += [f"| C++ FK, all {cpp['links']} links | {cpp['fk_all_links_us']:.3f} |",
                  f"| C++ FK + all {cpp['body_spheres']} body-point Jacobians | {cpp['fk_and_all_body_point_jacobians_us']:.3f} |",
                  f"| C++ IK (success {cpp['ik_success_rate']:.0%}) | {cpp['ik_median_us']:.1f} |"]
    for name, value in result["python_median_us"].items():
        lines.append(f"| Python {name} | {value:.2f} |")
    lines.append(f"| Python ik (success {result['python_ik_success_rate']:.0%}) | {result['python_ik_median_us']:.1f} |")
    if cpp:
        lines += ["", f"Python fk call / C++ FK of all links: {result['ratio_python_fk_over_cpp_fk']:.1f}x "
                      "(the binding's conversion overhead)."]
    else:
        lines += ["", "C++ bench_robot not found (build it, or pass --cpp-bench PATH)."]
    with open(os.path.join(args.out, "robot.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
