"""Plots of a demonstration against its adaptations (thesis Figs. 5.1-5.6)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_adaptations", "plot_adaptation_difference"]


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt
        _, ax = plt.subplots()
    return ax


def plot_adaptations(demo, adaptations, ax=None, joints=(0, 1), labels=None, title=None):
    """Draw the demonstration (gray) and its adaptations in the plane of two joints.

    With a 1-DOF demonstration (or ``joints=(j,)``) the joint is drawn against time instead.
    ``adaptations`` is one (N, dof) array or a list of them; returns the axes.
    """
    ax = _axes(ax)
    demo = np.asarray(demo, dtype=float)
    if isinstance(adaptations, np.ndarray) and adaptations.ndim == 2:
        adaptations = [adaptations]
    adaptations = [np.asarray(a, dtype=float) for a in adaptations]
    labels = labels or [f"adaptation {k + 1}" for k in range(len(adaptations))]
    one_d = demo.shape[1] == 1 or len(joints) == 1

    def xy(traj):
        if one_d:
            return np.linspace(0.0, 1.0, len(traj)), traj[:, joints[0]]
        return traj[:, joints[0]], traj[:, joints[1]]

    ax.plot(*xy(demo), color="0.6", lw=3, label="demonstration")
    for traj, label in zip(adaptations, labels):
        x, y = xy(traj)
        line, = ax.plot(x, y, lw=1.5, label=label)
        ax.plot([x[0], x[-1]], [y[0], y[-1]], "o", color=line.get_color(), ms=4)
    ax.set_xlabel("t" if one_d else f"joint {joints[0]}")
    ax.set_ylabel(f"joint {joints[0]}" if one_d else f"joint {joints[1]}")
    if not one_d:
        ax.set_aspect("equal", adjustable="datalim")
    if title:
        ax.set_title(title)
    ax.legend(loc="best", fontsize="small")
    return ax


def plot_adaptation_difference(demo, adapted, ax=None):
    """Plot adapted - demo per joint against time (the blue curve of Fig. 5.1)."""
    ax = _axes(ax)
    diff = np.asarray(adapted, dtype=float) - np.asarray(demo, dtype=float)
    t = np.linspace(0.0, 1.0, len(diff))
    for j in range(diff.shape[1]):
        ax.plot(t, diff[:, j], label=f"joint {j}")
    ax.set_xlabel("t")
    ax.set_ylabel("adapted - demonstration")
    ax.legend(loc="best", fontsize="small")
    return ax
