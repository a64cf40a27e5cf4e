"""Plots of trajectories: configuration-space paths, end-effector traces, arm poses as link
segments and body spheres, and scene obstacles. Every function takes an optional ``ax`` and
returns the axes it drew on (3-D axes for workspace plots)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_path_2d", "plot_end_effector_trace", "plot_arm_poses", "plot_scene_obstacles",
           "plot_cost_history", "set_equal_3d"]


def _axes(ax, three_d=False):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(7, 6))
    return fig.add_subplot(111, projection="3d") if three_d else fig.add_subplot(111)


def plot_path_2d(trajectory, ax=None, label=None, **style):
    """A 2-D configuration path (point robots): waypoints joined by lines, start and goal marked."""
    ax = _axes(ax)
    xi = np.asarray(trajectory, dtype=float)
    line, = ax.plot(xi[:, 0], xi[:, 1], marker=".", markersize=3, label=label, **style)
    ax.plot(*xi[0, :2], "o", color=line.get_color())
    ax.plot(*xi[-1, :2], "s", color=line.get_color())
    ax.set_aspect("equal")
    return ax


def end_effector_positions(robot, trajectory, tip=0):
    """(N, 3) world positions of tip `tip` along the trajectory."""
    return np.array([robot.fk(q, tip)[:3, 3] for q in np.asarray(trajectory, dtype=float)])


def plot_end_effector_trace(robot, trajectory, ax=None, tip=0, label="end effector", **style):
    """The tip's workspace path (3-D axes)."""
    ax = _axes(ax, three_d=True)
    p = end_effector_positions(robot, trajectory, tip)
    ax.plot(p[:, 0], p[:, 1], p[:, 2], label=label, **style)
    ax.scatter(*p[0], marker="o", s=30)
    ax.scatter(*p[-1], marker="s", s=30)
    return ax


def plot_arm_poses(robot, trajectory, indices=None, ax=None, spheres=True, color="tab:gray",
                   alpha=0.6):
    """Arm configurations at the given waypoint `indices` (default: 5 evenly spaced): link frame
    origins joined parent to child, and optionally the body spheres as translucent dots."""
    ax = _axes(ax, three_d=True)
    xi = np.asarray(trajectory, dtype=float)
    if indices is None:
        indices = np.linspace(0, len(xi) - 1, 5).round().astype(int)
    parents = _link_parents(robot)
    for k, i in enumerate(indices):
        poses = robot.link_poses(xi[i])
        shade = alpha * (0.4 + 0.6 * k / max(len(indices) - 1, 1))
        for child, parent in enumerate(parents):
            if parent >= 0:
                a, b = poses[parent][:3, 3], poses[child][:3, 3]
                ax.plot([a[0], b[0]], [a[1], b[1]], [a[2], b[2]], color=color, alpha=shade, lw=3)
        if spheres:
            s = robot.body_spheres(xi[i])
            ax.scatter(s[:, 0], s[:, 1], s[:, 2], s=(s[:, 3] * 400) ** 2 / 10, color=color,
                       alpha=0.25 * shade, depthshade=False)
    return ax


def _link_parents(robot):
    """Parent index per link: the robot's own list when it has one, else the chain order
    (the built-in robots are serial chains, links listed parents first)."""
    parents = getattr(robot, "link_parents", None)
    if parents is not None:
        return list(parents)
    return [-1] + list(range(len(robot.link_names) - 1))


def _box_faces(center, size, rotation):
    hx, hy, hz = 0.5 * np.asarray(size)
    corners = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    corners = corners @ rotation.T + center
    idx = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [[corners[i] for i in face] for face in idx]


def plot_scene_obstacles(obstacles, ax=None, color="tab:red", alpha=0.25):
    """Draws a Scene's obstacles (or its ``objects`` dicts: type box|sphere|cylinder|capsule,
    pose (4, 4), size, radius, length) on 3-D axes; meshes are skipped."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    ax = _axes(ax, three_d=True)
    if hasattr(obstacles, "objects"):
        obstacles = obstacles.objects
    for ob in obstacles:
        pose = np.asarray(ob["pose"], dtype=float)
        c, r = pose[:3, 3], pose[:3, :3]
        kind = ob["type"]
        if kind == "box":
            ax.add_collection3d(Poly3DCollection(_box_faces(c, ob["size"], r), facecolor=color,
                                                 edgecolor="k", linewidths=0.3, alpha=alpha))
        elif kind == "sphere":
            u, v = np.mgrid[0:2 * np.pi:16j, 0:np.pi:8j]
            rad = ob["radius"]
            ax.plot_surface(c[0] + rad * np.cos(u) * np.sin(v), c[1] + rad * np.sin(u) * np.sin(v),
                            c[2] + rad * np.cos(v), color=color, alpha=alpha, linewidth=0)
        elif kind in ("cylinder", "capsule"):
            u, h = np.mgrid[0:2 * np.pi:16j, -0.5:0.5:2j]
            rad, length = ob["radius"], ob["length"]
            local = np.stack([rad * np.cos(u), rad * np.sin(u), h * length], axis=-1)
            world = local @ r.T + c
            ax.plot_surface(world[..., 0], world[..., 1], world[..., 2], color=color, alpha=alpha,
                            linewidth=0)
    return ax


def plot_cost_history(result, ax=None, terms=None):
    """Each term of ``result.cost_history`` against the iteration (log scale when positive)."""
    ax = _axes(ax)
    for name, values in result.cost_history.items():
        if terms is None or name in terms:
            ax.plot(np.arange(len(values)), values, label=name)
    ax.set_xlabel("iteration")
    ax.set_ylabel("cost")
    ax.legend()
    return ax


def set_equal_3d(ax, points):
    """Equal axis scales on 3-D axes around `points` (K, 3)."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    center, half = p.mean(axis=0), 0.5 * np.ptp(p, axis=0).max()
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), center):
        setter(c - half, c + half)
    return ax
