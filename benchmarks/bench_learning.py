"""Learning from experience benchmark (thesis §4.3.3, Figs. 4.24-4.26).

Builds (or resumes) two experience datasets of grasp-in-clutter situations with the circle of
grasps as goal set, one Goal Set CHOMP run per (situation, candidate goal), then:

- Fig. 4.24 (generalisation from limited data): a network on the first three features trained
  on two situations, tested on every test situation whose best goal (yaw on the circle) was
  never best in training, against the nearest-neighbour situation baseline.
- Fig. 4.25 (train/test similarity): one test set; training sets that differ more and more
  (same situations, other clutter, other targets, other starts, everything, everything with
  more variety); GP, network and nearest neighbour against random choice.
- Fig. 4.26 (main experiment): train on the training split, test on the test split (different
  starts, targets and clutter); percent loss over the best goal for the five learners, vanilla
  and data-efficient, and the baselines; the loss against the number of candidate goals; and
  one learned initialisation against the best of 5 random goals (wall time and cost).

    python benchmarks/bench_learning.py [--out DIR] [--quick | --full]
        [--backend process|ray|serial] [--address RAY_ADDRESS] [--workers N] [--data DIR]

Writes learning.json, learning.md and learning_fig4_2{4,5,6}.png to --out (default
benchmarks/results); the datasets go to --data (default build/learning-data, Parquet, resumed).
"""

import argparse
import json
import os
import statistics
import time

import numpy as np

import legible as lg
from legible import learning as L
from legible.learning import dataset as D

HERE = os.path.dirname(os.path.abspath(__file__))
LEARNERS = ("svm", "ioc", "linear", "gp", "mlp")
LEVELS = ("low", "medium", "high")
# CHOMP's default obstacle weight (10) lets most runs in these scenes converge into collision
# (1 of 18 runs succeeded on three test scenes, 13 of 18 with 50), which would make the dataset
# a record of failures; the thesis's runs mostly succeed.
CHOMP_OPTIONS = (("obstacle_weight", 50.0),)
# Costs of unsuccessful runs: the primary figures use the final U as the optimizer reports it
# (an infeasible trajectory's U carries its obstacle term); the second variant charges them twice
# their situation's worst successful cost (legible.learning.load_situations). The share of
# chosen runs that succeeded is reported beside the losses.
FAILURE_FACTORS = {"as_is": 0.0, "charged": 2.0}
_SUCCESS = {}


def _sizes(args):
    if args.full:
        return dict(train_layouts=2, test_layouts=5, n_goals=32)
    if args.quick:
        return dict(train_layouts=1, test_layouts=1, n_goals=16)
    return dict(train_layouts=2, test_layouts=2, n_goals=24)


def _datasets(args):
    size = _sizes(args)
    os.makedirs(args.data, exist_ok=True)
    out, timing = {}, {}
    for split, layouts in (("train", size["train_layouts"]), ("test", size["test_layouts"])):
        spec = D.DatasetSpec(split=split, levels=LEVELS, layouts=layouts, n_goals=size["n_goals"], n_waypoints=50,
                             options=CHOMP_OPTIONS)
        t0 = time.perf_counter()
        rows = D.build_dataset(spec, os.path.join(args.data, f"learning_{split}.parquet"), backend=args.backend,
                               workers=args.workers, address=args.address)
        timing[split] = time.perf_counter() - t0
        out[split] = D.load_situations(rows, failure_factor=FAILURE_FACTORS["as_is"])
        out[split + "_charged"] = D.load_situations(rows, failure_factor=FAILURE_FACTORS["charged"])
        out[split + "_rows"] = rows
        _SUCCESS.update({(r["situation"], r["goal_index"]): r["success"] for r in rows})
    return out, timing


def _loss(learner, situations):
    if not situations:
        return float("nan")
    return float(np.mean([L.expected_percent_loss(s.costs, learner.choice_probabilities(s.features, s.goals, s.descriptor))
                          for s in situations]))


