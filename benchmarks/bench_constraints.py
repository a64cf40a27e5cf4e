"""Constraints benchmark (thesis §4.2): Goal Set CHOMP vs CHOMP on four task types (§4.2.4),
with the goal set as a workspace region and as the finite list of its discretised goals,
the cost of one projection step for the upright constraint against the thesis's dense
B A^-1 B^T solve (§4.2.5), and the upright-bottle extraction from a microwave (Fig. 4.13).

    python benchmarks/bench_constraints.py [--out DIR] [--quick | --full]

Writes constraints.json and constraints.md to --out (default benchmarks/results).
"""

import argparse
import json
import os
import statistics
import time

import numpy as np
from scipy import stats

import legible as lg

HERE = os.path.dirname(os.path.abspath(__file__))

# Hand z axis (approach) along world +x, hand x axis down: a horizontal side grasp.
SIDE = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])


def _ik(robot, position, seed, rotation=SIDE):
    region = lg.GoalRegion(lg.pose_matrix(position, rotation), np.zeros((6, 2)))
    return lg.GoalRegionConstraint(robot, region).ik(seed)


# ------------------------------------------------------------------ projection scaling
def projection_scaling(robot, sizes, reps):
    """Median time of one constrained step (constraint evaluation + solve) for the upright
    constraint, sparse KKT vs the dense B A^-1 B^T solve of the thesis, in one run. All sparse
    timings come first: BLAS worker threads keep spinning after a dense product and would
    otherwise be billed to the single-threaded sparse step that follows."""
    rng = np.random.default_rng(0)
    q0 = _ik(robot, (0.62, 0.0, 0.45), np.array([0, 0.9, 0, 1.6, 0, -0.9, 0.0]))
    q1 = _ik(robot, (0.3, 0.35, 0.5), q0)
    axis = robot.fk(q0)[:3, :3].T @ np.array([0.0, 0.0, 1.0])
    upright = lg.OrientationConstraint(robot, tip_axis=axis, world_axis=(0, 0, 1))
    eta = 10.0
    problems = []
    for n in sizes:
        traj = np.linspace(q0, q1, n) + 0.01 * rng.standard_normal((n, 7))
        traj[0], traj[-1] = q0, q1
        problems.append((n, traj, rng.standard_normal((n, 7)), lg.Metric.velocity(n - 2)))
    # Per iteration inside a solve the rule is reused: the KKT sparsity pattern is unchanged, so
    # only the numeric LDL^T runs; the first step also pays the AMD ordering (reported apart).
    sparse, first = {}, {}
    rules = {n: lg.KktProjectionStep([upright]) for n, _, _, _ in problems}
    for _ in lg.log.progress(range(reps), desc="constraints: rounds"):  # interleave sizes
        for n, traj, grad, metric in problems:
            fresh = lg.KktProjectionStep([upright])
            t0 = time.perf_counter()
            fresh.step(traj, grad, metric, eta)
            first.setdefault(n, []).append(time.perf_counter() - t0)
            rules[n].step(traj, grad, metric, eta)  # warm the pattern
            t0 = time.perf_counter()
            d = rules[n].step(traj, grad, metric, eta)
            sparse.setdefault(n, []).append(time.perf_counter() - t0)
            sparse[(n, "delta")] = d
    rows = []
    for n, traj, grad, metric in problems:
        t_dense, err = [], 0.0
        for _ in range(reps if n <= 200 else 2):
            t0 = time.perf_counter()
            d_dense = _dense_step(upright, traj, grad, metric, eta)
            t_dense.append(time.perf_counter() - t0)
            err = max(err, float(np.abs(sparse[(n, "delta")] - d_dense).max()))
        row = {"N": n, "rows": 2 * (n - 2), "kkt_ms": 1e3 * statistics.median(sparse[n]),
               "kkt_first_step_ms": 1e3 * statistics.median(first[n]),
               "dense_ms": 1e3 * statistics.median(t_dense), "max_abs_difference": err}
        row["ratio"] = row["dense_ms"] / row["kkt_ms"]
        rows.append(row)
    logn = np.log([r["N"] for r in rows])
    slope = float(np.polyfit(logn, np.log([r["kkt_ms"] for r in rows]), 1)[0])
    first_slope = float(np.polyfit(logn, np.log([r["kkt_first_step_ms"] for r in rows]), 1)[0])
    dense_slope = float(np.polyfit(logn, np.log([r["dense_ms"] for r in rows]), 1)[0])
    return {"rows": rows, "kkt_loglog_slope": slope, "kkt_first_step_loglog_slope": first_slope,
            "dense_loglog_slope": dense_slope}


