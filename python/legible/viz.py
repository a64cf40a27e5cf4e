"""3-D viewer in the browser (viser): robot, scene, goals, trajectories, and what the observer infers.

``show(robot, scene, *trajectories, goals=, observer=, goal_index=)`` starts a viser server on
127.0.0.1 (a free port unless ``port`` is given), prints its address and returns a
:class:`Viewer`. The page shows, for every trajectory (a planner ``Result``, an ``(N, dof)``
array or a :class:`legible.timing.TimedTrajectory`), one copy of the world side by side:

- the robot, drawn from the URDF's visual meshes when ``urdf=`` names the file and its meshes
  load (trimesh), else from its collision shapes, else from its body spheres;
- the scene's objects (boxes, spheres, cylinders, capsules, meshes), the goals as spheres (tip
  positions for an end-effector or camera observer, the tip at each goal configuration
  otherwise, the point itself for a point robot);
- the tip's trace over the whole motion and the part travelled so far;
- above each goal a bar whose height is the observer's P(goal | snippet so far) (Eq. 3.18's
  posterior at the current time), the robot's actual goal in its trajectory's colour.

A time slider (normalised time t in [0, 1], or seconds for timed trajectories), a play/pause
checkbox and a speed slider in the side panel drive every copy at once. ``Viewer.set_time``
moves the slider from Python; ``Viewer.wait(timeout)`` serves until Ctrl-C or the timeout.

``export_html(path, robot, scene, *trajectories, ...)`` writes the same scene as one
self-contained HTML file (viser's client with the recording inlined, no server needed): the
motion is recorded frame by frame and plays with the page's own timeline controls.
"""

from __future__ import annotations

import logging
import os
import socket
import threading
import time
import xml.etree.ElementTree as ET
from typing import Dict, List, Optional, Sequence

import numpy as np
from scipy.spatial.transform import Rotation

from . import _core

__all__ = ["show", "export_html", "Viewer", "COLORS"]

log = logging.getLogger("legible.viz")

COLORS = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75)]
_ROBOT_GREY = (150, 155, 165)
_SCENE_COLOR = (185, 160, 120)


def _wxyz(R):
    x, y, z, w = Rotation.from_matrix(np.asarray(R)[:3, :3]).as_quat()
    return np.array([w, x, y, z])


def _free_port(host):
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def _as_path(traj, dof):
    """(label-free) (N, dof) waypoints and the duration in seconds (None for planner time)."""
    if hasattr(traj, "observed") and hasattr(traj, "duration"):
        n = max(2, min(400, traj.times.shape[0]))
        return traj.observed(n), float(traj.duration)
    xi = np.asarray(getattr(traj, "trajectory", traj), dtype=float)
    if xi.ndim != 2 or xi.shape[1] != dof or xi.shape[0] < 1:
        raise _core.InvalidArgumentError(f"a trajectory must have shape (N, {dof}), got {xi.shape}")
    return xi, None


def _urdf_visual_meshes(urdf, package_dirs, link_names):
    """{link: [(trimesh, origin 4x4, scale)]} for the URDF's <visual> meshes that load."""
    import trimesh

    root = ET.parse(urdf).getroot()
    base_dir = os.path.dirname(os.path.abspath(urdf))
    out: Dict[str, list] = {}
    for link in root.findall("link"):
        name = link.get("name")
        if name not in link_names:
            continue
        for visual in link.findall("visual"):
            mesh = visual.find("geometry/mesh")
            if mesh is None:
                continue
            filename = mesh.get("filename", "")
            candidates = []
            if filename.startswith("package://"):
                rel = filename[len("package://"):]
                candidates = [os.path.join(d, rel) for d in package_dirs]
            elif filename.startswith("file://"):
                candidates = [filename[len("file://"):]]
            else:
                candidates = [filename if os.path.isabs(filename) else os.path.join(base_dir, filename)]
            path = next((c for c in candidates if os.path.isfile(c)), None)
            if path is None:
                raise FileNotFoundError(f"visual mesh {filename!r} of link {name!r} (tried {candidates})")
            geom = trimesh.load(path, force="mesh")
            origin = np.eye(4)
            o = visual.find("origin")
            if o is not None:
                origin[:3, :3] = Rotation.from_euler("xyz", [float(v) for v in o.get("rpy", "0 0 0").split()]).as_matrix()
                origin[:3, 3] = [float(v) for v in o.get("xyz", "0 0 0").split()]
            scale = [float(v) for v in mesh.get("scale", "1 1 1").split()]
            out.setdefault(name, []).append((geom, origin, scale))
    return out


