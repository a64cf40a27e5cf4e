"""Open problems of thesis Ch. 9 (issue 15): adapting over repeated interactions, legible sequences.

Experiments (seeded; the machine was shared with other jobs, so only outcomes are reported, no
timings beyond the total run time):

- ``familiarity``: simulated observers whose true C_W (Eq. 5.20) differs from the robot's
  assumption W_R = (3, 3) (log W* = log W_R + N(0, 1) per dimension). Strategies of
  ``lg.familiarity.simulate``: fixed, adapt (the robot refits W from the observer's sampled goal
  reports, MAP under Eq. 3.18), familiarize (the observer refits its W ratios to the robot's
  revealed goals), familiarize_c (the observer learns from samples of the robot's own model of
  inference, so its W moves toward W_R), both (co-adaptation), oracle (the robot plans with the true W). Per trial: mean LEGIBILITY under the
  observer's current true C and mean confidence time (first t with P(correct goal) > 0.8; never =
  1) over held-out tasks; trials needed until that time is <= ``TARGET_TIME``. Point robot
  (2-D configuration observer) and the WAM with an end-effector observer.
- ``sequences``: random layouts of several goals; greedy order vs the best order vs the best order
  with the trust budget allocated across segments (``lg.sequences.plan_sequence``), point robot
  (4 and 5 goals) and WAM end-effector (3 goals); plus the constructed greedy trap of the tests.

Writes ``<out>/open_problems.json``, ``<out>/open_problems.md``, ``<out>/open_problems_familiarity.png``
and ``<out>/open_problems_sequences.png``. ``--quick`` shrinks every experiment (smoke run).
"""

import argparse
import json
import os
import time

import numpy as np

import legible as lg
from legible import familiarity as fam
from legible import sequences as sq

HERE = os.path.dirname(os.path.abspath(__file__))
TARGET_TIME = 0.6
W_ROBOT = np.array([3.0, 3.0])
WAM_START = np.array([0.0, 0.5, 0.0, 1.5, 0.0, 0.0, 0.0])
TRAP = np.array([[-1.0, 0.0], [1.0, 0.2], [1.6, 0.4]])


def _true_weights(seed, dim, w_robot):
    return np.exp(np.log(w_robot) + np.random.default_rng(1000 + seed).normal(0, 1, dim))


def _trials_to_target(times, target):
    for k, t in enumerate(times):
        if t <= target:
            return k
    return None


def _wam_tasks(robot, n, seed):
    """Tip-position tasks in front of the WAM's start hand position whose target IK succeeds."""
    p0 = robot.fk(WAM_START)[:3, 3]
    out, s = [], seed
    while len(out) < n:
        for t in fam.random_tasks(n, seed=s, n_goals=3, start=WAM_START, low=p0 + [-0.05, -0.3, -0.15],
                                  high=p0 + [0.15, 0.3, -0.05], min_separation=0.12):
            try:
                lg.goal_configuration(robot, t.goals[t.goal_index], "end_effector", t.start)
            except lg.PlanningError:
                continue
            out.append(t)
        s += 7919
    return out[:n]


def familiarity_experiment(quick):
    runs = []
    settings = [("point", lg.PointRobot(2), "configuration", 2 if quick else 5, 4 if quick else 15, 3 if quick else 4)]
    settings.append(("wam_ee", lg.robots.wam7(), "end_effector", 1 if quick else 2, 3 if quick else 8, 2 if quick else 3))
    for name, robot, space, n_seeds, n_trials, n_eval in lg.log.progress(settings, desc="open_problems: familiarity settings"):
        w_robot = W_ROBOT if space == "configuration" else np.full(3, 3.0)
        for seed in range(n_seeds):
            w_true = _true_weights(seed, w_robot.size, w_robot)
            if space == "configuration":
                tasks, ev = fam.random_tasks(n_trials, seed=seed), fam.random_tasks(n_eval, seed=100 + seed)
            else:
                tasks, ev = _wam_tasks(robot, n_trials, seed), _wam_tasks(robot, n_eval, 100 + seed)
            for strategy in fam.STRATEGIES:
                out = fam.simulate(strategy, robot, tasks, ev, w_true, w_robot, space=space, seed=seed)
                runs.append(dict(setting=name, seed=seed, true_weights=w_true.tolist(), **out,
                                 trials_to_target=_trials_to_target(out["confident_time"], TARGET_TIME)))
    return runs