def _dense_step(constraint, traj, grad, metric, eta):
    """The thesis's implementation of Eq. 4.16: A^-1 B^T by banded solves, then the dense
    k x k matrix B A^-1 B^T factorised and solved."""
    n, dof = traj.shape[0] - 2, traj.shape[1]
    b = constraint.value(traj)
    B = constraint.jacobian(traj)                      # (k, n * dof)
    k = B.shape[0]
    AinvBt = metric.solve(_blocks(B, n, dof))
    AinvBt = AinvBt.reshape(n, k, dof).transpose(0, 2, 1).reshape(n * dof, k)
    S = B @ AinvBt
    u = metric.solve(-grad[1:-1] / eta).reshape(-1)
    gamma = np.linalg.solve(S, B @ u + b)
    delta = np.zeros_like(traj)
    delta[1:-1] = (u - AinvBt @ gamma).reshape(n, dof)
    return delta


def _blocks(B, n, dof):
    # Columns of B^T as k (n, dof) blocks side by side: (n, k * dof), block c = row c of B.
    k = B.shape[0]
    return np.ascontiguousarray(B.reshape(k, n, dof).transpose(1, 0, 2).reshape(n, k * dof))


# ------------------------------------------------------------------ microwave (Fig. 4.13)
def microwave_scene():
    scene = lg.Scene()
    cx, cy, cz, W, D, H, t = 0.72, 0.0, 0.47, 0.44, 0.40, 0.34, 0.02
    scene.add_box(size=(D, W + 2 * t, t), position=(cx, cy, cz - H / 2 - t / 2), name="mw_bottom")
    scene.add_box(size=(D, W + 2 * t, t), position=(cx, cy, cz + H / 2 + t / 2), name="mw_top")
    scene.add_box(size=(t, W + 2 * t, H + 2 * t), position=(cx + D / 2 + t / 2, cy, cz), name="mw_back")
    scene.add_box(size=(D, t, H), position=(cx, cy - W / 2 - t / 2, cz), name="mw_left")
    scene.add_box(size=(D, t, H), position=(cx, cy + W / 2 + t / 2, cz), name="mw_right")
    return scene


def microwave(robot, reps):
    """Carry an upright bottle from the microwave down to the robot's right (Fig. 4.13). The
    destination is chosen so that the task needs the constraint: the straight joint line hits
    the microwave, and unconstrained CHOMP, which goes around it, tilts the bottle by 25 degrees."""
    scene = microwave_scene()
    q0 = _ik(robot, (0.62, 0.0, 0.45), np.array([0, 0.9, 0, 1.6, 0, -0.9, 0.0]))
    q1 = _ik(robot, (0.35, -0.45, 0.1), q0)
    axis = robot.fk(q0)[:3, :3].T @ np.array([0.0, 0.0, 1.0])
    upright = lg.OrientationConstraint(robot, tip_axis=axis, world_axis=(0, 0, 1))

    def tilt(trajectory):
        return max(float(np.degrees(np.arccos(np.clip((robot.fk(q)[:3, :3] @ axis)[2], -1, 1))))
                   for q in trajectory)

    line = lg.straight_line(q0, q1, 100)
    unconstrained = lg.chomp(robot, scene, q0, q1, n_waypoints=100)
    times, res = [], None
    for _ in lg.log.progress(range(reps), desc="constraints: rounds"):
        res = lg.chomp(robot, scene, q0, q1, n_waypoints=100, constraints=[upright])
        times.append(res.time_s)
    return {"time_s_median": statistics.median(times), "thesis_time_s": 17.02,
            "constraint_violation": res.constraint_violation, "max_tilt_deg": tilt(res.trajectory),
            "status": res.status, "success": res.success, "collision_free": res.collision_free,
            "iterations": res.iterations, "n_waypoints": 100,
            "straight_line_collision_free": bool(lg.CollisionChecker(robot, scene).check_path(line, 0.01)["collision_free"]),
            "straight_line_max_tilt_deg": tilt(line),
            "unconstrained_success": unconstrained.success, "unconstrained_max_tilt_deg": tilt(unconstrained.trajectory)}