def _add_shape(scene_api, name, shape, color, opacity=None):
    """A collision-shape dict (Robot.collision_geometry / Scene.objects) as a viser node."""
    kind = shape["type"]
    if kind == "box":
        return scene_api.add_box(name, color=color, dimensions=tuple(shape["size"]), opacity=opacity)
    if kind == "sphere":
        return scene_api.add_icosphere(name, radius=float(shape["radius"]), color=color, opacity=opacity)
    if kind == "cylinder":
        return scene_api.add_cylinder(name, radius=float(shape["radius"]), height=float(shape["length"]),
                                      color=color, opacity=opacity)
    if kind == "capsule":
        import trimesh
        mesh = trimesh.creation.capsule(height=float(shape["length"]), radius=float(shape["radius"]))
        return scene_api.add_mesh_simple(name, mesh.vertices, mesh.faces, color=color, opacity=opacity)
    if kind == "mesh":
        return scene_api.add_mesh_simple(name, np.asarray(shape["vertices"], dtype=np.float32),
                                         np.asarray(shape["triangles"], dtype=np.int32), color=color, opacity=opacity)
    log.warning("shape %s of type %r is not drawn", name, kind)
    return None


class Viewer:
    """A running viewer: ``url``, ``port``, ``server`` (the ``viser.ViserServer``),
    :meth:`set_time`, :meth:`wait`, :meth:`close`."""

    def __init__(self, robot, scene, trajectories, labels, goals, observer, goal_index, host, port, urdf,
                 package_dirs, spacing, announce=True):
        import viser

        self.robot = robot
        self.port = int(port) if port else _free_port(host)
        self.host = host
        self.server = viser.ViserServer(host=host, port=self.port, verbose=False)
        self.url = f"http://{host}:{self.port}"
        self._stop = threading.Event()
        self._lock = threading.Lock()
        dof = robot.dof
        paths = [_as_path(t, dof) for t in trajectories]
        self.paths = [p for p, _ in paths]
        self.labels = list(labels)
        durations = [d for _, d in paths if d is not None]
        self.duration = max(durations) if durations else None
        self.goal_index = int(goal_index)
        self.goals = None if goals is None else np.asarray(goals, dtype=float)
        self.observer = observer
        self.probabilities = [None if observer is None else np.asarray(observer.goal_probabilities(p))
                              for p in self.paths]
        tip = robot.tip_links[0] if robot.tip_links else robot.link_names[-1]
        self._tip_index = list(robot.link_names).index(tip)
        self.traces = [np.array([self._link_poses(q)[self._tip_index][:3, 3] for q in p]) for p in self.paths]
        self.goal_points = self._goal_points()
        self.offsets = self._offsets(scene, spacing)
        self._visuals = self._load_visuals(urdf, package_dirs)
        self.server.scene.set_up_direction("+z")
        self.server.scene.add_grid("/grid", width=max(4.0, 2 * float(np.max(np.abs(self.offsets))) + 3.0),
                                   height=4.0, cell_size=0.25, section_size=1.0, position=(0.0, 0.0, self._floor(scene)))
        self._frames: List[list] = []
        self._tips: list = []
        self._travelled: list = [None] * len(self.paths)
        for k in range(len(self.paths)):
            self._build(k, scene)
        self._build_gui()
        self._set_camera(scene)
        self.set_time(0.0)
        if announce:
            print(f"legible viewer at {self.url}", flush=True)
        log.info("viewer serving %d trajectories at %s", len(self.paths), self.url)

    # ---- geometry ------------------------------------------------------------------------------
    def _link_poses(self, q):
        poses = np.asarray(self.robot.link_poses(np.asarray(q, dtype=float)))
        return poses

    def _point(self, q):
        p = np.zeros(3)
        p[:min(3, len(q))] = np.asarray(q)[:3]
        return p

    def _goal_points(self):
        if self.goals is None:
            return None
        space = getattr(self.observer, "space", "configuration") if self.observer is not None else "configuration"
        if space != "configuration" or self.goals.shape[1] != self.robot.dof:
            return np.array([g[:3] for g in self.goals])
        return np.array([self._link_poses(g)[self._tip_index][:3, 3] for g in self.goals])

    def _floor(self, scene):
        lows = [t[:, 2].min() for t in self.traces if t.size]
        if scene is not None and scene.objects:
            lows.append(float(np.asarray(scene.bounds())[0][2]))
        return float(min(lows)) - 0.01 if lows else 0.0

    def _offsets(self, scene, spacing):
        n = len(self.paths)
        if spacing is None:
            ys = [t[:, 1] for t in self.traces]
            lo = min([y.min() for y in ys] + [0.0])
            hi = max([y.max() for y in ys] + [0.0])
            if scene is not None and scene.objects:
                b = np.asarray(scene.bounds())
                lo, hi = min(lo, b[0][1]), max(hi, b[1][1])
            if self.goal_points is not None:
                lo, hi = min(lo, self.goal_points[:, 1].min()), max(hi, self.goal_points[:, 1].max())
            reach = float(np.max([np.abs(t[:, :2]).max() for t in self.traces] + [0.3]))
            spacing = max(hi - lo, reach) + 0.6
        centre = (n - 1) / 2.0
        return np.array([[0.0, (k - centre) * float(spacing), 0.0] for k in range(n)])

    def _load_visuals(self, urdf, package_dirs):
        if not urdf:
            return {}
        try:
            return _urdf_visual_meshes(urdf, list(package_dirs) or [os.path.dirname(os.path.abspath(urdf))],
                                       set(self.robot.link_names))
        except Exception as err:  # a mesh that does not load: fall back to collision shapes
            log.warning("visual meshes of %s not drawn (%s); drawing collision shapes", urdf, err)
            return {}

    # ---- scene graph -----------------------------------------------------------------------
    def _build(self, k, scene):
        api = self.server.scene
        root = f"/traj{k}"
        color = COLORS[k % len(COLORS)]
        api.add_frame(root, show_axes=False, position=tuple(self.offsets[k]))
        api.add_label(f"{root}/label", self.labels[k], position=(0.0, 0.0, 1.3 if self.robot.dof > 3 else 0.6))
        if scene is not None:
            for obj in scene.objects:
                api.add_frame(f"{root}/scene/{obj['name']}", show_axes=False,
                              position=tuple(obj["pose"][:3, 3]), wxyz=tuple(_wxyz(obj["pose"])))
                _add_shape(api, f"{root}/scene/{obj['name']}/shape", obj, _SCENE_COLOR)
        poses = self._link_poses(self.paths[k][0])
        self._frames.append([api.add_frame(f"{root}/robot/{name}", show_axes=False, position=tuple(T[:3, 3]),
                                           wxyz=tuple(_wxyz(T))) for name, T in zip(self.robot.link_names, poses)])
        self._tips.append(api.add_icosphere(f"{root}/tip", radius=0.015, color=color,
                                            position=tuple(self.traces[k][0])))
        geometry = self.robot.collision_geometry
        drawn = set()
        for link, meshes in self._visuals.items():
            for j, (mesh, origin, scale) in enumerate(meshes):
                api.add_mesh_trimesh(f"{root}/robot/{link}/visual{j}", mesh, scale=tuple(scale),
                                     position=tuple(origin[:3, 3]), wxyz=tuple(_wxyz(origin)))
            drawn.add(link)
        for j, g in enumerate(geometry):
            if g["link"] in drawn:
                continue
            origin = np.asarray(g["origin"])
            if origin.shape == (3,):
                o = np.eye(4)
                o[:3, 3] = origin
                origin = o
            api.add_frame(f"{root}/robot/{g['link']}/c{j}", show_axes=False, position=tuple(origin[:3, 3]),
                          wxyz=tuple(_wxyz(origin)))
            _add_shape(api, f"{root}/robot/{g['link']}/c{j}/shape", g, _ROBOT_GREY)
        if not geometry and not self._visuals:
            for j, (link, centre, radius) in enumerate(self._sphere_specs()):
                api.add_icosphere(f"{root}/robot/{link}/s{j}", radius=radius, color=_ROBOT_GREY,
                                  position=tuple(centre))
        trace = self.traces[k]
        if trace.shape[0] > 1:
            api.add_spline_catmull_rom(f"{root}/trace", trace, color=tuple(int(0.5 * c + 127) for c in color),
                                       thickness=0.004)
        if self.goal_points is not None:
            for i, g in enumerate(self.goal_points):
                gcolor = color if i == self.goal_index else (160, 160, 160)
                api.add_icosphere(f"{root}/goals/g{i}", radius=0.03, color=gcolor, position=tuple(g))

    def _sphere_specs(self):
        """Body spheres in their link frames (for robots without collision shapes)."""
        q0 = self.paths[0][0]
        poses = self._link_poses(q0)
        names = list(self.robot.link_names)
        out = []
        for link, (x, y, z, r) in zip(self.robot.body_sphere_links, np.asarray(self.robot.body_spheres(q0))):
            T = poses[names.index(link)]
            out.append((link, T[:3, :3].T @ (np.array([x, y, z]) - T[:3, 3]), float(r)))
        return out

    def _update(self, k, s):
        """Shows trajectory k at normalised time s in [0, 1]."""
        api = self.server.scene
        root = f"/traj{k}"
        path = self.paths[k]
        i = int(round(s * (path.shape[0] - 1)))
        poses = self._link_poses(path[i])
        for frame, T in zip(self._frames[k], poses):
            frame.position = tuple(T[:3, 3])
            frame.wxyz = tuple(_wxyz(T))
        trace = self.traces[k]
        if self._travelled[k] is not None:
            self._travelled[k].remove()
            self._travelled[k] = None
        if i >= 1:
            self._travelled[k] = api.add_spline_catmull_rom(f"{root}/travelled", trace[:i + 1],
                                                            color=COLORS[k % len(COLORS)], thickness=0.012)
        self._tips[k].position = tuple(trace[i])
        probs = self.probabilities[k]
        if probs is not None and self.goal_points is not None:
            for g, p in enumerate(probs[i]):
                height = max(1e-3, 0.3 * float(p))
                base = self.goal_points[g]
                color = COLORS[k % len(COLORS)] if g == self.goal_index else (120, 120, 120)
                api.add_box(f"{root}/bars/b{g}", color=color, dimensions=(0.04, 0.04, height),
                            position=(base[0], base[1], base[2] + 0.06 + height / 2))

    # ---- GUI --------------------------------------------------------------------------------
    def _build_gui(self):
        gui = self.server.gui
        end = self.duration if self.duration is not None else 1.0
        label = "time (s)" if self.duration is not None else "time t"
        self.slider = gui.add_slider(label, min=0.0, max=float(end), step=float(end) / 200, initial_value=0.0)
        self.playing = gui.add_checkbox("play", False)
        self.speed = gui.add_slider("speed", min=0.1, max=4.0, step=0.1, initial_value=1.0)
        self.readout = gui.add_markdown("")
        self.slider.on_update(lambda _event: self._on_slider())
        self._player = threading.Thread(target=self._play_loop, daemon=True)
        self._player.start()

    def _on_slider(self):
        end = self.duration if self.duration is not None else 1.0
        s = float(np.clip(self.slider.value / end, 0.0, 1.0))
        with self._lock:
            with self.server.atomic():
                for k in range(len(self.paths)):
                    self._update(k, s)
            lines = []
            for k, probs in enumerate(self.probabilities):
                if probs is None:
                    continue
                i = int(round(s * (probs.shape[0] - 1)))
                ps = ", ".join(f"G{g}: {p:.2f}" for g, p in enumerate(probs[i]))
                lines.append(f"**{self.labels[k]}**: P(goal | snippet) {ps}")
            self.readout.content = "  \n".join(lines)

    def _play_loop(self):
        period = 1.0 / 30.0
        while not self._stop.wait(period):
            if not self.playing.value:
                continue
            end = self.duration if self.duration is not None else 1.0
            # Normalised-time motions play over 3 s at speed 1; timed ones in real time.
            rate = (1.0 if self.duration is not None else 1.0 / 3.0) * float(self.speed.value)
            value = self.slider.value + rate * period
            self.slider.value = 0.0 if value > end else value

    def _set_camera(self, scene):
        pts = np.concatenate([t + o for t, o in zip(self.traces, self.offsets)] + [self.offsets])
        centre = pts.mean(axis=0)
        extent = float(np.max(pts.max(axis=0) - pts.min(axis=0))) + 0.6
        cam = self.server.initial_camera
        cam.look_at = tuple(centre)
        cam.position = tuple(centre + np.array([0.9 * extent, 0.25 * extent, 0.5 * extent]))
        cam.up = (0.0, 0.0, 1.0)

    # ---- control ----------------------------------------------------------------------------
    def set_time(self, value: float) -> None:
        """Moves the time slider (seconds for timed trajectories, else t in [0, 1])."""
        end = self.duration if self.duration is not None else 1.0
        self.slider.value = float(np.clip(value, 0.0, end))
        self._on_slider()

    def set_robot_visible(self, visible: bool) -> None:
        """Shows or hides every robot copy (its links and their shapes)."""
        for frames in self._frames:
            for frame in frames:
                frame.visible = bool(visible)

    def wait(self, timeout: Optional[float] = None) -> None:
        """Serves until Ctrl-C, or for ``timeout`` seconds; then stops the server."""
        try:
            deadline = None if timeout is None else time.monotonic() + float(timeout)
            while deadline is None or time.monotonic() < deadline:
                time.sleep(0.2)
        except KeyboardInterrupt:
            pass
        finally:
            self.close()

    def close(self) -> None:
        """Stops the player thread and the server."""
        if not self._stop.is_set():
            self._stop.set()
            self._player.join(timeout=2.0)
            self.server.stop()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _viewer(robot, scene, trajectories, labels, goals, observer, goal_index, port, host, urdf, package_dirs,
            spacing, announce):
    if len(trajectories) == 1 and isinstance(trajectories[0], dict):
        labels = list(trajectories[0].keys()) if labels is None else labels
        trajectories = tuple(trajectories[0].values())
    if not trajectories:
        raise _core.InvalidArgumentError("show needs at least one trajectory")
    labels = list(labels) if labels is not None else [f"trajectory {k}" for k in range(len(trajectories))]
    if len(labels) != len(trajectories):
        raise _core.InvalidArgumentError(f"{len(labels)} labels for {len(trajectories)} trajectories")
    if observer is not None and goals is None:
        raise _core.InvalidArgumentError("observer needs goals= (the positions to draw its bars at)")
    if not 0 <= int(goal_index) < (len(goals) if goals is not None else 1):
        raise _core.InvalidArgumentError(f"goal_index {goal_index} out of range")
    return Viewer(robot, scene, list(trajectories), labels, goals, observer, goal_index, host, port, urdf,
                  package_dirs, spacing, announce)


