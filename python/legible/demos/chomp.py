"""Demo step: a CHOMP solution for the WAM reaching a bottle in high clutter (thesis §4.1.4).

Writes ``chomp_clutter.png`` (the obstacles, the end-effector trace and a few arm poses drawn
as link segments and body spheres, beside the cost history) and returns the numbers.
"""

import os

import numpy as np

import legible as lg
from legible.plotting import trajectory as tplot


def _pick_problem():
    """The first test problem in high clutter whose straight line collides (so CHOMP must bend it)."""
    problems = lg.scenes.grasp_in_clutter("test", levels=("high",))
    for p in problems:
        checker = lg.CollisionChecker(p.robot, p.scene)
        if any(checker.in_collision(q) for q in lg.straight_line(p.start, p.goal, 100)):
            return p
    return problems[0]


def run(out_dir):
    """Plans, draws ``out_dir/chomp_clutter.png`` and returns iterations, times, clearance, length."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(out_dir, exist_ok=True)
    p = _pick_problem()
    res = lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=100, eta=5.0, obstacle_weight=20.0)
    line = lg.straight_line(p.start, p.goal, 100)

    fig = plt.figure(figsize=(13, 6))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    tplot.plot_scene_obstacles(p.scene, ax=ax)
    tplot.plot_end_effector_trace(p.robot, line, ax=ax, label="straight-line initialisation",
                                  color="tab:orange", linestyle="--")
    tplot.plot_end_effector_trace(p.robot, res.trajectory, ax=ax, label="CHOMP", color="tab:blue", lw=2)
    tplot.plot_arm_poses(p.robot, res.trajectory, indices=[0, 33, 66, 99], ax=ax)
    pts = np.vstack([tplot.end_effector_positions(p.robot, res.trajectory), [[0, 0, -0.4], [1.1, 0.7, 0.5]]])
    tplot.set_equal_3d(ax, pts)
    ax.view_init(elev=35, azim=-140)
    ax.set_title(f"{p.name}: {res.status}, collision-free={res.collision_free}")
    ax.legend(loc="upper left", fontsize=8)
    ax2 = fig.add_subplot(1, 2, 2)
    tplot.plot_cost_history(res, ax=ax2)
    ax2.set_yscale("symlog", linthresh=1e-3)
    ax2.set_title("U = smoothness + alpha * obstacle per iteration")
    fig.tight_layout()
    path = os.path.join(out_dir, "chomp_clutter.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    numbers = {"problem": p.name, "status": res.status, "success": bool(res.success),
               "iterations": res.iterations, "time_s": round(res.time_s, 4),
               "time_to_first_feasible_s": res.time_to_first_feasible,
               "min_clearance_m": round(res.min_clearance, 4), "path_length_rad": round(res.path_length, 3),
               "straight_line_length_rad": round(lg.path_length(line), 3), "figure": path}
    print(numbers)
    return numbers
