"""Observer.goal_configuration: the one place a planner's goal configuration is derived from
goal_index (configuration goals as given, workspace goals by position-only IK of the observed
tip with the goal's extra-joint values)."""

import numpy as np
import pytest

import legible as lg


def test_configuration_observer_returns_the_goal():
    goals = np.array([[0.4, 1.0], [-0.4, 1.0]])
    obs = lg.Observer(goals)
    np.testing.assert_array_equal(obs.goal_configuration(1), goals[1])
    with pytest.raises(lg.InvalidArgumentError, match="goal_index"):
        obs.goal_configuration(2)


def test_end_effector_goal_reaches_the_position_and_sets_extra_joints():
    wam = lg.robots.wam7()
    start = np.zeros(7)
    q_ref = np.array([0.3, 0.5, 0.0, 1.2, 0.0, 0.3, 0.4])
    tip = wam.fk(q_ref)[:3, 3]
    obs = lg.Observer([np.r_[tip, 0.4], np.r_[tip + [0.0, 0.3, 0.0], 0.1]], space="end_effector", robot=wam,
                      extra_joints=[6])
    for g in range(2):
        q = obs.goal_configuration(g, start)
        np.testing.assert_allclose(obs.observe(np.array([q, q]))[0], obs.goals[g], atol=1e-4)
    # The planners end there.
    res = lg.plan_predictable(wam, start, obs.goals, 1, observer=obs, n_waypoints=20)
    np.testing.assert_allclose(res.trajectory[-1], obs.goal_configuration(1, start), atol=1e-9)
    with pytest.raises(lg.InvalidArgumentError, match="start"):
        obs.goal_configuration(0, np.zeros(3))


def test_unreachable_goal_raises_planning_error():
    wam = lg.robots.wam7()
    obs = lg.Observer([[5.0, 0.0, 0.5]], space="end_effector", robot=wam)
    with pytest.raises(lg.PlanningError, match="no IK solution reaches goal position"):
        obs.goal_configuration(0, np.zeros(7))