def _success(learner, situations):
    """Percent of chosen runs that ended collision-free with the goal set met (expected value)."""
    rates = []
    for s in situations:
        p = learner.choice_probabilities(s.features, s.goals, s.descriptor)
        ok = np.array([_SUCCESS[(s.name, g)] for g in range(len(s.costs))], dtype=float)
        rates.append(float(p @ ok))
    return 100.0 * float(np.mean(rates))


def _subset(situations, starts=None, targets=None, layouts=None):
    def keep(s):
        i = s.info
        return ((starts is None or i["start"] in starts) and (targets is None or i["target"] in targets)
                and (layouts is None or int(i["layout"].rsplit("-", 1)[1]) in layouts))
    return [s for s in situations if keep(s)]


# ------------------------------------------------------------------ Fig. 4.24
def fig_4_24(train, test):
    """Two training situations (same start and clutter level, different targets); every test
    situation whose best goal is more than one grid step from both training best goals."""
    pair = None
    for a in train:
        for b in train:
            if (a.info["start"] == b.info["start"] and a.info["clutter"] == b.info["clutter"]
                    and a.info["target"] < b.info["target"]):
                best = [a.goal_params[np.argmin(a.costs)], b.goal_params[np.argmin(b.costs)]]
                if abs(best[0] - best[1]) > 1e-9:
                    pair = (a, b)
                    break
        if pair:
            break
    step = 2 * np.pi / max(len(s.goal_params) for s in train)
    best_train = [s.goal_params[np.argmin(s.costs)] for s in pair]

    def novel(s):
        g = s.goal_params[np.argmin(s.costs)]
        return all(abs(np.angle(np.exp(1j * (g - b)))) > 1.5 * step for b in best_train)

    tests = [s for s in test if novel(s)]
    mlp = L.CostRegressor("mlp", columns=(0, 1, 2)).fit(list(pair))
    nn = L.NearestNeighborSituation().fit(list(pair))
    rnd = L.RandomGoal().fit(list(pair))
    novel_picks = np.mean([novel_pick(mlp, s, best_train, step) for s in tests]) if tests else float("nan")
    return {"train": [s.name for s in pair], "train_best_yaw": [float(b) for b in best_train],
            "n_test": len(tests), "mlp_loss": _loss(mlp, tests), "nn_loss": _loss(nn, tests),
            "random_loss": _loss(rnd, tests), "mlp_novel_pick_rate": float(novel_picks)}


def novel_pick(learner, s, best_train, step):
    g = s.goal_params[learner.choose(s.features)]
    return all(abs(np.angle(np.exp(1j * (g - b)))) > 1.5 * step for b in best_train)


# ------------------------------------------------------------------ Fig. 4.25
def fig_4_25(train, test):
    """Test set: training-split situations with starts {0, 1}, targets {0, 1, 2}, layout 0."""
    base = _subset(train, starts={0, 1}, targets={0, 1, 2}, layouts={0})
    settings = [
        ("same", base),
        ("clutter", _subset(train, starts={0, 1}, targets={0, 1, 2}, layouts={1})),
        ("target", _subset(train, starts={0, 1}, targets={3, 4, 5}, layouts={1})),
        ("start", _subset(train, starts={2, 3}, targets={3, 4, 5}, layouts={1})),
        ("all", test),
        ("all, wide", test + _subset(train, starts={2, 3}, targets={3, 4, 5})),
    ]
    out = []
    for name, data in lg.log.progress(settings, desc="learning: settings"):
        if not data:
            out.append({"setting": name, "n_train": 0})
            continue
        row = {"setting": name, "n_train": len(data)}
        for label, learner in (("gp", L.CostRegressor("gp")), ("mlp", L.CostRegressor("mlp")),
                               ("nn", L.NearestNeighborSituation()), ("random", L.RandomGoal())):
            row[label] = _loss(learner.fit(data), base)
        out.append(row)
    return out


