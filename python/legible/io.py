"""MoveIt planning scenes and motion plan requests as YAML files.

The public problem sets of the field (MotionBenchMaker, robowflex) ship a planning problem as
two YAML files: a ``moveit_msgs/PlanningScene`` (the world's collision objects) and a
``moveit_msgs/MotionPlanRequest`` (the start state and the goal constraints). This module reads
both into the project's types and writes them back:

- ``load_moveit_scene(path) -> Scene``, ``save_moveit_scene(path, scene)``;
- ``load_request(path, robot=None) -> MotionPlanRequest`` (unpacks as ``start, goal``),
  ``save_request(path, start, goal, joint_names=...)``. Goals are joint constraints, or a
  position and/or orientation constraint on the tip, read into a ``GoalRegion`` (a pose goal
  that ``chomp`` and ``plan_functional`` take directly).

What is read, and how (MoveIt's message semantics):

- Collision objects with ``primitives`` (box: full sizes; sphere: radius; cylinder: height then
  radius, along the local z axis) and ``meshes`` (inline ``vertices`` and ``triangles``; or, as
  robowflex writes them, a ``resource`` file path with ``dimensions`` as the scale). An object's
  ``pose`` (if present) composes with each shape's pose; an object with several shapes becomes
  several scene objects named ``id/0``, ``id/1``, ...
- Positions as ``[x, y, z]`` or ``{x: , y: , z: }``; quaternions as ``[x, y, z, w]`` or
  ``{x: , y: , z: , w: }``. An all-zero quaternion means the identity (as in MoveIt); any other
  quaternion must have a norm within 1e-3 of 1 (printed precision) and is normalised.
- Frames: an object's ``header.frame_id`` may be empty, the planning frame (``world``) or a
  frame of ``fixed_frame_transforms``. The scene is expressed in the robot's root frame: the
  pose of the root link given by the ``virtual_joint`` of ``robot_state`` (identity when absent)
  is divided out.
- Not read: the allowed collision matrix (the robot's self-collision filter comes from its
  SRDF, see ``Robot.from_urdf(..., srdf=)``), attached objects, colours. Planes, cones, octomaps
  and objects whose operation is not ADD are rejected with an error.

Every error is a ``legible.FileError`` that names the file and the field, e.g.
``scene0001.yaml: world.collision_objects[3] ('Cube1').primitives[0].dimensions: ...``.
Writing uses plain YAML lists of floats printed to round-trip precision: loading what was
written gives back the same joint arrays bit for bit and the same poses to about 1e-15 (a
rotation passes through a quaternion).
"""

from __future__ import annotations

import dataclasses
import os
from typing import Optional, Sequence

import numpy as np
import yaml
from scipy.spatial.transform import Rotation

from ._core import FileError, Scene

__all__ = ["load_moveit_scene", "save_moveit_scene", "scene_from_moveit", "scene_to_moveit",
           "MotionPlanRequest", "load_request", "save_request", "request_from_moveit",
           "request_to_moveit"]

_PLANNING_FRAME = "world"
# libyaml's parser when PyYAML was built with it (about 10x faster on MBM's scenes).
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_Dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


class _Where:
    """A position in a parsed YAML document, for error messages: file and field path."""

    def __init__(self, source: str, field: str = ""):
        self.source, self.field = source, field

    def __truediv__(self, key) -> "_Where":
        part = f"[{key}]" if isinstance(key, int) else (f".{key}" if self.field else str(key))
        return _Where(self.source, self.field + part)

    def fail(self, message: str):
        raise FileError(f"{self.source}: {self.field or '(document)'}: {message}")


def _get(where: _Where, mapping, key, default=KeyError):
    if not isinstance(mapping, dict):
        where.fail(f"expected a mapping, got {type(mapping).__name__}")
    if key not in mapping:
        if default is KeyError:
            (where / key).fail("missing")
        return default
    return mapping[key]


def _list(where: _Where, value) -> list:
    if not isinstance(value, list):
        where.fail(f"expected a list, got {type(value).__name__}")
    return value


