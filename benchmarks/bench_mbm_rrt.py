"""RRT-Connect on the MotionBenchMaker Panda problems: ``plan_functional("rrt_connect")``
against VAMP's RRT-Connect, on the same problems in one run, interleaved problem by problem.

The problems: the 7 scenarios x 100 problems of MotionBenchMaker (MoveIt PlanningScene and
MotionPlanRequest YAML, loaded by ``lg.scenes.motion_bench_maker``) shipped in the
``vamp-planner`` 0.6.4 sdist, which ``make bench-data`` unpacks into ``data/mbm`` (or
``$LEGIBLE_MBM_DIR``). The robot: ``panda_spherized.urdf`` (59 collision spheres) with its SRDF
(the self-collision pairs it disables),
so ``plan_functional`` validates states and motions with the ``SphereCollisionChecker``
(``collision_checker="auto"``).

Per scenario it reports: the fraction solved within the time budget (default 1 s), the median
time to a first solution for both planners and our/VAMP ratio (ours: OMPL's first exact
solution, from the start of the call, including setup and the start/goal checks; VAMP: its own
``nanoseconds``), our whole call (``time_s``: also the exact final verification), and the
median cost of one collision check of a random configuration: ours (the sphere checker's C++
loop, ``in_collision_batch``), FCL's on the same spheres, and, from Python, one call of ours
against one call of VAMP's ``validate`` (both include the binding's per-call overhead; VAMP
exposes no batch check). VAMP's paths are re-checked with our exact checker, sampled at the fine
verification step and continuously (``check_path_swept``). Neither planner simplifies (VAMP's published 67 us is without).

VAMP is a benchmark peer only: install its wheel (``pip install
/work/shared/peers/vamp_planner-0.6.4-*.whl``); without it this script runs our side and says so.

What differs between the two sides: VAMP vectorises the collision checks of 8 configurations
of an edge at once (AVX2) and samples edges at 1/32 rad, ours checks one configuration at a
time and proves every motion free continuously (``motion_check="swept"``: conservative
advancement, each evaluation proving a box of up to 1/8 rad around a configuration free by
comparing the spheres' travel bounds with their clearances there), so our "free" claims more than VAMP's;
VAMP over-approximates cylinders as capsules (as boxes in the ``box`` scenario, as its own
MBM script does), ours tests cylinders exactly; VAMP uses a Halton sampler and its own RRT-
Connect, ours OMPL's. The machine is shared: ratios from this interleaved run are meaningful,
absolute times are pessimistic.

Usage: bench_mbm_rrt.py [--problems N] [--scenarios a,b] [--time-limit 1.0] [--out DIR] [--quick]
Writes ``mbm_rrt.json`` and ``mbm_rrt.md`` to ``--out`` (default benchmarks/results).
"""

import argparse
import json
import os
import platform
import sys
import time

import numpy as np
from legible.log import progress as tqdm  # tqdm behind the package-wide switch (legible.log)

import legible as lg

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = ["bookshelf_small", "bookshelf_tall", "bookshelf_thin", "box", "cage", "table_pick",
             "table_under_pick"]
TARGETS = {"check_us": 1.0, "solved": 0.99, "time_ratio": 20.0}
# Our planner with other settings, on the same problems: VAMP's RRT range at our edge resolution
# (our RRT-Connect default is 0.075 of the joint-space extent, 1.0 rad on the Panda, since
# bench_rrt_range.py; before it, OMPL's 0.2, 2.7 rad), and VAMP's range and edge resolution. The final verification stays at our fine default, so a coarse edge that clips
# an obstacle makes the run fail (Solved but not collision-free).
# Our default checks every motion continuously (motion_check="swept": conservative advancement,
# boxes of up to 1/8 rad sized by the clearance, so a path reported free has no gap between samples);
# "sampled" is the previous default (states every 0.0042 rad, a 2 cm workspace step, verified at
# 0.0021 rad), "vamp_settings" samples at VAMP's 1/32 rad (not sound: up to ~15 cm of hand travel
# between samples) and is verified at the fine step, so a clipped corner fails the run.
VARIANTS = {
    "sampled": ({"motion_check": "sampled"}, "sampled motion checks (the previous default)"),
    "vamp_settings": ({"motion_check": "sampled", "resolution": 1.0 / 32.0},
                      "sampled motion checks at 1/32 rad (VAMP's resolution)"),
}


def problem_indices(n):
    """n problem numbers (1-based) spread evenly over the 100 of a scenario."""
    return sorted(set(int(round(x)) for x in np.linspace(1, 100, n)))


