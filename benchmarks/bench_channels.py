"""Choosing and combining channels (issue 15, thesis Ch. 9): motion, a pointing gesture, a word.

Seeded random table scenes on the WAM (three bottles/cups with random colours; the target and its
nearest distractor ``separation`` metres apart): legible reaching motion (end-effector observer
with C_W, W = 10 or 30 m^-2 per axis, trust region C <= 1.3 C[pred]), legible pointing (ray
model, §8.3) and the legible referring expression (§8.5). The joint observer multiplies the three
likelihoods (lg.channels); the robot picks the channel set minimising time to P(target) > 0.8
plus a per-channel effort (word 0.4 s, point 0.8 s; reach 2 s, 0.3 s per word, the gesture 1.5 s
before the reach). Reported per separation: how often each set is chosen, and the median time to
confidence of the choice against motion alone.

Writes ``<out>/channels.{json,md}`` and ``<out>/channels.png``.
"""

import argparse
import json
import os
import time

import numpy as np

import legible as lg
from legible import channels as ch

HERE = os.path.dirname(os.path.abspath(__file__))
SEPARATIONS = (0.08, 0.12, 0.2, 0.3, 0.45)
#: Sensitivity: a quick, cheap gesture (0.5 s, effort 0.2 s) and no word channel.
QUICK_GESTURE = ch.ChannelCosts(point_duration=0.5, effort={"motion": 0.0, "word": 0.4, "point": 0.2})
WEIGHTS = (10.0, 30.0)


def _name(s):
    return "+".join(s)


def experiment(n_seeds):
    robot = lg.robots.wam7()
    runs = []
    for w in WEIGHTS:
        for sep in SEPARATIONS:
            for seed in range(n_seeds):
                rng = np.random.default_rng(1000 * seed + int(sep * 100))
                pos, attrs = ch.random_table_scene(rng, sep)
                try:
                    r = ch.evaluate_scene(pos, attrs, weights=w, robot=robot)
                except lg.PlanningError as e:
                    runs.append(dict(weights=w, separation=sep, seed=seed, failed=str(e)))
                    continue
                quick_choice, quick_table = ch.choose_channels(r["motion_log_p"], 0, r["pointing_p"], None, 0,
                                                               QUICK_GESTURE)
                runs.append(dict(weights=w, separation=sep, seed=seed, choice=_name(r["choice"]),
                                 choice_quick_gesture=_name(quick_choice),
                                 chosen_time_quick_gesture=quick_table[quick_choice][0],
                                 choice_without_words=_name(r["choice_without_words"]),
                                 chosen_time_without_words=r["chosen_time_without_words"],
                                 motion_time=r["motion_time"], chosen_time=r["chosen_time"],
                                 utterance=r["utterance"], n_words=r["n_words"], motion_success=r["motion_success"],
                                 p_word=float(r["word_p"][0]),
                                 p_point=None if r["pointing_p"] is None else float(r["pointing_p"][0])))
    return runs


def summarise(runs):
    rows = []
    for w in WEIGHTS:
        for sep in SEPARATIONS:
            rs = [r for r in runs if r["weights"] == w and r["separation"] == sep and "failed" not in r]
            if not rs:
                continue
            row = dict(weights=w, separation=sep, scenes=len(rs),
                       failed=sum(1 for r in runs if r["weights"] == w and r["separation"] == sep and "failed" in r))
            for s in ch.CHANNEL_SETS:
                row[_name(s)] = sum(r["choice"] == _name(s) for r in rs) / len(rs)
            row["point_without_words"] = sum(r["choice_without_words"] == "motion+point" for r in rs) / len(rs)
            row["t_chosen_without_words"] = float(np.median([r["chosen_time_without_words"] for r in rs]))
            row["point_quick_gesture"] = sum(r["choice_quick_gesture"] == "motion+point" for r in rs) / len(rs)
            row["t_chosen_quick_gesture"] = float(np.median([r["chosen_time_quick_gesture"] for r in rs]))
            row["t_motion"] = float(np.median([r["motion_time"] for r in rs]))
            row["t_chosen"] = float(np.median([r["chosen_time"] for r in rs]))
            row["p_word"] = float(np.median([r["p_word"] for r in rs]))
            row["p_point"] = float(np.median([r["p_point"] for r in rs if r["p_point"] is not None]))
            rows.append(row)
    return rows