# ------------------------------------------------------------------ goal sets (§4.2.4)
def _total(res, weight):
    """C + weight U_obs with U_obs as in Eq. 4.2: a free goal's dwell term (ChompOptions.goal_dwell)
    is left out, so that both planners are scored on one objective."""
    u_obs = res.scores.get("obstacle", 0.0) - res.scores.get("obstacle_goal_dwell", 0.0)
    return res.scores.get("smoothness", 0.0) + weight * u_obs


def _tasks(robot, quick, goals_per_scenario=None):
    """(task type, scenario name, scene, start, region, discretised goals)."""
    tasks = []
    # Easy starts: the hand already beside the table; hard: the arm folded back and twisted.
    easy_starts = [np.array(q) for q in ([-0.6, 0.3, 0.0, 1.8, 0.0, 0.0, 0.0],
                                         [0.0, 0.3, 0.0, 1.8, 0.0, 0.0, 0.0],
                                         [0.6, 0.3, 0.0, 1.8, 0.0, 0.0, 0.0])]
    hard = np.array([1.2, -0.4, 0.8, 2.4, -0.5, 0.9, 0.5])
    k = goals_per_scenario or (6 if quick else 12)
    bottles = [(0.55, 0.3, 0.5), (0.5, -0.25, 0.45), (0.65, 0.0, 0.55)][: 1 if quick else 3]
    for b, (bx, by, bz) in enumerate(bottles):
        scene = lg.Scene()
        scene.add_box(size=(0.4, 0.4, 0.02), position=(bx, by, bz - 0.13), name="table")
        scene.add_box(size=(0.05, 0.05, 0.25), position=(bx, by - 0.15, bz), name="clutter1")
        scene.add_box(size=(0.05, 0.05, 0.25), position=(bx - 0.12, by + 0.1, bz), name="clutter2")
        region = lg.grasp_circle((bx, by, bz), 0.1)
        goals = []
        for yaw in np.linspace(-np.pi, np.pi, k if quick else 2 * k, endpoint=False):
            fixed = lg.GoalRegion(region.pose, np.array([[0, 0]] * 5 + [[yaw, yaw]], dtype=float), region.offset)
            goals.append(fixed)
        checker = lg.CollisionChecker(robot, scene)
        start = next((q for q in easy_starts if not checker.in_collision(q)), easy_starts[0])
        tasks.append(("grasp_clutter_easy", f"bottle{b}", scene, start, region, goals))
        tasks.append(("grasp_clutter_hard", f"bottle{b}", scene, hard, region, goals))
    # Hand-off: a box of positions in front of a person, hand pointing roughly forward.
    for s, centre in enumerate([(0.55, 0.35, 0.75), (0.45, -0.4, 0.8)][: 1 if quick else 2]):
        scene = lg.Scene()
        scene.add_box(size=(0.3, 0.4, 1.6), position=(centre[0] + 0.45, centre[1], 0.8), name="person")
        bounds = np.array([[-0.1, 0.1], [-0.1, 0.1], [-0.08, 0.08], [-0.8, 0.8], [-0.8, 0.8], [-np.pi, np.pi]])
        region = lg.GoalRegion(lg.pose_matrix(centre, SIDE), bounds)
        tasks.append(("hand_off", f"person{s}", scene, np.array([-0.8, 0.5, 0.2, 1.6, 0.0, 0.3, 0.0]),
                      region, _grid_goals(region, k)))
    # Recycling bin: the tip over the bin opening, any orientation about the vertical.
    for s, centre in enumerate([(0.3, -0.55, 0.45), (0.55, 0.45, 0.4)][: 1 if quick else 2]):
        scene = lg.Scene()
        x, y, z = centre
        for dx, dy, sx, sy in [(-0.16, 0, 0.02, 0.34), (0.16, 0, 0.02, 0.34), (0, -0.16, 0.34, 0.02), (0, 0.16, 0.34, 0.02)]:
            scene.add_box(size=(sx, sy, 0.3), position=(x + dx, y + dy, z - 0.25))
        down = np.array([[1.0, 0, 0], [0, -1.0, 0], [0, 0, -1.0]])
        bounds = np.array([[-0.12, 0.12], [-0.12, 0.12], [0.0, 0.08], [-0.6, 0.6], [-0.6, 0.6], [-np.pi, np.pi]])
        region = lg.GoalRegion(lg.pose_matrix(centre, down), bounds)
        tasks.append(("recycling_bin", f"bin{s}", scene, np.array([0.4, 0.4, 0.0, 1.5, 0.0, 0.5, 0.0]),
                      region, _grid_goals(region, k)))
    return tasks


