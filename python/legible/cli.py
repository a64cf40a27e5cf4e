"""The ``legible`` command: plan over files, view results in 3-D, list scenes, run benchmarks.

Subcommands::

    legible plan   --robot ROBOT --goal ... [--scene SCENE.yaml] --out result.json   plan and save
    legible view   result.json [--port P | --html F]  3-D viewer in the browser (lg.viz, viser)
    legible scenes [--write NAME FILE]             built-in and MotionBenchMaker problems
    legible bench  [--[no-]progress] NAME [ARGS ...]  run benchmarks/bench_NAME.py (source tree)
    legible demo   [--out DIR]                     the main job on the built-in scenes
    legible robots                                 the built-in robots
    legible info                                   versions

Exit codes: 0 success; 1 the planner ran but did not succeed (the result is still written,
with its status); 2 bad usage or argument (the message names the option); 3 an input file
is missing or malformed (the message names the file and the field); 4 an optional
dependency is missing (the message names the package).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_FILE, EXIT_DEPENDENCY = 0, 1, 2, 3, 4
RESULT_FORMAT = "legible.plan_result"
BUILTIN_ROBOTS = ("wam7", "point2", "point3", "planar3")
MODES = ("predictable", "legible", "deceptive", "functional")

_PLAN_EXAMPLES = """examples:
  # the WAM reaching for one of two hand positions on the demo table, watched at its hand
  legible plan --robot wam7 --scene table --start 0,-0.5,0,2,0,0.5,0 \\
      --goals 0.669,0.251,0.08 0.669,-0.251,0.08 --goal-index 0 --observer end_effector \\
      --mode predictable legible functional --out wam.json --plot wam.png
  # a 2-D point robot, configuration observer, trust region 1.5 C_pred
  legible plan --robot point2 --start 0,0 --goals 0.4,1 -0.4,1 --mode legible --trust-region 1.5 --out p.json
  # a URDF and a MoveIt planning scene + motion plan request (MotionBenchMaker layout)
  legible plan --robot panda.urdf --srdf panda.srdf --group panda_arm --package-dir . \\
      --scene scene0001.yaml --request request0001.yaml --mode predictable functional --out r.json
"""


class CliError(Exception):
    """An error the command reports in one line and maps to an exit code."""

    def __init__(self, message, code=EXIT_USAGE):
        super().__init__(message)
        self.code = code


# ---- argument parsing helpers -------------------------------------------------------------------

def _numbers(text, option):
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise CliError(f"{option}: expected numbers separated by commas, got {text!r}") from None
    if not values or not np.all(np.isfinite(values)):
        raise CliError(f"{option}: expected finite numbers, got {text!r}")
    return np.array(values)


def _urdf_chain_ends(path):
    """(root link, the single leaf below it) of a URDF file, for --base/--tip defaults."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as err:
        raise CliError(f"{path}: cannot read the URDF ({err})", EXIT_FILE) from None
    links = [link.get("name") for link in root.findall("link")]
    children = {j.find("child").get("link") for j in root.findall("joint") if j.find("child") is not None}
    parents = {j.find("parent").get("link") for j in root.findall("joint") if j.find("parent") is not None}
    roots = [name for name in links if name not in children]
    leaves = [name for name in links if name not in parents]
    if len(roots) != 1 or len(leaves) != 1:
        raise CliError(f"{path}: give --base and --tip (links without a parent: {roots}; without a child: {leaves})")
    return roots[0], leaves[0]