def _numbers(where: _Where, value, n: Optional[int] = None, keys: Sequence[str] = ()) -> np.ndarray:
    """A vector of finite numbers from a YAML list (or a mapping with `keys`, as ROS writes it)."""
    if isinstance(value, dict) and keys:
        missing = [k for k in keys if k not in value]
        if missing:
            where.fail(f"missing {', '.join(missing)}")
        value = [value[k] for k in keys]
    if not isinstance(value, list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                              for v in value):
        where.fail(f"expected a list of numbers, got {value!r}")
    if n is not None and len(value) != n:
        where.fail(f"expected {n} numbers, got {len(value)}")
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        where.fail(f"numbers must be finite, got {value!r}")
    return arr


def _rotation(where: _Where, value) -> np.ndarray:
    q = _numbers(where, value, 4, ("x", "y", "z", "w"))
    norm = np.linalg.norm(q)
    if norm == 0.0:
        return np.eye(3)
    if abs(norm - 1.0) > 1e-3:
        where.fail(f"quaternion (x, y, z, w) must have unit norm, got norm {norm:.6g}")
    return Rotation.from_quat(q / norm).as_matrix()


def _pose(where: _Where, value) -> np.ndarray:
    """A 4x4 transform from a geometry_msgs/Pose (position, orientation)."""
    T = np.eye(4)
    if value is None:
        return T
    T[:3, 3] = _numbers(where / "position", _get(where, value, "position"), 3, ("x", "y", "z"))
    T[:3, :3] = _rotation(where / "orientation", _get(where, value, "orientation"))
    return T


def _transform(where: _Where, value) -> np.ndarray:
    """A 4x4 transform from a geometry_msgs/Transform (translation, rotation)."""
    T = np.eye(4)
    T[:3, 3] = _numbers(where / "translation", _get(where, value, "translation"), 3, ("x", "y", "z"))
    T[:3, :3] = _rotation(where / "rotation", _get(where, value, "rotation"))
    return T


def _read_yaml(path) -> dict:
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.load(f, Loader=_Loader)
    except OSError as e:
        raise FileError(f"cannot read {path}: {e.strerror or e}") from None
    except yaml.YAMLError as e:
        raise FileError(f"{path}: not valid YAML: {e}") from None
    if not isinstance(data, dict):
        raise FileError(f"{path}: expected a YAML mapping at the top level, got {type(data).__name__}")
    return data


def _write_yaml(path, data: dict):
    path = os.fspath(path)
    try:
        with open(path, "w", encoding="utf-8") as f:
            yaml.dump(data, f, Dumper=_Dumper, default_flow_style=None, sort_keys=False)
    except OSError as e:
        raise FileError(f"cannot write {path}: {e.strerror or e}") from None


# ---------------------------------------------------------------- planning scenes

def _frames(where: _Where, data: dict) -> dict:
    """Fixed frames of the scene: frame id -> 4x4 pose in the planning frame. The planning
    frame is the parent (header.frame_id) of the fixed frame transforms, ``world`` without."""
    frames = {"": np.eye(4)}
    planning = None
    fixed = _get(where, data, "fixed_frame_transforms", [])
    for k, tf in enumerate(_list(where / "fixed_frame_transforms", fixed or [])):
        w = where / "fixed_frame_transforms" / k
        child = _get(w, tf, "child_frame_id")
        parent = str(_get(w / "header", _get(w, tf, "header", {}) or {}, "frame_id", "") or "").lstrip("/")
        if parent not in frames:
            if planning is not None:
                (w / "header" / "frame_id").fail(f"unknown frame {parent!r}; known: {sorted(f for f in frames if f)}")
            planning = parent
            frames[parent] = np.eye(4)
        frames[str(child).lstrip("/")] = frames[parent] @ _transform(w / "transform", _get(w, tf, "transform"))
    frames.setdefault(planning or _PLANNING_FRAME, np.eye(4))
    return frames


def _robot_root_pose(where: _Where, data: dict) -> np.ndarray:
    """Pose of the robot's root link in the planning frame: the scene's virtual joint."""
    state = _get(where, data, "robot_state", None) or {}
    w = where / "robot_state" / "multi_dof_joint_state"
    multi = _get(where / "robot_state", state, "multi_dof_joint_state", None) or {}
    names = _list(w / "joint_names", _get(w, multi, "joint_names", []) or [])
    transforms = _list(w / "transforms", _get(w, multi, "transforms", []) or [])
    if len(transforms) != len(names):
        (w / "transforms").fail(f"{len(transforms)} transforms for {len(names)} joint_names")
    if len(names) > 1:
        (w / "joint_names").fail(f"expected at most one (virtual) joint, got {names}")
    return _transform(w / "transforms" / 0, transforms[0]) if names else np.eye(4)


