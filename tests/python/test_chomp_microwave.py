"""CHOMP on the narrow microwave-in-a-corner problem (thesis Fig. 4.7) and its seeded
randomized restarts (§4.1.4: CHOMP's local minima in narrow passages, escaped by restarting
from perturbed initial trajectories)."""

import numpy as np
import pytest

import legible as lg

#: The options bench_chomp.py tuned on the grasp-in-clutter training split.
OPTIONS = dict(eta=5.0, obstacle_weight=20.0, epsilon=0.05)


@pytest.fixture(scope="module")
def problems():
    return {p.name: p for p in lg.scenes.microwave_in_corner()}


def _solve(p, **kw):
    return lg.chomp(p.robot, p.scene, p.start, p.goal, n_waypoints=100, **OPTIONS, **kw)


def _waypoints_free(p, trajectory):
    """FCL re-check of every waypoint (the solver itself checks the path between them)."""
    checker = lg.CollisionChecker(p.robot, p.scene)
    return not any(checker.in_collision(q) for q in trajectory)


def test_restarts_escape_a_local_minimum_the_deterministic_run_is_stuck_in(problems):
    p = problems["microwave-s0-t1"]
    plain = _solve(p)
    assert not plain.success and plain.min_clearance < 0.0
    a = _solve(p, restarts=5, seed=0)
    b = _solve(p, restarts=5, seed=0)
    assert a.success and a.collision_free and a.min_clearance >= 0.0
    assert _waypoints_free(p, a.trajectory)
    assert np.array_equal(a.trajectory, b.trajectory)


def test_restarts_leave_a_solved_pair_unchanged(problems):
    # Restarts only follow an infeasible run, so a solved pair gives the deterministic answer.
    p = problems["microwave-s1-t0"]
    plain = _solve(p)
    randomized = _solve(p, restarts=5, seed=3)
    assert plain.success
    assert np.array_equal(plain.trajectory, randomized.trajectory)
