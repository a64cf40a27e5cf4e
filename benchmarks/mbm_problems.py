"""The MotionBenchMaker problem sets as loaded by legible: counts and validity per scenario.

For every robot and scenario of the local data (``make bench-data``): how many problems load,
how many have a start and a goal free of collision under legible's FCL checker on the
spherized robot with its SRDF, the number of scene objects, and the load time. VAMP's own
count of valid problems (its README, same files, its sphere model with cylinders as capsules)
is shown beside ours.

    python benchmarks/mbm_problems.py [--out DIR] [--robots panda ur5 ...]

Writes mbm_problems.json and mbm_problems.md to --out (default benchmarks/results).
"""

import argparse
import json
import os
import statistics
import time

import legible as lg

HERE = os.path.dirname(os.path.abspath(__file__))
#: "Valid" problems per robot in VAMP 0.6.4's resources/README.md (of 700; Baxter not given).
VAMP_VALID = {"panda": 699, "ur5": 608, "fetch": 679}


def survey(robot):
    rows = {}
    for scenario, count in lg.scenes.motion_bench_maker_scenarios(robot).items():
        start_free = goal_free = valid = 0
        objects, load_s = [], []
        invalid = []
        for index in range(1, count + 1):
            t0 = time.perf_counter()
            p = lg.scenes.motion_bench_maker(robot=robot, scenario=scenario, index=index)
            load_s.append(time.perf_counter() - t0)
            checker = lg.CollisionChecker(p.robot, p.scene)
            s, g = not checker.in_collision(p.start), not checker.in_collision(p.goal)
            start_free += s
            goal_free += g
            valid += s and g
            if not (s and g):
                invalid.append(index)
            objects.append(len(p.scene))
        rows[scenario] = {"problems": count, "start_free": start_free, "goal_free": goal_free, "valid": valid,
                          "objects_median": statistics.median(objects), "load_ms_median": 1e3 * statistics.median(load_s),
                          "invalid_indices": invalid}
    return rows


def markdown(result):
    lines = ["# MotionBenchMaker problems as loaded by legible", "",
             "`python benchmarks/mbm_problems.py`. Validity: start and goal free of collision (scene and self) "
             "under legible's FCL checker, spherized URDF + SRDF. VAMP's count uses its own sphere model "
             "(cylinders as capsules) on the same files. Load time: one scene + request YAML pair and the "
             "problem object (the robot is built once), median, on a loaded 2-core machine.", ""]
    for robot, rows in result.items():
        total = {k: sum(r[k] for r in rows.values()) for k in ("problems", "start_free", "goal_free", "valid")}
        vamp = VAMP_VALID.get(robot)
        lines += [f"## {robot}: {total['valid']} / {total['problems']} valid"
                  + (f" (VAMP: {vamp} / 700)" if vamp is not None else ""), "",
                  "| scenario | problems | start free | goal free | valid | objects (median) | load (ms, median) |",
                  "|---|---|---|---|---|---|---|"]
        for scenario, r in rows.items():
            lines.append(f"| {scenario} | {r['problems']} | {r['start_free']} | {r['goal_free']} | {r['valid']} | "
                         f"{r['objects_median']:g} | {r['load_ms_median']:.1f} |")
        lines.append("")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--robots", nargs="*", default=None)
    args = parser.parse_args(argv)
    root = lg.motion_bench_maker.motion_bench_maker_dir()
    robots = args.robots or sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d)))
    result = {robot: survey(robot) for robot in robots}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "mbm_problems.json"), "w") as f:
        json.dump(result, f, indent=1)
    md = markdown(result)
    with open(os.path.join(args.out, "mbm_problems.md"), "w") as f:
        f.write(md)
    print(md)
    return result


if __name__ == "__main__":
    main()
