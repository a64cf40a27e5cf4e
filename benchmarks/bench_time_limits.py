"""Are time limits honoured? Every planner that takes a time limit, on a problem too big to
finish inside it, and the overshoot of the wall time of the whole call.

Issue 17's target: elapsed <= 1.1 x limit + 10 ms. Each case is a planner call with a budget
it cannot meet (no stationarity tolerance, more iterations than fit, unreachable goals, huge
goal-sample counts or waypoint counts), run ``--repeats`` times at each limit of ``--limits``.
Elapsed is the wall time around the Python call (what a user waits for), so conversion and
result checks count too. The pointing search has no time limit; it is timed at its caps to
show what an unbounded call costs.

Cases:

* ``chomp``: the WAM in a cluttered grasp problem, 400 waypoints, epsilon 0.3 m, 1 cm SDF
  (the distance field is built inside the budget), no tolerance, 10^6 iterations;
* ``plan_legible multi_start=6`` and ``plan_deceptive multi_start=6`` on the WAM in clutter
  (end-effector observer, 200 waypoints): the limit is ``options["time_limit_s"]``, the
  budget of one legibility solve, with the predictable solve's own ``time_limit_s`` the same;
* ``plan_functional`` RRT* (uses the whole budget), RRT-Connect for a 2-D point robot to a goal
  enclosed by walls (no solution), RRT-Connect with 100,000 waypoints, and RRT-Connect to a GoalRegion with
  10,000 goal samples (IK counts against the budget);
* ``robot.ik(time_limit=)`` with restarts=10,000 at an unreachable target;
* ``legible_pointing`` (max_evaluations=20,000): no time limit; elapsed is reported against
  the case's nominal limit only to show the cost.

Usage: bench_time_limits.py [--limits 0.05 0.2 0.5] [--repeats 3] [--quick] [--out DIR]
Writes ``time_limits.json`` and ``time_limits.md`` to ``--out`` (default benchmarks/results).
The machine may be shared and loaded: overshoots there include scheduling delays.
"""

import argparse
import json
import os
import platform
import time

import numpy as np

import legible as lg
from legible import pointing as lp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
START = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])
HAND_GOALS = np.array([[0.55, 0.25, 0.3], [0.55, -0.25, 0.3]])


def enclosed_scene():
    """Four walls around the point (0.7, 0.7) of the plane: a point robot's goal there is free
    and no path reaches it, so a planner searches until its budget ends."""
    s = lg.Scene()
    for k, (size, centre) in enumerate([((0.5, 0.05, 0.5), (0.7, 0.95, 0)), ((0.5, 0.05, 0.5), (0.7, 0.45, 0)),
                                         ((0.05, 0.5, 0.5), (0.45, 0.7, 0)), ((0.05, 0.5, 0.5), (0.95, 0.7, 0))]):
        s.add_box(size, position=centre, name=f"wall_{k}")
    return s