def _mesh_arrays(where: _Where, mesh) -> tuple:
    vertices = _list(where / "vertices", _get(where, mesh, "vertices"))
    triangles = _list(where / "triangles", _get(where, mesh, "triangles"))
    v = np.array([_numbers(where / "vertices" / i, p, 3, ("x", "y", "z")) for i, p in enumerate(vertices)])
    t = []
    for i, tri in enumerate(triangles):
        w = where / "triangles" / i
        idx = _get(w, tri, "vertex_indices") if isinstance(tri, dict) else tri
        idx = _numbers(w, idx, 3)
        if np.any(idx != np.round(idx)) or np.any(idx < 0) or np.any(idx >= len(v)):
            w.fail(f"vertex indices must be integers in [0, {len(v)}), got {idx.tolist()}")
        t.append(idx.astype(np.int64))
    if not len(v) or not t:
        where.fail("a mesh needs vertices and triangles")
    return v.reshape(-1, 3), np.array(t).reshape(-1, 3)


def _add_primitive(scene: Scene, where: _Where, name: str, primitive, pose: np.ndarray):
    kind = _get(where, primitive, "type")
    dims = _get(where, primitive, "dimensions")
    w = where / "dimensions"
    counts = {"box": 3, "sphere": 1, "cylinder": 2}
    if kind not in counts:
        (where / "type").fail(f"unsupported primitive {kind!r}; supported: box, sphere, cylinder")
    d = _numbers(w, dims, counts[kind])
    if np.any(d <= 0):
        w.fail(f"dimensions must be positive, got {d.tolist()}")
    if kind == "box":
        scene.add_box(size=d, pose=pose, name=name)
    elif kind == "sphere":
        scene.add_sphere(radius=float(d[0]), pose=pose, name=name)
    else:  # shape_msgs/SolidPrimitive: CYLINDER_HEIGHT = 0, CYLINDER_RADIUS = 1
        scene.add_cylinder(radius=float(d[1]), length=float(d[0]), pose=pose, name=name)


def _add_mesh(scene: Scene, where: _Where, name: str, mesh, pose: np.ndarray, base_dir: str,
              package_dirs: Sequence[str]):
    if isinstance(mesh, dict) and "resource" in mesh:
        scale = _get(where, mesh, "dimensions", [1.0, 1.0, 1.0])
        scale = _numbers(where / "dimensions", scale, 3)
        path = _resolve_resource(where / "resource", str(mesh["resource"]), base_dir, package_dirs)
        scene.add_mesh(path, scale=scale, pose=pose, name=name)
        return
    vertices, triangles = _mesh_arrays(where, mesh)
    scene.add_mesh(vertices, triangles, pose=pose, name=name)


def _resolve_resource(where: _Where, uri: str, base_dir: str, package_dirs: Sequence[str]) -> str:
    candidates = []
    if uri.startswith("file://"):
        candidates.append(uri[len("file://"):])
    elif uri.startswith("package://"):
        candidates += [os.path.join(d, uri[len("package://"):]) for d in package_dirs]
    else:
        candidates.append(uri if os.path.isabs(uri) else os.path.join(base_dir, uri))
    for c in candidates:
        if os.path.isfile(c):
            return c
    where.fail(f"mesh file {uri!r} not found (looked at {candidates or 'no package_dirs given'})")


