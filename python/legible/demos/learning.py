"""Demo step: learning which goal to start Goal Set CHOMP at (thesis §4.3, Fig. 4.18).

Builds a small experience dataset on the fly (training grasp-in-clutter situations, one Goal Set
CHOMP run per candidate grasp on the circle around the bottle), fits data-efficient
maximum-margin IOC on it, then for one test scene runs Goal Set CHOMP from every candidate goal
and draws ``learning_polar.png``: the final cost as a function of the initial grasp yaw (polar,
Fig. 4.18 bottom) with the best goal (green *), the worst (red) and the learner's pick marked,
and the best/worst/picked costs as bars. Costs are the final U as reported; runs that did
not end collision-free are drawn as crosses.
"""

import os

import numpy as np

from legible import learning as L
from legible.learning import dataset as D

# The benchmark's CHOMP options (benchmarks/bench_learning.py: obstacle weight 50, so that most
# runs end collision-free).
_OPTIONS = (("obstacle_weight", 50.0),)
_TRAIN = D.DatasetSpec(split="train", levels=("medium", "high"), n_goals=24, limit=14, n_waypoints=50,
                       options=_OPTIONS)


def run(out_dir):
    """Fits, plans, draws ``out_dir/learning_polar.png`` and returns the costs and the pick."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(out_dir, exist_ok=True)
    # Final costs as reported, also for unsuccessful runs (the benchmark's primary variant).
    train = D.load_situations(D.build_dataset(_TRAIN, None, backend="serial", progress=False), failure_factor=0.0)
    learner = L.MaxMarginIOC(data_efficient=True).fit(train)
    # The first test scene (of at most 4 tried) with >= 6 candidate grasps and mostly
    # successful runs, so that the contour shows basins rather than failures.
    for p in [s for s in L.grasp_situations("test", levels=("medium",), n_goals=24) if len(s.goals) >= 6][:4]:
        costs, success = [], []
        for g in range(len(p.goals)):
            cost, _, r = D.run_goal(p, g, n_waypoints=50, options=_OPTIONS)
            costs.append(cost)
            success.append(bool(r.success))
        if sum(success) >= 2 * len(success) / 3:
            break
    costs, success = np.array(costs), np.array(success)
    pick = learner.choose_goal(p)
    best, worst = int(np.argmin(costs)), int(np.argmax(costs))

    fig = plt.figure(figsize=(10, 4.5))
    ax = fig.add_subplot(1, 2, 1, projection="polar")
    yaw = p.goal_params
    order = np.argsort(yaw)
    # The contour covers only the reachable arc of the circle (unreachable grasps have no goal).
    ax.plot(yaw[order], costs[order], "k-", lw=1.5)
    ax.plot(yaw[success], costs[success], "k.", ms=5)
    ax.plot(yaw[~success], costs[~success], "kx", ms=7, label="run not collision-free")
    ax.plot(yaw[best], costs[best], "g*", ms=16, label="best initial goal")
    ax.plot(yaw[worst], costs[worst], "rs", ms=9, label="worst initial goal")
    ax.plot(yaw[pick], costs[pick], "o", mfc="none", mec="tab:blue", mew=2, ms=14, label="learner's pick (IOC)")
    ax.set_title("final cost vs initial grasp yaw (Fig. 4.18; yaw 0 faces the robot)", fontsize=9)
    ax.legend(loc="lower left", bbox_to_anchor=(-0.15, -0.2), fontsize=8)
    ax2 = fig.add_subplot(1, 2, 2)
    ax2.bar(["best", "learner's pick", "worst"], [costs[best], costs[pick], costs[worst]],
            color=["tab:green", "tab:blue", "tab:red"])
    ax2.set_ylabel("final cost U of Goal Set CHOMP")
    ax2.set_title(f"{p.name}\n{len(p.goals)} candidate grasps; IOC trained on {len(train)} situations", fontsize=9)
    fig.tight_layout()
    path = os.path.join(out_dir, "learning_polar.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return {"scene": p.name, "n_goals": len(p.goals), "train_situations": len(train),
            "best_cost": float(costs[best]), "worst_cost": float(costs[worst]),
            "picked_cost": float(costs[pick]), "picked_index": int(pick), "best_index": best,
            "picked_loss_percent": float(L.percent_loss(costs, pick)), "picked_run_success": bool(success[pick]),
            "unsuccessful_runs": int(len(success) - success.sum()), "figure": path}
