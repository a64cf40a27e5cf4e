"""Legible pointing and legible referring expressions (thesis §8.3, §8.5).

The WAM points at the far one of two bottles on a table, the near bottle partly in the way
(Fig. 8.12). Predictable pointing minimises C_G (Eq. 8.5); legible pointing maximises
P(G | P) (Eq. 8.8). Writes ``pointing_surfaces_2d.png`` (the 2-D surfaces of Figs. 8.14-8.15)
and ``pointing_wam.png`` (both configurations from above and from the
side, with the rays coloured by the object they hit first) and prints P(goal | P) under the
optimised model and under an independent one (10x the rays, von Mises-Fisher weights), the
gestures' legibility from ``plan_motion``, and what the robot would say with
``lg.language.describe``.
"""

import os

import numpy as np

import legible as lg
from legible import language as ll
from legible import pointing as lp

BOTTLES = [(0.55, 0.05), (0.80, 0.12)]
GOAL = 1
COLOURS = ["green", "red"]


def _draw(ax, robot, model, q, goal, plane, title, max_rays=120):
    import matplotlib.patches as mpatches

    i, j = (0, 1) if plane == "top" else (0, 2)
    cast = model.cast_rays(q, goal)
    o = np.asarray(cast["origin"])
    names = cast["object_names"]
    colour_of = {"bottle_0": "tab:green", "bottle_1": "tab:red", "table": "0.6"}
    step = max(1, len(cast["distance"]) // max_rays)
    for d, obj, dist in zip(cast["directions"][::step], cast["object"][::step], cast["distance"][::step]):
        end = o + d * (dist if obj >= 0 else 0.6)
        ax.plot([o[i], end[i]], [o[j], end[j]], lw=0.5, alpha=0.6,
                color=colour_of.get(names[obj], "tab:blue") if obj >= 0 else "0.85")
    pts = np.asarray(robot.link_poses(q))[:, :3, 3]
    ax.plot(pts[:, i], pts[:, j], "-o", color="k", lw=2, ms=3)
    cx, cy = lp.TABLE_CENTER
    if plane == "top":
        ax.add_patch(mpatches.Rectangle((cx - lp.TABLE_SIZE[0] / 2, cy - lp.TABLE_SIZE[1] / 2), *lp.TABLE_SIZE,
                                        color="0.9", zorder=0))
        for k, (x, y) in enumerate(BOTTLES):
            ax.add_patch(mpatches.Circle((x, y), lp.BOTTLE_RADIUS, color=colour_of[f"bottle_{k}"]))
    else:
        ax.add_patch(mpatches.Rectangle((cx - lp.TABLE_SIZE[0] / 2, lp.TABLE_HEIGHT - 0.05), lp.TABLE_SIZE[0], 0.05,
                                        color="0.8", zorder=0))
        for k, (x, _) in enumerate(BOTTLES):
            ax.add_patch(mpatches.Rectangle((x - lp.BOTTLE_RADIUS, lp.TABLE_HEIGHT), 2 * lp.BOTTLE_RADIUS,
                                            lp.BOTTLE_HEIGHT, color=colour_of[f"bottle_{k}"]))
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)" if plane == "top" else "z (m)")