def _grid_goals(region, k):
    """k sub-regions of a region: one position each (random inside the bounds), with the
    region's orientation bounds, so the discretised goals differ in where the tip ends."""
    rng = np.random.default_rng(1)
    bounds = region.bounds
    goals = []
    for _ in range(k):
        u = rng.uniform(0.1, 0.9, 3)
        sub = bounds.copy()
        point = bounds[:3, 0] + u * (bounds[:3, 1] - bounds[:3, 0])
        sub[:3, 0] = sub[:3, 1] = point
        goals.append(lg.GoalRegion(region.pose, sub, region.offset))
    return goals


SEEDS = [np.array(s, dtype=float) for s in (
    [0, 0.8, 0, 1.6, 0, 0.6, 0], [0.8, 0.6, 0, 1.6, 0, 0.6, 0], [-0.8, 0.6, 0, 1.6, 0, 0.6, 0],
    [0, 0.3, 0, 2.2, 0, -0.5, 0], [1.5, 0.5, 0, 1.8, 0, 0.3, 0], [-1.5, 0.5, 0, 1.8, 0, 0.3, 0])]


def _goal_configuration(robot, goal_region, start, checker):
    """A collision-free IK solution for a discretised goal, seeded from the start first."""
    c = lg.GoalRegionConstraint(robot, goal_region)
    for seed in [start] + SEEDS:
        q = c.ik(seed)
        if q is not None and not checker.in_collision(q):
            return q
    return None


def goal_set_experiment(robot, quick, goals_per_scenario=None):
    weight = lg.ChompOptions().obstacle_weight
    runs = []
    for task, scenario, scene, start, region, goals in _tasks(robot, quick, goals_per_scenario):
        checker = lg.CollisionChecker(robot, scene)
        if checker.in_collision(start):
            continue
        configs = [(g, _goal_configuration(robot, goal_region, start, checker))
                   for g, goal_region in enumerate(goals)]
        configs = [(g, q) for g, q in configs if q is not None]
        # The discretised goals as a finite configuration-space goal set (DiscreteGoalSet).
        listed = np.array([q for _, q in configs]) if configs else None
        if listed is not None and len(listed) > 1:
            gaps = np.linalg.norm(listed[:, None] - listed[None], axis=2) + np.diag([np.inf] * len(listed))
            spacing = float(np.median(gaps.min(axis=1)))
        else:
            spacing = None
        for member, (g, goal) in enumerate(configs):
            fixed = lg.chomp(robot, scene, start, goal, n_waypoints=60)
            free = lg.chomp(robot, scene, start, goal, n_waypoints=60, goal_set=region)
            discrete = lg.chomp(robot, scene, start, goal, n_waypoints=60, goal_set=listed)
            end_move = float(np.linalg.norm(free.trajectory[-1] - goal))
            reached = int(np.argmin(np.linalg.norm(listed - discrete.trajectory[-1], axis=1)))
            runs.append({"task": task, "scenario": scenario, "goal": g,
                         "chomp_cost": _total(fixed, weight), "goal_set_cost": _total(free, weight),
                         "discrete_cost": _total(discrete, weight),
                         "chomp_success": fixed.success, "goal_set_success": free.success,
                         "discrete_success": discrete.success,
                         "goal_moved_rad": end_move,
                         "discrete_set_size": len(configs), "discrete_set_spacing_rad": spacing,
                         "discrete_moved_to_other_goal": reached != member,
                         "discrete_end_distance": float(np.min(np.linalg.norm(listed - discrete.trajectory[-1], axis=1))),
                         "in_region": bool(region.contains(robot.fk(free.trajectory[-1]), 1e-5))})
    summary = {}
    for task in sorted({r["task"] for r in runs}) + ["overall"]:
        sel = [r for r in runs if task in ("overall", r["task"])]
        a = np.array([r["chomp_cost"] for r in sel])
        b = np.array([r["goal_set_cost"] for r in sel])
        p = float(stats.wilcoxon(a, b).pvalue) if len(sel) >= 6 and np.any(a != b) else None
        summary[task] = {"runs": len(sel), "chomp_mean": float(a.mean()), "goal_set_mean": float(b.mean()),
                         "cost_ratio": float(b.mean() / a.mean()),
                         "median_paired_ratio": float(np.median(b / a)),
                         "improvement_pct": float(100 * (1 - b.mean() / a.mean())),
                         "wilcoxon_p": p,
                         "goal_set_worse": int(np.sum(b > a * (1 + 1e-4))),
                         "chomp_success": int(sum(r["chomp_success"] for r in sel)),
                         "goal_set_success": int(sum(r["goal_set_success"] for r in sel))}
    for task in summary:
        sel = [r for r in runs if task in ("overall", r["task"])]
        a = np.array([r["chomp_cost"] for r in sel])
        c = np.array([r["discrete_cost"] for r in sel])
        p = float(stats.wilcoxon(a, c).pvalue) if len(sel) >= 6 and np.any(a != c) else None
        summary[task].update({
            "discrete_mean": float(c.mean()), "discrete_cost_ratio": float(c.mean() / a.mean()),
            "discrete_median_paired_ratio": float(np.median(c / a)),
            "discrete_improvement_pct": float(100 * (1 - c.mean() / a.mean())),
            "discrete_wilcoxon_p": p,
            "discrete_worse": int(np.sum(c > a * (1 + 1e-4))),
            "discrete_moved": int(sum(r["discrete_moved_to_other_goal"] for r in sel)),
            "discrete_success": int(sum(r["discrete_success"] for r in sel))})
    worse = []
    for r in runs:
        if r["goal_set_cost"] > r["chomp_cost"] * (1 + 1e-4):
            if not r["goal_set_success"]:
                why = "goal-set run found no collision-free trajectory"
            elif r["goal_moved_rad"] > 0.3:
                why = "moved to another goal and converged to a shallower local minimum"
            else:
                why = "same goal neighbourhood; a different local minimum of the obstacle term"
            worse.append({**r, "why": why})
    return {"runs": runs, "summary": summary, "worse": worse}


