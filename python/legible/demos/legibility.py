"""The project's main job (thesis Ch. 6): predictable vs legible motion on two built-in scenes.

1. A 2-D point robot and two candidate goals (Fig. 6.1).
2. The WAM reaching for one of two bottles on a table, watched at its hand (end-effector
   observer; the goal configurations come from IK of a pre-grasp hand position). A carton
   stands where the direct joint path to the left bottle would sweep the arm, so functional
   motion (RRT-Connect) differs from the straight line and from the predictable trajectory.

For each, plans the predictable trajectory (CHOMP on C, with obstacles) and the legible one
(Eq. 6.11 inside the trust region C <= 1.3 C_pred, Eqs. 6.12-6.20), writes
``legibility_2d.png``, ``legibility_wam.png`` and ``p_correct.png`` and prints a table of
predictability, legibility and the time at which P(correct goal) first exceeds 0.8.
For the WAM it also plans functional motion with RRT-Connect (the thesis's baseline, §7.1) to
the same goal configuration. ``extra`` adds further labelled trajectories to the WAM comparison.
"""

import os

import numpy as np

import legible as lg
from legible.plotting import observer as oplot

TABLE_TOP = -0.05
BOTTLE_XY = [(0.80, 0.30), (0.80, -0.30)]
WAM_START = np.array([0.0, -0.5, 0.0, 2.0, 0.0, 0.5, 0.0])
TRUST = 1.3


def table_scene():
    """A table with two bottles in front of the WAM (world = the WAM's base frame) and a carton
    (0.08 x 0.08 x 0.4 m) near the table's front edge that the straight joint line from
    ``WAM_START`` to the left bottle's pre-grasp runs into."""
    scene = lg.Scene()
    scene.add_box(size=(0.6, 1.2, 0.1), position=(0.9, 0.0, TABLE_TOP - 0.05), name="table")
    for k, (x, y) in enumerate(BOTTLE_XY):
        scene.add_cylinder(radius=0.035, length=0.22, position=(x, y, TABLE_TOP + 0.11), name=f"bottle{k}")
    scene.add_box(size=(0.08, 0.08, 0.4), position=(0.64, 0.08, TABLE_TOP + 0.2), name="carton")
    return scene


def hand_goals():
    """Pre-grasp hand positions: 0.14 m in front of each bottle (toward the robot), mid-height."""
    goals = []
    for x, y in BOTTLE_XY:
        d = np.array([x, y]) / np.hypot(x, y)
        goals.append([x - 0.14 * d[0], y - 0.14 * d[1], TABLE_TOP + 0.13])
    return np.array(goals)


def _row(name, obs, xi, goal):
    return dict(name=name, predictability=obs.predictability(xi), log_predictability=obs.log_predictability(xi),
                legibility=obs.legibility(xi, goal), confident_time=obs.first_confident_time(xi, goal, 0.8))


