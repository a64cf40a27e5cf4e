"""CHOMP's per-iteration shortcuts (issue 10) leave the results as they were.

The obstacle cost skips the exact SDF query of spheres whose block lower bound clears the band,
and safeguarded solves defer their FCL checks after the first feasible iterate. Neither may
change what a solve returns: on the 32 grasp-in-clutter test problems (WAM, N = 100, eta 5,
alpha 20, cap 1000) the statuses, iteration and rejection counts must equal those recorded
before the change (data/chomp_clutter_reference.json: the fixed-step entries written by the code
of commit 35a808d; the safeguarded ones rewritten when its step-length rule became the ratio
test of chomp_solver.hpp, 514 iterations and 42 rejected trials where the old rule took 536 and
105, every problem converged under both), and the final U and the trajectory's entry sum must
agree to 1e-9 relative (the floating-point tolerance between machines; on the machine that
wrote the file they agree to the bit).
"""

import json
import os

import numpy as np
import pytest

import legible as lg

HERE = os.path.dirname(os.path.abspath(__file__))
TUNED = dict(eta=5.0, obstacle_weight=20.0, n_waypoints=100, max_iterations=1000)


@pytest.fixture(scope="module")
def problems():
    return lg.scenes.grasp_in_clutter(split="test")


@pytest.fixture(scope="module")
def reference():
    with open(os.path.join(HERE, "data", "chomp_clutter_reference.json")) as fh:
        return json.load(fh)


@pytest.mark.parametrize("control", ["safeguarded", "fixed"])
def test_clutter_suite_results_match_the_recorded_ones(problems, reference, control):
    ref = {r["problem"]: r for r in reference[control]}
    assert len(ref) == 32 and {p.name for p in problems} == set(ref)
    for p in problems:
        r = lg.chomp(p.robot, p.scene, p.start, p.goal, step_control=control, **TUNED)
        want = ref[p.name]
        assert (r.status, r.iterations, r.rejected_steps) == (want["status"], want["iterations"],
                                                              want["rejected"]), p.name
        assert r.cost_history["total"][-1] == pytest.approx(want["final_U"], rel=1e-9), p.name
        assert float(np.sum(r.trajectory)) == pytest.approx(want["trajectory_sum"], rel=1e-9), p.name


def test_deferred_checks_return_the_eager_trajectories(problems):
    checks = {True: 0, False: 0}
    for p in problems:
        out = {}
        for defer in (True, False):
            out[defer] = lg.chomp(p.robot, p.scene, p.start, p.goal, defer_checks=defer, **TUNED)
            checks[defer] += out[defer].collision_checks
        a, b = out[True], out[False]
        assert (a.status, a.success, a.iterations, a.message) == (b.status, b.success, b.iterations, b.message)
        assert np.array_equal(a.trajectory, b.trajectory), p.name
        assert a.min_clearance == b.min_clearance
    assert checks[True] < 0.75 * checks[False], checks
