"""Demo step: assistive teleoperation (thesis §8.4) and the coordination-time table (Ch. 7).

A simulated operator (NOT a person) reaches for the hard, far object of the §8.4.3 layout while
the robot's amnesic prediction first believes the other, nearer object; the figure shows, for
timid and aggressive arbitration, the user's input and the blended robot path (tip, top view),
the prediction over time, alpha, and the distance to the intended object. A small simulated
collaboration study (Ch. 7: functional, predictable, legible reaching, simulated people) gives
the coordination-time table.
"""

import os

import numpy as np

import legible as lg


def _teleop_episodes():
    T = lg.teleop
    robot = lg.robots.wam7()
    layouts = T.study_layouts()
    layout = layouts["hard"]
    reach = T._reach_for(robot, layouts, 0.1)
    skill = T.UserSkill()
    episodes = {}
    for mode in ("timid", "aggressive"):
        ctrl = T.controller(robot, layout.goal_configurations, predictor="amnesic", arbitration=mode, scene=layout.scene,
                            goal_positions=layout.goal_positions, max_joint_speed=0.5, confidence_distance=0.6)
        user = T.NoisyDelayedOperator(layout.goal_configurations[0], skill, reach, seed=0)
        ep = T.run_episode(ctrl, user, layout.start, 0, max_time=30.0)
        user_tips = np.array([robot.fk(u)[:3, 3] for u in ep.inputs])
        episodes[mode] = (ep, user_tips)
    return robot, layout, episodes


def run(out_dir):
    """Writes ``out_dir/teleop.png`` and ``out_dir/coordination_time.md``; returns the numbers."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    robot, layout, episodes = _teleop_episodes()
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    colors = {"timid": "tab:blue", "aggressive": "tab:red"}
    ax = axes[0, 0]
    for mode, (ep, user_tips) in episodes.items():
        ax.plot(user_tips[:, 0], user_tips[:, 1], ":", color=colors[mode], lw=1, label=f"user input ({mode})")
        ax.plot(ep.tip[:, 0], ep.tip[:, 1], "-", color=colors[mode], lw=2, label=f"robot, blended ({mode})")
    for k, (p, name) in enumerate(zip(layout.goal_positions, ("intended (hard)", "other"))):
        ax.plot(p[0], p[1], "o" if k == 0 else "s", color="k", ms=9)
        ax.annotate(name, p[:2], textcoords="offset points", xytext=(6, 6))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("tip paths from above")
    ax.axis("equal")
    ax.legend(fontsize=7)
    for mode, (ep, _) in episodes.items():
        t = np.arange(1, len(ep.alpha) + 1) / 100.0
        axes[0, 1].step(t, ep.predicted_goal == 0, color=colors[mode], label=mode, where="post")
        axes[1, 0].plot(t, ep.alpha, color=colors[mode], label=mode)
        d = np.linalg.norm(ep.tip - layout.goal_positions[0], axis=1)
        axes[1, 1].plot(np.arange(len(d)) / 100.0, d, color=colors[mode], label=f"{mode}: {ep.time_to_goal:.2f} s")
    axes[0, 1].set_yticks([0, 1], ["other", "intended"])
    axes[0, 1].set_title("amnesic prediction over time")
    axes[1, 0].set_title("arbitration alpha(c), distance-based c")
    axes[1, 1].set_title("tip distance to the intended object")
    for a in (axes[0, 1], axes[1, 0], axes[1, 1]):
        a.set_xlabel("time (s)")
        a.legend(fontsize=8)
    axes[1, 1].set_ylabel("m")
    fig.suptitle("Assistive teleoperation, hard & wrong task, one SIMULATED operator (not a user study)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "teleop.png"), dpi=110)
    plt.close(fig)

    C = lg.collaboration
    result = C.study(n_scenes=2, people=C.sample_people(1, seed=0), seed=0, k_functional=3)
    lines = ["# Coordination time with SIMULATED people (thesis Ch. 7; not a user study)", "",
             "| motion | coordination time | task time | wrong starts / trial | near-miss rate |", "|---|---|---|---|---|"]
    for m in C.MOTION_TYPES:
        s = result.summary[m]
        lines.append(f"| {m} | {s['coordination_time'][0]:.2f} s | {s['task_time'][0]:.2f} s | "
                     f"{s['wrong_starts'][0]:.2f} | {s['near_miss'][0]:.0%} |")
    lines += ["", f"{2 - len(result.failures)} scenes x {len(result.trials) // max(1, 3 * (2 - len(result.failures)))} people; "
              "the full table with bootstrap CIs: `python benchmarks/bench_collaboration.py`."]
    with open(os.path.join(out_dir, "coordination_time.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    numbers = {f"time_to_grasp_{mode}_s": float(ep.time_to_goal) for mode, (ep, _) in episodes.items()}
    numbers.update({f"coordination_time_{m}_s": result.summary[m]["coordination_time"][0] for m in C.MOTION_TYPES})
    return numbers
