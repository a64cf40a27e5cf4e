"""Fuzzing of the file loaders and the ``legible`` command (issue 17).

The strategies draw documents as text: a valid seed document (a MoveIt PlanningScene or
MotionPlanRequest, a trajectory in JSON / CSV / MoveIt YAML, a URDF with meshes plus an SRDF),
then structural mutations (a value replaced by a hostile one: None, a string, NaN, 1e300, a
huge or empty list, a nested mapping) and textual ones (bytes deleted, inserted, duplicated).
The worker writes the files into a fresh directory and loads them. A loader must return or
raise a typed error (fuzzlib's classification); the CLI must return one of its documented exit
codes (docs/tools/cli.md: 0 ok, 1 planner did not succeed, 2 usage, 3 file, 4 dependency) and
never let an exception out (that is a traceback for the user).
"""

import copy
import io
import json
import os
import tempfile

import numpy as np
from hypothesis import strategies as st

HOSTILE = [None, "", "x", "nan", float("nan"), float("inf"), -1.0, 0, 1e300, -1e300, 2**63, [], {}, [[]],
           [1.0] * 5000, {"a": {"b": {"c": [1, 2]}}}, True, "\udcff", "é" * 3, "../../etc/passwd"]
TEXT_INSERTS = ['"', "'", "<", ">", "/>", "<a>", "&", "\x00", "é", ":", "- ", "{", "[", "\n  ", ",", "*a", "&a ", "!!python/object:os.system"]

# ------------------------------------------------------------------ seed documents


def _pose(x=0.0, y=0.0, z=0.0):
    return {"position": {"x": x, "y": y, "z": z}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}


def scene_seed():
    return {"name": "fz", "robot_state": {"multi_dof_joint_state": {"joint_names": ["virtual_joint"],
                                                                   "transforms": [{"translation": {"x": 0, "y": 0, "z": 0},
                                                                                   "rotation": {"x": 0, "y": 0, "z": 0, "w": 1}}]}},
            "fixed_frame_transforms": [{"header": {"frame_id": "world"}, "child_frame_id": "table_frame",
                                        "transform": {"translation": {"x": 0.5, "y": 0, "z": 0},
                                                      "rotation": {"x": 0, "y": 0, "z": 0, "w": 1}}}],
            "world": {"collision_objects": [
                {"id": "box", "header": {"frame_id": "world"}, "pose": _pose(0.6, 0.0, 0.1), "operation": 0,
                 "primitives": [{"type": "box", "dimensions": [0.1, 0.2, 0.3]}], "primitive_poses": [_pose()]},
                {"id": "bottle", "header": {"frame_id": "table_frame"}, "operation": 0,
                 "primitives": [{"type": "cylinder", "dimensions": [0.2, 0.04]}, {"type": "sphere", "dimensions": [0.05]}],
                 "primitive_poses": [_pose(0, 0.2, 0.1), _pose(0, 0.2, 0.25)]},
                {"id": "tri", "header": {"frame_id": "world"}, "pose": _pose(0.4, -0.3, 0.0),
                 "meshes": [{"vertices": [{"x": 0, "y": 0, "z": 0}, {"x": 0.1, "y": 0, "z": 0},
                                          {"x": 0, "y": 0.1, "z": 0}, {"x": 0, "y": 0, "z": 0.1}],
                             "triangles": [{"vertex_indices": [0, 2, 1]}, {"vertex_indices": [0, 1, 3]},
                                           {"vertex_indices": [0, 3, 2]}, {"vertex_indices": [1, 2, 3]}]}],
                 "mesh_poses": [_pose()]},
                {"id": "file_mesh", "header": {"frame_id": "world"}, "pose": _pose(0.3, 0.3, 0.0),
                 "meshes": [{"resource": "package://fzpkg/meshes/part.stl", "dimensions": [1.0, 1.0, 1.0]}],
                 "mesh_poses": [_pose()]}]}}


WAM_JOINTS = [f"wam_joint{i}" for i in range(1, 8)]


