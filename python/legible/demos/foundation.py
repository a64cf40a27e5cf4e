"""Foundation demo: the WAM reaching over a table-top scene, its body spheres, and a slice of
the signed distance field the CHOMP obstacle cost reads (thesis Eq. 4.1), with the foundation
figures (collision check and SDF timings; see benchmarks/bench_foundation.py for the full set).

``run(out_dir)`` writes ``out_dir/foundation_wam_scene.png`` and returns the key numbers.
"""

from __future__ import annotations

import os
import time

import numpy as np

from .. import robots, world

#: A reaching configuration of the WAM: the hand between the two bottles, above the table.
REACH_Q = np.array([0.25, 1.0, 0.0, 1.45, 0.0, 0.55, 0.0])
#: Height of the distance field slice: just above the table top (z = -0.25).
SLICE_Z = -0.2


def table_top_scene():
    """A table (top at z = -0.25 in the WAM's base frame), two bottles and three boxes."""
    scene = world.Scene()
    scene.add_box((0.8, 1.2, 0.05), position=(0.75, 0.0, -0.275), name="table")
    scene.add_cylinder(0.035, 0.24, position=(0.62, 0.32, -0.13), name="bottle_left")
    scene.add_cylinder(0.035, 0.24, position=(0.95, -0.05, -0.13), name="bottle_right")
    c, s = np.cos(0.35), np.sin(0.35)
    scene.add_box((0.12, 0.18, 0.1), position=(0.55, -0.3, -0.2), orientation=(0, 0, s, c), name="box_front")
    scene.add_box((0.1, 0.1, 0.16), position=(0.95, 0.35, -0.17), name="box_back")
    scene.add_box((0.2, 0.08, 0.06), position=(1.0, -0.4, -0.22), orientation=(0, 0, -s, c), name="box_side")
    return scene


def _timings(robot, scene, field, rng):
    """Median collision check (µs) over random configurations and SDF value+gradient query (ns),
    both through batched Python calls (bench_world measures the C++ calls alone)."""
    lower, upper = robot.joint_limits
    qs = lower + (upper - lower) * rng.random((2000, robot.dof))
    checker = world.CollisionChecker(robot, scene)
    per_check = []
    for _ in range(5):
        start = time.perf_counter()
        checker.in_collision_batch(qs)
        per_check.append((time.perf_counter() - start) / len(qs) * 1e6)
    lo, hi = field.bounds
    pts = lo + (hi - lo) * rng.random((200000, 3))
    per_query = []
    for _ in range(5):
        start = time.perf_counter()
        field.value_and_gradient(pts)
        per_query.append((time.perf_counter() - start) / len(pts) * 1e9)
    return float(np.median(per_check)), float(np.median(per_query))


def run(out_dir="out"):
    """Draws the figure into ``out_dir/foundation_wam_scene.png`` and returns the key numbers."""
    import matplotlib

    if os.environ.get("MPLBACKEND") is None:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting.scene import draw_robot_spheres, draw_scene, plot_sdf_slice, set_equal_3d

    os.makedirs(out_dir, exist_ok=True)
    robot = robots.wam7()
    scene = table_top_scene()
    field = world.DistanceField(scene, bounds=((-0.3, -0.75, -0.5), (1.2, 0.75, 1.0)), resolution=0.01)
    checker = world.CollisionChecker(robot, scene)
    # Clearance to the obstacles (self pairs are reported separately).
    closest = world.CollisionChecker(robot, scene, self_collision=False).closest(REACH_Q)
    self_clearance = world.CollisionChecker(robot, world.Scene()).distance(REACH_Q)
    spheres = robot.body_spheres(REACH_Q)
    sphere_clearance = float((field.value(spheres[:, :3]) - spheres[:, 3]).min())
    check_us, query_ns = _timings(robot, scene, field, np.random.default_rng(0))

    fig = plt.figure(figsize=(13, 6))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    draw_scene(ax3, scene)
    draw_robot_spheres(ax3, robot, REACH_Q)
    ax3.plot(*closest["points"].T, "-", color="#f0ad4e", linewidth=2.5, label=f"closest pair ({closest['distance']:.3f} m)")
    set_equal_3d(ax3, (-0.2, -0.65, -0.45), (1.15, 0.65, 0.7))
    ax3.view_init(elev=28, azim=-62)
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    ax3.set_title(f"WAM at a reaching configuration: {len(spheres)} body spheres")
    ax3.legend(loc="upper left")
    ax2 = fig.add_subplot(1, 2, 2)
    plot_sdf_slice(ax2, field, SLICE_Z, samples=300, limit=0.25, levels=(0.025, 0.1, 0.2))
    tip = robot.fk(REACH_Q)[:3, 3]
    ax2.plot(tip[0], tip[1], "k*", markersize=12, label=f"hand (z = {tip[2]:.2f} m)")
    ax2.legend(loc="lower left")
    ax2.set_title(f"signed distance, plane z = {SLICE_Z:.2f} m (table top + 5 cm); zero contour in black")
    fig.suptitle(f"SDF {field.shape[0]}x{field.shape[1]}x{field.shape[2]} at 1 cm built in "
                 f"{field.build_time:.2f} s; collision check {check_us:.1f} µs batched from Python (thesis: 444 µs)")
    fig.tight_layout()
    path = os.path.join(out_dir, "foundation_wam_scene.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)

    numbers = {
        "figure": path,
        "body_spheres": int(len(spheres)),
        "sdf_shape": list(field.shape),
        "sdf_build_s": round(field.build_time, 4),
        "min_clearance_m": round(float(closest["distance"]), 4),
        "closest_pair": [closest["link"], closest["other"]],
        "min_sphere_clearance_sdf_m": round(sphere_clearance, 4),
        "self_clearance_m": round(float(self_clearance), 4),
        "in_collision": bool(checker.in_collision(REACH_Q)),
        "collision_check_us": round(check_us, 3),
        "sdf_value_gradient_ns_via_python": round(query_ns, 2),
    }
    for key, value in numbers.items():
        print(f"  {key}: {value}")
    return numbers


if __name__ == "__main__":
    run()
