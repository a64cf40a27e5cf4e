"""Solves release the GIL and share no mutable state: four Python threads planning at once
(CHOMP on the WAM in clutter, and legible motion with one shared Observer) return the same bits
as the same solves run one after another."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np

import legible as lg


def _jobs():
    problems = lg.scenes.grasp_in_clutter(split="test", levels=("high",))[:2]
    wam = lg.robots.wam7()
    start = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])
    goals = np.array([[0.55, 0.25, 0.3], [0.55, -0.25, 0.3]])
    obs = lg.Observer(goals, space="end_effector", robot=wam, weights=[3.0] * 3)
    pred = lg.plan_predictable(wam, start, goals, 0, observer=obs, n_waypoints=30)
    beta = 1.5 * obs.cost(pred.trajectory)
    jobs = [lambda p=p: lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=60, eta=5.0,
                                 obstacle_weight=20.0) for p in problems]
    jobs += [lambda g=g: lg.plan_legible(wam, start, goals, g, trust_region=beta, observer=obs,
                                         n_waypoints=30, options=dict(max_iterations=60))
             for g in (0, 1)]
    return jobs


def test_four_threads_give_the_same_bits_as_one():
    jobs = _jobs()
    serial = [job() for job in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda job: job(), jobs))
    for a, b in zip(serial, parallel):
        assert a.status == b.status and a.iterations == b.iterations
        assert np.array_equal(a.trajectory, b.trajectory)
        assert np.array_equal(a.cost_history["total"], b.cost_history["total"])


def _mixed_jobs():
    """Five kinds of call on one shared robot, clutter scene, observer, checker and pointing
    model: CHOMP, legible planning, RRT-Connect, path and batch checks, legible pointing. Each
    is deterministic: fixed seeds, time limits far beyond the work, RRT-Connect unsimplified."""
    from legible import pointing as lp

    problem = lg.scenes.grasp_in_clutter(split="test", levels=("high",))[0]
    robot, scene = problem.robot, problem.scene
    start = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])
    goals = np.array([[0.55, 0.25, 0.3], [0.55, -0.25, 0.3]])
    obs = lg.Observer(goals, space="end_effector", robot=robot, weights=[3.0] * 3)
    checker = lg.CollisionChecker(robot, scene)
    rng = np.random.default_rng(4)
    lo, hi = robot.joint_limits
    qs = lo + (hi - lo) * rng.random((40, robot.dof))
    line = np.linspace(problem.start, problem.goal, 12)
    bottles, names = lp.table_scene([(0.55, 0.05), (0.80, 0.12)])
    pointer = lp.PointingModel(robot, bottles, names, lp.WAM_START, **lp.WAM_OPTIONS)

    def chomp():
        r = lg.chomp(robot, scene, problem.start, problem.goal, n_waypoints=40, eta=5.0,
                     obstacle_weight=20.0, time_limit_s=600.0)
        return r.status, r.iterations, r.trajectory, r.cost_history["total"]

    def legible():
        r = lg.plan_legible(robot, start, goals, 1, scene=scene, observer=obs, n_waypoints=25,
                            trust_region=1e3, options=dict(max_iterations=30, time_limit_s=600.0))
        return r.status, r.iterations, r.trajectory, r.cost_history["total"], r.scores["legibility"]

    def rrt():
        r = lg.plan_functional(robot, scene, problem.start, problem.goal, seed=3, simplify=False,
                               time_limit=600.0, n_waypoints=30)
        return r.status, r.collision_checks, r.trajectory, r.min_clearance

    def checks():
        path = checker.check_path(line, 0.005)
        dist = [checker.distance(q) for q in qs[:5]]
        return (checker.in_collision_batch(qs), path["collision_free"], path["first_colliding_fraction"],
                path["checks"], dist)

    def pointing():
        r = lp.legible_pointing(pointer, "bottle_1", samples=8, restarts=2, max_evaluations=300)
        return str(r.status), r.success, r.q, r.objective

    return [chomp, legible, rrt, checks, pointing]


def _same_bits(a, b):
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_same_bits(x, y) for x, y in zip(a, b))
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def test_four_threads_of_mixed_planners_on_shared_objects_give_the_sequential_bits():
    jobs = _mixed_jobs()
    serial = [job() for job in jobs]
    assert serial[0][0] in ("converged", "iteration_limit") and serial[0][1] > 0  # CHOMP moved
    assert serial[2][0] == "solved"
    assert not serial[3][1]  # the straight line through the clutter collides
    # Each of 4 threads runs every job twice, starting at a different one, so that all kinds
    # overlap with all others on the shared robot, scene, observer, checker and pointing model.
    order = [[(t + k) % len(jobs) for k in range(2 * len(jobs))] for t in range(4)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        runs = list(pool.map(lambda seq: [(j, jobs[j]()) for j in seq], order))
    bad = [(t, j) for t, run in enumerate(runs) for j, out in run if not _same_bits(out, serial[j])]
    assert not bad, f"(thread, job) pairs that differ from the sequential run: {bad}"