def cases():
    problem = lg.scenes.grasp_in_clutter(split="test", levels=("high",))[0]
    robot, scene = problem.robot, problem.scene
    obs = lg.Observer(HAND_GOALS, space="end_effector", robot=robot, weights=[3.0] * 3)
    centre = np.eye(4)
    centre[:3, 3] = [0.55, 0.0, 0.3]
    region = lg.GoalRegion(centre, np.array([[-0.05, 0.05]] * 3 + [[-np.pi, np.pi]] * 3))
    walls, point = enclosed_scene(), lg.PointRobot(2, radius=0.05, bound=1.0)
    inside = np.array([0.7, 0.7])
    bottles, names = lp.table_scene([(0.55, 0.05), (0.80, 0.12)])
    pointer = lp.PointingModel(robot, bottles, names, lp.WAM_START, **lp.WAM_OPTIONS)
    big = dict(max_iterations=10**6, relative_tolerance=0.0, absolute_tolerance=0.0)

    def observer_opts(limit):
        return dict(options=dict(big, time_limit_s=limit), predictable_options=dict(time_limit_s=limit))

    return {
        "chomp": (True, lambda L: lg.chomp(robot, scene, problem.start, problem.goal, n_waypoints=400, epsilon=0.3,
                                           sdf_resolution=0.01, time_limit_s=L, **big)),
        "plan_legible multi_start=6": (True, lambda L: lg.plan_legible(
            robot, START, HAND_GOALS, 0, scene=scene, observer=obs, n_waypoints=200, multi_start=6,
            trust_region=1e3, **observer_opts(L))),
        "plan_deceptive multi_start=6": (True, lambda L: lg.plan_deceptive(
            robot, START, HAND_GOALS, 0, scene=scene, observer=obs, n_waypoints=200, multi_start=6,
            **observer_opts(L))),
        "plan_functional rrt_star": (True, lambda L: lg.plan_functional(
            robot, scene, problem.start, problem.goal, planner="rrt_star", time_limit=L)),
        "plan_functional no solution": (True, lambda L: lg.plan_functional(
            point, walls, np.array([-0.8, -0.8]), inside, time_limit=L)),
        "plan_functional 100,000 waypoints": (True, lambda L: lg.plan_functional(
            robot, scene, problem.start, problem.goal, n_waypoints=100000, time_limit=L)),
        "plan_functional GoalRegion 10,000 samples": (True, lambda L: lg.plan_functional(
            robot, scene, problem.start, region, goal_samples=10000, time_limit=L)),
        "robot.ik restarts=10,000": (True, lambda L: robot.ik(np.array([3.0, 0.0, 0.0]), restarts=10000, time_limit=L)),
        "legible_pointing 20,000 evaluations (no limit)": (False, lambda L: lp.legible_pointing(
            pointer, "bottle_1", restarts=40, max_evaluations=20000)),
    }, inside, walls, point


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limits", type=float, nargs="+", default=[0.05, 0.2, 0.5])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="one limit (0.05 s), one repeat")
    ap.add_argument("--full", action="store_true", help="(same as the default)")
    ap.add_argument("--only", nargs="*", help="run only the cases whose name starts with one of these")
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "results"))
    args = ap.parse_args(argv)
    limits, repeats = ([0.05], 1) if args.quick else (args.limits, args.repeats)
    table, inside, walls, robot = cases()
    if lg.CollisionChecker(robot, walls).in_collision(inside):
        raise SystemExit("the enclosed goal collides: fix enclosed_scene()")
    rows = []
    for name, (limited, call) in table.items():
        if args.only and not any(name.startswith(o) for o in args.only):
            continue
        runs = []
        # Interleaved: every limit once per repeat, so load changes hit all limits alike.
        for _ in range(repeats):
            for L in limits:
                t0 = time.perf_counter()
                res = call(L)
                elapsed = time.perf_counter() - t0
                status = str(getattr(res, "status", "ik" if hasattr(res, "position_error") else ""))
                runs.append({"limit": L, "elapsed": elapsed, "ratio": elapsed / L,
                             "within": elapsed <= 1.1 * L + 0.010, "status": status})
        over = [r["elapsed"] - r["limit"] for r in runs]
        rows.append({"case": name, "limited": limited, "runs": runs,
                     "median_over_s": float(np.median(over)), "max_over_s": float(np.max(over)),
                     "median_ratio": float(np.median([r["ratio"] for r in runs])),
                     "max_ratio": float(np.max([r["ratio"] for r in runs])),
                     "within": sum(r["within"] for r in runs), "n": len(runs),
                     "statuses": sorted({r["status"] for r in runs})})
        print(f"{name}: median overshoot {rows[-1]['median_over_s'] * 1e3:.0f} ms, max "
              f"{rows[-1]['max_over_s'] * 1e3:.0f} ms, within {rows[-1]['within']}/{rows[-1]['n']}", flush=True)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "time_limits.json"), "w") as f:
        json.dump({"limits": limits, "repeats": repeats, "python": platform.python_version(), "rows": rows}, f, indent=1)
    lines = ["# Time limits (`benchmarks/bench_time_limits.py`)", "",
             f"Limits {', '.join(f'{L:g}' for L in limits)} s, {repeats} repeat(s), interleaved; elapsed = wall time of "
             "the Python call. Target (issue 17): elapsed <= 1.1 x limit + 10 ms. Measured on a shared, loaded 2-core "
             "machine: overshoots include scheduling delays, so compare cases with each other rather than reading "
             "the milliseconds as this code's alone. Cases marked 'no limit' have no time-limit option; their "
             "elapsed is shown against the nominal limit only to show the cost of one call at its caps.", "",
             "| case | runs within 1.1 L + 10 ms | median overshoot (ms) | max overshoot (ms) | median elapsed / L "
             "| max elapsed / L | statuses |", "|---|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['within']}/{r['n']} | {r['median_over_s'] * 1e3:.0f} | {r['max_over_s'] * 1e3:.0f} "
                     f"| {r['median_ratio']:.2f} | {r['max_ratio']:.2f} | {', '.join(r['statuses'])} |")
    with open(os.path.join(args.out, "time_limits.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return rows


if __name__ == "__main__":
    main()
