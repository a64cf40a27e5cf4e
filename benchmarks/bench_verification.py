"""The final FCL verification of a CHOMP result on MotionBenchMaker's Panda with meshes (issue 11:
"verification of a CHOMP result on the Panda with meshes ... goal <= 20 ms with exact FCL meshes
on the final check").

CHOMP (``lg.chomp``, default options, ``--waypoints`` rows, ``--budget`` s) runs on MBM problems
of every scenario with the mesh URDF (``spherized=False``: FCL BVHs of the Panda's collision
meshes, the MBM scene's boxes and cylinders). For each result trajectory the verification CHOMP
ends with is timed both ways, interleaved in one process (the order alternates per problem):

- before (round 1): the checker is built from scratch (every checker built the robot's BVHs),
  ``check_path`` at CHOMP's ``collision_check_resolution`` (with its covering-sphere pre-pass,
  FCL's narrow phase on every pair whose boxes overlap: ``pair_spheres=False``), and the
  clearance as one FCL ``distance`` query per waypoint (the minimum over them);
- after: the checker for a robot whose geometry is already cached (any earlier checker of the
  same RobotModel, e.g. the solve's own), ``path_distance`` (branch and bound on sphere bounds,
  FCL only where a bound could beat the best so far), then ``check_path`` with the per-pair
  sphere pre-tests, reusing the clearance's per-(waypoint, pair) bounds when the clearance is
  positive (a pair whose bound less its motion since the waypoint stays positive is apart).

The clearances must be equal (bit for bit, asserted); "cold" builds use a fresh RobotModel of
the same URDF so that nothing is cached. Medians over the problems, with the machine's load
average (2 cores shared with other jobs: read the ratios, which are measured in one
interleaved run, rather than the seconds).

    python benchmarks/bench_verification.py [--per-scenario 3] [--waypoints 100] [--budget 2]

Writes verification.json and verification.md to --out (default benchmarks/results); needs
``make bench-data`` (or ``$LEGIBLE_MBM_DIR``).
"""

import argparse
import json
import os
import platform
import statistics
import time

import numpy as np

import legible as lg
from legible import motion_bench_maker as mbm

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIOS = ["bookshelf_small", "bookshelf_tall", "bookshelf_thin", "box", "cage", "table_pick",
             "table_under_pick"]
GOAL_S = 0.020


def fresh_mesh_panda(group):
    """A new RobotModel of the mesh Panda (not the lru-cached one): its FCL geometry is not cached."""
    folder = os.path.join(mbm.motion_bench_maker_dir(), "panda")
    return lg.Robot.from_urdf(os.path.join(folder, "panda.urdf"), srdf=os.path.join(folder, "panda.srdf"),
                              group=group, package_dirs=[folder])


def timed(f):
    t0 = time.perf_counter()
    out = f()
    return time.perf_counter() - t0, out


def verify_before(p, trajectory, resolution):
    robot = fresh_mesh_panda(p.features["group"])
    build, checker = timed(lambda: lg.CollisionChecker(robot, p.scene, pair_spheres=False))
    check, report = timed(lambda: checker.check_path(trajectory, resolution))
    clear, clearance = timed(lambda: min(checker.distance(q) for q in trajectory))
    return {"build_s": build, "check_path_s": check, "clearance_s": clear, "clearance": clearance,
            "collision_free": bool(report["collision_free"]), "fcl_queries": len(trajectory)}


def verify_after(p, trajectory, resolution):
    build, checker = timed(lambda: lg.CollisionChecker(p.robot, p.scene))
    clear, r = timed(lambda: checker.path_distance(trajectory))
    check, report = timed(lambda: checker.check_path(trajectory, resolution))
    plain = lg.CollisionChecker(p.robot, p.scene)  # the same check without the clearance's bounds
    if plain.check_path(trajectory, resolution) != report:
        raise AssertionError(f"{p.name}: check_path after path_distance differs from check_path alone")
    return {"build_s": build, "check_path_s": check, "clearance_s": clear, "clearance": r["distance"],
            "collision_free": bool(report["collision_free"]), "fcl_queries": r["exact_pairs"],
            "pairs": r["pairs"]}