def run(out_dir, extra=None, n_waypoints=100):
    """Plans both scenes, writes the three PNGs into ``out_dir`` and returns the table rows
    (``{"2d": [...], "wam": [...]}``). ``extra``: optional list of ``(label, (N, 7) trajectory)``
    for the WAM scene."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(out_dir, exist_ok=True)
    out = {}

    # 1. point robot, two goals
    goals2 = np.array([[0.4, 1.0], [-0.4, 1.0]])
    robot2 = lg.PointRobot(2)
    obs2 = lg.Observer(goals2)
    pred2 = lg.plan_predictable(robot2, [0, 0], goals2, 0, n_waypoints=n_waypoints)
    leg2 = lg.plan_legible(robot2, [0, 0], goals2, 0, trust_region=TRUST * pred2.scores["cost"],
                           n_waypoints=n_waypoints, initial=pred2.trajectory)
    out["2d"] = [_row("predictable", obs2, pred2.trajectory, 0), _row("legible", obs2, leg2.trajectory, 0)]
    fig, axs = plt.subplots(1, 2, figsize=(10, 4.5))
    oplot.plot_traces_2d([pred2.trajectory, leg2.trajectory], goals2, ["predictable", "legible"], goal_index=0,
                         start=[0, 0], ax=axs[0])
    axs[0].set_title("point robot: legible bends away from G1")
    oplot.plot_score_history(leg2, "legibility", ax=axs[1])
    axs[1].set_title("LEGIBILITY per iteration (C <= 1.3 C_pred)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "legibility_2d.png"), dpi=110)
    plt.close(fig)

    # 2. WAM, two bottles, end-effector observer
    wam = lg.wam7()
    scene = table_scene()
    goals = hand_goals()
    obs = lg.Observer(goals, space="end_effector", robot=wam)
    pred = lg.plan_predictable(wam, WAM_START, goals, 0, scene=scene, n_waypoints=n_waypoints, space="end_effector")
    leg = lg.plan_legible(wam, WAM_START, goals, 0, scene=scene, trust_region=TRUST * obs.cost(pred.trajectory),
                          n_waypoints=n_waypoints, space="end_effector", initial=pred.trajectory)
    # Functional motion as the thesis produces it (a bi-directional RRT, §7.1), to the same goal.
    rrt = lg.plan_functional(wam, scene, WAM_START, pred.trajectory[-1], planner="rrt_connect",
                             time_limit=2.0, seed=0, n_waypoints=n_waypoints)
    functional = [("functional (RRT-Connect)", rrt.trajectory)] if rrt.success else []
    trajs = [("predictable", pred.trajectory), ("legible", leg.trajectory)] + functional + list(extra or [])
    out["wam"] = [_row(name, obs, xi, 0) for name, xi in trajs]
    out["wam_collision_free"] = {"predictable": bool(pred.collision_free), "legible": bool(leg.collision_free),
                                 "functional": bool(rrt.collision_free)}
    line = lg.straight_line(WAM_START, pred.trajectory[-1], n_waypoints)
    out["wam_straight_line_collision_free"] = bool(lg.CollisionChecker(wam, scene).check_path(line, 0.01)["collision_free"])
    out["wam_functional_deviation_from_line_rad"] = (float(np.abs(rrt.trajectory - line).max())
                                                     if rrt.success and rrt.trajectory.shape == line.shape else None)
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.8))
    oplot.plot_end_effector_traces(wam, [xi for _, xi in trajs], goals, [n for n, _ in trajs], goal_index=0,
                                   dims=(0, 1), ax=axs[0])
    axs[0].set_title("WAM hand, top view")
    oplot.plot_end_effector_traces(wam, [xi for _, xi in trajs], goals, [n for n, _ in trajs], goal_index=0,
                                   dims=(1, 2), ax=axs[1])
    axs[1].set_title("WAM hand, seen from the front (y-z)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "legibility_wam.png"), dpi=110)
    plt.close(fig)

    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    oplot.plot_goal_probabilities(obs2, [pred2.trajectory, leg2.trajectory], 0, ["predictable", "legible"], ax=axs[0])
    axs[0].set_title("point robot")
    oplot.plot_goal_probabilities(obs, [xi for _, xi in trajs], 0, [n for n, _ in trajs], ax=axs[1])
    axs[1].set_title("WAM (end-effector observer)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "p_correct.png"), dpi=110)
    plt.close(fig)

    print(format_table(out))
    return out


def format_table(out):
    """The Markdown table of the demo's scores."""
    lines = ["| scene | trajectory | predictability exp(-C) | legibility | t(P(correct) > 0.8) |",
             "|---|---|---|---|---|"]
    for scene in ("2d", "wam"):
        for r in out[scene]:
            t = "never" if r["confident_time"] < 0 else f"{r['confident_time']:.2f}"
            lines.append(f"| {scene} | {r['name']} | {r['predictability']:.4g} | {r['legibility']:.3f} | {t} |")
    return "\n".join(lines)


if __name__ == "__main__":
    run("out")