def load_robot(spec, base=None, tip=None, package_dirs=(), srdf=None, group=None):
    """A robot from a built-in name (wam7, point2, point3, planar3) or a URDF path (with an
    optional SRDF and planning ``group``, which then gives the base and tip)."""
    import legible as lg

    builtins = {"wam7": lg.robots.wam7, "point2": lambda: lg.PointRobot(2), "point3": lambda: lg.PointRobot(3),
                "planar3": lambda: lg.PlanarArm([0.5, 0.4, 0.3])}
    if spec in builtins:
        if srdf or group:
            raise CliError("--srdf and --group apply to a URDF file, not to a built-in robot")
        return builtins[spec]()
    if not os.path.isfile(spec):
        raise CliError(f"--robot: {spec!r} is neither a built-in robot ({', '.join(BUILTIN_ROBOTS)}) nor a file",
                       EXIT_FILE)
    if group and not srdf:
        raise CliError("--group needs --srdf (the SRDF defines the planning groups)")
    if not group and (base is None or tip is None):
        root, leaf = _urdf_chain_ends(spec)
        base, tip = base or root, tip or leaf
    options = {"package_dirs": list(package_dirs) or [os.path.dirname(os.path.abspath(spec))]}
    if srdf:
        if not os.path.isfile(srdf):
            raise CliError(f"--srdf: no file {srdf!r}", EXIT_FILE)
        options["srdf"] = srdf
    if group:
        options["group"] = group
    try:
        return lg.Robot.from_urdf(spec, base=base, tip=tip, **options)
    except TypeError as err:
        if srdf and "srdf" in str(err):
            raise CliError("--srdf: this build of legible has no SRDF support", EXIT_DEPENDENCY) from None
        raise


def load_scene(spec):
    """A scene from a MoveIt PlanningScene YAML file, a built-in name ("table") or None."""
    import legible as lg

    if spec is None or spec == "none":
        return None
    if spec == "table":
        from .demos.legibility import table_scene
        return table_scene()
    if not os.path.isfile(spec):
        raise CliError(f"--scene: {spec!r} is neither a file nor a built-in scene (table, none)", EXIT_FILE)
    return lg.io.load_moveit_scene(spec)


def scene_to_dict(scene):
    import legible as lg
    return None if scene is None else lg.io.scene_to_moveit(scene)


def scene_from_dict(data, source):
    import legible as lg
    return None if data is None else lg.io.scene_from_moveit(data, source)


# ---- plan -----------------------------------------------------------------------------------------

def make_observer(goals, space, robot, camera=None):
    """The observer of a plan: configuration, end-effector, or camera (``{"eye", "target"}``)."""
    import legible as lg

    if space == "camera":
        if camera is None:
            raise CliError("--observer camera needs --camera EYE TARGET (e.g. --camera 2,0,1 0.6,0,0)")
        cam = lg.Camera.look_at(np.asarray(camera["eye"], dtype=float), np.asarray(camera["target"], dtype=float))
        return lg.Observer(goals, space="camera", robot=robot, camera=cam)
    return lg.Observer(goals, space=space, robot=None if space == "configuration" else robot)


def _plan_one(lg, mode, robot, scene, start, goals, goal_index, observer, trust_factor, n_waypoints, time_limit,
              seed):
    space = observer.space
    # The goal configuration comes from the goal's position for tip observers (IK), and the
    # predictable trajectory does not depend on where the observer stands.
    tip_space = "configuration" if space == "configuration" else "end_effector"
    if mode == "functional":
        q_goal = lg.goal_configuration(robot, goals[goal_index], tip_space, start)
        res = lg.plan_functional(robot, scene, start, q_goal, time_limit=time_limit, seed=seed,
                                 n_waypoints=n_waypoints)
    elif mode == "predictable":
        res = lg.plan_predictable(robot, start, goals, goal_index, scene=scene, n_waypoints=n_waypoints,
                                  space=tip_space)
    else:
        pred = lg.plan_predictable(robot, start, goals, goal_index, scene=scene, n_waypoints=n_waypoints,
                                   space=tip_space)
        beta = None if trust_factor is None else trust_factor * observer.cost(pred.trajectory)
        plan = lg.plan_legible if mode == "legible" else lg.plan_deceptive
        res = plan(robot, start, goals, goal_index, scene=scene, trust_region=beta, n_waypoints=n_waypoints,
                   observer=observer, initial=pred.trajectory)
    from .log import log_summary
    log_summary(res, mode)  # -vv: the planners log each iteration live (legible.log.iteration_callback)
    xi = res.trajectory
    scores = {"legibility": float(observer.legibility(xi, goal_index)),
              "predictability": float(observer.predictability(xi)),
              "confident_time": float(observer.first_confident_time(xi, goal_index, 0.8))}
    return res, scores


