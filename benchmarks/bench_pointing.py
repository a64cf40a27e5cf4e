"""Pointing and language benchmarks (issue 13, thesis §8.3 and §8.5).

Cases, in one process:
- ``time``: time to a legible pointing configuration for the WAM (``lg.robots.wam7()``) with
  2-5 candidate bottles on a table and 256 rays (``lg.pointing.WAM_OPTIONS``), the legible search
  alone (``from_predictable=False``) and the full call (predictable search first, then the legible
  search seeded with it); medians over seeded scenes, interleaved. Goal <= 50 ms.
- ``gain``: P(goal | P) of the legible vs the predictable pointing configuration on 50 seeded
  random table scenes (2-4 bottles, random goal), under the optimised model and under an
  independent one (10x the rays, von Mises-Fisher weights, another ray seed); win rate.
- ``language``: P(target | expression) of the legible vs the shortest (predictable) expression
  over 200 seeded random scenes of 3-8 objects (``lg.language``).

Writes ``<out>/pointing.json`` and ``<out>/pointing.md``.
"""

import argparse
import json
import os
import statistics
import time

import numpy as np

import legible as lg
from legible import language as ll
from legible import pointing as lp


def _bottles(rng, n):
    pts = []
    while len(pts) < n:
        p = np.array([rng.uniform(0.45, 0.95), rng.uniform(-0.5, 0.5)])
        if all(np.linalg.norm(p - q) > 0.12 for q in pts):
            pts.append(p)
    return np.array(pts)


def _model(robot, bottles, **changes):
    scene, names = lp.table_scene(bottles)
    opts = dict(lp.WAM_OPTIONS)
    opts.update(changes)
    return lp.PointingModel(robot, scene, names, lp.WAM_START, **opts)


def bench_time(robot, n_scenes):
    rows = []
    for n in lg.log.progress((2, 3, 4, 5), desc="pointing: goal counts"):
        alone, full, evals, status = [], [], [], []
        for s in range(n_scenes):
            rng = np.random.default_rng(1000 * n + s)
            model = _model(robot, _bottles(rng, n))
            goal = int(rng.integers(n))
            # interleaved: the two variants alternate on the same scene
            t0 = time.perf_counter()
            r = lp.legible_pointing(model, goal, from_predictable=False)
            t1 = time.perf_counter()
            lp.legible_pointing(model, goal)
            t2 = time.perf_counter()
            alone.append(t1 - t0)
            full.append(t2 - t1)
            evals.append(r.evaluations)
            status.append(str(r.status))
        rows.append(dict(candidates=n, scenes=n_scenes, legible_alone_ms=1e3 * statistics.median(alone),
                         legible_full_ms=1e3 * statistics.median(full), evaluations=statistics.median(evals),
                         us_per_evaluation=1e6 * statistics.median(a / e for a, e in zip(alone, evals)),
                         statuses={k: status.count(k) for k in sorted(set(status))}))
    return rows


def bench_gain(robot, n_scenes):
    out = dict(scenes=n_scenes, model=[], independent=[], success=0, failures=[])
    for s in lg.log.progress(range(n_scenes), desc="pointing: scenes"):
        rng = np.random.default_rng(s)
        n = int(rng.integers(2, 5))
        bottles = _bottles(rng, n)
        model = _model(robot, bottles)
        indep = _model(robot, bottles, n_rays=2560, weight="vmf", concentration=8.0, seed=99)
        goal = int(rng.integers(n))
        pred = lp.predictable_pointing(model, goal)
        leg = lp.legible_pointing(model, goal)
        if not (pred.success and leg.success):
            out["failures"].append(dict(scene=s, predictable=str(pred.status), legible=str(leg.status)))
            continue
        out["success"] += 1
        out["model"].append((float(np.exp(pred.evaluation.log_probability[goal])), float(leg.objective)))
        out["independent"].append((float(indep.probabilities(pred.q, goal)[goal]),
                                   float(indep.probabilities(leg.q, goal)[goal])))
    summary = {}
    for key in ("model", "independent"):
        a = np.array(out[key])
        gain = a[:, 1] - a[:, 0]
        summary[key] = dict(p_predictable=float(a[:, 0].mean()), p_legible=float(a[:, 1].mean()),
                            mean_gain=float(gain.mean()), median_gain=float(np.median(gain)),
                            win_rate=float(np.mean(gain > 1e-9)), tie_rate=float(np.mean(np.abs(gain) <= 1e-9)),
                            loss_rate=float(np.mean(gain < -1e-9)))
    return dict(scenes=n_scenes, both_succeeded=out["success"], failures=out["failures"], **summary)


def _random_language_scene(rng):
    cats = ["cup", "bottle", "bowl", "box", "book"]
    cols = ["red", "green", "blue", "white", "black"]
    ents = []
    for k in range(int(rng.integers(3, 9))):
        h = rng.uniform(0.03, 0.1)
        ents.append(ll.Entity(f"o{k}", str(rng.choice(cats)), str(rng.choice(cols)),
                              (rng.uniform(0.3, 1.2), rng.uniform(-0.6, 0.6), h), (h, h, h)))
    return ll.LanguageScene(ents)


