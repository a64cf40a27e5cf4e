"""Trajectory files: JSON, CSV and MoveIt's RobotTrajectory / DisplayTrajectory YAML.

Every writer takes a :class:`legible.timing.TimedTrajectory` and every reader returns one, so
a round trip keeps times, positions, velocities, accelerations and joint names.

- JSON (``save_json`` / ``load_json``): ``{"format": "legible.timed_trajectory", "version": 1,
  "joint_names": [...], "method": ..., "times": [...], "positions": [[...]], "velocities": ...,
  "accelerations": ...}``.
- CSV (``save_csv`` / ``load_csv``): a header ``time, <joint>..., <joint>.velocity...,
  <joint>.acceleration...`` and one row per sample. Velocity and acceleration columns are
  optional on reading; missing ones come from a cubic spline through the positions.
- MoveIt YAML (``save_moveit`` / ``load_moveit``): a ``moveit_msgs/RobotTrajectory``
  (``joint_trajectory: {joint_names, points: [{positions, velocities, accelerations,
  time_from_start: {sec, nanosec}}]}``) or, with ``display=True``, a
  ``moveit_msgs/DisplayTrajectory`` (``model_id``, ``trajectory: [RobotTrajectory]``,
  ``trajectory_start``). The reader accepts both messages and ROS 1's ``secs``/``nsecs``.

``save`` and ``load`` pick the format from the file extension (.json, .csv, .yaml/.yml).
Malformed files raise ``legible.FileError`` naming the file and the field.
"""

from __future__ import annotations

import csv
import json
import os
from typing import Any, Dict

import numpy as np
from scipy.interpolate import CubicSpline

from . import _core
from .timing import TimedTrajectory

__all__ = ["save", "load", "to_dict", "from_dict", "save_json", "load_json", "save_csv", "load_csv", "save_moveit", "load_moveit"]

_FORMAT = "legible.timed_trajectory"


def _fail(path, what):
    raise _core.FileError(f"{path}: {what}")


def _field(path, mapping, key, where=""):
    if not isinstance(mapping, dict) or key not in mapping:
        _fail(path, f"missing field '{where}{key}'")
    return mapping[key]


def _array(path, value, name, shape_hint):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        _fail(path, f"field '{name}' must be numbers ({shape_hint})")
    return arr


def _timed(path, **kwargs):
    try:
        return TimedTrajectory(**kwargs)
    except _core.InvalidArgumentError as err:
        _fail(path, str(err))


def _derivatives(times, positions):
    # Unordered times or mismatched shapes are left to TimedTrajectory's checks to report.
    if times.ndim != 1 or positions.ndim != 2 or positions.shape[0] != times.shape[0] \
            or times.shape[0] < 2 or not np.all(np.diff(times) > 0):
        z = np.zeros_like(positions)
        return z, z.copy()
    spline = CubicSpline(times, positions, axis=0, bc_type="clamped" if times.shape[0] > 2 else "not-a-knot")
    return spline(times, 1), spline(times, 2)


# ---- JSON -----------------------------------------------------------------------------------

def to_dict(traj: TimedTrajectory) -> Dict[str, Any]:
    """The JSON-ready dictionary of a trajectory."""
    return {"format": _FORMAT, "version": 1, "joint_names": list(traj.joint_names), "method": traj.method,
            "times": traj.times.tolist(), "positions": traj.positions.tolist(),
            "velocities": traj.velocities.tolist(), "accelerations": traj.accelerations.tolist()}


def from_dict(data: Dict[str, Any], path: str = "<dict>") -> TimedTrajectory:
    """Inverse of :func:`to_dict`; ``path`` names the source in errors."""
    if not isinstance(data, dict):
        _fail(path, "expected a JSON object at the top level")
    if data.get("format") != _FORMAT:
        _fail(path, f"field 'format' must be {_FORMAT!r}, got {data.get('format')!r}")
    times = _array(path, _field(path, data, "times"), "times", "a list of seconds")
    positions = _array(path, _field(path, data, "positions"), "positions", "(samples, dof)")
    if "velocities" in data and "accelerations" in data:
        v = _array(path, data["velocities"], "velocities", "(samples, dof)")
        a = _array(path, data["accelerations"], "accelerations", "(samples, dof)")
    else:
        if positions.ndim != 2 or positions.shape[0] != times.shape[0]:
            _fail(path, f"field 'positions' must have shape ({times.shape[0]}, dof), got {positions.shape}")
        v, a = _derivatives(times, positions)
    return _timed(path, times=times, positions=positions, velocities=v, accelerations=a,
                  joint_names=data.get("joint_names") or [], method=str(data.get("method", "imported")))