def _markdown(result):
    lines = ["# Constraints and goal sets (thesis §4.2)", ""]
    gs = result["goal_sets"]["summary"]
    lines += ["## Goal Set CHOMP vs CHOMP (§4.2.4; thesis: 43% lower cost, significant in 3 of 4)", "",
              "| task | runs | CHOMP mean cost | Goal Set mean cost | ratio | improvement | Wilcoxon p | goal set worse | success CHOMP / GS |",
              "|---|---|---|---|---|---|---|---|---|"]
    for task, s in gs.items():
        p = f"{s['wilcoxon_p']:.2g}" if s["wilcoxon_p"] is not None else "n/a"
        lines.append(f"| {task} | {s['runs']} | {s['chomp_mean']:.4g} | {s['goal_set_mean']:.4g} | "
                     f"{s['cost_ratio']:.3f} | {s['improvement_pct']:.1f}% | {p} | {s['goal_set_worse']} | "
                     f"{s['chomp_success']} / {s['goal_set_success']} |")
    worse = result["goal_sets"]["worse"]
    lines += ["", f"Runs where the goal-set version is worse (by more than 0.01%): {len(worse)}", ""]
    for w in worse[:12]:
        lines.append(f"- {w['task']}/{w['scenario']} goal {w['goal']}: {w['goal_set_cost']:.4g} vs "
                     f"{w['chomp_cost']:.4g} — {w['why']}")
    lines += ["", "## Discrete goal set: the same discretised goals as a (k, dof) list (DiscreteGoalSet)", "",
              "Each run starts from the straight line to one listed goal; every step puts the endpoint on the "
              "member nearest the end of the unconstrained step (Eq. 4.19 onto a finite set).", "",
              "| task | runs | CHOMP mean cost | discrete mean cost | ratio | median paired ratio | Wilcoxon p | "
              "discrete worse | moved to another goal | success CHOMP / discrete |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for task, s in gs.items():
        p = f"{s['discrete_wilcoxon_p']:.2g}" if s["discrete_wilcoxon_p"] is not None else "n/a"
        lines.append(f"| {task} | {s['runs']} | {s['chomp_mean']:.4g} | {s['discrete_mean']:.4g} | "
                     f"{s['discrete_cost_ratio']:.3f} | {s['discrete_median_paired_ratio']:.3f} | {p} | "
                     f"{s['discrete_worse']} | {s['discrete_moved']} | {s['chomp_success']} / {s['discrete_success']} |")
    spacings = [r["discrete_set_spacing_rad"] for r in result["goal_sets"]["runs"]
                if r["discrete_set_spacing_rad"] is not None]
    if spacings:
        lines += ["", f"Median distance from a listed goal to its nearest neighbour: {np.median(spacings):.2f} rad. "
                  "The endpoint leaves its goal only when one unconstrained step (1/eta of the way to the "
                  "unconstrained optimum) ends nearer another member, so coarse lists mostly keep the initial "
                  "goal; the region version moves continuously."]
    ps = result["projection"]
    lines += ["", "## Projection step, upright constraint on the WAM (2 rows per waypoint)", "",
              "Per iteration (the rule reused as inside a solve); first step includes the AMD ordering. The "
              "trajectories lie 0.01 rad off the constraint set (violation above 1e-3), so every step here also "
              "checks its offset correction (correction_backtracking.hpp: one more solve and one more constraint "
              "evaluation, about twice the cost); near the set, as in most iterations of a solve, the check is "
              "skipped.", "",
              "| N | rows | sparse KKT per iteration (ms) | first step (ms) | dense B A^-1 B^T (ms) | ratio | max abs difference |",
              "|---|---|---|---|---|---|---|"]
    for r in ps["rows"]:
        d = f"{r['dense_ms']:.3f}" if r["dense_ms"] else "—"
        q = f"{r['ratio']:.0f}x" if r["ratio"] else "—"
        lines.append(f"| {r['N']} | {r['rows']} | {r['kkt_ms']:.3f} | {r['kkt_first_step_ms']:.3f} | {d} | {q} | "
                     f"{r['max_abs_difference']:.1e} |")
    lines += ["", f"Log-log slope of the sparse step per iteration: {ps['kkt_loglog_slope']:.2f} (goal <= 1.2); "
              f"first step: {ps['kkt_first_step_loglog_slope']:.2f}; dense: {ps['dense_loglog_slope']:.2f} "
              "(dense timings use multi-threaded BLAS and include forming the dense Jacobian)."]
    mw = result["microwave"]
    lines += ["", "## Upright bottle out of a microwave (Fig. 4.13), WAM, N = 100", "",
              f"- total time (median): {mw['time_s_median'] * 1e3:.1f} ms (goal <= 200 ms; thesis 17.02 s)",
              f"- final constraint violation: {mw['constraint_violation']:.2e} (goal <= 1e-6); max tilt "
              f"{mw['max_tilt_deg']:.2e} deg",
              f"- status {mw['status']}, success {mw['success']}, collision-free {mw['collision_free']}, "
              f"{mw['iterations']} iterations",
              f"- without the constraint: the straight joint line is "
              f"{'collision-free' if mw['straight_line_collision_free'] else 'in collision'} and tilts "
              f"{mw['straight_line_max_tilt_deg']:.1f} deg; CHOMP (success {mw['unconstrained_success']}) tilts the "
              f"bottle by {mw['unconstrained_max_tilt_deg']:.1f} deg", ""]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(HERE, "results"))
    parser.add_argument("--quick", action="store_true", help="smoke-test size")
    parser.add_argument("--full", action="store_true", help="finer goal discretisation (4x the runs)")
    args = parser.parse_args(argv)
    robot = lg.robots.wam7()
    sizes = [50, 100, 200] if args.quick else [50, 100, 200, 400, 800]
    reps = 3 if args.quick else 7
    result = {"projection": projection_scaling(robot, sizes, reps),
              "microwave": microwave(robot, 3 if args.quick else 7),
              "goal_sets": goal_set_experiment(robot, args.quick, 24 if args.full else None)}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "constraints.json"), "w") as f:
        json.dump(result, f, indent=1)
    md = _markdown(result)
    with open(os.path.join(args.out, "constraints.md"), "w") as f:
        f.write(md)
    print(md)
    return result


if __name__ == "__main__":
    main()
