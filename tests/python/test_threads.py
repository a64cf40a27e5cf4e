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