def _figure(out, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(WEIGHTS) + 1, figsize=(14, 4))
    colors = ["0.6", "tab:blue", "tab:orange", "tab:red"]
    for ax, w in zip(axes, WEIGHTS):
        rs = [r for r in rows if r["weights"] == w]
        x = np.arange(len(rs))
        bottom = np.zeros(len(rs))
        for s, c in zip(ch.CHANNEL_SETS, colors):
            v = np.array([r[_name(s)] for r in rs])
            ax.bar(x, v, bottom=bottom, color=c, label=_name(s))
            bottom += v
        ax.set_xticks(x, [f"{r['separation']:.2f}" for r in rs])
        ax.set_xlabel("target-distractor separation (m)")
        ax.set_ylabel("fraction of scenes")
        ax.set_title(f"channel chosen, W = {w:g}")
        ax.legend(fontsize=7)
    for w, ls in zip(WEIGHTS, ("-", "--")):
        rs = [r for r in rows if r["weights"] == w]
        sep = [r["separation"] for r in rs]
        axes[-1].plot(sep, [r["t_motion"] for r in rs], ls, color="0.4", label=f"motion only, W={w:g}")
        axes[-1].plot(sep, [r["t_chosen"] for r in rs], ls, color="tab:red", label=f"chosen, W={w:g}")
    axes[-1].set_xlabel("separation (m)")
    axes[-1].set_ylabel("median time to P(target) > 0.8 (s)")
    axes[-1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "channels.png"), dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--full", action="store_true", help="same as the default run")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    t0 = time.perf_counter()
    runs = experiment(2 if args.quick else 8)
    rows = summarise(runs)
    _figure(args.out, rows)
    elapsed = time.perf_counter() - t0
    with open(os.path.join(args.out, "channels.json"), "w") as f:
        json.dump(dict(rows=rows, runs=runs, elapsed_s=elapsed, quick=args.quick), f, indent=1)
    names = [_name(s) for s in ch.CHANNEL_SETS]
    lines = ["# Choosing and combining channels (issue 15)", "",
             f"`python benchmarks/bench_channels.py{' --quick' if args.quick else ''}`; {elapsed:.0f} s on a shared "
             "2-core machine. Fractions of scenes choosing each channel set; median times to P(target) > 0.8 "
             "(s, the reach takes 2 s, so 2.0 = only at the end); median P(target) of the word and the gesture "
             "alone. `no words`: the choice when the word channel is unavailable (motion alone or with the "
             "gesture). `quick gesture`: no words, and a gesture of 0.5 s with effort 0.2 s.", "",
             "| W | separation (m) | scenes | failed | " + " | ".join(names) + " | t motion only | t chosen "
             "| P word | P point | no words: point chosen | no words: t chosen | quick gesture: point chosen "
             "| quick gesture: t chosen |",
             "|---|---|---|---|" + "---|" * len(names) + "---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['weights']:g} | {r['separation']:.2f} | {r['scenes']} | {r['failed']} | " +
                     " | ".join(f"{r[n]:.2f}" for n in names) +
                     f" | {r['t_motion']:.2f} | {r['t_chosen']:.2f} | {r['p_word']:.2f} | {r['p_point']:.2f} "
                     f"| {r['point_without_words']:.2f} | {r['t_chosen_without_words']:.2f} "
                     f"| {r['point_quick_gesture']:.2f} | {r['t_chosen_quick_gesture']:.2f} |")
    lines += ["", "![channels](channels.png)", ""]
    with open(os.path.join(args.out, "channels.md"), "w") as f:
        f.write("\n".join(lines))
    return rows


if __name__ == "__main__":
    main()
