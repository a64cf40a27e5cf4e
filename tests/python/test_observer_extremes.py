"""Regression tests for issue 17's observer finding: finite inputs near 1e300 (and 1e154,
whose squares reach 1e308) gave NaN probabilities and legibility (benchmarks/results/fuzz.md,
"observer ... broken"). Each input must now either work (finite, rows summing to 1) or raise
InvalidArgumentError naming what to rescale, for every inference with a gradient."""

import numpy as np
import pytest

import legible as lg

CASES = [
    # The two shrunk reproducers listed under "Findings" in benchmarks/results/fuzz.md.
    (np.array([[4.94065646e-324, -3.27999762e-112, -1.0e300], [1.0e-300, -0.0, -1.0],
               [6.70618001e-001, 1.49648099e+016, 4.05000908e+016]]),
     np.array([[0.0, 0.0, -1.0e300], [1.84324375e-103, 7.18985232e+016, -1.08335232e-132]]), 0),
    (np.array([[1.0e300], [-0.0], [-7.7750099e-001]]),
     np.array([[-1.9], [5.35756702e+016], [-1.95186918e-214]]), 1),
    # Found again by tests/fuzz's observer strategy (seed 5): one goal, waypoints at 1e154.
    (np.array([[-3.08960291e+16]]),
     np.array([[1.11253693e-308], [-3.08960291e+016], [-9.90981976e-219], [1.0e154], [1.0e154]]), 0),
    # ||G - y||^2 finite (1.4e308) but divided by the remaining time it overflows for every goal.
    (np.array([[1.2e154], [-1.2e154]]), np.zeros((6, 1)), 0),
    (np.array([[1.2e154, 0.0], [-1.2e154, 0.0]]), np.zeros((8, 2)), 1),
    (np.array([[1.0e154, 1.0e154], [-1.0e154, 1.0e154], [0.0, 0.0]]),
     np.linspace([0.0, 0.0], [1e154, 1e154], 7), 2),
    (np.array([[1.0e300], [-1.0e300]]), np.zeros((4, 1)), 0),
    (np.array([[1.0], [-1.0]]), np.array([[0.0], [1e300], [-1e300], [1.0]]), 0),
]


@pytest.mark.parametrize("inference", ["closed_form", "laplace"])
@pytest.mark.parametrize("case", range(len(CASES)))
def test_extreme_finite_inputs_work_or_raise(case, inference):
    goals, traj, goal_index = CASES[case]
    obs = lg.Observer(goals, inference=inference)
    try:
        p = obs.goal_probabilities(traj)
    except lg.InvalidArgumentError as e:
        assert "rescale" in str(e)
        return
    assert np.all(np.isfinite(p)), p
    np.testing.assert_allclose(p.sum(axis=1), 1.0, atol=1e-12)
    assert np.isfinite(obs.legibility(traj, goal_index))
    try:
        g = obs.legibility_gradient(traj, goal_index)
    except lg.InvalidArgumentError as e:
        assert "rescale" in str(e)
        return
    assert np.all(np.isfinite(g))


def test_symmetric_goals_at_1e154_keep_the_symmetric_answer():
    # The rescaled closed form (s = h (a / h - d2)) gives the exact 1/2 where the direct one
    # overflowed to NaN.
    obs = lg.Observer([[1.2e154], [-1.2e154]])
    np.testing.assert_array_equal(obs.goal_probabilities(np.zeros((6, 1))), np.full((6, 2), 0.5))
    one = lg.Observer([[-3.08960291e+16]])
    traj = CASES[2][1]
    np.testing.assert_array_equal(one.goal_probabilities(traj), np.ones((5, 1)))