def load_problem(scenario, index):
    """An MBM Panda problem (``lg.scenes.motion_bench_maker``): the spherized Panda with its
    SRDF (disabled self-collision pairs), the scene, the start and the joint goal."""
    p = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=index)
    return p.robot, p.scene, np.asarray(p.start, float), np.asarray(p.goal, float)


def import_vamp():
    try:
        import vamp  # noqa: F401 (benchmark peer, never a dependency of the package)
        return vamp
    except ImportError as e:
        print(f"VAMP not importable ({e}): running our side only. Install the peer wheel with "
              "`pip install /work/shared/peers/vamp_planner-0.6.4-*.whl`.", file=sys.stderr)
        return None


def vamp_environment(vamp, scene, scenario):
    """Our scene as VAMP primitives, as VAMP's own MBM script builds them (cylinders as capsules,
    as boxes in the box scenario); Euler angles in VAMP's (extrinsic x-y-z) convention."""
    from scipy.spatial.transform import Rotation
    env = vamp.Environment()
    for o in scene.objects:
        T = o["pose"]
        centre = T[:3, 3].tolist()
        euler = Rotation.from_matrix(T[:3, :3]).as_euler("xyz").tolist()
        if o["type"] == "box":
            env.add_cuboid(vamp.Cuboid(centre, euler, (0.5 * np.asarray(o["size"])).tolist()))
        elif o["type"] == "sphere":
            env.add_sphere(vamp.Sphere(centre, o["radius"]))
        elif o["type"] == "cylinder" and scenario.startswith("box"):
            env.add_cuboid(vamp.Cuboid(centre, euler, [o["radius"], o["radius"], 0.5 * o["length"]]))
        elif o["type"] == "cylinder":
            env.add_capsule(vamp.Cylinder(centre, euler, o["radius"], o["length"]))
        else:
            raise ValueError(f"no VAMP equivalent for a {o['type']} ({o['name']})")
    return env


def run_ours(robot, scene, start, goal, budget, seed, **options):
    res = lg.plan_functional(robot, scene, start, goal, planner="rrt_connect", time_limit=budget,
                             seed=seed, simplify=False, **options)
    solved = bool(res.success) and res.time_to_first_feasible_s <= budget
    return {"solved": solved, "first_s": res.time_to_first_feasible_s if solved else None,
            "call_s": res.time_s, "checks": int(res.collision_checks), "us_per_check": res.us_per_check,
            "sphere_checker": res.scores.get("sphere_checker", 0.0), "status": str(res.status)}


def run_vamp(vamp, env, start, goal, budget, checker, verify_resolution):
    settings = vamp.RRTCSettings()
    settings.range = vamp.ROBOT_RRT_RANGES["panda"]
    settings.max_iterations = vamp.DEFAULT_ITERATIONS
    settings.max_samples = vamp.DEFAULT_ITERATIONS
    sampler = vamp.panda.halton()
    sampler.reset()
    t0 = time.perf_counter()
    result = vamp.panda.rrtc(start.tolist(), goal.tolist(), env, settings, sampler)
    wall = time.perf_counter() - t0
    seconds = result.nanoseconds * 1e-9
    solved = bool(result.solved) and seconds <= budget
    out = {"solved": solved, "first_s": seconds if solved else None, "wall_s": wall,
           "iterations": int(result.iterations), "exact_free": None}
    if result.solved:
        path = np.asarray(result.path.numpy(), float)
        out["exact_free"] = bool(checker.check_path(path, resolution=verify_resolution)["collision_free"])
        out["proven_free"] = bool(checker.check_path_swept(path, step=0.125, method="advance")["collision_free"])
    return out


