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


def test_restarts_escape_local_minima_the_deterministic_run_is_stuck_in(problems):
    # Which narrow pairs defeat deterministic CHOMP depends on rounding-level details, so the
    # test finds them rather than naming one; the bench's per-pair table has the full picture.
    stuck = [p for p in problems.values() if not _solve(p).success]
    assert stuck, "deterministic CHOMP should be stuck on at least one narrow pair"
    escaped = None
    for p in stuck:
        for seed in range(3):
            r = _solve(p, restarts=5, seed=seed, perturbation=0.8)
            if r.success:
                escaped = (p, seed, r)
                break
        if escaped:
            break
    assert escaped is not None, "seeded restarts should escape at least one local minimum"
    p, seed, a = escaped
    assert a.collision_free and a.min_clearance >= 0.0
    assert _waypoints_free(p, a.trajectory)
    b = _solve(p, restarts=5, seed=seed, perturbation=0.8)
    assert np.array_equal(a.trajectory, b.trajectory)


def test_restarts_leave_a_solved_pair_unchanged(problems):
    # Restarts only follow an infeasible run, so a solved pair gives the deterministic answer.
    p = problems["microwave-s1-t0"]
    plain = _solve(p)
    randomized = _solve(p, restarts=5, seed=3)
    assert plain.success
    assert np.array_equal(plain.trajectory, randomized.trajectory)