def scene_from_moveit(data: dict, source: str = "<planning scene>", base_dir: str = ".",
                      package_dirs: Sequence[str] = ()) -> Scene:
    """A ``Scene`` from a parsed PlanningScene mapping (see the module docs for what is read).

    ``source`` names the document in error messages; ``base_dir`` and ``package_dirs`` resolve
    mesh ``resource`` paths (relative, ``package://NAME/...``).
    """
    root = _Where(source)
    if not isinstance(data, dict):
        root.fail(f"expected a mapping, got {type(data).__name__}")
    frames = _frames(root, data)
    to_robot = np.linalg.inv(_robot_root_pose(root, data))
    world = _get(root, data, "world", None) or {}
    if _get(root / "world", world, "octomap", None):
        (root / "world" / "octomap").fail("octomaps are not supported")
    scene = Scene()
    objects = _list(root / "world" / "collision_objects", _get(root / "world", world, "collision_objects", []) or [])
    for k, co in enumerate(objects):
        w = root / "world" / "collision_objects" / k
        oid = _get(w, co, "id")
        w = _Where(source, f"{w.field} ({oid!r})")
        if not isinstance(oid, str) or not oid:
            (w / "id").fail(f"must be a non-empty string, got {oid!r}")
        operation = _get(w, co, "operation", 0)
        if operation not in (0, "0", "ADD", "add"):
            (w / "operation").fail(f"only ADD (0) can build a scene, got {operation!r}")
        for unsupported in ("planes", "plane_poses"):
            if _get(w, co, unsupported, None):
                (w / unsupported).fail("planes are not supported")
        frame = str(_get(w / "header", _get(w, co, "header", {}) or {}, "frame_id", "") or "").lstrip("/")
        if frame not in frames:
            (w / "header" / "frame_id").fail(f"unknown frame {frame!r}; known: {sorted(f for f in frames if f)}")
        base = to_robot @ frames[frame] @ _pose(w / "pose", _get(w, co, "pose", None))
        shapes = []
        for kind, poses_key in (("primitives", "primitive_poses"), ("meshes", "mesh_poses")):
            items = _list(w / kind, _get(w, co, kind, []) or [])
            poses = _list(w / poses_key, _get(w, co, poses_key, []) or [])
            if len(poses) != len(items):
                (w / poses_key).fail(f"{len(poses)} poses for {len(items)} {kind}")
            shapes += [(kind, i, item, pose) for i, (item, pose) in enumerate(zip(items, poses))]
        if not shapes:
            w.fail("the object has no primitives or meshes")
        for n, (kind, i, item, pose) in enumerate(shapes):
            name = oid if len(shapes) == 1 else f"{oid}/{n}"
            T = base @ _pose(w / ("primitive_poses" if kind == "primitives" else "mesh_poses") / i, pose)
            try:
                if kind == "primitives":
                    _add_primitive(scene, w / kind / i, name, item, T)
                else:
                    _add_mesh(scene, w / kind / i, name, item, T, base_dir, package_dirs)
            except ValueError as e:  # e.g. a duplicate object name, checked by Scene
                (w / kind / i).fail(str(e))
    return scene


def load_moveit_scene(path, package_dirs: Sequence[str] = ()) -> Scene:
    """Reads a MoveIt PlanningScene YAML file into a ``Scene`` (robot root frame).

    Raises ``legible.FileError`` naming the file and the field for unreadable files, invalid
    YAML and unsupported or malformed entries.
    """
    path = os.fspath(path)
    return scene_from_moveit(_read_yaml(path), source=path,
                             base_dir=os.path.dirname(os.path.abspath(path)), package_dirs=package_dirs)


def _pose_yaml(T: np.ndarray) -> dict:
    q = Rotation.from_matrix(T[:3, :3]).as_quat()
    return {"position": [float(v) for v in T[:3, 3]], "orientation": [float(v) for v in q]}


def scene_to_moveit(scene: Scene, name: str = "") -> dict:
    """A PlanningScene mapping of the scene's objects, in the planning frame ``world`` with the
    robot's root at its origin. Capsules have no MoveIt primitive and raise ValueError."""
    objects = []
    for obj in scene.objects:
        co = {"id": obj["name"], "header": {"frame_id": _PLANNING_FRAME}}
        pose = _pose_yaml(np.asarray(obj["pose"]))
        kind = obj["type"]
        if kind == "box":
            co["primitives"] = [{"type": "box", "dimensions": [float(v) for v in obj["size"]]}]
        elif kind == "sphere":
            co["primitives"] = [{"type": "sphere", "dimensions": [float(obj["radius"])]}]
        elif kind == "cylinder":
            co["primitives"] = [{"type": "cylinder", "dimensions": [float(obj["length"]), float(obj["radius"])]}]
        elif kind == "mesh":
            co["meshes"] = [{"vertices": np.asarray(obj["vertices"], dtype=float).tolist(),
                             "triangles": [{"vertex_indices": [int(i) for i in t]} for t in obj["triangles"]]}]
        else:
            raise ValueError(f"scene object {obj['name']!r}: a {kind} has no MoveIt shape type "
                             "(box, sphere, cylinder, mesh)")
        co["primitive_poses" if "primitives" in co else "mesh_poses"] = [pose]
        objects.append(co)
    return {"name": name, "robot_state": {}, "fixed_frame_transforms": [],
            "world": {"collision_objects": objects}}