def result_entry(label, res, scores, timed=None):
    """One trajectory of a result file."""
    from . import trajectory_io
    return {"label": label, "status": res.status, "success": bool(res.success),
            "collision_free": bool(res.collision_free), "time_s": float(res.time_s),
            "scores": {k: float(v) for k, v in scores.items()}, "trajectory": np.asarray(res.trajectory).tolist(),
            "timed": None if timed is None else trajectory_io.to_dict(timed)}


def _plan(args):
    import legible as lg
    from . import timing

    if args.trust_region is not None and not (args.trust_region >= 1.0 and np.isfinite(args.trust_region)):
        raise CliError(f"--trust-region: a factor >= 1 of the predictable trajectory's cost, got {args.trust_region}")
    robot = load_robot(args.robot, args.base, args.tip, args.package_dir, args.srdf, args.group)
    scene = load_scene(args.scene)
    start = goal_list = None
    if args.request:
        request = lg.io.load_request(args.request, robot=robot)
        if request.goals is None:
            raise CliError(f"--request: {args.request} has a pose goal; legible plan takes joint goals from a "
                           "request (give a tip position with --goals and --observer end_effector)")
        start, goal_list = request.start, [np.asarray(request.goals[0])]
    if args.start is not None:
        start = _numbers(args.start, "--start")
    if args.goals:
        goal_list = [_numbers(g, "--goals") for g in args.goals]
    elif args.goal is not None:
        goal_list = [_numbers(args.goal, "--goal")]
    if start is None:
        raise CliError("--start (or --request) is required")
    if not goal_list:
        raise CliError("--goal, --goals (or --request) is required")
    if len({g.shape for g in goal_list}) != 1:
        raise CliError(f"--goals: every goal needs the same number of values, got {[g.size for g in goal_list]}")
    goals = np.array(goal_list)
    if not 0 <= args.goal_index < len(goals):
        raise CliError(f"--goal-index: must be in [0, {len(goals)}), got {args.goal_index}")
    want = robot.dof if args.observer == "configuration" else 3
    if goals.shape[1] != want:
        raise CliError(f"--goals: a {args.observer} goal has {want} values, got {goals.shape[1]}")
    if start.shape != (robot.dof,):
        raise CliError(f"--start: the robot has {robot.dof} joints, got {start.size} values")
    camera = None
    if args.camera:
        camera = {"eye": _numbers(args.camera[0], "--camera").tolist(),
                  "target": _numbers(args.camera[1], "--camera").tolist()}
        if len(camera["eye"]) != 3 or len(camera["target"]) != 3:
            raise CliError("--camera: EYE and TARGET are x,y,z positions")
    observer = make_observer(goals, args.observer, robot, camera)
    entries, all_ok = [], True
    for mode in args.mode:
        res, scores = _plan_one(lg, mode, robot, scene, start, goals, args.goal_index, observer,
                                args.trust_region, args.waypoints, args.time_limit, args.seed)
        timed = None
        if args.retime != "none" and res.success:
            timed = timing.time_parameterize(res, robot, method=args.retime,
                                             velocity_scaling=args.velocity_scaling)
        all_ok &= bool(res.success)
        entries.append(result_entry(mode, res, scores, timed))
        print(f"{mode:12s} {res.status:24s} success={bool(res.success)!s:5s} legibility={scores['legibility']:.4f} "
              f"predictability={scores['predictability']:.4f}" + (f" duration={timed.duration:.2f}s" if timed else ""))
    data = {"format": RESULT_FORMAT, "version": 1,
            "robot": {"spec": args.robot if args.robot in BUILTIN_ROBOTS else os.path.abspath(args.robot),
                      "base": args.base, "tip": args.tip, "group": args.group,
                      "srdf": None if args.srdf is None else os.path.abspath(args.srdf),
                      "package_dirs": [os.path.abspath(d) for d in args.package_dir]},
            "joint_names": list(robot.joint_names), "scene": scene_to_dict(scene),
            "start": start.tolist(), "goals": goals.tolist(), "goal_index": args.goal_index,
            "observer": args.observer, "camera": camera, "results": entries}
    with open(args.out, "w") as f:
        json.dump(data, f)
    print(f"wrote {args.out}")
    if args.plot:
        _plot(robot, scene, data, args.plot)
        print(f"wrote {args.plot}")
    if args.view:
        _serve(data, args.out, args.port, args.host, args.timeout)
    return EXIT_OK if all_ok else EXIT_FAILED


