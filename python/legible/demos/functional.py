"""Demo step: functional motion (OMPL RRT-Connect) vs CHOMP on one grasp-in-clutter problem.

Thesis §4.1.4: on day-to-day manipulation problems CHOMP tends to find a feasible, short
trajectory in the time a bi-directional RRT finds a feasible but long one (H2). The figure
shows both end-effector traces from above and from the side.
"""

import os

import numpy as np

import legible as lg
from legible import scenes


def _tip_trace(robot, trajectory):
    return np.array([robot.fk(q)[:3, 3] for q in trajectory])


def _extent(obj):
    """Centre and half extents of the axis-aligned box around a scene object (dict)."""
    pose = np.asarray(obj["pose"])
    if obj["type"] == "box":
        half = 0.5 * np.asarray(obj["size"])
    elif obj["type"] in ("cylinder", "capsule"):
        r = obj["radius"]
        half = np.array([r, r, 0.5 * obj["length"] + (r if obj["type"] == "capsule" else 0.0)])
    elif obj["type"] == "sphere":
        half = np.full(3, obj["radius"])
    else:
        vertices = np.asarray(obj["vertices"])
        half = 0.5 * (vertices.max(axis=0) - vertices.min(axis=0))
    return pose[:3, 3], np.abs(pose[:3, :3]) @ half


def run(out_dir):
    """Plans one clutter problem with RRT-Connect and CHOMP; writes
    ``out_dir/functional_vs_chomp.png`` and returns the numbers."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(out_dir, exist_ok=True)
    test = scenes.grasp_in_clutter(split="test")
    problem = next((p for p in test if p.features.get("clutter") == "medium"), test[0])
    rrt = lg.plan_functional(problem.robot, problem.scene, problem.start, problem.goal,
                             planner="rrt_connect", time_limit=2.0, seed=0, n_waypoints=100)
    chomp = lg.chomp(problem.robot, problem.scene, problem.start, problem.goal, n_waypoints=100)
    numbers = {"problem": problem.name}
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for label, res, style in [("RRT-Connect (shortcut)", rrt, "C0-"), ("CHOMP", chomp, "C3-")]:
        key = "rrt_connect" if res is rrt else "chomp"
        numbers[key] = dict(success=bool(res.success), path_length_rad=float(res.path_length),
                            time_s=float(res.time_s),
                            time_to_first_feasible_s=float(res.time_to_first_feasible_s))
        if res.trajectory.shape[0] == 0:
            continue
        trace = _tip_trace(problem.robot, res.trajectory)
        tag = f"{label}: {res.path_length:.2f} rad, {res.time_s * 1e3:.0f} ms"
        axes[0].plot(trace[:, 0], trace[:, 1], style, label=tag)
        axes[1].plot(trace[:, 0], trace[:, 2], style, label=tag)
    if rrt.success:
        numbers["rrt_collision_checks"] = int(rrt.collision_checks)
        numbers["rrt_us_per_check"] = float(rrt.us_per_check)
    boxes = [_extent(obj) for obj in problem.scene.objects]
    for ax, (i, j), name in [(axes[0], (0, 1), "top view (x, y)"), (axes[1], (0, 2), "side view (x, z)")]:
        for centre, half in boxes:
            ax.add_patch(plt.Rectangle((centre[i] - half[i], centre[j] - half[j]), 2 * half[i],
                                       2 * half[j], color="0.6", alpha=0.35, lw=0))
        ax.set_title(name)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle(f"End-effector traces, {problem.name}")
    fig.tight_layout()
    path = os.path.join(out_dir, "functional_vs_chomp.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    numbers["figure"] = path
    for key in ("rrt_connect", "chomp"):
        print(f"{key}: {numbers[key]}")
    return numbers