def save_moveit_scene(path, scene: Scene, name: str = ""):
    """Writes the scene as a MoveIt PlanningScene YAML file (see ``scene_to_moveit``)."""
    _write_yaml(path, scene_to_moveit(scene, name))


# ---------------------------------------------------------------- motion plan requests

@dataclasses.dataclass
class MotionPlanRequest:
    """A motion plan request. Unpacks as ``start, goal``.

    Joint goals: ``goals`` holds one row per goal constraint of the request (MoveIt accepts
    any of them, a goal set) and ``tolerances`` (n_goals, dof, 2) each joint's (below, above)
    tolerance. Pose goals: ``goal_regions`` holds one ``GoalRegion`` per goal constraint (for
    ``goal_link``) and ``goals`` is None. ``goal`` is the first goal of either kind, which
    ``chomp`` and ``plan_functional`` take as it is. ``joint_names`` is the order of every array.
    """

    start: np.ndarray
    goals: Optional[np.ndarray]
    joint_names: list
    group_name: str = ""
    tolerances: Optional[np.ndarray] = None
    allowed_planning_time: Optional[float] = None
    goal_regions: list = dataclasses.field(default_factory=list)
    goal_link: str = ""

    @property
    def goal(self):
        return self.goals[0] if self.goals is not None else self.goal_regions[0]

    def __iter__(self):
        return iter((self.start, self.goal))


def _joint_values(where: _Where, names, positions) -> dict:
    names = _list(where / "name", names)
    values = _numbers(where / "position", positions)
    if len(values) != len(names):
        (where / "position").fail(f"{len(values)} positions for {len(names)} joint names")
    return dict(zip((str(n) for n in names), values))


def _single(where: _Where, mapping, key) -> Optional[dict]:
    items = _list(where / key, _get(where, mapping, key, []) or [])
    if len(items) > 1:
        (where / key).fail(f"at most one entry per goal is supported, got {len(items)}")
    return items[0] if items else None