def _plot(robot, scene, data, path):
    try:
        import matplotlib
    except ImportError:
        raise CliError("--plot needs matplotlib (pip install matplotlib)", EXIT_DEPENDENCY) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plotting import observer as oplot

    goals, gi, space = np.array(data["goals"]), data["goal_index"], data["observer"]
    trajs = [np.array(e["trajectory"]) for e in data["results"]]
    labels = [e["label"] for e in data["results"]]
    obs = make_observer(goals, space, robot, data.get("camera"))
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    if space == "configuration" and goals.shape[1] == 2:
        oplot.plot_traces_2d(trajs, goals, labels, goal_index=gi, start=data["start"], ax=axs[0])
    else:
        oplot.plot_end_effector_traces(robot, trajs, goals if space != "configuration" else None, labels,
                                       goal_index=gi, dims=(0, 1), ax=axs[0])
    oplot.plot_goal_probabilities(obs, trajs, gi, labels, ax=axs[1])
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---- result files ---------------------------------------------------------------------------------

def load_result(path):
    """Reads a result file written by ``legible plan``; returns (data, robot, scene)."""
    try:
        with open(path) as f:
            data = json.load(f)
    except OSError as err:
        raise CliError(f"{path}: cannot read ({err.strerror})", EXIT_FILE) from None
    except json.JSONDecodeError as err:
        raise CliError(f"{path}: not valid JSON (line {err.lineno}: {err.msg})", EXIT_FILE) from None
    if not isinstance(data, dict) or data.get("format") != RESULT_FORMAT:
        raise CliError(f"{path}: field 'format' must be {RESULT_FORMAT!r} (a file written by legible plan)", EXIT_FILE)
    for key in ("robot", "results", "goals", "observer"):
        if key not in data:
            raise CliError(f"{path}: missing field '{key}'", EXIT_FILE)
    r = data["robot"]
    if not isinstance(r, dict) or "spec" not in r:
        raise CliError(f"{path}: missing field 'robot.spec'", EXIT_FILE)
    robot = load_robot(r["spec"], r.get("base"), r.get("tip"), r.get("package_dirs") or (), r.get("srdf"),
                       r.get("group"))
    for i, e in enumerate(data["results"]):
        if not isinstance(e, dict) or "trajectory" not in e:
            raise CliError(f"{path}: missing field 'results[{i}].trajectory'", EXIT_FILE)
        xi = np.asarray(e["trajectory"], dtype=float)
        if xi.ndim != 2 or xi.shape[1] != robot.dof:
            raise CliError(f"{path}: field 'results[{i}].trajectory' must have shape (N, {robot.dof}), got {xi.shape}",
                           EXIT_FILE)
    return data, robot, scene_from_dict(data.get("scene"), path)


def _serve(data, path, port, host, timeout, html=None):
    try:
        from . import viz
    except ImportError as err:
        raise CliError(f"the viewer needs viser (pip install viser): {err}", EXIT_DEPENDENCY) from None
    r = data["robot"]
    robot = load_robot(r["spec"], r.get("base"), r.get("tip"), r.get("package_dirs") or (), r.get("srdf"),
                       r.get("group"))
    scene = scene_from_dict(data.get("scene"), path)
    goals, space = np.array(data["goals"]), data["observer"]
    observer = make_observer(goals, space, robot, data.get("camera"))
    trajectories = {e["label"]: np.array(e["trajectory"]) for e in data["results"]}
    urdf = data["robot"]["spec"] if data["robot"]["spec"] not in BUILTIN_ROBOTS else None
    options = dict(goals=goals, observer=observer, goal_index=data.get("goal_index", 0), urdf=urdf,
                   package_dirs=data["robot"].get("package_dirs") or ())
    if html:
        viz.export_html(html, robot, scene, trajectories, **options)
        return
    viz.show(robot, scene, trajectories, port=port, host=host, **options).wait(timeout)