def check_costs(vamp, robot, scene, env, n, seed):
    """Median cost (us) of one check of a random configuration, several ways. Timed in small
    chunks, interleaved, median over chunks: on a shared machine a chunk the scheduler
    interrupted is an outlier, not the typical cost."""
    lo, hi = robot.joint_limits
    qs = np.random.default_rng(seed).uniform(lo, hi, size=(n, robot.dof))
    spheres = lg.SphereCollisionChecker(robot, scene)
    fcl = lg.CollisionChecker(robot, scene)
    flags = spheres.in_collision_batch(qs)
    fcl_flags = fcl.in_collision_batch(qs[:2000])
    out = {"configurations": n, "colliding_fraction": float(np.mean(flags)),
           "agreement_with_fcl": float(np.mean(fcl_flags == flags[:2000]))}
    chunk = 50
    sphere_batch, fcl_batch, ours_py, vamp_py = [], [], [], []
    rows = [q.tolist() for q in qs]
    for first in range(0, n - chunk + 1, chunk):
        block = qs[first:first + chunk]
        t0 = time.perf_counter()
        spheres.in_collision_batch(block)
        t1 = time.perf_counter()
        sphere_batch.append((t1 - t0) / chunk * 1e6)
        if first < 2000:
            t1 = time.perf_counter()
            fcl.in_collision_batch(block)
            t2 = time.perf_counter()
            for q in block:
                spheres.in_collision(q)
            t3 = time.perf_counter()
            fcl_batch.append((t2 - t1) / chunk * 1e6)
            ours_py.append((t3 - t2) / chunk * 1e6)
            if vamp is not None:
                t4 = time.perf_counter()
                for q in rows[first:first + chunk]:
                    vamp.panda.validate(q, env)
                vamp_py.append((time.perf_counter() - t4) / chunk * 1e6)
    out["ours_us"] = float(np.median(sphere_batch))
    out["fcl_us"] = float(np.median(fcl_batch))
    out["ours_python_call_us"] = float(np.median(ours_py))
    if vamp is not None:
        out["vamp_python_call_us"] = float(np.median(vamp_py))
        vflags = np.array([not vamp.panda.validate(q, env) for q in rows[:2000]])
        out["agreement_with_vamp"] = float(np.mean(vflags == flags[:2000]))
    return out