def _goal_region(where: _Where, constraints: dict, tip_link: Optional[str]):
    """The GoalRegion of a goal's position and orientation constraints, and the link they
    constrain. Exact for a box aligned with the target orientation (or with the orientation
    free) and for orientation-only goals; a sphere becomes its inscribed cube (a subset, so a
    solution of the region solves the request)."""
    from ._core import GoalRegion
    pc, oc = _single(where, constraints, "position_constraints"), _single(where, constraints, "orientation_constraints")
    links = []
    centre, box_rotation, half, sphere = None, None, None, False
    if pc is not None:
        wp = where / "position_constraints" / 0
        links.append((wp / "link_name", str(_get(wp, pc, "link_name"))))
        offset = _numbers(wp / "target_point_offset", _get(wp, pc, "target_point_offset", [0, 0, 0]), 3, ("x", "y", "z"))
        if np.any(offset != 0.0):
            (wp / "target_point_offset").fail("must be zero: the link's origin is what reaches the region")
        wr = wp / "constraint_region"
        region = _get(wp, pc, "constraint_region")
        if _get(wr, region, "meshes", None):
            (wr / "meshes").fail("mesh regions are not supported")
        primitives = _list(wr / "primitives", _get(wr, region, "primitives"))
        poses = _list(wr / "primitive_poses", _get(wr, region, "primitive_poses"))
        if len(primitives) != 1 or len(poses) != 1:
            wr.fail(f"exactly one primitive and one pose are supported, got {len(primitives)} and {len(poses)}")
        T = _pose(wr / "primitive_poses" / 0, poses[0])
        centre, box_rotation = T[:3, 3], T[:3, :3]
        wq = wr / "primitives" / 0
        kind = _get(wq, primitives[0], "type")
        if kind == "box":
            half = 0.5 * _numbers(wq / "dimensions", _get(wq, primitives[0], "dimensions"), 3)
        elif kind == "sphere":
            half = np.full(3, _numbers(wq / "dimensions", _get(wq, primitives[0], "dimensions"), 1)[0] / np.sqrt(3.0))
            sphere = True
        else:
            (wq / "type").fail(f"unsupported region {kind!r}; supported: box, sphere")
        if np.any(half < 0):
            (wq / "dimensions").fail("dimensions must be non-negative")
    target, tolerance = None, np.full(3, np.pi)
    if oc is not None:
        wo = where / "orientation_constraints" / 0
        links.append((wo / "link_name", str(_get(wo, oc, "link_name"))))
        target = _rotation(wo / "orientation", _get(wo, oc, "orientation"))
        tolerance = np.array([_numbers(wo / f"absolute_{a}_axis_tolerance", [_get(wo, oc, f"absolute_{a}_axis_tolerance")], 1)[0]
                              for a in "xyz"])
        if np.any(tolerance < 0):
            wo.fail(f"axis tolerances must be non-negative, got {tolerance.tolist()}")
        if _get(wo, oc, "parameterization", 0) not in (0, "XYZ_EULER_ANGLES"):
            (wo / "parameterization").fail("only XYZ Euler angle tolerances (0) are supported")
        tolerance = np.minimum(tolerance, np.pi)
    for w, link in links[1:]:
        if link != links[0][1]:
            w.fail(f"constrains {link!r} but the goal's other constraint constrains {links[0][1]!r}")
    if tip_link is not None and links[0][1] != tip_link:
        links[0][0].fail(f"constrains link {links[0][1]!r}; the robot's tip is {tip_link!r}")
    pose, bounds = np.eye(4), np.zeros((6, 2))
    if pc is None:
        pose[:3, :3] = target
        bounds[:3] = [-np.inf, np.inf]
    elif oc is None or np.all(tolerance >= np.pi):
        pose[:3, :3], pose[:3, 3] = box_rotation, centre
        bounds[:3, 0], bounds[:3, 1] = -half, half
    else:
        # Bounds live in one frame: the target's. The box must be axis-aligned in it.
        M = box_rotation.T @ target
        P = np.round(M)
        aligned = np.allclose(M, P, atol=1e-9) and np.all(np.abs(P).sum(axis=0) == 1)
        if not (aligned or sphere):
            (where / "position_constraints" / 0 / "constraint_region").fail(
                "a box region must be aligned with the orientation constraint's target (or the orientation free)")
        pose[:3, :3], pose[:3, 3] = target, centre
        h = half if sphere else np.abs(P).T @ half
        bounds[:3, 0], bounds[:3, 1] = -h, h
    bounds[3:, 0], bounds[3:, 1] = -tolerance, tolerance
    return GoalRegion(pose, bounds), links[0][1]