def _view(args):
    data, _robot, _scene = load_result(args.result)
    if args.html:
        _serve(data, args.result, args.port, args.host, args.timeout, html=args.html)
        print(f"wrote {args.html}")
        return EXIT_OK
    _serve(data, args.result, args.port, args.host, args.timeout)
    return EXIT_OK


# ---- scenes, bench, demo, robots, info ----------------------------------------------------------

def mbm_dir():
    """Where ``make bench-data`` put MotionBenchMaker (``legible.motion_bench_maker``'s folder:
    ``$LEGIBLE_MBM_DIR`` or <repo>/data/mbm), or None when it is not there."""
    from .motion_bench_maker import motion_bench_maker_dir
    import legible as lg

    try:
        return motion_bench_maker_dir()
    except lg.FileError:
        return None


def _scenes(args):
    from . import scenes

    if args.write:
        import legible as lg
        name, path = args.write
        scene = load_scene(name) if name in ("table",) else None
        if scene is None:
            raise CliError(f"--write: built-in scenes are: table; got {name!r}")
        lg.io.save_moveit_scene(path, scene, name=name)
        print(f"wrote {path}")
        return EXIT_OK
    print("built-in scenes (legible plan --scene NAME):")
    print("  table                  the demo's table with two bottles in front of the WAM")
    print("built-in problem suites (legible.scenes):")
    print(f"  grasp_in_clutter       WAM, thesis §4.1.4: {len(scenes.grasp_in_clutter())} problems")
    print(f"  microwave_in_corner    WAM, Fig. 4.7: {len(scenes.microwave_in_corner())} problems")
    print("  two_basins             2-D point robot, Fig. 4.15: 1 problem")
    from .motion_bench_maker import motion_bench_maker_scenarios

    root = mbm_dir()
    if root is None:
        print("MotionBenchMaker: not present (`make bench-data` fetches it, or set LEGIBLE_MBM_DIR)")
        return EXIT_OK
    print(f"MotionBenchMaker problems ({root}; lg.motion_bench_maker.motion_bench_maker(robot, scenario, index),")
    print("  or problems/<scenario>_<robot>/sceneNNNN.yaml + requestNNNN.yaml for --scene/--request):")
    for robot in sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d, "problems"))):
        for scenario, n in motion_bench_maker_scenarios(robot).items():
            print(f"  {robot:8s} {scenario:28s} {n:4d} problems")
    return EXIT_OK


def _bench_dir():
    return os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "benchmarks")


def _bench(args):
    import importlib.util

    folder = _bench_dir()
    if not os.path.isdir(folder):
        raise CliError(f"benchmarks/ is part of the source tree, not of an installed package (looked in {folder})",
                       EXIT_FILE)
    names = sorted(f[len("bench_"):-3] for f in os.listdir(folder) if f.startswith("bench_") and f.endswith(".py"))
    if args.name in (None, "list"):
        print("benchmarks:", " ".join(names))
        return EXIT_OK
    if args.name not in names:
        raise CliError(f"bench: no benchmark {args.name!r} (available: {', '.join(names)})")
    spec = importlib.util.spec_from_file_location(f"bench_{args.name}", os.path.join(folder, f"bench_{args.name}.py"))
    module = importlib.util.module_from_spec(spec)
    sys.path.insert(0, folder)
    saved = os.environ.get("LEGIBLE_PROGRESS")
    if args.progress is not None:
        os.environ["LEGIBLE_PROGRESS"] = "1" if args.progress else "0"
    try:
        spec.loader.exec_module(module)
        module.main(args.args)
    finally:
        sys.path.remove(folder)
        if saved is None:
            os.environ.pop("LEGIBLE_PROGRESS", None)
        else:
            os.environ["LEGIBLE_PROGRESS"] = saved
    return EXIT_OK