def request_seed():
    start = [0.0, -0.5, 0.0, 2.0, 0.0, 0.5, 0.0]
    joint_goal = {"joint_constraints": [{"joint_name": n, "position": v, "tolerance_above": 1e-3,
                                         "tolerance_below": 1e-3, "weight": 1.0}
                                        for n, v in zip(WAM_JOINTS, [0.4, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])]}
    pose_goal = {"position_constraints": [{"link_name": "wam_hand", "target_point_offset": {"x": 0, "y": 0, "z": 0},
                                           "constraint_region": {"primitives": [{"type": "box", "dimensions": [0.02, 0.02, 0.02]}],
                                                                 "primitive_poses": [_pose(0.6, 0.2, 0.3)]}}],
                 "orientation_constraints": [{"link_name": "wam_hand", "orientation": {"x": 0, "y": 0, "z": 0, "w": 1},
                                              "absolute_x_axis_tolerance": 0.1, "absolute_y_axis_tolerance": 0.1,
                                              "absolute_z_axis_tolerance": 3.2, "parameterization": 0}]}
    return joint_goal, pose_goal, {"group_name": "arm", "allowed_planning_time": 1.0,
                                   "start_state": {"joint_state": {"name": WAM_JOINTS, "position": start}}}


def trajectory_seed(n=4, dof=3):
    names = [f"j{i}" for i in range(dof)]
    times = [0.1 * i for i in range(n)]
    q = [[0.1 * i + 0.01 * j for j in range(dof)] for i in range(n)]
    return names, times, q


def urdf_with_meshes(mesh_refs, scales):
    links = ['<link name="base"/>']
    joints = []
    for i, (ref, scale) in enumerate(zip(mesh_refs, scales), start=1):
        links.append(f'<link name="l{i}"><collision><origin xyz="0 0 0.1"/><geometry><mesh filename="{ref}" '
                     f'scale="{scale} {scale} {scale}"/></geometry></collision></link>')
        joints.append(f'<joint name="j{i}" type="revolute"><parent link="{"base" if i == 1 else f"l{i - 1}"}"/>'
                      f'<child link="l{i}"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>'
                      f'<limit lower="-2" upper="2" effort="1" velocity="1"/></joint>')
    return f'<robot name="fzmesh">{"".join(links)}{"".join(joints)}</robot>'


SRDF_SEED = ('<robot name="fzmesh"><group name="arm"><chain base_link="base" tip_link="l{n}"/></group>'
             '<group_state name="home" group="arm">{states}</group_state>'
             '<disable_collisions link1="l1" link2="l2" reason="Adjacent"/>'
             '<disable_collisions link1="base" link2="l1" reason="Adjacent"/></robot>')

# ------------------------------------------------------------------ mutations


@st.composite
def mutated_tree(draw, doc, max_edits=3):
    """``doc`` with up to ``max_edits`` values (at any depth) replaced by hostile ones, or
    entries dropped."""
    doc = copy.deepcopy(doc)
    for _ in range(draw(st.integers(0, max_edits))):
        paths = []

        def walk(node, path):
            paths.append(path)
            if isinstance(node, dict):
                for k, v in node.items():
                    walk(v, path + (k,))
            elif isinstance(node, list):
                for i, v in enumerate(node):
                    walk(v, path + (i,))
        walk(doc, ())
        path = draw(st.sampled_from(paths[1:])) if len(paths) > 1 else ()
        if not path:
            break
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        if draw(st.integers(0, 4)) == 0:
            del parent[path[-1]]
        else:
            parent[path[-1]] = copy.deepcopy(draw(st.sampled_from(HOSTILE)))
    return doc


@st.composite
def mutated_text(draw, text, max_edits=2):
    for _ in range(draw(st.sampled_from([0, 0, 1, max_edits]))):
        if not text:
            break
        pos = draw(st.integers(0, len(text) - 1))
        op = draw(st.sampled_from(["delete", "insert", "duplicate", "truncate"]))
        if op == "delete":
            text = text[:pos] + text[pos + draw(st.integers(1, 12)):]
        elif op == "insert":
            text = text[:pos] + draw(st.sampled_from(TEXT_INSERTS)) + text[pos:]
        elif op == "duplicate":
            text = text[:pos] + text[pos:pos + 60] + text[pos:]
        else:
            text = text[:pos]
    return text


def _yaml(doc):
    import yaml
    try:
        return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, allow_unicode=True)
    except (yaml.YAMLError, UnicodeError):
        return "{}"


# A mesh file as the worker writes it: valid (binary/ASCII STL, OBJ), corrupt or missing.
MESH_FILES = ["stl_binary", "stl_ascii", "obj", "empty", "garbage", "truncated_stl", "huge_count_stl",
              "degenerate_obj", "nan_obj", "missing"]