def request_from_moveit(data: dict, joint_names: Optional[Sequence[str]] = None,
                        source: str = "<motion plan request>", tip_link: Optional[str] = None) -> MotionPlanRequest:
    """A ``MotionPlanRequest`` from a parsed MotionPlanRequest mapping.

    Arrays follow ``joint_names`` (default: the joints of the first joint goal in file order,
    or of the start state for pose goals); joints of the file not in ``joint_names`` (fingers,
    say) are ignored. A goal constraint holds joint constraints or a position and/or an
    orientation constraint (a pose goal, read into a GoalRegion; ``tip_link``, if given, must be
    the constrained link). Visibility constraints raise.
    """
    root = _Where(source)
    if not isinstance(data, dict):
        root.fail(f"expected a mapping, got {type(data).__name__}")
    goals_in = _list(root / "goal_constraints", _get(root, data, "goal_constraints"))
    if not goals_in:
        (root / "goal_constraints").fail("the request has no goal constraint")
    joint_goals, regions, goal_links = [], [], []
    for k, constraints in enumerate(goals_in):
        w = root / "goal_constraints" / k
        if _get(w, constraints, "visibility_constraints", None):
            (w / "visibility_constraints").fail("visibility constraints are not supported")
        joints = _list(w / "joint_constraints", _get(w, constraints, "joint_constraints", []) or [])
        if _get(w, constraints, "position_constraints", None) or _get(w, constraints, "orientation_constraints", None):
            if joints:
                w.fail("a goal holds joint constraints or pose constraints, not both")
            region, link = _goal_region(w, constraints, tip_link)
            regions.append(region)
            goal_links.append((w, link))
            continue
        values, tolerances = {}, {}
        for i, jc in enumerate(joints):
            wj = w / "joint_constraints" / i
            name = str(_get(wj, jc, "joint_name"))
            values[name] = float(_numbers(wj / "position", [_get(wj, jc, "position")], 1)[0])
            tolerances[name] = (float(_numbers(wj / "tolerance_below", [_get(wj, jc, "tolerance_below", 0.0)], 1)[0]),
                                float(_numbers(wj / "tolerance_above", [_get(wj, jc, "tolerance_above", 0.0)], 1)[0]))
        if not values:
            (w / "joint_constraints").fail("the goal has no constraint")
        joint_goals.append((w, values, tolerances))
    if joint_goals and regions:
        (root / "goal_constraints").fail("joint goals and pose goals cannot be mixed in one request")
    for w, link in goal_links[1:]:
        if link != goal_links[0][1]:
            w.fail(f"constrains {link!r}, the first goal constrains {goal_links[0][1]!r}")
    ws = root / "start_state" / "joint_state"
    state = _get(root / "start_state", _get(root, data, "start_state"), "joint_state")
    start_values = _joint_values(ws, _get(ws, state, "name"), _get(ws, state, "position"))
    if joint_names is not None:
        names = list(joint_names)
    else:
        names = list(joint_goals[0][1]) if joint_goals else list(start_values)
    missing = [n for n in names if n not in start_values]
    if missing:
        ws.fail(f"no position for joint(s) {missing}")
    goals, tols = [], []
    for w, values, tolerances in joint_goals:
        missing = [n for n in names if n not in values]
        if missing:
            (w / "joint_constraints").fail(f"no constraint for joint(s) {missing}")
        goals.append([values[n] for n in names])
        tols.append([tolerances[n] for n in names])
    time = _get(root, data, "allowed_planning_time", None)
    return MotionPlanRequest(
        start=np.array([start_values[n] for n in names]), goals=np.array(goals) if goals else None,
        joint_names=names, group_name=str(_get(root, data, "group_name", "") or ""),
        tolerances=np.array(tols) if tols else None,
        allowed_planning_time=None if time is None else float(time), goal_regions=regions,
        goal_link=goal_links[0][1] if goal_links else "")


def load_request(path, robot=None, joint_names: Optional[Sequence[str]] = None) -> MotionPlanRequest:
    """Reads a MoveIt MotionPlanRequest YAML file: the start state and the joint goal(s) or
    pose goal(s), in ``robot.joint_names`` order (or ``joint_names``; default: the goal's joints
    in file order). With ``robot``, pose goals must constrain its first tip link.

    Raises ``legible.FileError`` naming the file and the field.
    """
    if robot is not None and joint_names is not None:
        raise ValueError("give robot or joint_names, not both")
    names = list(robot.joint_names) if robot is not None else joint_names
    path = os.fspath(path)
    return request_from_moveit(_read_yaml(path), names, source=path,
                               tip_link=robot.tip_links[0] if robot is not None else None)


def _vector(value, name: str, n: Optional[int] = None) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim != 1 or (n is not None and arr.shape[0] != n) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a finite 1-D array" + (f" of {n} joint values" if n else "")
                         + f", got shape {arr.shape}")
    return arr