# ------------------------------------------------------------------ Fig. 4.26
def fig_4_26(train, test, train_charged, test_charged):
    table = {}
    timings = {}
    for name in lg.log.progress(LEARNERS, desc="learning: learners"):
        for efficient in (False, True):
            t0 = time.perf_counter()
            learner = L.make_learner(name, data_efficient=efficient).fit(train)
            timings[f"{name}{'+' if efficient else ''}"] = time.perf_counter() - t0
            charged = _loss(L.make_learner(name, data_efficient=efficient).fit(train_charged), test_charged)
            table[(name, efficient)] = (_loss(learner, test), learner, _success(learner, test), charged)
    base = {}
    for name, cls in (("random", L.RandomGoal), ("nearest_neighbor", L.NearestNeighborSituation)):
        learner = cls().fit(train)
        base[name] = _loss(learner, test)
        base[name + "_success"] = _success(learner, test)
        base[name + "_charged"] = _loss(cls().fit(train_charged), test_charged)
    # Not a learner: the candidate nearest to the start in configuration space (feature 0 alone).
    nearest = [int(np.argmin(s.features[:, 0])) for s in test]
    base["nearest_goal"] = float(np.mean([L.percent_loss(s.costs, i) for s, i in zip(test, nearest)]))
    base["nearest_goal_success"] = 100.0 * float(np.mean([_SUCCESS[(s.name, i)] for s, i in zip(test, nearest)]))
    base["nearest_goal_charged"] = float(np.mean([L.percent_loss(s.costs, i) for s, i in zip(test_charged, nearest)]))
    # Loss against the number of candidate goals: k evenly spaced members of each test goal set.
    ioc = table[("ioc", True)][1]
    by_k = []
    for k in lg.log.progress((2, 3, 5, 8, 12, None), desc="learning: k"):
        true_min, picked, rnd = [], [], []
        for s in test:
            n = len(s.costs)
            idx = np.arange(n) if k is None or k >= n else np.unique(np.round(np.linspace(0, n - 1, k)).astype(int))
            best = s.costs.min()
            sub = L.Situation(features=s.features[idx], costs=s.costs[idx])
            true_min.append(100 * (s.costs[idx].min() - best) / best)
            picked.append(100 * (s.costs[idx][ioc.choose(sub.features)] - best) / best)
            rnd.append(100 * (s.costs[idx].mean() - best) / best)
        by_k.append({"k": k or "all", "best_of_k_loss": float(np.mean(true_min)),
                     "ioc_pick_loss": float(np.mean(picked)), "random_loss": float(np.mean(rnd))})
    return table, base, by_k, timings


def learned_vs_random_five(test_problems, test, learner, rows, seed=0):
    """One learned initialisation (features + one run) vs the best of 5 random goals (5 runs):
    median wall-time ratio and mean percent loss of each; run times from the dataset, feature
    time measured here."""
    rng = np.random.default_rng(seed)
    by_name = {s.name: s for s in test}
    time_of = {(r["situation"], r["goal_index"]): r["time_s"] for r in rows}
    ratios, learned_loss, five_loss = [], [], []
    for p in lg.log.progress(test_problems, desc="learning: test problems"):
        s = by_name.get(p.name)
        if s is None or len(s.costs) < 5:
            continue
        t0 = time.perf_counter()
        f = L.goal_features(p, p.goals)
        pick = learner.choose(f)
        t_feat = time.perf_counter() - t0
        five = rng.choice(len(s.costs), size=5, replace=False)
        t_one = t_feat + time_of[(p.name, pick)]
        t_five = sum(time_of[(p.name, int(g))] for g in five)
        ratios.append(t_five / t_one)
        best = s.costs.min()
        learned_loss.append(100 * (s.costs[pick] - best) / best)
        five_loss.append(100 * (s.costs[five].min() - best) / best)
    return {"n": len(ratios), "median_time_ratio_five_over_one": float(statistics.median(ratios)),
            "learned_loss": float(np.mean(learned_loss)), "best_of_five_random_loss": float(np.mean(five_loss))}


