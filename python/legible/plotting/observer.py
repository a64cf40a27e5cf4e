"""Plots of the observer's view: 2-D traces, end-effector traces, P(G) over time, scores over
iterations. Every function takes an optional matplotlib ``ax`` and returns the axes."""

import numpy as np

__all__ = ["plot_traces_2d", "plot_end_effector_traces", "plot_goal_probabilities", "plot_score_history"]


def _axes(ax, projection=None):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(5, 4.5))
    return fig.add_subplot(1, 1, 1, projection=projection)


def _goal_markers(ax, goals, goal_index, dims=(0, 1)):
    goals = np.atleast_2d(np.asarray(goals, dtype=float))
    for k, g in enumerate(goals):
        correct = goal_index is not None and k == goal_index
        ax.scatter(g[dims[0]], g[dims[1]], s=160, marker="o", zorder=5,
                   facecolor="tab:green" if correct else "lightgray", edgecolor="k")
        ax.annotate(f"G{k}", (g[dims[0]], g[dims[1]]), textcoords="offset points", xytext=(8, 6))


def plot_traces_2d(trajectories, goals=None, labels=None, goal_index=None, start=None, ax=None, boxes=None):
    """2-D trajectories (each (N, 2)), the goals (the correct one green) and optional
    axis-aligned ``boxes`` ((lower, upper) corners: obstacles or occluders)."""
    ax = _axes(ax)
    labels = labels or [None] * len(trajectories)
    for xi, label in zip(trajectories, labels):
        xi = np.asarray(xi)
        ax.plot(xi[:, 0], xi[:, 1], "-", lw=2, label=label)
    for lo, hi in boxes or []:
        ax.add_patch(__import__("matplotlib.patches", fromlist=["Rectangle"]).Rectangle(
            lo[:2], hi[0] - lo[0], hi[1] - lo[1], color="0.5", alpha=0.4))
    if goals is not None:
        _goal_markers(ax, goals, goal_index)
    if start is not None:
        ax.scatter(*np.asarray(start)[:2], marker="s", s=80, color="k", zorder=5)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if any(labels):
        ax.legend(loc="best", fontsize=8)
    return ax


def plot_end_effector_traces(robot, trajectories, goals=None, labels=None, goal_index=None, dims=(0, 1), ax=None):
    """The tip's world path (FK of every waypoint) of each (N, dof) trajectory, projected on
    the world axes ``dims`` (default the top view x-y)."""
    ax = _axes(ax)
    labels = labels or [None] * len(trajectories)
    for xi, label in zip(trajectories, labels):
        tip = np.array([robot.fk(q)[:3, 3] for q in np.asarray(xi)])
        ax.plot(tip[:, dims[0]], tip[:, dims[1]], "-", lw=2, label=label)
        ax.scatter(tip[0, dims[0]], tip[0, dims[1]], marker="s", color="k", s=40, zorder=5)
    if goals is not None:
        _goal_markers(ax, goals, goal_index, dims)
    names = "xyz"
    ax.set_xlabel(f"{names[dims[0]]} (m)")
    ax.set_ylabel(f"{names[dims[1]]} (m)")
    ax.set_aspect("equal", adjustable="datalim")
    if any(labels):
        ax.legend(loc="best", fontsize=8)
    return ax


def plot_goal_probabilities(observer, trajectories, goal_index, labels=None, threshold=0.8, ax=None):
    """P(goal_index | xi_{S->xi(t)}) over t for each trajectory, with the confidence
    threshold."""
    ax = _axes(ax)
    labels = labels or [None] * len(trajectories)
    for xi, label in zip(trajectories, labels):
        p = observer.goal_probabilities(xi)[:, goal_index]
        ax.plot(np.linspace(0, 1, len(p)), p, lw=2, label=label)
    ax.axhline(threshold, color="0.4", ls="--", lw=1)
    ax.set_xlabel("t")
    ax.set_ylabel(f"P(G{goal_index} | trajectory so far)")
    ax.set_ylim(0, 1.02)
    if any(labels):
        ax.legend(loc="best", fontsize=8)
    return ax


def plot_score_history(result, term="legibility", ax=None, negate=None):
    """A cost term of ``result.cost_history`` over the iterations; ``legibility`` and
    ``deception`` are recorded as the minimised -score and plotted as the score itself."""
    ax = _axes(ax)
    h = np.asarray(result.cost_history[term], dtype=float)
    if negate is None:
        negate = term in ("legibility",)
    ax.plot(-h if negate else h, lw=2)
    ax.set_xlabel("iteration")
    ax.set_ylabel(term.upper() if negate else term)
    return ax