def _summarise_familiarity(runs):
    rows = []
    for setting in sorted({r["setting"] for r in runs}):
        for strategy in fam.STRATEGIES:
            rs = [r for r in runs if r["setting"] == setting and r["strategy"] == strategy]
            leg = np.array([r["legibility"] for r in rs])
            ct = np.array([r["confident_time"] for r in rs])
            reached = [r["trials_to_target"] for r in rs if r["trials_to_target"] is not None]
            ratio_err = []
            for r in rs:
                w = np.log(r["robot_weights"][-1] if strategy == "adapt" else r["observer_weights"][-1])
                ref = np.log(r["true_weights"] if strategy == "adapt" else np.full(w.size, W_ROBOT[0]))
                ratio_err.append(float(np.linalg.norm((w - w.mean()) - (ref - ref.mean()))))
            rows.append(dict(setting=setting, strategy=strategy, seeds=len(rs), trials=leg.shape[1],
                             legibility_first=float(leg[:, 0].mean()), legibility_last=float(leg[:, -1].mean()),
                             legibility_mean=float(leg.mean()), confident_time_first=float(ct[:, 0].mean()),
                             confident_time_last=float(ct[:, -1].mean()), reached=len(reached),
                             median_trials_to_target=(float(np.median(reached)) if reached else None),
                             final_log_ratio_distance=float(np.mean(ratio_err))))
    return rows


def _layouts(n, m, seed):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        g = rng.uniform([-1.2, -1.2], [1.2, 1.2], size=(m, 2))
        d = np.linalg.norm(g[:, None] - g[None], axis=-1) + np.eye(m) * 9
        if d.min() > 0.35 and np.linalg.norm(g, axis=1).min() > 0.35:
            out.append(g)
    return out


def _compare(robot, start, goals, space):
    table = sq.SegmentTable(robot, goals, space=space)
    res = {}
    for m in sq.METHODS:
        p = sq.plan_sequence(robot, start, goals, method=m, space=space, table=table)
        res[m] = dict(order=p.order, levels=p.levels, legibility=p.legibility, cost=p.cost,
                      fallbacks=len(p.fallbacks))
    res["plans"] = table.plans
    return res


def sequences_experiment(quick):
    point = lg.PointRobot(2)
    cases = [dict(setting="trap", goals=TRAP.tolist(), **_compare(point, np.zeros(2), TRAP, "configuration"))]
    for m, n in ((4, 3 if quick else 12), (5, 0 if quick else 3)):
        for k, g in lg.log.progress(enumerate(_layouts(n, m, seed=m)), desc="open_problems: sequence layouts"):
            cases.append(dict(setting=f"point_{m}", goals=g.tolist(), **_compare(point, np.zeros(2), g, "configuration")))
    wam = lg.robots.wam7()
    p0 = wam.fk(WAM_START)[:3, 3]
    rng = np.random.default_rng(3)
    n_wam = 1 if quick else 6
    while sum(c["setting"] == "wam_ee_3" for c in cases) < n_wam:
        g = p0 + rng.uniform([-0.05, -0.3, -0.15], [0.15, 0.3, -0.05], size=(3, 3))
        if (np.linalg.norm(g[:, None] - g[None], axis=-1) + np.eye(3)).min() < 0.12:
            continue
        try:
            cases.append(dict(setting="wam_ee_3", goals=g.tolist(), **_compare(wam, WAM_START, g, "end_effector")))
        except lg.PlanningError:
            continue
    return cases