def _region_constraints(region, link_name: str) -> dict:
    """Position and orientation constraints of a GoalRegion (the inverse of _goal_region)."""
    if not link_name:
        raise ValueError("a pose goal needs link_name (the constrained link; save_request(robot=) uses its tip)")
    if not np.allclose(region.offset, np.eye(4), atol=1e-12):
        raise ValueError("a GoalRegion with a tip offset has no MotionPlanRequest form")
    pose, b = np.asarray(region.pose), np.asarray(region.bounds)
    out = {}
    position = b[:3]
    if np.all(np.isinf(position)):
        pass
    elif np.all(np.isfinite(position)):
        mid = 0.5 * (position[:, 0] + position[:, 1])
        centre = pose[:3, :3] @ mid + pose[:3, 3]
        out["position_constraints"] = [{
            "link_name": link_name, "target_point_offset": [0.0, 0.0, 0.0], "weight": 1.0,
            "constraint_region": {"primitives": [{"type": "box", "dimensions": [float(v) for v in position[:, 1] - position[:, 0]]}],
                                  "primitive_poses": [_pose_yaml(np.block([[pose[:3, :3], centre[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]]))]}}]
    else:
        raise ValueError("a GoalRegion with some position axes unbounded has no MotionPlanRequest form")
    rotation = b[3:]
    free = rotation[:, 1] - rotation[:, 0] >= 2 * np.pi - 1e-12
    if not np.all(free):
        if not np.allclose(rotation[:, 0], -rotation[:, 1]):
            raise ValueError("a GoalRegion with asymmetric orientation bounds has no MotionPlanRequest form")
        tolerance = np.where(free, np.pi, rotation[:, 1])
        out["orientation_constraints"] = [{
            "link_name": link_name, "orientation": _pose_yaml(pose)["orientation"], "parameterization": 0,
            "absolute_x_axis_tolerance": float(tolerance[0]), "absolute_y_axis_tolerance": float(tolerance[1]),
            "absolute_z_axis_tolerance": float(tolerance[2]), "weight": 1.0}]
    if not out:
        raise ValueError("the GoalRegion bounds nothing: all of space and every orientation")
    return out


def request_to_moveit(start, goal, joint_names: Sequence[str], group_name: str = "",
                      tolerance: float = 0.0, allowed_planning_time: Optional[float] = None,
                      link_name: str = "") -> dict:
    """A MotionPlanRequest mapping: ``start`` (dof,) and ``goal`` (dof,) or a goal set
    (n_goals, dof) as joint constraints with a symmetric ``tolerance``; or ``goal`` a GoalRegion
    / tip pose (4, 4) (or a list of them) as position and orientation constraints on
    ``link_name`` (a box region and symmetric axis tolerances)."""
    from .goals import as_goal_region
    names = [str(n) for n in joint_names]
    start = _vector(start, "start", len(names))
    data = {"group_name": group_name,
            "start_state": {"joint_state": {"name": names, "position": [float(v) for v in start]}}}
    items = goal if isinstance(goal, (list, tuple)) else [goal]
    regions = [as_goal_region(g) for g in items]
    if all(r is not None for r in regions):
        data["goal_constraints"] = [_region_constraints(r, link_name) for r in regions]
    else:
        goals = np.asarray(goal, dtype=float)
        goals = goals[None] if goals.ndim == 1 else goals
        if goals.ndim != 2 or goals.shape[1] != len(names) or not len(goals) or not np.all(np.isfinite(goals)):
            raise ValueError(f"goal must be finite, of shape ({len(names)},) or (n_goals, {len(names)}), "
                             f"or a GoalRegion / (4, 4) pose; got shape {np.shape(goal)}")
        if not (tolerance >= 0.0 and np.isfinite(tolerance)):
            raise ValueError(f"tolerance must be finite and non-negative, got {tolerance}")
        data["goal_constraints"] = [
            {"joint_constraints": [
                {"joint_name": n, "position": float(v), "tolerance_above": float(tolerance),
                 "tolerance_below": float(tolerance), "weight": 1.0} for n, v in zip(names, g)]}
            for g in goals]
    if allowed_planning_time is not None:
        data["allowed_planning_time"] = float(allowed_planning_time)
    return data


def save_request(path, start, goal, joint_names: Optional[Sequence[str]] = None, robot=None, **options):
    """Writes a MotionPlanRequest YAML file (see ``request_to_moveit``; joint names from
    ``robot`` or ``joint_names``; a pose goal constrains ``robot``'s first tip unless
    ``link_name`` is given)."""
    if (robot is None) == (joint_names is None):
        raise ValueError("give exactly one of robot or joint_names")
    names = list(robot.joint_names) if robot is not None else list(joint_names)
    if robot is not None:
        options.setdefault("link_name", robot.tip_links[0])
    _write_yaml(path, request_to_moveit(start, goal, names, **options))
