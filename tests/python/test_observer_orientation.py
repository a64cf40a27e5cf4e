"""End-effector observers that also see where the hand points (orientation_scale > 0).

y = (tip position, s R a, extra joints): R a is the difference of two points fixed to the tip,
so its Jacobian is exact; the observer's inference (Eq. 3.18) and legibility (Eq. 3.19) are the
ones of any observed space, now over position and direction together."""

import numpy as np
import pytest

import legible as lg

S = 0.2
Q_MID = np.array([0.0, 0.7, 0.0, 1.4, 0.0, 0.6, 0.0])


def central_difference(f, x, h=1e-6):
    g = np.zeros_like(x)
    for idx in np.ndindex(x.shape):
        e = np.zeros_like(x)
        e[idx] = h
        g[idx] = (f(x + e) - f(x - e)) / (2 * h)
    return g


@pytest.fixture(scope="module")
def wam():
    return lg.robots.wam7()


def tip_pose(robot, q):
    return np.asarray(robot.fk(q, 0))


def test_observation_is_position_then_scaled_axis(wam):
    obs = lg.Observer([[0.5, 0.2, 0.5, 0, 0, -1], [0.5, -0.2, 0.5, 1, 0, 0]], space="end_effector", robot=wam,
                      orientation_scale=S)
    assert obs.observed_dim == 6
    xi = np.linspace(np.zeros(7), Q_MID, 5)
    y = obs.observe(xi)
    plain = lg.Observer([[0.5, 0.2, 0.5], [0.5, -0.2, 0.5]], space="end_effector", robot=wam).observe(xi)
    np.testing.assert_allclose(y[:, :3], plain, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(y[:, 3:], axis=1), S, atol=1e-12)
    # A roll about the tip's own z axis (the last joint of the WAM turns about it) leaves the
    # observed direction unchanged; a wrist bend changes it.
    rolled = Q_MID.copy()
    rolled[6] += 0.7
    bent = Q_MID.copy()
    bent[5] += 0.7
    y0, yr, yb = obs.observe(np.array([Q_MID, rolled, bent]))
    np.testing.assert_allclose(yr[3:], y0[3:], atol=1e-9)
    assert np.linalg.norm(yb[3:] - y0[3:]) > 0.05


@pytest.mark.parametrize("weights", [None, [1, 1, 1, 3, 3, 3]])
def test_gradients_match_finite_differences(wam, weights):
    goals = [[0.5, 0.25, 0.4, 0, 0, -1], [0.5, -0.25, 0.4, 0, 1, 0]]
    obs = lg.Observer(goals, space="end_effector", robot=wam, orientation_scale=S, weights=weights)
    xi = np.linspace(np.zeros(7), Q_MID, 8)
    g = obs.legibility_gradient(xi, 0)
    fd = central_difference(lambda x: obs.legibility(x, 0), xi)
    assert np.abs(g - fd).max() < 1e-6 * max(1.0, np.abs(fd).max())
    c = obs.cost_gradient(xi)
    fdc = central_difference(obs.cost, xi)
    assert np.abs(c - fdc).max() < 1e-6 * max(1.0, np.abs(fdc).max())


def test_same_position_different_approach_is_told_apart_only_with_orientation(wam):
    # Two goals at one place, one reached from above, one from the side: a position-only
    # observer cannot tell them apart at any time; the orientation observer can.
    end = Q_MID
    pose = tip_pose(wam, end)
    p, axis = pose[:3, 3], pose[:3, 2]
    other = np.cross(axis, [0.0, 0.0, 1.0])
    other = other / np.linalg.norm(other) if np.linalg.norm(other) > 1e-6 else np.array([1.0, 0.0, 0.0])
    xi = np.linspace(np.zeros(7), end, 30)
    with_o = lg.Observer([np.r_[p, axis], np.r_[p, other]], space="end_effector", robot=wam, orientation_scale=S)
    without = lg.Observer([p, p + [1e-3, 0, 0]], space="end_effector", robot=wam)
    p_with = with_o.goal_probabilities(xi)[:, 0]
    p_without = without.goal_probabilities(xi)[:-1, 0]
    assert np.abs(p_without - 0.5).max() < 0.02
    assert p_with[-1] == pytest.approx(1.0) and p_with[-5] > p_without[-5] + 0.05
    assert abs(without.legibility(xi, 0) - 0.5) < 0.01 and with_o.legibility(xi, 0) > 0.505


def test_goal_configuration_points_the_axis_and_legible_planning_gains(wam):
    # Reachable goals: the tip poses (position, approach axis) of two configurations.
    poses = [tip_pose(wam, np.array([sign * 0.4, 0.9, 0.0, 1.5, 0.0, 0.6, 0.0])) for sign in (1.0, -1.0)]
    goals = np.array([np.r_[T[:3, 3], T[:3, 2]] for T in poses])
    obs = lg.Observer(goals, space="end_effector", robot=wam, orientation_scale=S)
    start = np.array([0.0, 0.3, 0.0, 1.2, 0.0, 0.3, 0.0])
    q = obs.goal_configuration(0, start)
    pose = tip_pose(wam, q)
    np.testing.assert_allclose(pose[:3, 3], goals[0, :3], atol=1e-4)
    assert pose[:3, 2] @ goals[0, 3:] > 1.0 - 1e-6
    pred = lg.plan_predictable(wam, start, goals, 0, observer=obs, n_waypoints=40)
    leg = lg.plan_legible(wam, start, goals, 0, observer=obs, n_waypoints=40,
                          trust_region=1.3 * obs.cost(pred.trajectory))
    assert leg.success, leg.message
    assert obs.cost(leg.trajectory) <= 1.3 * obs.cost(pred.trajectory) * (1 + 1e-6)
    assert obs.legibility(leg.trajectory, 0) >= obs.legibility(pred.trajectory, 0) - 1e-9
    end = tip_pose(wam, leg.trajectory[-1])
    assert end[:3, 2] @ goals[0, 3:] > 1.0 - 1e-6


@pytest.mark.parametrize("kwargs, match", [
    (dict(orientation_scale=-1.0), "orientation_scale"),
    (dict(orientation_scale=float("nan")), "orientation_scale"),
    (dict(orientation_scale=S, orientation_axis=[0, 0, 0]), "orientation_axis"),
    (dict(orientation_scale=S, orientation_axis=[0, 1]), "orientation_axis"),
])
def test_bad_orientation_options(wam, kwargs, match):
    with pytest.raises(lg.InvalidArgumentError, match=match):
        lg.Observer([[0.5, 0.2, 0.5, 0, 0, 1]], space="end_effector", robot=wam, **kwargs)


def test_orientation_needs_an_end_effector_observer_and_non_zero_goal_axes(wam):
    with pytest.raises(lg.InvalidArgumentError, match="orientation_scale needs space='end_effector'"):
        lg.Observer([[0.0] * 7], robot=wam, orientation_scale=S)
    with pytest.raises(lg.InvalidArgumentError, match="orientation_scale needs space='end_effector'"):
        lg.Observer([[0.5, 0.2, 0.5]], space="camera", robot=wam,
                    camera=lg.Camera.look_at([2.0, 0.0, 1.0], [0.0, 0.0, 0.5]), orientation_scale=S)
    with pytest.raises(lg.InvalidArgumentError, match="axis direction"):
        lg.Observer([[0.5, 0.2, 0.5, 0, 0, 0]], space="end_effector", robot=wam, orientation_scale=S)
    with pytest.raises(lg.InvalidArgumentError):
        lg.Observer([[0.5, 0.2, 0.5]], space="end_effector", robot=wam, orientation_scale=S)