def _plots(out, f24, f25, table, base, by_k):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4.5, 3.2))
    ax.bar(["network\n(3 features)", "nearest\nneighbour", "random"], [f24["mlp_loss"], f24["nn_loss"], f24["random_loss"]],
           color=["tab:green", "tab:gray", "tab:red"])
    ax.set_ylabel("% loss over the best goal")
    ax.set_title(f"Fig. 4.24: 2 training scenes, {f24['n_test']} novel test scenes", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "learning_fig4_24.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 3.4))
    names = [r["setting"] for r in f25 if r["n_train"]]
    for label, style in (("gp", "o-"), ("mlp", "s-"), ("nn", "^-"), ("random", "k--")):
        ax.plot(names, [r[label] for r in f25 if r["n_train"]], style, label=label)
    ax.set_ylabel("% loss over the best goal")
    ax.set_xlabel("what differs between training and test situations")
    ax.set_title("Fig. 4.25: loss vs train/test similarity", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "learning_fig4_25.png"), dpi=120)
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 6))
    x = np.arange(len(LEARNERS))
    a1.bar(x - 0.2, [table[(n, False)][0] for n in LEARNERS], 0.4, alpha=0.4, color="tab:blue", label="vanilla")
    a1.bar(x + 0.2, [table[(n, True)][0] for n in LEARNERS], 0.4, color="tab:blue", label="data-efficient")
    a1.axhline(base["random"], color="tab:red", ls="--", label="random goal")
    a1.axhline(base["nearest_neighbor"], color="tab:gray", ls=":", label="nearest neighbour")
    a1.set_xticks(x, ["SVM", "IOC", "linear", "GP", "network"])
    a1.set_ylabel("% loss over the best goal")
    a1.legend(fontsize=8)
    a1.set_title("Fig. 4.26: test situations differ in start, target and clutter", fontsize=9)
    ks = [str(r["k"]) for r in by_k]
    a2.plot(ks, [r["best_of_k_loss"] for r in by_k], "o-", label="best of k (tries all k)")
    a2.plot(ks, [r["ioc_pick_loss"] for r in by_k], "s-", label="data-efficient IOC pick among k")
    a2.plot(ks, [r["random_loss"] for r in by_k], "k--", label="random among k")
    a2.set_xlabel("number of candidate goals k")
    a2.set_ylabel("% over the best of all goals")
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "learning_fig4_26.png"), dpi=120)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--data", default=os.path.join(os.path.dirname(HERE), "build", "learning-data"))
    parser.add_argument("--quick", action="store_true", help="smallest dataset (smoke run)")
    parser.add_argument("--full", action="store_true", help="thesis-size datasets (>= 90 train, >= 108 test situations)")
    parser.add_argument("--backend", default="process", choices=D.BACKENDS)
    parser.add_argument("--address", default=None, help="Ray cluster address (default: start a local Ray)")
    parser.add_argument("--workers", type=int, default=None, help="pool size (default: CPU count)")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    t_start = time.perf_counter()
    data, build_s = _datasets(args)
    train, test = data["train"], data["test"]
    f24 = fig_4_24(train, test)
    f25 = fig_4_25(train, test)
    table, base, by_k, fit_s = fig_4_26(train, test, data["train_charged"], data["test_charged"])
    size = _sizes(args)
    from legible.learning.situations import grasp_situations
    test_problems = grasp_situations("test", levels=LEVELS, layouts=size["test_layouts"], n_goals=size["n_goals"])
    speed = learned_vs_random_five(test_problems, test, table[("ioc", True)][1], data["test_rows"])
    _plots(args.out, f24, f25, table, base, by_k)

    n_runs = {k: len(data[k + "_rows"]) for k in ("train", "test")}
    failed = {k: sum(not r["success"] for r in data[k + "_rows"]) for k in ("train", "test")}
    result = {
        "machine": "2 cores shared with other jobs (loaded); times are indicative, ratios from one run",
        "flags": " --full" if args.full else (" --quick" if args.quick else ""),
        "sizes": size, "situations": {"train": len(train), "test": len(test)}, "runs": n_runs,
        "failed_runs": failed, "dataset_build_s": build_s, "backend": args.backend,
        "fig_4_24": f24, "fig_4_25": f25,
        "fig_4_26": {"learners": {f"{n}{' data-efficient' if e else ' vanilla'}":
                                  {"loss": v[0], "chosen_success_percent": v[2], "loss_failures_charged": v[3]}
                                  for (n, e), v in table.items()},
                     "baselines": base, "by_k": by_k, "fit_s": fit_s},
        "one_learned_vs_five_random": speed,
        "total_s": time.perf_counter() - t_start,
    }
    with open(os.path.join(args.out, "learning.json"), "w") as f:
        json.dump(result, f, indent=2)
    with open(os.path.join(args.out, "learning.md"), "w") as f:
        f.write(_markdown(result, table, base))
    print(_markdown(result, table, base))
    return result


