"""Benchmarks of the demonstrations room (thesis §5.2).

1. Speed: Hilbert-norm adaptation of a 7-DOF demonstration with N = 1000 (goal <= 100 us),
   through the Python API and through the compiled call with a prebuilt norm; DMP fit and
   rollout; time per subgradient step of norm learning (Eq. 5.19).
2. §5.2.4 synthetic study, ideal demonstrations: random norms, learned from 2 demonstrations
   (free translations) / 3 (general); waypoint and norm error should be ~0.
3. §5.2.4 noise sweep: 2..64 demonstrations x noise scale 1..10000 (more noise mid-trajectory)
   x seeds; waypoint error on held-out endpoint pairs and its ratio to the training noise
   (thesis: error 6.71x below the noise; no improvement after ~8 demonstrations).

Default: reduced sweep (3 seeds, 300 held-out pairs, < 2 min). ``--full``: 30 seeds and 1200
pairs as in the thesis. ``--quick``: a smoke-test size. Writes demonstrations.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

import numpy as np

import legible as lg
from legible import _core, norms

N_SYNTH = 25   # waypoints of the synthetic study
DOF_SYNTH = 2


def _median_time(fn, repeats, inner=1):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(inner):
            fn()
        times.append((time.perf_counter() - t0) / inner)
    return float(np.median(times))


def speed(quick):
    rng = np.random.default_rng(0)
    n, dof = 1000, 7
    t = np.linspace(0, 1, n)[:, None]
    demo = np.ascontiguousarray(t * rng.normal(size=dof) + 0.3 * np.sin(np.pi * t * (1 + np.arange(dof))))
    s, g = rng.normal(size=dof), rng.normal(size=dof)
    reps = 20 if quick else 100
    out = {}
    for name, recipe in [("velocity", norms.velocity()), ("jerk", norms.jerk()),
                         ("velocity_free_translations", norms.velocity(True))]:
        compiled = recipe.build(n)
        lg.adapt(demo, s, g, recipe)
        out[f"adapt_{name}_python_us"] = 1e6 * _median_time(lambda: lg.adapt(demo, s, g, recipe), reps, 20)
        out[f"adapt_{name}_core_us"] = 1e6 * _median_time(lambda: _core._adapt(demo, s, g, compiled), reps, 20)
    out["norm_build_velocity_ms"] = 1e3 * _median_time(lambda: _core.TrajectoryNorm.velocity(n), 10)
    out["norm_build_jerk_ms"] = 1e3 * _median_time(lambda: _core.TrajectoryNorm.jerk(n), 10)
    dmp = lg.DMP(n_basis=50)
    out["dmp_fit_ms"] = 1e3 * _median_time(lambda: dmp.fit(demo), 10 if quick else 30)
    out["dmp_rollout_ms"] = 1e3 * _median_time(lambda: dmp.rollout(s, g), 10 if quick else 30)
    out["dmp_fit_rollout_ms"] = out["dmp_fit_ms"] + out["dmp_rollout_ms"]
    steps = []
    for n_learn in (25, 50, 100):
        true = random_norm(n_learn, rng)
        base = smooth_demo(n_learn)
        # Noisy demonstrations, so that the run does not stop at machine precision.
        demos = [lg.adapt(base, rng.normal(size=2), rng.normal(size=2), true)
                 + 0.01 * rng.normal(size=base.shape) for _ in range(8)]
        learned = lg.learn_norm(demos, max_iterations=50, tolerance=0.0)
        steps.append({"n_waypoints": n_learn,
                      "median_step_ms": 1e3 * float(np.median(learned.step_times_s)),
                      "ms_per_evaluation": 1e3 * float(np.sum(learned.step_times_s))
                      / max(learned.evaluations - 1, 1)})
    out["learn_norm_step"] = steps
    return out


def smooth_demo(n, dof=DOF_SYNTH):
    t = np.linspace(0.0, 1.0, n)[:, None]
    return np.hstack([t * (j + 1) + 0.4 * np.sin((j + 1) * np.pi * t) for j in range(dof)])


def random_norm(n, rng, free_translations=True):
    """A random SPD norm (the velocity norm plus a random dense SPD part)."""
    base = norms.velocity(free_translations).matrix(n)
    b = rng.normal(size=base.shape) / np.sqrt(base.shape[0])
    return norms.custom(base / n + b @ b.T + 1e-2 * np.eye(base.shape[0]),
                        free_translations=free_translations)


def adapt_many(demo, starts, goals, norm):
    """Adaptations of one demonstration to many endpoint pairs at once via the influence."""
    compiled = norm.build(len(demo))
    g = compiled.influence
    n = len(demo)
    out = np.repeat(demo[None], len(starts), axis=0)
    if compiled.free_translations:
        delta = (goals - starts) - (demo[-1] - demo[0])
        out += (starts - demo[0])[:, None, :]
        out[:, 1:-1] += g[:, 0][None, :, None] * delta[:, None, :]
    else:
        out[:, 1:-1] += (g[:, 0][None, :, None] * (starts - demo[0])[:, None, :]
                         + g[:, 1][None, :, None] * (goals - demo[-1])[:, None, :])
    out[:, 0], out[:, n - 1] = starts, goals
    return out


def waypoint_error(learned, true, demo, starts, goals):
    a = adapt_many(demo, starts, goals, learned)
    b = adapt_many(demo, starts, goals, true)
    return float(np.linalg.norm(a - b, axis=2).mean())


def ideal(count_norms, test_pairs):
    rng = np.random.default_rng(1)
    demo = smooth_demo(N_SYNTH)
    rows = {}
    for free, n_demos in ((True, 2), (False, 3)):
        wp, ne = [], []
        for _ in lg.log.progress(range(count_norms), desc=f"ideal free_translations={free}"):
            true = random_norm(N_SYNTH, rng, free)
            demos = [lg.adapt(demo, rng.normal(size=2), rng.normal(size=2), true)
                     for _ in range(n_demos)]
            learned = lg.learn_norm(demos, free_translations=free)
            starts, goals = rng.normal(size=(test_pairs, 2)), rng.normal(size=(test_pairs, 2))
            wp.append(waypoint_error(learned, true, demo, starts, goals))
            ne.append(lg.norm_error(learned, true))
        rows["free_translations" if free else "general"] = {
            "demonstrations": n_demos, "norms": count_norms,
            "waypoint_error_max": float(np.max(wp)), "waypoint_error_median": float(np.median(wp)),
            "norm_error_max": float(np.max(ne)), "norm_error_median": float(np.median(ne))}
    return rows


def noise_covariance(n):
    """Smooth noise over the interior waypoints, largest mid-trajectory, zero at the ends."""
    t = np.linspace(0.0, 1.0, n)[1:-1]
    profile = np.sin(np.pi * t)
    corr = np.exp(-0.5 * ((t[:, None] - t[None, :]) / 0.1) ** 2)
    return profile[:, None] * corr * profile[None, :] + 1e-12 * np.eye(len(t))


def sweep(counts, scales, seeds, test_pairs):
    demo = smooth_demo(N_SYNTH)
    chol = np.linalg.cholesky(noise_covariance(N_SYNTH))
    rng0 = np.random.default_rng(123)
    # Base noise std so that scale 10000 gives waypoint noise of 50% of the start-goal distance.
    mean_dist = np.mean(np.linalg.norm(rng0.normal(size=(2000, 2)) - rng0.normal(size=(2000, 2)), axis=1))
    samples = np.einsum("ij,sjk->sik", chol, rng0.normal(size=(2000, N_SYNTH - 2, 2)))
    unit = np.linalg.norm(samples, axis=2).sum(axis=1).mean() / N_SYNTH  # mean waypoint noise
    sigma0 = 0.5 * mean_dist / (np.sqrt(max(scales)) * unit)
    results = []
    jobs = [(c, s, seed) for c in counts for s in scales for seed in range(seeds)]
    for count, scale, seed in lg.log.progress(jobs, desc="noise sweep"):
        rng = np.random.default_rng(10_000 + seed)
        true = random_norm(N_SYNTH, rng)
        demos, noise = [], []
        for _ in range(count):
            ideal_demo = lg.adapt(demo, rng.normal(size=2), rng.normal(size=2), true)
            eps = np.zeros_like(ideal_demo)
            eps[1:-1] = sigma0 * np.sqrt(scale) * (chol @ rng.normal(size=(N_SYNTH - 2, 2)))
            demos.append(ideal_demo + eps)
            noise.append(np.linalg.norm(eps, axis=1).mean())
        learned = lg.learn_norm(demos, max_iterations=300)
        starts, goals = rng.normal(size=(test_pairs, 2)), rng.normal(size=(test_pairs, 2))
        err = waypoint_error(learned, true, demo, starts, goals)
        results.append({"demonstrations": count, "noise_scale": scale, "seed": seed,
                        "waypoint_error": err, "training_noise": float(np.mean(noise)),
                        "norm_error": lg.norm_error(learned, true),
                        "iterations": learned.iterations})
    return results


def summarize(results, counts, scales):
    table = []
    for c in counts:
        for s in scales:
            rows = [r for r in results if r["demonstrations"] == c and r["noise_scale"] == s]
            err = np.array([r["waypoint_error"] for r in rows])
            noise = np.array([r["training_noise"] for r in rows])
            table.append({"demonstrations": c, "noise_scale": s,
                          "waypoint_error_mean": float(err.mean()),
                          "waypoint_error_sem": float(err.std(ddof=1) / np.sqrt(len(err))) if len(err) > 1 else 0.0,
                          "training_noise_mean": float(noise.mean()),
                          "noise_to_error_ratio": float(noise.mean() / err.mean())})
    ratios = np.array([r["training_noise"] / r["waypoint_error"] for r in results])
    by_count = {}
    for c in counts:
        # error relative to the noise, averaged over the noise levels
        rel = [r["waypoint_error"] / r["training_noise"] for r in results if r["demonstrations"] == c]
        by_count[str(c)] = float(np.mean(rel))
    return table, {"mean_noise_to_error_ratio": float(np.mean(ratios)),
                   "median_noise_to_error_ratio": float(np.median(ratios)),
                   "relative_error_by_demonstrations": by_count}


def write_markdown(path, data):
    sp, lines = data["speed"], []
    lines.append("# Demonstrations benchmark (thesis §5.2)\n")
    lines.append(f"Mode: {data['mode']}; command: `{data['command']}`\n")
    lines.append("## Speed (medians)\n")
    lines.append("| quantity | value |\n|---|---|")
    for k, v in sp.items():
        if k != "learn_norm_step":
            lines.append(f"| {k} | {v:.3g} |")
    for row in sp["learn_norm_step"]:
        lines.append(f"| learn_norm step, N={row['n_waypoints']} (ms) | {row['median_step_ms']:.3g} |")
        lines.append(f"| learn_norm gradient+projection, N={row['n_waypoints']} (ms) | {row['ms_per_evaluation']:.3g} |")
    lines.append("\n## Ideal demonstrations (§5.2.4 sanity check)\n")
    lines.append("| case | demos | norms | waypoint error max | norm error max |\n|---|---|---|---|---|")
    for k, v in data["ideal"].items():
        lines.append(f"| {k} | {v['demonstrations']} | {v['norms']} | {v['waypoint_error_max']:.2e} | {v['norm_error_max']:.2e} |")
    lines.append("\n## Noise sweep (waypoint error on held-out endpoints)\n")
    lines.append("| demos | noise scale | waypoint error (mean ± sem) | training noise | noise / error |\n|---|---|---|---|---|")
    for r in data["sweep_table"]:
        lines.append(f"| {r['demonstrations']} | {r['noise_scale']} | {r['waypoint_error_mean']:.3g} ± {r['waypoint_error_sem']:.2g} | {r['training_noise_mean']:.3g} | {r['noise_to_error_ratio']:.2f} |")
    s = data["sweep_summary"]
    lines.append(f"\nMean noise/error ratio over all runs: **{s['mean_noise_to_error_ratio']:.2f}** "
                 f"(median {s['median_noise_to_error_ratio']:.2f}; thesis: 6.71).\n")
    lines.append("Error / noise by number of demonstrations: " + ", ".join(
        f"{k}: {v:.3f}" for k, v in s["relative_error_by_demonstrations"].items()) + "\n")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join("benchmarks", "results"))
    parser.add_argument("--quick", action="store_true", help="smoke-test size")
    parser.add_argument("--full", action="store_true", help="the thesis's full sweep (30 seeds, 1200 pairs)")
    args = parser.parse_args(argv)
    counts = [2, 4, 8, 16, 32, 64]
    scales = [1, 10, 100, 1000, 10000]
    if args.full:
        mode, seeds, pairs, n_norms = "full", 30, 1200, 100
    elif args.quick:
        mode, seeds, pairs, n_norms = "quick", 1, 100, 5
        counts, scales = [2, 8, 32], [1, 100, 10000]
    else:
        mode, seeds, pairs, n_norms = "default", 3, 300, 100
    t0 = time.perf_counter()
    data = {"mode": mode, "command": "python benchmarks/bench_demonstrations.py" +
            (" --full" if args.full else " --quick" if args.quick else ""),
            "platform": platform.platform(), "python": sys.version.split()[0]}
    data["speed"] = speed(args.quick)
    data["ideal"] = ideal(n_norms, pairs)
    results = sweep(counts, scales, seeds, pairs)
    data["sweep_table"], data["sweep_summary"] = summarize(results, counts, scales)
    data["sweep_runs"] = results
    data["seeds"], data["held_out_pairs"] = seeds, pairs
    data["wall_time_s"] = time.perf_counter() - t0
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "demonstrations.json"), "w") as f:
        json.dump(data, f, indent=1)
    write_markdown(os.path.join(args.out, "demonstrations.md"), data)
    print(f"wrote {args.out}/demonstrations.{{json,md}} in {data['wall_time_s']:.1f} s")
    return data


if __name__ == "__main__":
    main()