def save_json(path: str, traj: TimedTrajectory) -> None:
    """Writes ``traj`` as JSON."""
    with open(path, "w") as f:
        json.dump(to_dict(traj), f)


def load_json(path: str) -> TimedTrajectory:
    """Reads a trajectory written by :func:`save_json`."""
    try:
        with open(path) as f:
            data = json.load(f)
    except OSError as err:
        raise _core.FileError(f"{path}: cannot read ({err.strerror})") from None
    except json.JSONDecodeError as err:
        raise _core.FileError(f"{path}: not valid JSON (line {err.lineno}: {err.msg})") from None
    return from_dict(data, path)


# ---- CSV ------------------------------------------------------------------------------------

def save_csv(path: str, traj: TimedTrajectory) -> None:
    """Writes one row per sample: time, positions, velocities, accelerations."""
    names = traj.joint_names
    header = ["time"] + names + [f"{n}.velocity" for n in names] + [f"{n}.acceleration" for n in names]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for i in range(traj.times.shape[0]):
            w.writerow([repr(float(traj.times[i]))] + [repr(float(x)) for x in traj.positions[i]]
                       + [repr(float(x)) for x in traj.velocities[i]] + [repr(float(x)) for x in traj.accelerations[i]])


def load_csv(path: str) -> TimedTrajectory:
    """Reads a CSV with a ``time`` column and one column per joint (velocity and acceleration
    columns ``<joint>.velocity`` / ``<joint>.acceleration`` optional)."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as err:
        raise _core.FileError(f"{path}: cannot read ({err.strerror})") from None
    if not rows or "time" not in rows[0]:
        _fail(path, "the header must have a 'time' column")
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if r]
    try:
        table = np.array([[float(x) for x in r] for r in body], dtype=float).reshape(len(body), -1)
    except ValueError as err:
        _fail(path, f"non-numeric value ({err})")
    if table.shape[1] != len(header):
        _fail(path, f"rows have {table.shape[1]} values but the header has {len(header)} columns")
    col = {h: i for i, h in enumerate(header)}
    names = [h for h in header if h != "time" and not h.endswith((".velocity", ".acceleration"))]
    if not names:
        _fail(path, "no joint position columns")
    times = table[:, col["time"]]
    positions = table[:, [col[n] for n in names]]
    if all(f"{n}.velocity" in col and f"{n}.acceleration" in col for n in names):
        v = table[:, [col[f"{n}.velocity"] for n in names]]
        a = table[:, [col[f"{n}.acceleration"] for n in names]]
    else:
        v, a = _derivatives(times, positions)
    return _timed(path, times=times, positions=positions, velocities=v, accelerations=a, joint_names=names)


# ---- MoveIt YAML ----------------------------------------------------------------------------

def _duration(t: float) -> Dict[str, int]:
    sec = int(np.floor(t))
    nanosec = int(round((t - sec) * 1e9))
    if nanosec >= 1_000_000_000:
        sec, nanosec = sec + 1, nanosec - 1_000_000_000
    return {"sec": sec, "nanosec": nanosec}


def _robot_trajectory(traj: TimedTrajectory, frame_id: str) -> Dict[str, Any]:
    header = {"frame_id": frame_id, "stamp": {"sec": 0, "nanosec": 0}}
    points = [{"positions": traj.positions[i].tolist(), "velocities": traj.velocities[i].tolist(),
               "accelerations": traj.accelerations[i].tolist(), "effort": [],
               "time_from_start": _duration(float(traj.times[i]))} for i in range(traj.times.shape[0])]
    return {"joint_trajectory": {"header": header, "joint_names": list(traj.joint_names), "points": points},
            "multi_dof_joint_trajectory": {"header": header, "joint_names": [], "points": []}}


def save_moveit(path: str, traj: TimedTrajectory, display: bool = False, model_id: str = "",
                frame_id: str = "") -> None:
    """Writes a ``moveit_msgs/RobotTrajectory`` YAML, or a ``DisplayTrajectory`` (``display=True``,
    with ``model_id`` the robot's name) whose start state is the first sample."""
    import yaml

    msg: Dict[str, Any] = _robot_trajectory(traj, frame_id)
    if display:
        msg = {"model_id": model_id, "trajectory": [msg],
               "trajectory_start": {"joint_state": {"header": {"frame_id": frame_id, "stamp": {"sec": 0, "nanosec": 0}},
                                                    "name": list(traj.joint_names),
                                                    "position": traj.positions[0].tolist(),
                                                    "velocity": [], "effort": []},
                                    "multi_dof_joint_state": {"joint_names": [], "transforms": [], "twist": [],
                                                              "wrench": []},
                                    "attached_collision_objects": [], "is_diff": False}}
    with open(path, "w") as f:
        yaml.safe_dump(msg, f, sort_keys=False, default_flow_style=None)


def _seconds(path, stamp, where):
    if isinstance(stamp, (int, float)):
        return float(stamp)
    if not isinstance(stamp, dict):
        _fail(path, f"field '{where}' must be {{sec, nanosec}}")
    sec = stamp.get("sec", stamp.get("secs"))
    nsec = stamp.get("nanosec", stamp.get("nsecs", 0))
    if sec is None:
        _fail(path, f"field '{where}.sec' is missing")
    return float(sec) + float(nsec) * 1e-9


def load_moveit(path: str, index: int = 0) -> TimedTrajectory:
    """Reads a RobotTrajectory or DisplayTrajectory YAML (``index`` picks one of a
    DisplayTrajectory's trajectories). Empty velocity/acceleration lists are estimated."""
    import yaml

    try:
        with open(path) as f:
            msg = yaml.safe_load(f)
    except OSError as err:
        raise _core.FileError(f"{path}: cannot read ({err.strerror})") from None
    except yaml.YAMLError as err:
        raise _core.FileError(f"{path}: not valid YAML ({err})") from None
    where = ""
    if isinstance(msg, dict) and "trajectory" in msg:
        trajs = msg["trajectory"]
        if not isinstance(trajs, list) or not 0 <= index < len(trajs):
            _fail(path, f"field 'trajectory' has no entry {index}")
        msg, where = trajs[index], f"trajectory[{index}]."
    jt = _field(path, msg, "joint_trajectory", where)
    where += "joint_trajectory."
    names = _field(path, jt, "joint_names", where)
    points = _field(path, jt, "points", where)
    if not isinstance(points, list) or not points:
        _fail(path, f"field '{where}points' must be a non-empty list")
    dof = len(names)
    times, q, v, a = [], [], [], []
    for i, p in enumerate(points):
        w = f"{where}points[{i}]."
        pos = _array(path, _field(path, p, "positions", w), w + "positions", f"{dof} values")
        if pos.shape != (dof,):
            _fail(path, f"field '{w}positions' has {pos.size} values for {dof} joint_names")
        q.append(pos)
        times.append(_seconds(path, _field(path, p, "time_from_start", w), w + "time_from_start"))
        v.append(np.asarray(p.get("velocities") or [], dtype=float))
        a.append(np.asarray(p.get("accelerations") or [], dtype=float))
    times_arr, positions = np.array(times), np.array(q)
    if all(x.shape == (dof,) for x in v) and all(x.shape == (dof,) for x in a):
        vel, acc = np.array(v), np.array(a)
    else:
        vel, acc = _derivatives(times_arr, positions)
    return _timed(path, times=times_arr, positions=positions, velocities=vel, accelerations=acc,
                  joint_names=list(names))


# ---- by extension ---------------------------------------------------------------------------

def _ext(path):
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".json", ".csv", ".yaml", ".yml"):
        raise _core.InvalidArgumentError(f"{path}: unknown trajectory format {ext!r} (use .json, .csv, .yaml)")
    return ext


def save(path: str, traj: TimedTrajectory, **options) -> None:
    """Writes ``traj`` in the format of the extension (``options`` go to :func:`save_moveit`)."""
    ext = _ext(path)
    if ext == ".json":
        save_json(path, traj)
    elif ext == ".csv":
        save_csv(path, traj)
    else:
        save_moveit(path, traj, **options)


def load(path: str, **options) -> TimedTrajectory:
    """Reads a trajectory in the format of the extension."""
    ext = _ext(path)
    if ext == ".json":
        return load_json(path)
    if ext == ".csv":
        return load_csv(path)
    return load_moveit(path, **options)