def _markdown(r, table, base):
    lines = ["# Learning from experience (thesis §4.3.3)", "",
             f"Machine: {r['machine']}. Command: `python benchmarks/bench_learning.py{r['flags']}` "
             f"(sizes {r['sizes']}). Situations: {r['situations']['train']} train, {r['situations']['test']} test; "
             f"Goal Set CHOMP runs: {r['runs']['train']} + {r['runs']['test']} "
             f"(unsuccessful, i.e. not collision-free or goal set unmet: {r['failed_runs']['train']} + "
             f"{r['failed_runs']['test']}). Loss = 100 (final cost U of the run from the chosen initial goal - best over "
             "the goal set) / best; random and the classifiers' ties are expected values. Costs of unsuccessful runs: "
             "the final U as reported (first columns), or charged twice the situation's worst successful cost "
             "(last columns, learners refitted on those costs).", "",
             "## Fig. 4.26: main experiment (test situations differ in start, target and clutter)", "",
             "| learner | vanilla % loss | data-efficient % loss | chosen runs successful (vanilla / data-eff.) "
             "| failures charged: vanilla / data-eff. % loss |", "|---|---|---|---|---|"]
    for n in LEARNERS:
        v, e = table[(n, False)], table[(n, True)]
        lines.append(f"| {n} | {v[0]:.1f} | {e[0]:.1f} | {v[2]:.0f}% / {e[2]:.0f}% | {v[3]:.1f} / {e[3]:.1f} |")
    lines += [f"| random collision-free goal | {base['random']:.1f} | | {base['random_success']:.0f}% | {base['random_charged']:.1f} |",
              f"| nearest-neighbour situation | {base['nearest_neighbor']:.1f} | | {base['nearest_neighbor_success']:.0f}% "
              f"| {base['nearest_neighbor_charged']:.1f} |",
              f"| nearest goal to the start (feature 0 alone, no learning) | {base['nearest_goal']:.1f} | | "
              f"{base['nearest_goal_success']:.0f}% | {base['nearest_goal_charged']:.1f} |", "",
              "Loss against the number k of candidate goals (k evenly spaced members of each goal set):", "",
              "| k | best of k | data-efficient IOC's pick | random among k |", "|---|---|---|---|"]
    for row in r["fig_4_26"]["by_k"]:
        lines.append(f"| {row['k']} | {row['best_of_k_loss']:.1f} | {row['ioc_pick_loss']:.1f} | {row['random_loss']:.1f} |")
    s = r["one_learned_vs_five_random"]
    lines += ["", f"One learned initialisation (features + 1 run) vs the best of 5 random goals (5 runs), "
              f"{s['n']} test situations: median time ratio 5-random / learned = {s['median_time_ratio_five_over_one']:.2f}; "
              f"mean loss learned {s['learned_loss']:.1f}% vs best-of-5 {s['best_of_five_random_loss']:.1f}%.", "",
              "## Fig. 4.25: loss vs train/test similarity (test: train-split starts {0,1}, targets {0,1,2}, layout 0)", "",
              "| training set differs in | n train | GP | network | nearest neighbour | random |", "|---|---|---|---|---|---|"]
    for row in r["fig_4_25"]:
        if row["n_train"]:
            lines.append(f"| {row['setting']} | {row['n_train']} | {row['gp']:.1f} | {row['mlp']:.1f} | {row['nn']:.1f} | {row['random']:.1f} |")
    per_situation = (r["runs"]["train"] + r["runs"]["test"]) / (r["situations"]["train"] + r["situations"]["test"])
    unsuccessful = (r["failed_runs"]["train"] + r["failed_runs"]["test"]) / (r["runs"]["train"] + r["runs"]["test"])
    better = [n for n in LEARNERS if table[(n, True)][0] < table[(n, False)][0]]
    worse = [n for n in LEARNERS if n not in better]
    beats_nearest = [f"{n}{' data-efficient' if e else ' vanilla'}" for (n, e), v in sorted(table.items())
                     if v[0] < base["nearest_goal"]]
    best_name, best_loss = min(((f"{n}{' data-efficient' if e else ''}", v[0]) for (n, e), v in table.items()),
                               key=lambda t: t[1])
    lines += ["", "## Against the thesis (§4.3.3)", "",
              f"- Random collision-free goal: thesis about 62% loss; here {base['random']:.1f}%.",
              f"- Learners on far transfer: thesis about 8% (Fig. 4.25, wide training; Fig. 4.26 similar); here the "
              f"best learner is {best_name} with {best_loss:.1f}% (Fig. 4.26) and every learner beats random "
              f"by {min(base['random'] - v[0] for v in table.values()):.1f} points or more"
              if all(v[0] < base['random'] for v in table.values()) else
              f"- Learners on far transfer: thesis about 8%; here the best learner is {best_name} with {best_loss:.1f}%, "
              f"and not every learner beats random.",
              f"- Data-efficient better than vanilla: thesis always; here for {', '.join(better) or 'none'}"
              f"{' but not for ' + ', '.join(worse) if worse else ''}.",
              f"- A strong trivial baseline the thesis does not report: the candidate nearest to the start gives "
              f"{base['nearest_goal']:.1f}% ({base['nearest_goal_success']:.0f}% of its runs successful); learners below "
              f"it here: {', '.join(beats_nearest) or 'none'}.",
              f"- With unsuccessful runs charged a penalty the losses grow (random {base['random_charged']:.1f}%, best "
              f"learner {min(v[3] for v in table.values()):.1f}%): the penalty, not the optimizer's cost, then "
              "dominates the loss.",
              f"- What differs: fewer candidate goals per situation (only the reachable arc of the grasp circle has "
              f"collision-free IK: {per_situation:.1f} of {r['sizes']['n_goals']} yaws on average; the thesis about 13), "
              f"{r['situations']['test']} test situations (thesis 108), {100 * unsuccessful:.0f}% of the runs unsuccessful, "
              "our own scene generator and WAM model, and CHOMP with obstacle weight 50; the ordering between learners "
              "changes between dataset sizes (compare learning.md and learning_full.md)."]
    f = r["fig_4_24"]
    lines += ["", "## Fig. 4.24: generalisation from two training scenes", "",
              f"Training: {f['train']} (best yaws {np.round(f['train_best_yaw'], 2).tolist()}); tested on the {f['n_test']} "
              f"test situations whose best goal is > 1.5 grid steps from both. Network on the first three features: "
              f"{f['mlp_loss']:.1f}% loss (its pick is a never-best-in-training goal in {100 * f['mlp_novel_pick_rate']:.0f}% "
              f"of them); nearest neighbour {f['nn_loss']:.1f}%; random {f['random_loss']:.1f}%.", ""]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