def _surfaces(plt, out_dir):
    """Figs. 8.14-8.15: C_G and P(G | P) for a point pointer on a grid, aimed at the goal."""
    robot = lg.PointRobot(2, radius=0.05, bound=1.0)
    scene = lg.Scene()
    scene.add_sphere(0.08, position=(0.5, 0.3, 0.0), name="goal")
    scene.add_sphere(0.08, position=(0.5, 0.0, 0.0), name="other")
    start = np.array([-0.6, -0.6])
    model = lp.PointingModel(robot, scene, ["goal", "other"], start, aim="goal", half_angle=0.8, concentration=4.0)
    xs = np.linspace(-1.0, 1.0, 81)
    cost, leg = lp.surface(model, "goal", xs, xs)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, z, title in ((axes[0], cost, "C_G (Eq. 8.5)"), (axes[1], leg, "P(G | P) (Eq. 8.8)")):
        im = ax.pcolormesh(xs, xs, z, shading="auto", cmap="viridis")
        fig.colorbar(im, ax=ax)
        ax.add_patch(plt.Circle((0.5, 0.3), 0.08, color="tab:green"))
        ax.add_patch(plt.Circle((0.5, 0.0), 0.08, color="tab:red"))
        ax.plot(*start, "w*", ms=10)
        ax.set_aspect("equal")
        ax.set_title(title + ": pointer on the grid, aimed at the green goal", fontsize=9)
    fig.tight_layout()
    path = os.path.join(out_dir, "pointing_surfaces_2d.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    iy, ix = np.unravel_index(np.nanargmax(leg), leg.shape)
    return dict(figure=path, max_legibility=float(np.nanmax(leg)), argmax=[float(xs[ix]), float(xs[iy])],
                min_cost=float(np.nanmin(cost)))


def run(out_dir):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    robot = lg.robots.wam7()
    scene, names = lp.table_scene(BOTTLES)
    model = lp.PointingModel(robot, scene, names, lp.WAM_START, **lp.WAM_OPTIONS)
    indep = model.with_options(n_rays=10 * model.options["n_rays"], weight="vmf", concentration=8.0, seed=5)
    pred = lp.predictable_pointing(model, GOAL)
    leg = lp.legible_pointing(model, GOAL)
    numbers = {}
    for label, r in (("predictable", pred), ("legible", leg)):
        numbers[label] = dict(status=str(r.status), p_goal=float(np.exp(r.evaluation.log_probability[GOAL])),
                              p_goal_independent=float(indep.probabilities(r.q, GOAL)[GOAL]),
                              ray_value=[float(v) for v in r.evaluation.ray_value],
                              cost=float(r.evaluation.cost[GOAL]), time_ms=1e3 * r.time_s)
        motion = lp.plan_motion(model, GOAL, r, strategy=label, n_waypoints=40)
        numbers[label]["gesture"] = dict(status=str(motion.status), success=bool(motion.success),
                                         legibility=float(motion.scores["legibility"]))
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    for col, (label, r) in enumerate((("predictable", pred), ("legible", leg))):
        p = numbers[label]
        title = f"{label}: P(goal|P) = {p['p_goal']:.3f} (independent {p['p_goal_independent']:.3f})"
        _draw(axes[0, col], robot, model, r.q, GOAL, "top", title + "\nfrom above")
        _draw(axes[1, col], robot, model, r.q, GOAL, "side", "from the side")
    fig.suptitle("WAM pointing at the red bottle (thesis Fig. 8.12): rays coloured by their first hit")
    fig.tight_layout()
    path = os.path.join(out_dir, "pointing_wam.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)

    numbers["surfaces"] = _surfaces(plt, out_dir)

    # What the robot says about the same scene, with a second red bottle further away.
    words = lg.Scene()
    for k, (x, y) in enumerate(BOTTLES + [(0.9, -0.35)]):
        words.add_cylinder(lp.BOTTLE_RADIUS, lp.BOTTLE_HEIGHT, position=(x, y, lp.TABLE_HEIGHT + 0.11), name=f"b{k}")
    words.add_box(size=(0.1, 0.1, 0.08), position=(0.6, -0.3, lp.TABLE_HEIGHT + 0.04), name="cup")
    attrs = {"b0": dict(category="bottle", colour="green"), "b1": dict(category="bottle", colour="red"),
             "b2": dict(category="bottle", colour="red"), "cup": dict(category="cup", colour="white")}
    said = {t: ll.describe(words, t, attrs) for t in ("b1", "b0", "cup")}
    numbers["describe"] = {t: dict(legible=d["legible"], p_legible=d["p_target_legible"], predictable=d["predictable"],
                                   p_predictable=d["p_target_predictable"]) for t, d in said.items()}
    print(f"{'':12s} {'P(goal|P)':>10s} {'independent':>12s} {'C_G':>7s} {'gesture legibility':>19s}")
    for label in ("predictable", "legible"):
        p = numbers[label]
        print(f"{label:12s} {p['p_goal']:10.3f} {p['p_goal_independent']:12.3f} {p['cost']:7.3f} "
              f"{p['gesture']['legibility']:19.3f}")
    for t, d in numbers["describe"].items():
        print(f"describe({t!r}): legible {d['legible']!r} (P = {d['p_legible']:.2f}); "
              f"shortest {d['predictable']!r} (P = {d['p_predictable']:.2f})")
    numbers["figure"] = path
    return numbers