def median(rows, key):
    return statistics.median(r[key] for r in rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--per-scenario", type=int, default=3)
    ap.add_argument("--waypoints", type=int, default=100)
    ap.add_argument("--budget", type=float, default=2.0, help="CHOMP time limit (s)")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    args = ap.parse_args()

    resolution = lg.ChompOptions().collision_check_resolution
    load_before = os.getloadavg()
    rows = []
    indices = [int(round(x)) for x in np.linspace(1, 100, args.per_scenario + 2)[1:-1]]
    for k, (scenario, index) in enumerate((s, i) for s in SCENARIOS for i in indices):
        p = mbm.motion_bench_maker("panda", scenario, index, spherized=False)
        solve_s, result = timed(lambda: lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=args.waypoints,
                                                 time_limit_s=args.budget))
        trajectory = np.asarray(result.trajectory)
        runs = {}
        order = ("before", "after") if k % 2 == 0 else ("after", "before")
        for name in order:
            runs[name] = (verify_before if name == "before" else verify_after)(p, trajectory, resolution)
        b, a = runs["before"], runs["after"]
        if a["clearance"] != b["clearance"] or a["collision_free"] != b["collision_free"]:
            raise AssertionError(f"{p.name}: after {a} differs from before {b}")
        if result.min_clearance != a["clearance"]:
            raise AssertionError(f"{p.name}: CHOMP reported {result.min_clearance}, FCL gives {a['clearance']}")
        row = {"problem": p.name, "scenario": scenario, "index": index, "chomp_status": str(result.status),
               "chomp_success": bool(result.success), "chomp_s": solve_s, "min_clearance": a["clearance"],
               "collision_free": a["collision_free"], "before": b, "after": a}
        for name in ("before", "after"):
            r = runs[name]
            r["verify_s"] = r["check_path_s"] + r["clearance_s"]
            r["total_s"] = r["verify_s"] + r["build_s"]
        rows.append(row)
        print(f"{p.name}: clearance {a['clearance']:+.4f} m, verify before {1e3 * b['verify_s']:.1f} ms "
              f"(+ build {1e3 * b['build_s']:.1f}), after {1e3 * a['verify_s']:.1f} ms (+ build "
              f"{1e3 * a['build_s']:.2f}), FCL pair queries {a['fcl_queries']} of {a['pairs']}", flush=True)
    load_after = os.getloadavg()

    def side(name):
        sub = [r[name] for r in rows]
        return {key: median(sub, key) for key in ("build_s", "check_path_s", "clearance_s", "verify_s", "total_s",
                                                   "fcl_queries")}

    summary = {"before": side("before"), "after": side("after")}
    ratios = {key: statistics.median(r["before"][key] / r["after"][key] for r in rows)
              for key in ("build_s", "check_path_s", "clearance_s", "verify_s", "total_s")}
    within_goal = sum(r["after"]["total_s"] <= GOAL_S for r in rows)
    free = [r for r in rows if r["collision_free"]]
    free_after = statistics.median(r["after"]["total_s"] for r in free) if free else float("nan")
    free_before = statistics.median(r["before"]["total_s"] for r in free) if free else float("nan")
    free_within = sum(r["after"]["total_s"] <= GOAL_S for r in free)
    met = summary["after"]["total_s"] <= GOAL_S and free_after <= GOAL_S
    out = {"problems": len(rows), "waypoints": args.waypoints, "resolution": resolution, "budget_s": args.budget,
           "load_average_1_5_15": {"start": load_before, "end": load_after}, "cpus": os.cpu_count(),
           "machine": platform.processor() or platform.machine(), "summary": summary,
           "median_ratio_before_over_after": ratios, "after_total_within_20ms": within_goal,
           "penetrating_results": sum(r["min_clearance"] < 0 for r in rows),
           "goal_median_total_within_20ms_met": bool(met),
           "collision_free_results": {"count": len(free), "median_after_total_s": free_after,
                                      "median_before_total_s": free_before, "after_total_within_20ms": free_within},
           "rows": rows}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "verification.json"), "w") as f:
        json.dump(out, f, indent=1)

    ms = lambda s: f"{1e3 * s:.2f}"
    lines = [
        "# Verifying a CHOMP result on the MBM Panda with meshes",
        "",
        "`python benchmarks/bench_verification.py` (issue 11). "
        f"{len(rows)} CHOMP results (`lg.chomp`, default options, {args.waypoints} waypoints, {args.budget:g} s budget) on "
        f"MotionBenchMaker Panda problems ({args.per_scenario} per scenario, indices {indices}) with the mesh URDF "
        "(`spherized=False`); for each, the final verification timed both ways in one interleaved run. "
        f"Check resolution {resolution} rad (CHOMP's `collision_check_resolution`).",
        "",
        f"Machine: {os.cpu_count()} cores shared with other jobs, load average "
        f"{load_before[0]:.1f} at the start and {load_after[0]:.1f} at the end: the seconds are pessimistic, the "
        "ratios (same run, interleaved) are the figures to read.",
        "",
        "| median per result | before | after | before / after (median of ratios) |",
        "|---|---|---|---|",
        f"| checker build (ms) | {ms(summary['before']['build_s'])} | {ms(summary['after']['build_s'])} | "
        f"{ratios['build_s']:.0f}x |",
        f"| `check_path` (ms) | {ms(summary['before']['check_path_s'])} | {ms(summary['after']['check_path_s'])} | "
        f"{ratios['check_path_s']:.1f}x |",
        f"| clearance (ms) | {ms(summary['before']['clearance_s'])} | {ms(summary['after']['clearance_s'])} | "
        f"{ratios['clearance_s']:.1f}x |",
        f"| FCL queries for the clearance | {summary['before']['fcl_queries']:.0f} waypoints | "
        f"{summary['after']['fcl_queries']:.0f} pairs | |",
        f"| verification = check_path + clearance (ms) | {ms(summary['before']['verify_s'])} | "
        f"{ms(summary['after']['verify_s'])} | {ratios['verify_s']:.1f}x |",
        f"| build + verification (ms) | {ms(summary['before']['total_s'])} | {ms(summary['after']['total_s'])} | "
        f"{ratios['total_s']:.1f}x |",
        "",
        f"Goal (issue 11: median build + verification <= 20 ms, also on the collision-free results): "
        f"**{'met' if met else 'not met'}** in this run (median {ms(summary['after']['total_s'])} ms over all "
        f"{len(rows)} results, {ms(free_after)} ms over the {len(free)} collision-free ones, at load "
        f"{load_before[0]:.1f}-{load_after[0]:.1f} on 2 cores).",
        "",
        f"After: build + verification within 20 ms on {within_goal} of {len(rows)} results. The clearance is the "
        "same value bit for bit both ways (asserted, and equal to the solver's `min_clearance`); "
        f"{out['penetrating_results']} of the results penetrate (negative clearance; there, once a penetration "
        "is found, a pair without a positive bound is measured only if FCL's boolean query finds it colliding). "
        f"Collision-free results only ({len(free)}): median build + verification {ms(free_after)} ms after, "
        f"{ms(free_before)} ms before; within 20 ms on {free_within} of them.",
        "",
        "Before: every checker built the robot's BVHs (a fresh RobotModel here), `check_path` sent every pair "
        "whose boxes overlap to FCL once the whole-robot covering spheres failed (they failed on all 297 samples of "
        "each of the two paths probed, bookshelf_thin-0075 and box-0026), and the clearance was one full FCL "
        "distance query per waypoint. After: the robot's FCL geometry is built once per RobotModel and shared "
        "(CollisionModel), `check_path` first tests each such pair's covering and triangle spheres (FCL only where "
        "they touch), and the clearance is `path_distance`: each (waypoint, pair) gets a lower bound (box gap, "
        "then the capsule of covering spheres of the link's mesh, then spheres of at most 1.5 cm over its triangles), "
        "and FCL measures pairs in increasing order of bound, each query starting from the best value so far, until "
        "no bound left can beat the best measured value. Most of the remaining queries are self pairs: probed on "
        "bookshelf_small-0050 and box-0050, the scene pairs alone need 7-8 FCL queries (1-2 ms) and the self pairs "
        "100-165; on box-0050 the closest self pair at every waypoint is panda_link5 - panda_link7, 2.13-2.2 cm "
        "apart along the whole path, so nearly every waypoint lies within a bound's slack of the minimum. "
        "`check_path` runs after `path_distance` and, when the clearance is positive, reuses its bounds on the "
        "same trajectory (bit-equal rows): every (waypoint, pair) ends the branch and bound with a lower bound of "
        "its distance (measured, or the bound that pruned it), a pair's distance at a sample of an adjacent segment "
        "is at least that bound less the motion of its objects' containing balls since the waypoint, and a pair "
        "whose remainder stays above 1e-5 m is skipped; the other pairs get the box, sphere and FCL tests as "
        "before. The benchmark asserts the report equals that of a checker that never measured the clearance "
        "(same samples, same verdict); penetrating results (clearance <= 0) reuse nothing.",
        "",
        "| problem | CHOMP | clearance (m) | before: build / check / clearance (ms) | after: build / check / clearance (ms) | FCL pair queries after |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        b, a = r["before"], r["after"]
        lines.append(f"| {r['problem']} | {r['chomp_status']} | {r['min_clearance']:+.4f} | "
                     f"{ms(b['build_s'])} / {ms(b['check_path_s'])} / {ms(b['clearance_s'])} | "
                     f"{ms(a['build_s'])} / {ms(a['check_path_s'])} / {ms(a['clearance_s'])} | "
                     f"{a['fcl_queries']} of {a['pairs']} |")
    with open(os.path.join(args.out, "verification.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines[:16]))


if __name__ == "__main__":
    main()