def bench_language(n_scenes):
    p_leg, p_short, amb, words_leg, words_short, times = [], [], [], [], [], []
    for s in lg.log.progress(range(n_scenes), desc="pointing: scenes"):
        rng = np.random.default_rng(5000 + s)
        sc = _random_language_scene(rng)
        t = int(rng.integers(len(sc.entities)))
        t0 = time.perf_counter()
        d = ll.describe(sc, t)
        times.append(time.perf_counter() - t0)
        p_leg.append(d["p_target_legible"])
        p_short.append(d["p_target_predictable"])
        amb.append(sum(e.category == sc.entities[t].category for e in sc.entities) > 1)
        words_leg.append(len(d["legible"].split()))
        words_short.append(len(d["predictable"].split()))
    p_leg, p_short, amb = np.array(p_leg), np.array(p_short), np.array(amb)
    return dict(scenes=n_scenes, ambiguous_scenes=int(amb.sum()), p_target_legible=float(p_leg.mean()),
                p_target_shortest=float(p_short.mean()),
                p_target_legible_ambiguous=float(p_leg[amb].mean()) if amb.any() else None,
                p_target_shortest_ambiguous=float(p_short[amb].mean()) if amb.any() else None,
                win_rate=float(np.mean(p_leg > p_short + 1e-9)), mean_words_legible=float(np.mean(words_leg)),
                mean_words_shortest=float(np.mean(words_short)), describe_ms_median=1e3 * statistics.median(times))


def _markdown(res):
    lines = ["# Pointing and language (issue 13)", "",
             "Machine shared with other jobs (2 cores, loaded): absolute times are indicative; compare "
             "the two columns, measured interleaved on the same scenes.", "",
             "## Time to a legible pointing configuration (WAM, 256 rays)", "",
             "| candidates | scenes | legible search alone (ms, median) | predictable + legible (ms, median) | "
             "model evaluations | search time / model evaluation (us) | statuses |", "|---|---|---|---|---|---|---|"]
    for r in res["time"]:
        lines.append(f"| {r['candidates']} | {r['scenes']} | {r['legible_alone_ms']:.1f} | {r['legible_full_ms']:.1f} | "
                     f"{r['evaluations']:.0f} | {r['us_per_evaluation']:.1f} | {r['statuses']} |")
    g = res["gain"]
    lines += ["", f"## P(goal | P): legible vs predictable pointing ({g['scenes']} seeded table scenes, "
              f"both searches succeeded on {g['both_succeeded']})", "",
              "| evaluated by | P predictable | P legible | mean gain | median gain | win | tie | loss |",
              "|---|---|---|---|---|---|---|---|"]
    for key, label in (("model", "the optimised model (256 rays, cos^4)"),
                       ("independent", "independent (2560 rays, von Mises-Fisher kappa 8)")):
        s = g[key]
        lines.append(f"| {label} | {s['p_predictable']:.3f} | {s['p_legible']:.3f} | {s['mean_gain']:+.3f} | "
                     f"{s['median_gain']:+.3f} | {s['win_rate']:.0%} | {s['tie_rate']:.0%} | {s['loss_rate']:.0%} |")
    if g["failures"]:
        lines += ["", "Scenes where a search did not succeed (status): " +
                  ", ".join(f"{f['scene']} (predictable {f['predictable']}, legible {f['legible']})" for f in g["failures"])]
    lines += ["", "Win = legible P(goal | P) above the predictable one. The model bounds P(goal | P) by "
              "1 / (1 + (n - 1) e^-1) (R_goal = 1, R_other = 0), 0.73 for two candidates."]
    la = res["language"]
    lines += ["", f"## Referring expressions ({la['scenes']} seeded scenes, {la['ambiguous_scenes']} with an "
              "ambiguous shortest expression)", "",
              "| expression | P(target), all scenes | P(target), ambiguous scenes | mean words |", "|---|---|---|---|",
              f"| shortest (predictable) | {la['p_target_shortest']:.3f} | {la['p_target_shortest_ambiguous']:.3f} | "
              f"{la['mean_words_shortest']:.2f} |",
              f"| legible | {la['p_target_legible']:.3f} | {la['p_target_legible_ambiguous']:.3f} | "
              f"{la['mean_words_legible']:.2f} |", "",
              f"Legible strictly better in {la['win_rate']:.0%} of the scenes; describe() median "
              f"{la['describe_ms_median']:.1f} ms.", "",
              "Command: `PYTHONPATH=python:build/python python3 benchmarks/bench_pointing.py --out benchmarks/results`"]
    return "\n".join(lines) + "\n"


def main(argv=None):
    """Runs the cases and writes pointing.{json,md}; returns the result dict."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "results"))
    ap.add_argument("--quick", action="store_true", help="few scenes (smoke run)")
    ap.add_argument("--full", action="store_true", help="same as the default")
    args = ap.parse_args(argv)
    robot = lg.robots.wam7()
    res = dict(time=bench_time(robot, 3 if args.quick else 10),
               gain=bench_gain(robot, 5 if args.quick else 50),
               language=bench_language(20 if args.quick else 200))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "pointing.json"), "w") as f:
        json.dump(res, f, indent=2)
    with open(os.path.join(args.out, "pointing.md"), "w") as f:
        f.write(_markdown(res))
    return res


if __name__ == "__main__":
    print(_markdown(main()))