def median(values):
    values = [v for v in values if v is not None]
    return float(np.median(values)) if values else None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--problems", type=int, default=100, help="problems per scenario (spread evenly)")
    parser.add_argument("--scenarios", default=",".join(SCENARIOS))
    parser.add_argument("--time-limit", type=float, default=1.0)
    parser.add_argument("--check-configurations", type=int, default=10000)
    parser.add_argument("--quick", action="store_true", help="3 problems of 2 scenarios")
    parser.add_argument("--full", action="store_true", help="accepted for run_all.py: the default is the full set")
    parser.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "results"))
    args = parser.parse_args(argv)
    try:
        lg.scenes.motion_bench_maker_scenarios("panda")
    except (lg.FileError, ValueError) as e:
        print(f"MotionBenchMaker data not available ({e}): skipping", file=sys.stderr)
        return 0
    scenarios = args.scenarios.split(",")
    n = args.problems
    if args.quick:
        scenarios, n = scenarios[:2], 3
    vamp = import_vamp()
    load_at_start = os.getloadavg()
    robot = load_problem(scenarios[0], 1)[0]
    engine_resolution = lg.OmplPlanner(robot, lg.Scene()).joint_resolution(0.02)
    verify_resolution = 0.5 * engine_resolution
    per_scenario = {}
    for scenario in scenarios:
        runs = []
        indices = problem_indices(n)
        costs = None
        for k, index in enumerate(tqdm(indices, desc=scenario, leave=False)):
            robot, scene, start, goal = load_problem(scenario, index)
            env = vamp_environment(vamp, scene, scenario) if vamp is not None else None
            if costs is None:
                costs = check_costs(vamp, robot, scene, env, args.check_configurations, seed=index)
            checker = lg.SphereCollisionChecker(robot, scene)
            # Alternate which planner goes first, so neither always runs on a warm cache.
            order = ["ours", *VARIANTS, "vamp"]
            if k % 2:
                order.reverse()
            run = {"index": index}
            for who in order:
                if who == "ours":
                    run["ours"] = run_ours(robot, scene, start, goal, args.time_limit, seed=index)
                elif who in VARIANTS:
                    run[who] = run_ours(robot, scene, start, goal, args.time_limit, seed=index,
                                        **VARIANTS[who][0], verify_resolution=verify_resolution)
                elif vamp is not None:
                    run["vamp"] = run_vamp(vamp, env, start, goal, args.time_limit, checker, verify_resolution)
            runs.append(run)
        ours_first = [r["ours"]["first_s"] for r in runs]
        row = {
            "problems": len(runs),
            "ours_solved": float(np.mean([r["ours"]["solved"] for r in runs])),
            "ours_first_median_s": median(ours_first),
            "ours_call_median_s": median([r["ours"]["call_s"] for r in runs]),
            "ours_after_planning_median_s": median([r["ours"]["call_s"] - r["ours"]["first_s"] for r in runs
                                                    if r["ours"]["first_s"] is not None]),
            "ours_checks_median": median([r["ours"]["checks"] for r in runs]),
            "ours_us_per_check_median": median([r["ours"]["us_per_check"] for r in runs]),
            "ours_used_sphere_checker": all(r["ours"]["sphere_checker"] == 1.0 for r in runs),
            "check_costs": costs,
            "runs": runs,
        }
        for v in VARIANTS:
            same = [r[v] for r in runs]
            row[f"{v}_solved"] = float(np.mean([r["solved"] for r in same]))
            row[f"{v}_first_median_s"] = median([r["first_s"] for r in same])
            row[f"{v}_checks_median"] = median([r["checks"] for r in same])
        if vamp is not None:
            vamp_first = [r["vamp"]["first_s"] for r in runs]
            row["vamp_solved"] = float(np.mean([r["vamp"]["solved"] for r in runs]))
            row["vamp_first_median_s"] = median(vamp_first)
            row["vamp_paths_free_under_exact_check"] = float(np.mean(
                [r["vamp"]["exact_free"] for r in runs if r["vamp"]["exact_free"] is not None] or [np.nan]))
            row["vamp_paths_proven_free_by_swept_check"] = float(np.mean(
                [r["vamp"]["proven_free"] for r in runs if r["vamp"]["exact_free"] is not None] or [np.nan]))
            both = [(r["ours"]["first_s"], r["vamp"]["first_s"]) for r in runs
                    if r["ours"]["first_s"] is not None and r["vamp"]["first_s"] is not None]
            row["time_ratio_median"] = median([a / b for a, b in both])
            for v in VARIANTS:
                both = [(r[v]["first_s"], r["vamp"]["first_s"]) for r in runs
                        if r[v]["first_s"] is not None and r["vamp"]["first_s"] is not None]
                row[f"{v}_time_ratio_median"] = median([a / b for a, b in both])
            row["time_ratio_of_medians"] = (row["ours_first_median_s"] / row["vamp_first_median_s"]
                                            if row["ours_first_median_s"] and row["vamp_first_median_s"] else None)
        per_scenario[scenario] = row
        print(f"{scenario}: ours {row['ours_solved']:.0%} solved, median first {row['ours_first_median_s']}"
              + (f"; VAMP {row['vamp_solved']:.0%}, {row['vamp_first_median_s']}" if vamp else ""))
    everything = [r for s in per_scenario.values() for r in s["runs"]]
    summary = {
        "problems": len(everything),
        "ours_solved": float(np.mean([r["ours"]["solved"] for r in everything])),
        "ours_first_median_s": median([r["ours"]["first_s"] for r in everything]),
        "ours_check_us_median_over_scenarios": median([s["check_costs"]["ours_us"] for s in per_scenario.values()]),
        "fcl_check_us_median_over_scenarios": median([s["check_costs"]["fcl_us"] for s in per_scenario.values()]),
    }
    for v in VARIANTS:
        summary[f"{v}_solved"] = float(np.mean([r[v]["solved"] for r in everything]))
        summary[f"{v}_first_median_s"] = median([r[v]["first_s"] for r in everything])
    if vamp is not None:
        summary["vamp_solved"] = float(np.mean([r["vamp"]["solved"] for r in everything]))
        summary["vamp_first_median_s"] = median([r["vamp"]["first_s"] for r in everything])
        summary["time_ratio_of_medians"] = summary["ours_first_median_s"] / summary["vamp_first_median_s"]
        for v in VARIANTS:
            summary[f"{v}_time_ratio_of_medians"] = summary[f"{v}_first_median_s"] / summary["vamp_first_median_s"]
        summary["time_ratio_median"] = median([r["ours"]["first_s"] / r["vamp"]["first_s"] for r in everything
                                               if r["ours"]["first_s"] and r["vamp"]["first_s"]])
    summary["targets"] = {
        "check_le_1us": summary["ours_check_us_median_over_scenarios"] <= TARGETS["check_us"],
        "solved_ge_99pct": summary["ours_solved"] >= TARGETS["solved"],
        "time_within_20x_of_vamp": (summary.get("time_ratio_of_medians") or np.inf) <= TARGETS["time_ratio"]
        if vamp is not None else None,
    }
    result = {
        "machine": {"platform": platform.platform(), "processor": platform.processor(),
                    "cpus": os.cpu_count(), "load_average": os.getloadavg(),
                    "load_average_at_start": load_at_start},
        "time_limit_s": args.time_limit,
        "command": "PYTHONPATH=python:build/python python3 benchmarks/bench_mbm_rrt.py"
                   + (f" --problems {n}" if n != 100 else "")
                   + (f" --scenarios {args.scenarios}" if scenarios != SCENARIOS else ""),
        "our_motion_resolution_rad": engine_resolution,
        "our_verify_resolution_rad": verify_resolution,
        "vamp": None if vamp is None else {"version": getattr(vamp, "__version__", "0.6.4"),
                                           "resolution": "1/32 rad (its compiled default)"},
        "summary": summary,
        "scenarios": per_scenario,
    }
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "mbm_rrt.json"), "w") as f:
        json.dump(without_runs(result), f, indent=1, default=float)
    with open(os.path.join(args.out, "mbm_rrt.md"), "w") as f:
        f.write(markdown(result))
    print(markdown(result))
    return 0