def _summarise_sequences(cases):
    rows = []
    for setting in dict.fromkeys(c["setting"] for c in cases):
        cs = [c for c in cases if c["setting"] == setting]
        g = np.array([c["greedy"]["legibility"] for c in cs])
        b = np.array([c["best_order"]["legibility"] for c in cs])
        o = np.array([c["optimal"]["legibility"] for c in cs])
        rows.append(dict(setting=setting, layouts=len(cs), greedy=float(g.mean()), best_order=float(b.mean()),
                         optimal=float(o.mean()), greedy_order_worse=int(np.sum(b > g + 1e-4)),
                         max_gain_order=float((b - g).max()), max_gain_budget=float((o - b).max()),
                         cost_greedy=float(np.mean([c["greedy"]["cost"] for c in cs])),
                         cost_optimal=float(np.mean([c["optimal"]["cost"] for c in cs])),
                         fallbacks=int(sum(c[m]["fallbacks"] for c in cs for m in sq.METHODS)),
                         plans=int(sum(c["plans"] for c in cs))))
    return rows


def _figures(out, runs, cases):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colors = dict(fixed="0.5", adapt="tab:blue", familiarize="tab:orange", familiarize_c="tab:brown", both="tab:purple",
                  oracle="tab:green")
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for setting, ls in (("point", "-"), ("wam_ee", "--")):
        for strategy in fam.STRATEGIES:
            rs = [r for r in runs if r["setting"] == setting and r["strategy"] == strategy]
            if not rs:
                continue
            for ax, key in zip(axes, ("legibility", "confident_time")):
                v = np.array([r[key] for r in rs]).mean(axis=0)
                ax.plot(np.arange(v.size), v, ls, color=colors[strategy], label=f"{setting} {strategy}")
    axes[0].set_ylabel("LEGIBILITY under the observer's true C (Eq. 3.19)")
    axes[1].set_ylabel("first t with P(correct goal) > 0.8")
    axes[1].axhline(TARGET_TIME, color="k", lw=0.5)
    for ax in axes:
        ax.set_xlabel("trial")
    axes[0].legend(fontsize=7)
    fig.suptitle("Repeated interactions: mean over seeded simulated observers")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "open_problems_familiarity.png"), dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    trap = cases[0]
    robot = lg.PointRobot(2)
    for method, color in (("greedy", "tab:red"), ("best_order", "tab:blue")):
        p = sq.plan_sequence(robot, [0, 0], TRAP, method=method)
        for k, xi in enumerate(p.trajectories):
            axes[0].plot(xi[:, 0], xi[:, 1], color=color, alpha=1.0 - 0.25 * k,
                         label=f"{method} {['ABC'[i] for i in p.order]} LEG={p.legibility:.3f}" if k == 0 else None)
    axes[0].scatter(TRAP[:, 0], TRAP[:, 1], c="k")
    for i, g in enumerate(TRAP):
        axes[0].annotate("ABC"[i], g + [0.03, 0.05])
    axes[0].scatter([0], [0], marker="s", c="k")
    axes[0].set_aspect("equal")
    axes[0].legend(fontsize=7, loc="upper left")
    axes[0].set_title("constructed case: greedy takes the lone goal first")
    for setting, marker in (("point_4", "o"), ("point_5", "s"), ("wam_ee_3", "^")):
        cs = [c for c in cases if c["setting"] == setting]
        if cs:
            g = [c["greedy"]["legibility"] for c in cs]
            axes[1].scatter(g, [c["best_order"]["legibility"] for c in cs], marker=marker, color="tab:blue",
                            label=f"{setting} best order")
            axes[1].scatter(g, [c["optimal"]["legibility"] for c in cs], marker=marker, facecolors="none",
                            edgecolors="tab:green", label=f"{setting} order + budget")
    lim = axes[1].get_xlim()
    axes[1].plot(lim, lim, "k", lw=0.5)
    axes[1].set_xlabel("greedy plan LEGIBILITY")
    axes[1].set_ylabel("whole-sequence plan LEGIBILITY")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "open_problems_sequences.png"), dpi=110)
    plt.close(fig)