@st.composite
def scene_file_args(draw):
    doc = draw(mutated_tree(scene_seed()))
    return draw(mutated_text(_yaml(doc))), draw(st.sampled_from(MESH_FILES)), draw(st.sampled_from([True, True, False]))


@st.composite
def request_file_args(draw):
    joint_goal, pose_goal, base = request_seed()
    doc = dict(base, goal_constraints=[draw(st.sampled_from([joint_goal, pose_goal]))])
    if draw(st.integers(0, 5)) == 0:
        doc["goal_constraints"].append(copy.deepcopy(joint_goal))
    doc = draw(mutated_tree(doc))
    return draw(mutated_text(_yaml(doc))), draw(st.sampled_from(["wam7", "names", "none"]))


@st.composite
def trajectory_file_args(draw):
    fmt = draw(st.sampled_from(["json", "csv", "yaml", "display_yaml"]))
    names, times, q = trajectory_seed(draw(st.integers(1, 5)), draw(st.integers(1, 4)))
    if fmt == "json":
        doc = {"format": "legible.timed_trajectory", "times": times, "positions": q, "velocities": q, "accelerations": q, "joint_names": names,
               "method": "fz"}
        text = json.dumps(draw(mutated_tree(doc)), allow_nan=True)
    elif fmt == "csv":
        header = ["time"] + names + ([f"{n}.velocity" for n in names] if draw(st.booleans()) else [])
        rows = [[t] + row + (row if len(header) > len(names) + 1 else []) for t, row in zip(times, q)]
        doc = draw(mutated_tree({"header": header, "rows": rows}))
        out = io.StringIO()
        rows = doc.get("rows", [])
        for row in [doc.get("header", [])] + (rows if isinstance(rows, list) else [rows]):
            out.write(",".join(str(x) for x in (row if isinstance(row, list) else [row])) + "\n")
        text = out.getvalue()
    else:
        points = [{"positions": row, "velocities": [], "accelerations": [],
                   "time_from_start": {"sec": int(t), "nanosec": int(round((t % 1) * 1e9))}}
                  for t, row in zip(times, q)]
        msg = {"joint_trajectory": {"header": {"frame_id": ""}, "joint_names": names, "points": points}}
        if fmt == "display_yaml":
            msg = {"model_id": "fz", "trajectory": [msg]}
        text = _yaml(draw(mutated_tree(msg)))
    return fmt, draw(mutated_text(text)), draw(st.sampled_from([0, 0, 1, -1]))


@st.composite
def urdf_mesh_args(draw):
    n = draw(st.integers(1, 3))
    refs = [draw(st.sampled_from(["package://fzpkg/meshes/part.stl", "package://fzpkg/meshes/part.obj",
                                  "meshes/part.stl", "file://{dir}/fzpkg/meshes/part.stl",
                                  "package://fzpkg/../outside.stl", "package://other/part.stl",
                                  "package://fzpkg/meshes/part.dae", "package://", "{dir}/fzpkg/meshes/part.obj"]))
            for _ in range(n)]
    scales = [draw(st.sampled_from([1.0, 1.0, 0.5, 0.0, -1.0, 1e-300, 1e299, "nan", "inf"])) for _ in range(n)]
    urdf = draw(mutated_text(urdf_with_meshes(refs, scales), 1))
    states = "".join(f'<joint name="j{i}" value="{draw(st.sampled_from(["0", "0.5", "nan", "9", "x"]))}"/>'
                     for i in range(1, n + 1))
    srdf = draw(st.one_of(st.none(), st.just(SRDF_SEED.format(n=n, states=states)).flatmap(lambda s: mutated_text(s, 2))))
    as_file = draw(st.booleans())
    return (urdf, srdf, draw(st.sampled_from(MESH_FILES)), draw(st.sampled_from(["pkg", "parent", "none"])),
            as_file, draw(st.sampled_from([None, "arm", "nope"])))


# ------------------------------------------------------------------ CLI argument strategies

_NUM_LISTS = ["0,0", "0,-0.5,0,2,0,0.5,0", "0.4,0.6,0,1.6,0,0.4,0", "-0.4,1", "0.4,1", "0.669,0.251,0.08",
              "nan,0", "1e300,0", "a,b", "", ",", "0,,0", "inf", "-1e-400,2", "0 0"]