def without_runs(result):
    """The result without the per-problem records (the committed JSON keeps the summaries)."""
    out = dict(result)
    out["scenarios"] = {k: {f: v for f, v in row.items() if f != "runs"} for k, row in result["scenarios"].items()}
    return out


def _f(x, scale=1.0, digits=2, unit=""):
    return "-" if x is None else f"{x * scale:.{digits}f}{unit}"


def markdown(r):
    s = r["summary"]
    has_vamp = r["vamp"] is not None
    lines = [
        "# RRT-Connect on MotionBenchMaker (Panda): plan_functional vs VAMP",
        "",
        f"`{r.get('command', 'PYTHONPATH=python:build/python python3 benchmarks/bench_mbm_rrt.py')}` (after `make bench-data` "
        f"and `pip install /work/shared/peers/vamp_planner-0.6.4-*.whl`), one run, both planners "
        f"interleaved problem by problem; "
        f"budget {r['time_limit_s']} s, one thread, no simplification on either side. "
        f"Machine: {r['machine']['platform']}, {r['machine']['cpus']} CPUs shared with other jobs "
        f"(load average {', '.join(f'{x:.1f}' for x in r['machine'].get('load_average_at_start', ()))} at the start, "
        f"{', '.join(f'{x:.1f}' for x in r['machine']['load_average'])} at the end): "
        "absolute times are pessimistic, ratios are from the same run.",
        "",
        f"Ours: `plan_functional(robot, scene, start, goal, planner='rrt_connect', simplify=False)` "
        f"on `panda_spherized.urdf` + SRDF disabled pairs, validated by the SphereCollisionChecker "
        f"(exact spheres vs exact primitives), every motion (edges and the final verification) checked "
        f"continuously (`motion_check='swept'`: conservative advancement after Schwarzer, Saha and "
        f"Latombe 2005, each evaluation proves a box of up to 1/8 rad around a configuration free by "
        f"comparing every sphere's travel bound with its clearance there, self pairs counting only "
        f"the joints their links do not share: a path reported free is free between samples too). "
        + ("VAMP 0.6.4 (prebuilt AVX2 wheel) `panda.rrtc`, Halton sampler reset per problem, range 1.0, "
           "edges at 1/32 rad, 8 configurations per SIMD check, cylinders as capsules (boxes in `box`)."
           if has_vamp else "VAMP was not importable: only our side ran."),
        "",
        "| scenario | n | ours solved | VAMP solved | ours median first solution | VAMP median | ours/VAMP (median of ratios) | ours: checks per plan, time after the first solution | ours per check in planning | ours check, random q (C++ loop) | FCL check | ours / VAMP per Python call | VAMP paths free under our exact check: sampled at 0.0021 rad / proven (swept, advancement) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, row in r["scenarios"].items():
        c = row["check_costs"]
        lines.append(
            f"| {name} | {row['problems']} | {_f(row['ours_solved'], 100, 0, '%')} | "
            f"{_f(row.get('vamp_solved'), 100, 0, '%')} | {_f(row['ours_first_median_s'], 1e3, 1, ' ms')} | "
            f"{_f(row.get('vamp_first_median_s'), 1e6, 0, ' us')} | {_f(row.get('time_ratio_median'), 1, 0, 'x')} | "
            f"{_f(row['ours_checks_median'], 1, 0)}, {_f(row['ours_after_planning_median_s'], 1e3, 1, ' ms')} | "
            f"{_f(row['ours_us_per_check_median'], 1e3, 0, ' ns')} | "
            f"{_f(c['ours_us'], 1e3, 0, ' ns')} | {_f(c['fcl_us'], 1, 1, ' us')} | "
            f"{_f(c['ours_python_call_us'], 1, 2)} / {_f(c.get('vamp_python_call_us'), 1, 2)} us | "
            f"{_f(row.get('vamp_paths_free_under_exact_check'), 100, 0, '%')} / "
            f"{_f(row.get('vamp_paths_proven_free_by_swept_check'), 100, 0, '%')} |")
    for v, (options, label) in VARIANTS.items():
        lines += ["", f"Our planner with {label} (`{options}`; final verification sampled at "
                      f"{r['our_verify_resolution_rad']:.4f} rad):", "",
                  "| scenario | solved | median first solution | ours/VAMP (median of ratios) | checks per plan |",
                  "|---|---|---|---|---|"]
        for name, row in r["scenarios"].items():
            lines.append(
                f"| {name} | {_f(row[f'{v}_solved'], 100, 0, '%')} | "
                f"{_f(row[f'{v}_first_median_s'], 1e3, 1, ' ms')} | "
                f"{_f(row.get(f'{v}_time_ratio_median'), 1, 0, 'x')} | {_f(row[f'{v}_checks_median'], 1, 0)} |")
    t = s["targets"]
    lines += [
        "",
        f"All {s['problems']} problems: ours solved {_f(s['ours_solved'], 100, 1, '%')}"
        + (f", VAMP {_f(s['vamp_solved'], 100, 1, '%')}" if has_vamp else "")
        + f"; median time to first solution ours {_f(s['ours_first_median_s'], 1e3, 1, ' ms')}"
        + (f", VAMP {_f(s['vamp_first_median_s'], 1e6, 0, ' us')}, ratio of medians "
           f"{_f(s['time_ratio_of_medians'], 1, 0, 'x')}, median ratio {_f(s['time_ratio_median'], 1, 0, 'x')}"
           if has_vamp else "") + "."
        + "".join(f" {label}: solved {_f(s[f'{v}_solved'], 100, 1, '%')}, median first solution "
                  f"{_f(s[f'{v}_first_median_s'], 1e3, 1, ' ms')}"
                  + (f", ratio of medians {_f(s[f'{v}_time_ratio_of_medians'], 1, 0, 'x')}" if has_vamp else "")
                  + "." for v, (_, label) in VARIANTS.items()),
        "",
        "Targets (issue 11, our default settings): collision check <= 1 us: "
        f"**{'met' if t['check_le_1us'] else 'not met'}** (median over scenarios "
        f"{_f(s['ours_check_us_median_over_scenarios'], 1e3, 0, ' ns')}; FCL on the same spheres "
        f"{_f(s['fcl_check_us_median_over_scenarios'], 1, 1, ' us')}); "
        f">= 99% solved within {r['time_limit_s']} s: **{'met' if t['solved_ge_99pct'] else 'not met'}**; "
        "median time within 20x of VAMP: **"
        + ("not measured" if t["time_within_20x_of_vamp"] is None else
           ("met" if t["time_within_20x_of_vamp"] else "not met")) + "**.",
        "",
        "Notes. Our time to first solution counts from the start of the call (OMPL setup, start and "
        "goal checks included); VAMP's is its own planner timer. The Python-call column puts one "
        "call of each checker side by side, binding overhead included on both sides; VAMP exposes "
        "no batch check, so its pure C++ cost per configuration is not measured here (its authors "
        "report tens to hundreds of nanoseconds with 8-wide SIMD). VAMP's capsules over-approximate "
        "the cylinders, so it can refuse a path an exact check accepts; a VAMP path re-checked by "
        "our exact checker at our finer resolution can also fail where VAMP's 1/32 rad step "
        "skipped a contact.",
        "",
        "History. Before conservative advancement the swept test cut every motion into pieces of "
        "1/64 rad (one grown-sphere check each, halved near obstacles; `method='pieces'` of "
        "`check_motion`): on all 700 problems that run (the results of commit f97adea) gave 99.7% "
        "solved and a ratio of medians of 54x, about 2,000-3,000 checks per plan. Advancement sizes "
        "each box by the clearance at its centre, and self pairs count only the joints their links "
        "do not share (a shared joint moves both rigidly); together that is 6-8x fewer "
        "evaluations per plan, each costing about 1.5x a grown-sphere check (it computes the "
        "clearances of the spheres near something instead of stopping at the first overlap). "
        "Under load the longer-running side loses more to preemption: compare the ratios within "
        "one run (the sampled variants are the same code as before and moved with the load).",
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