def _demo(args):
    from . import demos

    demos.run_all(args.out, steps=args.steps or None)
    return EXIT_OK


def _robots(_args):
    from . import robots

    for name, make in (("PointRobot(2)", lambda: robots.PointRobot(2)),
                       ("PlanarArm([0.5, 0.4, 0.3])", lambda: robots.PlanarArm([0.5, 0.4, 0.3])),
                       ("wam7()", robots.wam7)):
        print(f"{name:28s} {make()!r}")
    return EXIT_OK


def _info(_args):
    from . import __version__

    print(f"legible {__version__}, numpy {np.__version__}, python {sys.version.split()[0]}")
    return EXIT_OK


def build_parser():
    parser = argparse.ArgumentParser(prog="legible", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-v", "--verbose", action="count", default=0, help="log progress (-vv: solver iterations)")
    sub = parser.add_subparsers(dest="command", required=True)

    plan = sub.add_parser("plan", help="plan predictable, legible, deceptive or functional motion; write a result file",
                          epilog=_PLAN_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    plan.add_argument("--robot", required=True, help=f"a built-in robot ({', '.join(BUILTIN_ROBOTS)}) or a URDF file")
    plan.add_argument("--base", help="URDF base link (default: the root link)")
    plan.add_argument("--tip", help="URDF tip link (default: the only leaf link)")
    plan.add_argument("--package-dir", action="append", default=[],
                      help="where package://NAME/... resolves (DIR/NAME/...); default the URDF's folder")
    plan.add_argument("--srdf", help="SRDF file (disabled collision pairs, planning groups)")
    plan.add_argument("--group", help="SRDF planning group (gives base and tip), e.g. panda_arm")
    plan.add_argument("--scene", help="MoveIt PlanningScene YAML, or a built-in scene (table, none)")
    plan.add_argument("--request", help="MoveIt MotionPlanRequest YAML giving the start and a joint goal")
    plan.add_argument("--start", help="start configuration, e.g. 0,-0.5,0,2,0,0.5,0")
    plan.add_argument("--goal", help="one goal (a configuration, or x,y,z for a tip observer)")
    plan.add_argument("--goals", nargs="+", help="candidate goals the observer considers, one argument each")
    plan.add_argument("--goal-index", type=int, default=0, help="which of --goals the robot reaches (default 0)")
    plan.add_argument("--observer", choices=("configuration", "end_effector", "camera"), default="configuration",
                      help="the space the observer watches (default configuration)")
    plan.add_argument("--camera", nargs=2, metavar=("EYE", "TARGET"),
                      help="where a camera observer stands and looks (x,y,z each); needs --observer camera")
    plan.add_argument("--mode", nargs="+", choices=MODES, default=["legible"],
                      help="one or more kinds of motion, planned side by side (default legible)")
    plan.add_argument("--trust-region", type=float, default=None,
                      help="beta as a factor of the predictable trajectory's cost C (e.g. 1.5): C[xi] <= 1.5 C_pred")
    plan.add_argument("--waypoints", type=int, default=100, help="N waypoints (default 100)")
    plan.add_argument("--time-limit", type=float, default=1.0, help="functional planner's time limit, s (default 1)")
    plan.add_argument("--seed", type=int, default=0, help="seed of the functional planner (default 0)")
    plan.add_argument("--retime", choices=("topp", "planned", "none"), default="topp",
                      help="time parameterisation stored in the result (default topp; see legible.timing)")
    plan.add_argument("--velocity-scaling", type=float, default=1.0, help="fraction of the URDF velocity limits")
    plan.add_argument("--out", required=True, help="result file (JSON) to write")
    plan.add_argument("--plot", help="also write a PNG: traces and P(goal | snippet)")
    plan.add_argument("--view", action="store_true", help="then open the 3-D viewer")
    for p in (plan,):
        p.add_argument("--port", type=int, default=0, help="viewer port (default: a free one)")
        p.add_argument("--host", default="127.0.0.1", help="viewer address (default 127.0.0.1)")
        p.add_argument("--timeout", type=float, default=None, help="stop the viewer after this many seconds")
    plan.set_defaults(func=_plan)

    view = sub.add_parser("view", help="show a result file in the 3-D viewer (browser)",
                          epilog="examples:\n  legible view wam.json --port 8080\n  legible view wam.json --html wam.html",
                          formatter_class=argparse.RawDescriptionHelpFormatter)
    view.add_argument("result", help="a result file written by legible plan")
    view.add_argument("--port", type=int, default=0, help="port (default: a free one)")
    view.add_argument("--host", default="127.0.0.1", help="address (default 127.0.0.1)")
    view.add_argument("--timeout", type=float, default=None, help="stop after this many seconds (default: Ctrl-C)")
    view.add_argument("--html", help="instead of serving, write a self-contained HTML page of the motion")
    view.set_defaults(func=_view)

    scenes = sub.add_parser("scenes", help="list built-in and MotionBenchMaker problems",
                            epilog="example:\n  legible scenes --write table table.yaml   # as a MoveIt PlanningScene",
                            formatter_class=argparse.RawDescriptionHelpFormatter)
    scenes.add_argument("--write", nargs=2, metavar=("NAME", "FILE"), help="write a built-in scene as MoveIt YAML")
    scenes.set_defaults(func=_scenes)

    bench = sub.add_parser("bench", help="run one benchmark script of benchmarks/ (source tree)",
                           epilog="examples:\n  legible bench list\n  legible bench timing --out /tmp/results",
                           formatter_class=argparse.RawDescriptionHelpFormatter)
    bench.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                       help="progress bars on stderr (default: on a terminal unless CI or LEGIBLE_PROGRESS=0 is set)")
    bench.add_argument("name", nargs="?", help="benchmark name (bench_NAME.py), or 'list'")
    bench.add_argument("args", nargs=argparse.REMAINDER, help="arguments for the benchmark (e.g. --out DIR --quick)")
    bench.set_defaults(func=_bench)

    demo = sub.add_parser("demo", help="run the main job on the built-in scenes, write figures")
    demo.add_argument("--out", default="out", help="output directory (default: out)")
    demo.add_argument("--steps", nargs="*", help="run only these demo steps")
    demo.set_defaults(func=_demo)
    sub.add_parser("robots", help="list the built-in robots").set_defaults(func=_robots)
    sub.add_parser("info", help="print versions").set_defaults(func=_info)
    return parser


_NUMBER_LIST = re.compile(r"^-\d*\.?\d+([eE][-+]?\d+)?(,[-+]?\d*\.?\d*([eE][-+]?\d+)?)+$")


def _protect_negative_lists(argv):
    """argparse reads "-0.4,1" as an option; a leading space keeps such number lists values."""
    return [" " + a if _NUMBER_LIST.match(a) else a for a in argv]


def main(argv=None):
    """Entry point of the ``legible`` command; returns the exit code."""
    argv = _protect_negative_lists(sys.argv[1:] if argv is None else list(argv))
    args = build_parser().parse_args(argv)
    if args.verbose:
        from . import log
        log.set_verbose(args.verbose)
    import legible as lg

    try:
        return args.func(args)
    except CliError as err:
        print(f"legible {args.command}: error: {err}", file=sys.stderr)
        return err.code
    except (OSError, lg.ModelError) as err:  # lg.FileError is an OSError; so is an unwritable --out
        print(f"legible {args.command}: error: {err}", file=sys.stderr)
        return EXIT_FILE
    except lg.PlanningError as err:
        print(f"legible {args.command}: planning failed: {err}", file=sys.stderr)
        return EXIT_FAILED
    except (lg.InvalidArgumentError, ValueError) as err:
        print(f"legible {args.command}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        logging.getLogger("legible").info("interrupted")
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
