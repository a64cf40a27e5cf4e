"""Foundation benchmark (issue 2): the figures everything else stands on, next to their goals.

Runs the C++ micro-benchmarks ``bench_world`` (WAM collision check against a seeded 20-object
clutter scene, signed distance query, SDF build of a 1.5 m cube at 1 cm, SDF value+gradient
query) and ``bench_robot`` (WAM FK + all body-point Jacobians), each reporting medians over
interleaved batches, and writes ``foundation.json`` and ``foundation.md``.

    python benchmarks/bench_foundation.py [--out DIR] [--quick] [--build-dir DIR]

The executables are looked up in ``--build-dir`` (default: <repo>/build), first directly,
then in its sub-directories (newest first). Build them with
``cmake --build <build-dir> --target bench_world bench_robot``.
"""

import argparse
import glob
import json
import os
import platform
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

THESIS_CHECK_US = 444.0  # OpenRAVE collision check in the thesis, Sec. 4.1.4


def find_executable(build_dir, name):
    """Path of ``name`` in ``build_dir`` or below it (newest first); FileNotFoundError otherwise."""
    direct = os.path.join(build_dir, name)
    if os.access(direct, os.X_OK):
        return direct
    found = [p for p in glob.glob(os.path.join(build_dir, "**", name), recursive=True) if os.access(p, os.X_OK)]
    if not found:
        raise FileNotFoundError(f"no {name} executable under {build_dir}; build it with "
                                f"`cmake --build {build_dir} --target {name}`")
    return max(found, key=os.path.getmtime)


def run_json(path, quick):
    """Runs a benchmark executable and parses the JSON it prints."""
    out = subprocess.run([path] + (["--quick"] if quick else []), check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def rows(world, robot):
    """(figure, measured, unit, goal, verdict-or-ratio) rows of the Markdown table."""
    def verdict(value, goal):
        return "meets goal" if value <= goal else f"{value / goal:.1f}x over goal"

    table = [
        ("FK + all body-point Jacobians (WAM, %d spheres)" % robot["body_spheres"],
         robot["fk_and_all_body_point_jacobians_us"], "µs", "-", "-"),
        ("FK, all links (WAM)", robot["fk_all_links_us"], "µs", "-", "-"),
        ("collision check, WAM vs %d objects (FCL AABB tree)" % world["scene_objects"],
         world["collision_check_us"], "µs", "<= 10 (thesis OpenRAVE: 444)",
         f"{verdict(world['collision_check_us'], 10.0)}; {THESIS_CHECK_US / world['collision_check_us']:.0f}x faster than thesis"),
        ("collision check, plain AABB loop", world["collision_check_loop_us"], "µs", "<= 10",
         f"tree/loop = {world['manager_over_loop']:.2f}"),
        ("signed distance query (closest pair)", world["distance_query_us"], "µs", "-", "-"),
        ("SDF build, 1.5 m cube at 1 cm (%s nodes)" % "x".join(map(str, world["sdf_grid"])),
         world["sdf_build_s"], "s", "<= 0.5 (thesis: 0.1 s SDF)", verdict(world["sdf_build_s"], 0.5)),
        ("SDF value + gradient query", world["sdf_value_gradient_ns"], "ns", "<= 50",
         verdict(world["sdf_value_gradient_ns"], 50.0)),
        ("SDF value query", world["sdf_value_ns"], "ns", "-", "-"),
    ]
    return table


def main(argv=None):
    """Runs bench_world and bench_robot; writes ``foundation.json`` and ``foundation.md`` to ``--out``."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--quick", action="store_true", help="fewer repetitions (smoke run)")
    parser.add_argument("--full", action="store_true", help="accepted for run_all.py; same as default")
    parser.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    args = parser.parse_args(argv)

    world_exe = find_executable(args.build_dir, "bench_world")
    robot_exe = find_executable(args.build_dir, "bench_robot")
    world = run_json(world_exe, args.quick)
    robot = run_json(robot_exe, args.quick)
    table = rows(world, robot)
    result = {
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform()},
        "quick": args.quick,
        "executables": {"bench_world": world_exe, "bench_robot": robot_exe},
        "world": world,
        "robot": robot,
        "goals": {"collision_check_us": 10.0, "sdf_build_s": 0.5, "sdf_value_gradient_ns": 50.0,
                  "thesis_collision_check_us": THESIS_CHECK_US},
        "thesis_over_ours_collision_check": THESIS_CHECK_US / world["collision_check_us"],
    }
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "foundation.json"), "w") as f:
        json.dump(result, f, indent=2)
    lines = [
        "# Foundation benchmark",
        "",
        f"Medians over interleaved batches on {os.cpu_count()} CPU cores"
        + (" (quick run)" if args.quick else "") + ". Produced by `python benchmarks/bench_foundation.py`.",
        f"Scene: `table_clutter_scene(19, seed=2015)` (20 objects); {world['configurations']} random WAM "
        f"configurations within limits, {100 * world['colliding_fraction']:.0f}% in collision; "
        f"{world['robot_collision_objects']} robot shapes, {world['self_pairs']} self pairs.",
        "",
        "| figure | measured | unit | goal | verdict |",
        "|---|---:|---|---|---|",
    ]
    for name, value, unit, goal, note in table:
        lines.append(f"| {name} | {value:.3g} | {unit} | {goal} | {note} |")
    with open(os.path.join(args.out, "foundation.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return result


if __name__ == "__main__":
    main()