def _fmt(v):
    if v is None:
        return "never"
    return f"{v:.3f}" if isinstance(v, float) else str(v)


def _markdown(fam_rows, seq_rows, elapsed, quick):
    lines = ["# Open problems (issue 15): repeated interactions and goal sequences", "",
             f"`python benchmarks/bench_open_problems.py{' --quick' if quick else ''}`; total run time "
             f"{elapsed:.0f} s on a shared 2-core machine (outcomes only, no speed claims).", "",
             "## Adapting over repeated interactions (`lg.familiarity`)", "",
             f"Robot's assumed W_R = 3 per dimension; true log W* = log W_R + N(0, 1) per seed. Budget: "
             f"C_own <= 1.5 C_own[pred] in the robot's own C. Target: mean confidence time <= {TARGET_TIME} "
             "on the held-out tasks; `trials` = first trial index (0 = before any update) reaching it, "
             "median over the seeds that do. `log-ratio dist.`: distance of the final log-W ratios to "
             "the true W's (adapt: the robot's estimate) or, in the other rows, of the observer's final W "
             "to the robot's W_R (fixed and oracle: the initial mismatch).", "",
             "| setting | strategy | seeds | trials | LEG first | LEG last | LEG mean | conf. t first | conf. t last "
             "| seeds reaching target | trials to target | log-ratio dist. |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in fam_rows:
        lines.append("| " + " | ".join(_fmt(r[k]) for k in (
            "setting", "strategy", "seeds", "trials", "legibility_first", "legibility_last", "legibility_mean",
            "confident_time_first", "confident_time_last", "reached", "median_trials_to_target",
            "final_log_ratio_distance")) + " |")
    lines += ["", "![familiarity](open_problems_familiarity.png)", "",
              "## Legible sequences of goals (`lg.sequences`)", "",
              "Mean LEGIBILITY of the whole plan (mean over the segments with >= 2 remaining goals). "
              "`order worse`: layouts where the best order beats the greedy order by more than 1e-4. Gains are the largest "
              "over layouts. Costs: the plan's summed observer C.", "",
              "| setting | layouts | greedy | best order | order + budget | order worse | max gain (order) "
              "| max gain (budget) | C greedy | C optimal | fallbacks | solves |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in seq_rows:
        lines.append("| " + " | ".join(_fmt(r[k]) for k in (
            "setting", "layouts", "greedy", "best_order", "optimal", "greedy_order_worse", "max_gain_order",
            "max_gain_budget", "cost_greedy", "cost_optimal", "fallbacks", "plans")) + " |")
    lines += ["", "![sequences](open_problems_sequences.png)", ""]
    return "\n".join(lines)


def _rounded(v):
    """Floats to 4 significant digits, to keep the committed JSON small."""
    if isinstance(v, float):
        return float(f"{v:.4g}")
    if isinstance(v, dict):
        return {k: _rounded(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_rounded(x) for x in v]
    return v


def main(argv=None):
    """Runs both experiments and writes open_problems.{json,md} and two figures; returns the summary."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--full", action="store_true", help="same as the default run")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    t0 = time.perf_counter()
    runs = familiarity_experiment(args.quick)
    cases = sequences_experiment(args.quick)
    fam_rows, seq_rows = _summarise_familiarity(runs), _summarise_sequences(cases)
    _figures(args.out, runs, cases)
    elapsed = time.perf_counter() - t0
    summary = dict(target_time=TARGET_TIME, familiarity=fam_rows, sequences=seq_rows, quick=args.quick,
                   runs=runs, cases=cases, elapsed_s=elapsed)
    with open(os.path.join(args.out, "open_problems.json"), "w") as f:
        json.dump(_rounded(summary), f, separators=(",", ":"))
    with open(os.path.join(args.out, "open_problems.md"), "w") as f:
        f.write(_markdown(fam_rows, seq_rows, elapsed, args.quick))
    return summary


if __name__ == "__main__":
    main()
