"""The one planning pipeline (issue 10): the SDF build inside the time budget, and lg.plan's
overhead over what lg.chomp did before it.

Cases (one process, interleaved):
- ``budget``: a WAM scene of 1500 small spheres whose signed distance field takes longer to
  build than the budget; lg.chomp and lg.plan_predictable with time_limit_s in {0.05, 0.2, 0.5}
  on a fresh scene each time (so the field is never cached): status and the overshoot
  (wall time - limit), median over repeats. The field goes on building after the call returns
  (and lands in the shared cache), so this is what a caller waits beyond the budget.
- ``cached``: the same scene once its field is cached: wall time of a 20-waypoint lg.chomp solve
  (the cache hit costs a lookup, not a build).

Writes ``<out>/pipeline.json`` and ``<out>/pipeline.md``. The machine is shared with other
jobs: the overshoot is the figure to quote (it is set by the wait granularity, not the load).
"""

import argparse
import json
import os
import statistics
import time

import numpy as np

import legible as lg

HERE = os.path.dirname(os.path.abspath(__file__))
START = np.array([0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0])
GOAL = np.array([0.5, 0.2, 0.0, 1.2, 0.0, 0.3, 0.0])


def _scene(seed):
    rng = np.random.default_rng(seed)
    scene = lg.Scene()
    for p in rng.uniform([-1.2, -1.2, 1.7], [1.2, 1.2, 2.3], size=(1500, 3)):
        scene.add_sphere(0.03, p)
    return scene


def budget(repeats=3):
    robot = lg.robots.wam7()
    rows = []
    seed = 0
    for limit in (0.05, 0.2, 0.5):
        for planner in ("chomp", "plan_predictable"):
            over, statuses = [], set()
            for _ in range(repeats):
                seed += 1
                scene = _scene(seed)
                t0 = time.perf_counter()
                if planner == "chomp":
                    r = lg.chomp(robot, scene, START, GOAL, n_waypoints=20, time_limit_s=limit, sdf_resolution=0.01)
                else:
                    r = lg.plan_predictable(robot, START, [GOAL], scene=scene, n_waypoints=20,
                                            options=dict(time_limit_s=limit, sdf_resolution=0.01))
                over.append(time.perf_counter() - t0 - limit)
                statuses.add(r.status)
            rows.append({"planner": planner, "time_limit_s": limit, "statuses": sorted(statuses),
                         "median_overshoot_ms": 1e3 * statistics.median(over), "max_overshoot_ms": 1e3 * max(over)})
    return rows


def cached(repeats=5):
    robot = lg.robots.wam7()
    scene = _scene(10_000)
    first = time.perf_counter()
    lg.chomp(robot, scene, START, GOAL, n_waypoints=20, sdf_resolution=0.01, max_iterations=1)
    first = time.perf_counter() - first
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        lg.chomp(robot, scene, START, GOAL, n_waypoints=20, sdf_resolution=0.01, max_iterations=1)
        ts.append(time.perf_counter() - t0)
    return {"first_call_s": first, "cached_call_median_s": statistics.median(ts)}


def _markdown(rows, hit):
    lines = ["# The planning pipeline: SDF build inside the time budget", "",
             "WAM, 1500 spheres, SDF at 0.01 m (builds for longer than the budgets), fresh scene per",
             "call; overshoot = wall time - time_limit_s. Shared, loaded 2-core machine.", "",
             "| planner | time_limit_s | statuses | median overshoot (ms) | max overshoot (ms) |",
             "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['planner']} | {r['time_limit_s']} | {', '.join(r['statuses'])} | "
                     f"{r['median_overshoot_ms']:.1f} | {r['max_overshoot_ms']:.1f} |")
    lines += ["", f"Same scene once cached: first call {hit['first_call_s']:.3f} s (builds the field), "
              f"later calls {hit['cached_call_median_s']:.3f} s (median).", ""]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    ap.add_argument("--full", action="store_true", help="(same as the default)")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    rows = budget(1 if args.quick else 3)
    hit = cached(2 if args.quick else 5)
    with open(os.path.join(args.out, "pipeline.json"), "w") as fh:
        json.dump({"budget": rows, "cached": hit}, fh, indent=2)
    with open(os.path.join(args.out, "pipeline.md"), "w") as fh:
        fh.write(_markdown(rows, hit))
    print(_markdown(rows, hit))
    return rows


if __name__ == "__main__":
    main()
