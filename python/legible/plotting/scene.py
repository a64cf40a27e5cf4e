"""Drawing the world: scene objects and robot body spheres in 3-D, and distance field slices.

Each function takes an optional matplotlib axes (a 3-D axes for the first two) and returns it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["draw_scene", "draw_robot_spheres", "plot_sdf_slice", "set_equal_3d"]

_COLORS = {"box": "#b08d57", "sphere": "#7a9cc6", "cylinder": "#6aa57a", "capsule": "#a679b5", "mesh": "#999999"}


def _axes_3d(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        ax = plt.figure().add_subplot(projection="3d")
    return ax


def _transform(pose, points):
    return points @ pose[:3, :3].T + pose[:3, 3]


def _box_faces(size):
    h = np.asarray(size, float) / 2
    c = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    quads = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
    return [c[q] for q in quads]


def _surface(ax, pose, x, y, z, color, alpha):
    pts = _transform(pose, np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1))
    shape = x.shape
    ax.plot_surface(pts[:, 0].reshape(shape), pts[:, 1].reshape(shape), pts[:, 2].reshape(shape),
                    color=color, alpha=alpha, linewidth=0, shade=True)


def draw_scene(ax=None, scene=None, alpha=0.55, colors=None):
    """Draws every object of ``scene`` (boxes, spheres, cylinders, capsules, meshes) on a 3-D axes."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    if scene is None:
        raise ValueError("draw_scene needs a scene")
    ax = _axes_3d(ax)
    palette = dict(_COLORS, **(colors or {}))
    u = np.linspace(0, 2 * np.pi, 24)
    for obj in scene.objects:
        kind, pose = obj["type"], obj["pose"]
        color = palette.get(kind, "#999999")
        if kind == "box":
            faces = [_transform(pose, f) for f in _box_faces(obj["size"])]
            ax.add_collection3d(Poly3DCollection(faces, facecolor=color, edgecolor="k", linewidths=0.3, alpha=alpha))
        elif kind == "sphere":
            v = np.linspace(0, np.pi, 12)
            r = obj["radius"]
            _surface(ax, pose, r * np.outer(np.cos(u), np.sin(v)), r * np.outer(np.sin(u), np.sin(v)),
                     r * np.outer(np.ones_like(u), np.cos(v)), color, alpha)
        elif kind in ("cylinder", "capsule"):
            r, half = obj["radius"], obj["length"] / 2
            z = np.linspace(-half, half, 2)
            _surface(ax, pose, r * np.outer(np.cos(u), np.ones_like(z)), r * np.outer(np.sin(u), np.ones_like(z)),
                     np.outer(np.ones_like(u), z), color, alpha)
            if kind == "cylinder":
                for zc in (-half, half):
                    cap = _transform(pose, np.stack([r * np.cos(u), r * np.sin(u), np.full_like(u, zc)], axis=1))
                    ax.add_collection3d(Poly3DCollection([cap], facecolor=color, alpha=alpha))
            else:
                v = np.linspace(0, np.pi / 2, 6)
                for sign in (-1, 1):
                    _surface(ax, pose, r * np.outer(np.cos(u), np.cos(v)), r * np.outer(np.sin(u), np.cos(v)),
                             sign * (half + r * np.outer(np.ones_like(u), np.sin(v))), color, alpha)
        elif kind == "mesh":
            tris = _transform(pose, obj["vertices"])[obj["triangles"]]
            ax.add_collection3d(Poly3DCollection(list(tris), facecolor=color, edgecolor="k", linewidths=0.1, alpha=alpha))
    return ax


def draw_robot_spheres(ax=None, robot=None, q=None, color="#d9534f", alpha=0.35, skeleton=True):
    """Draws the robot's body spheres at configuration ``q`` (and its link origins as a polyline)."""
    if robot is None or q is None:
        raise ValueError("draw_robot_spheres needs a robot and a configuration q")
    ax = _axes_3d(ax)
    spheres = robot.body_spheres(np.asarray(q, float))
    u = np.linspace(0, 2 * np.pi, 14)
    v = np.linspace(0, np.pi, 8)
    unit = np.stack([np.outer(np.cos(u), np.sin(v)), np.outer(np.sin(u), np.sin(v)), np.outer(np.ones_like(u), np.cos(v))])
    for x, y, z, r in spheres:
        ax.plot_surface(x + r * unit[0], y + r * unit[1], z + r * unit[2], color=color, alpha=alpha, linewidth=0)
    if skeleton:
        origins = robot.link_poses(np.asarray(q, float))[:, :3, 3]
        ax.plot(origins[:, 0], origins[:, 1], origins[:, 2], "-o", color="k", markersize=3, linewidth=1.5)
    return ax


def set_equal_3d(ax, lower, upper):
    """Equal scaling on a 3-D axes over the box [lower, upper]."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    centre, half = (lower + upper) / 2, (upper - lower).max() / 2
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    return ax


def plot_sdf_slice(ax=None, field=None, z=0.0, samples=200, limit=None, colorbar=True, levels=()):
    """Colour map of ``field`` on the horizontal plane at height ``z``, with its zero contour.

    ``limit`` clips the colour scale to [-limit, limit] metres (default: the slice's range);
    ``levels`` adds thin grey contours at those distances (metres).
    """
    import matplotlib.pyplot as plt

    if field is None:
        raise ValueError("plot_sdf_slice needs a DistanceField")
    if ax is None:
        ax = plt.figure().add_subplot()
    lo, hi = field.bounds
    xs = np.linspace(lo[0], hi[0], samples)
    ys = np.linspace(lo[1], hi[1], samples)
    X, Y = np.meshgrid(xs, ys)
    pts = np.stack([X.ravel(), Y.ravel(), np.full(X.size, float(z))], axis=1)
    D = field.value(pts).reshape(X.shape)
    lim = float(limit) if limit is not None else max(abs(D.min()), abs(D.max()))
    image = ax.imshow(D, origin="lower", extent=(lo[0], hi[0], lo[1], hi[1]), cmap="RdBu", vmin=-lim, vmax=lim)
    if len(levels):
        lines = ax.contour(X, Y, D, levels=sorted(levels), colors="0.35", linewidths=0.6)
        ax.clabel(lines, fmt="%.2f", fontsize=7)
    ax.contour(X, Y, D, levels=[0.0], colors="k", linewidths=1.2)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"signed distance at z = {z:.2f} m")
    if colorbar:
        plt.colorbar(image, ax=ax, label="distance (m)", shrink=0.8)
    return ax