def _pick(good, bad):
    """A good value about nine times in ten, else a bad one (hypothesis favours small indices,
    so the good values come first)."""
    return st.sampled_from(list(good) * max(1, 9 * len(bad) // len(good)) + list(bad))


@st.composite
def cli_args(draw):
    """An argv for ``legible``: mostly a plan over built-in robots and scene files with small
    budgets (each option good nine times in ten), sometimes another subcommand, sometimes
    garbage. Paths with {dir} are made by the worker (a scene YAML, a request YAML, a URDF with
    meshes and its SRDF, a result JSON, or files that do not exist)."""
    kind = draw(st.sampled_from(["plan"] * 6 + ["view", "scenes", "robots", "info", "garbage"]))
    if kind == "garbage":
        return draw(st.lists(st.sampled_from(["plan", "--robot", "wam7", "--out", "-v", "-vv", "--help", "--mode",
                                              "legible", "\x00", "é", "--", "-", "--goal", "0,0", "view", "{dir}/r.json"]),
                             max_size=6))
    if kind in ("robots", "info"):
        return [kind]
    if kind == "scenes":
        return ["scenes"] + draw(st.sampled_from([[], ["--write", "table", "{dir}/t.yaml"], ["--write", "nope", "{dir}/t.yaml"],
                                                  ["--write", "table", "{dir}/no/such/dir/t.yaml"], ["--write", "table"]]))
    if kind == "view":
        return ["view", draw(_pick(["{dir}/result.json"], ["{dir}/bad.json", "{dir}/missing.json", "{dir}/scene.yaml"])),
                "--html", "{dir}/v.html"]
    robot = draw(_pick(["point2", "planar3", "wam7", "{dir}/robot.urdf"], ["{dir}/missing.urdf"]))
    dof = {"point2": 2, "planar3": 3, "wam7": 7}.get(robot, 2)
    starts = {2: "0,0", 3: "0,0.3,0.2", 7: "0,-0.5,0,2,0,0.5,0"}
    goal_list = {2: ["0.4,1", "-0.4,1"], 3: ["0.5,0.2,0.1", "-0.5,0.2,0.1"],
                 7: ["0.4,0.6,0,1.6,0,0.4,0", "-0.4,0.6,0,1.6,0,0.4,0"]}[dof]
    argv = ["plan", "--robot", robot, "--out", draw(_pick(["{dir}/out.json"], ["{dir}/no/dir/out.json", "{dir}"]))]
    argv += ["--start", draw(_pick([starts[dof]], _NUM_LISTS))]
    if draw(st.integers(0, 4)):
        argv += ["--goals"] + draw(_pick([goal_list], [goal_list[:1], goal_list * 2, [goal_list[0], "nan,0"], []]))
    else:
        argv += ["--goal", draw(_pick(goal_list, _NUM_LISTS))]
    argv += ["--mode"] + draw(st.lists(_pick(["predictable", "legible", "deceptive", "functional"], ["bogus"]),
                                       min_size=1, max_size=2, unique=True))
    argv += ["--waypoints", draw(_pick(["12", "8"], ["3", "2", "0", "-5", "x", "100000000"]))]
    if draw(st.booleans()):
        argv += ["--time-limit", draw(_pick(["0.2"], ["0", "-1", "nan", "inf", "1e-9"]))]
    if draw(st.booleans()):
        argv += ["--trust-region", draw(_pick(["1.5", "1.2"], ["0.5", "0", "-1", "nan", "inf"]))]
    if draw(st.booleans()):
        argv += ["--goal-index", draw(_pick(["0", "1"], ["-1", "5", "2147483648"]))]
    if draw(st.booleans()):
        argv += ["--scene", draw(_pick(["table", "none", "{dir}/scene.yaml"], ["{dir}/bad.yaml", "{dir}/missing.yaml"]))]
    if robot == "wam7" and draw(st.integers(0, 3)) == 0:
        argv += ["--request", draw(_pick(["{dir}/request.yaml"], ["{dir}/bad.yaml", "{dir}/missing.yaml"]))]
    if draw(st.integers(0, 4)) == 0:
        argv += ["--observer", draw(st.sampled_from(["end_effector", "camera", "configuration"]))]
    if draw(st.integers(0, 5)) == 0:
        argv += ["--retime", draw(st.sampled_from(["topp", "planned", "none"])),
                 "--velocity-scaling", draw(_pick(["1", "0.5"], ["0", "-1", "nan"]))]
    if robot.endswith("robot.urdf") and draw(st.booleans()):
        argv += ["--srdf", draw(_pick(["{dir}/robot.srdf"], ["{dir}/missing.srdf"])), "--group", draw(_pick(["arm"], ["nope"]))]
    return argv


# ------------------------------------------------------------------ worker side


def _write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(path, mode, **({} if mode == "wb" else {"encoding": "utf-8", "errors": "surrogateescape"})) as f:
        f.write(data)


def _tetra():
    v = np.array([[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0], [0, 0, 0.05]], np.float32)
    t = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    return v, t


def _mesh_bytes(kind, ext):
    """The bytes of a mesh file of the given kind (None: do not write one)."""
    v, tris = _tetra()
    if kind == "missing":
        return None
    if kind == "empty":
        return b""
    if kind == "garbage":
        return bytes(range(256)) * 3
    if ext == ".obj" or kind in ("obj", "degenerate_obj", "nan_obj"):
        if kind == "degenerate_obj":
            return b"v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n"
        if kind == "nan_obj":
            return b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n"
        return ("".join(f"v {a} {b} {c}\n" for a, b, c in v) + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in tris)).encode()
    if kind == "stl_ascii":
        body = "".join("facet normal 0 0 0\nouter loop\n" + "".join(f"vertex {x} {y} {z}\n" for x, y, z in v[list(t)])
                       + "endloop\nendfacet\n" for t in tris)
        return f"solid fz\n{body}endsolid fz\n".encode()
    tri_bytes = b"".join(np.zeros(3, np.float32).tobytes() + v[list(t)].tobytes() + b"\0\0" for t in tris)
    count = len(tris) if kind != "huge_count_stl" else 2**31
    data = b"\0" * 80 + np.uint32(count).tobytes() + tri_bytes
    return data[:100] if kind == "truncated_stl" else data


def _mesh_tree(root, kind):
    for name in ("part.stl", "part.obj", "part.dae"):
        data = _mesh_bytes(kind, os.path.splitext(name)[1])
        if data is not None:
            _write(os.path.join(root, "fzpkg", "meshes", name), data)
    _write(os.path.join(root, "outside.stl"), _mesh_bytes("stl_binary", ".stl"))


def call(entry, args):
    """Runs one file or CLI entry point in the worker; returns the invariant violations."""
    import legible as lg
    out = []
    with tempfile.TemporaryDirectory(prefix="lgfz") as d:
        if entry == "io.load_moveit_scene":
            text, mesh_kind, give_pkg = args
            _mesh_tree(d, mesh_kind)
            path = os.path.join(d, "scene.yaml")
            _write(path, text)
            scene = lg.io.load_moveit_scene(path, package_dirs=[d] if give_pkg else [])
            if len(scene):
                lo, hi = scene.bounds()
                if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
                    out.append("non-finite bounds of a loaded scene")
                again = lg.io.scene_from_moveit(lg.io.scene_to_moveit(scene))
                if len(again) != len(scene):
                    out.append("a loaded scene does not survive scene_to_moveit -> scene_from_moveit")
        elif entry == "io.load_request":
            text, robot = args
            path = os.path.join(d, "request.yaml")
            _write(path, text)
            kwargs = {"wam7": {"robot": lg.robots.wam7()}, "names": {"joint_names": WAM_JOINTS}, "none": {}}[robot]
            req = lg.io.load_request(path, **kwargs)
            for name in ("start", "goals", "tolerances"):
                v = getattr(req, name)
                if v is not None and not np.isfinite(np.asarray(v, float)).all():
                    out.append(f"non-finite request.{name} accepted")
        elif entry == "trajectory_io.load":
            fmt, text, index = args
            path = os.path.join(d, "traj." + {"json": "json", "csv": "csv"}.get(fmt, "yaml"))
            _write(path, text)
            traj = lg.trajectory_io.load(path, **({"index": index} if fmt == "display_yaml" else {}))
            for name in ("times", "positions", "velocities", "accelerations"):
                v = np.asarray(getattr(traj, name))
                if v.dtype.kind != "f" or not np.isfinite(v).all():
                    out.append(f"non-finite or non-float trajectory.{name} accepted")
            if np.any(np.diff(np.asarray(traj.times)) < 0):
                out.append("decreasing times accepted")
        elif entry == "robot.from_urdf_meshes":
            urdf, srdf, mesh_kind, pkg, as_file, group = args
            _mesh_tree(d, mesh_kind)
            urdf = urdf.replace("{dir}", d)
            kwargs = {"package_dirs": {"pkg": [d], "parent": [os.path.join(d, "fzpkg")], "none": []}[pkg]}
            source = urdf
            if as_file:
                source = os.path.join(d, "fzpkg", "robot.urdf")
                _write(source, urdf)
            if srdf is not None:
                kwargs["srdf"] = srdf
                if group:
                    kwargs["group"] = group
            if "group" not in kwargs:
                kwargs.update(base="base", tip="l1")
            robot = lg.Robot.from_urdf(source, **kwargs)
            q = np.zeros(robot.dof)
            _finite_arrays_local(np.asarray(robot.fk(q)), "fk", out)
            checker = lg.CollisionChecker(robot, lg.Scene())
            checker.in_collision(q)
        elif entry == "cli":
            out += _run_cli(args, d)
        else:
            raise KeyError(entry)
    return out


def _finite_arrays_local(a, where, out):
    if a.dtype.kind == "f" and np.isnan(a).any():
        out.append(f"NaN in returned array {where}")


def _cli_files(d):
    import legible as lg
    from legible.demos.legibility import table_scene
    lg.io.save_moveit_scene(os.path.join(d, "scene.yaml"), table_scene())
    _write(os.path.join(d, "bad.yaml"), "world: {collision_objects: [{id: 3, primitives: nan}]}\n")
    _write(os.path.join(d, "bad.json"), '{"format": "legible.plan_result", "results": [{"trajectory": "x"}]}')
    _, _, base = request_seed()
    joint_goal, _, _ = request_seed()
    _write(os.path.join(d, "request.yaml"), _yaml(dict(base, goal_constraints=[joint_goal])))
    _mesh_tree(d, "stl_binary")
    _write(os.path.join(d, "robot.urdf"), urdf_with_meshes(["package://fzpkg/meshes/part.stl"] * 2, [1.0, 1.0]))
    _write(os.path.join(d, "robot.srdf"), SRDF_SEED.format(n=2, states='<joint name="j1" value="0"/>'))


def _run_cli(argv, d):
    """Calls legible.cli.main(argv) in this (worker) process with stdout/stderr captured."""
    import contextlib
    from legible import cli
    out = []
    _cli_files(d)
    argv = [a.replace("{dir}", d) for a in argv]
    if "view" in argv and "--html" not in argv:
        return out  # the viewer would serve forever; only its --html form is fuzzed
    if "view" in argv:  # a real result file to view
        plan = ["plan", "--robot", "point2", "--start", "0,0", "--goals", "0.4,1", "-0.4,1", "--waypoints", "8",
                "--mode", "predictable", "--out", os.path.join(d, "result.json")]
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            cli.main(plan)
    stderr = io.StringIO()
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(stderr):
            code = cli.main(argv)
    except SystemExit as e:  # argparse: --help (0) and usage errors (2)
        code = e.code
        if code not in (0, 2):
            out.append(f"argparse exit code {code!r}")
        return out
    except BaseException as e:
        out.append(f"exception escaped the CLI (a traceback for the user): {type(e).__name__}: {e}"[:300])
        return out
    if os.environ.get("LEGIBLE_FUZZ_CLI_LOG"):
        with open(os.environ["LEGIBLE_FUZZ_CLI_LOG"], "a") as f:
            f.write(f"{code} {stderr.getvalue().strip()[:150]!r}\n")
    if code not in (0, 1, 2, 3, 4):
        out.append(f"exit code {code!r} outside the documented 0-4")
    if "Traceback" in stderr.getvalue():
        out.append("traceback printed on stderr")
    return out


ENTRY_POINTS = {
    "io.load_moveit_scene": scene_file_args(),
    "io.load_request": request_file_args(),
    "trajectory_io.load": trajectory_file_args(),
    "robot.from_urdf_meshes": urdf_mesh_args(),
    "cli": cli_args(),
}
