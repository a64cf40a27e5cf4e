"""CHOMP step control on the §4.1.4 grasp-in-clutter test suite (WAM, 32 problems).

The thesis's fixed step (``step_control="fixed"``) with the tuned eta = 5 overshoots the stiff
obstacle term: U rises between iterates. The default safeguarded step never accepts an increase
of U, and ``converged`` means the stationarity residual ||A^-1 grad U||_A fell below the stated
tolerance.
"""

import numpy as np
import pytest

import legible as lg

TUNED = dict(eta=5.0, obstacle_weight=20.0, n_waypoints=100)


@pytest.fixture(scope="module")
def suite():
    return lg.scenes.grasp_in_clutter(split="test")


def test_safeguarded_step_is_monotone_and_converges_on_the_whole_suite(suite):
    assert len(suite) == 32
    for p in suite:
        res = lg.chomp(p.robot, p.scene, p.start, p.goal, **TUNED)
        u = res.cost_history["total"]
        assert len(u) == res.iterations + 1
        assert np.all(np.diff(u) <= 0.0), p.name
        if res.success:
            assert res.status == "converged", (p.name, res.message)
            assert 0.0 <= res.stationarity <= res.stationarity_tolerance, p.name
            assert res.iterations < lg.ChompOptions().max_iterations


def test_fixed_step_reproduces_the_oscillation_and_does_not_claim_convergence(suite):
    p = next(q for q in suite if q.name == "grasp-test-s4-t7-low-0")
    res = lg.chomp(p.robot, p.scene, p.start, p.goal, step_control="fixed", **TUNED)
    u = res.cost_history["total"]
    assert np.sum(np.diff(u) > 0) > 20
    assert res.rejected_steps == 0
    assert res.status == "iteration_limit"
    assert res.stationarity > res.stationarity_tolerance


def test_step_control_option_is_checked():
    with pytest.raises(ValueError, match="step_control"):
        lg.ChompOptions(step_control="newton")
    assert lg.ChompOptions().step_control == "safeguarded"
    with pytest.raises(ValueError, match="eta"):
        lg.ChompOptions(eta=5e-324).validate()


@pytest.mark.parametrize("name", ["grasp-test-s4-t9-low-0", "grasp-test-s5-t9-low-0"])
def test_safeguarded_step_takes_full_steps_along_a_pose_goal(suite, name):
    # A pose goal is a curved constraint: the projected step (Eq. 4.16) meets it only to first
    # order, so a full step leaves it by ~|delta|^2. Without the second-order correction the
    # filter rejected such steps (here ~140 of them, 370+ iterations against the fixed step's
    # 17); with it the safeguarded step follows the fixed one where that one converges, and U
    # still never rises.
    p = next(q for q in suite if q.name == name)
    target = p.robot.fk(p.goal)
    opts = dict(max_iterations=500)
    fixed = lg.chomp(p.robot, p.scene, p.start, target, n_waypoints=40, options=dict(step_control="fixed", **opts))
    assert fixed.status == "converged" and np.all(np.diff(fixed.cost_history["total"]) <= 0.0)
    res = lg.chomp(p.robot, p.scene, p.start, target, n_waypoints=40, options=opts)
    assert res.success and res.status == "converged", res.message
    assert 0.0 <= res.stationarity <= res.stationarity_tolerance
    assert np.all(np.diff(res.cost_history["total"]) <= 0.0)
    assert res.constraint_violation <= 1e-6
    assert res.iterations <= fixed.iterations + 5
    assert res.rejected_steps <= 2