def export_html(path, robot, scene=None, *trajectories, frames: int = 120, seconds: Optional[float] = None,
                labels: Optional[Sequence[str]] = None, goals=None, observer=None, goal_index: int = 0,
                urdf: Optional[str] = None, package_dirs: Sequence[str] = (), spacing: Optional[float] = None,
                dark_mode: bool = False) -> str:
    """Writes a self-contained HTML page of the scene and its motion (arguments as :func:`show`).

    The motion is recorded as ``frames`` frames over ``seconds`` (the timed trajectories'
    duration, else 4 s); a temporary viser server on 127.0.0.1 renders the recording and is
    stopped before returning. Returns ``path``.
    """
    frames = int(frames)
    if frames < 2:
        raise _core.InvalidArgumentError(f"frames must be >= 2, got {frames}")
    viewer = _viewer(robot, scene, trajectories, labels, goals, observer, goal_index, 0, "127.0.0.1", urdf,
                     package_dirs, spacing, announce=False)
    try:
        total = float(seconds) if seconds is not None else (viewer.duration or 4.0)
        if not (np.isfinite(total) and total > 0):
            raise _core.InvalidArgumentError(f"seconds must be > 0, got {seconds}")
        serializer = viewer.server.get_scene_serializer()
        for f in range(frames):
            s = f / (frames - 1)
            with viewer._lock:
                for k in range(len(viewer.paths)):
                    viewer._update(k, s)
            serializer.insert_sleep(total / (frames - 1))
        html = serializer.as_html(dark_mode=dark_mode)
    finally:
        viewer.close()
    with open(path, "w") as f:
        f.write(html)
    log.info("wrote %s (%d frames, %.1f s)", path, frames, total)
    return path


def show(robot, scene=None, *trajectories, labels: Optional[Sequence[str]] = None, goals=None, observer=None,
         goal_index: int = 0, port: int = 0, host: str = "127.0.0.1", urdf: Optional[str] = None,
         package_dirs: Sequence[str] = (), spacing: Optional[float] = None) -> Viewer:
    """Starts the viewer for ``trajectories`` (Results, arrays, TimedTrajectory, or one dict
    label -> trajectory) and returns the running :class:`Viewer`; see the module doc.

    ``goals`` with ``observer`` (a :class:`legible.Observer` over those goals) adds the goal
    markers and the P(goal | snippet) bars; ``goals`` alone only the markers. ``urdf`` (and
    ``package_dirs``) draw the URDF's visual meshes. ``spacing`` (m) separates the copies.
    """
    return _viewer(robot, scene, trajectories, labels, goals, observer, goal_index, port, host, urdf, package_dirs,
                   spacing, announce=True)
