"""The Observer's inference choice from Python (thesis Eqs. 3.13, 3.17, 3.18) and the
obstacle-aware observer C' = C + U_obs of Fig. 6.8, end to end through the planners."""

import numpy as np
import pytest

import legible as lg

GOALS = np.array([[0.4, 1.0], [-0.4, 1.0]])
GRID = dict(lower=[-2.0, -1.6], upper=[2.0, 2.6], resolution=0.02)
WALL = [([0.3, 0.5], 0.2)]


def bumpy(goal, n=20, seed=0, amplitude=0.15):
    rng = np.random.default_rng(seed)
    s = np.linspace(0, 1, n)[:, None]
    c1, c2 = rng.standard_normal((2, len(goal)))
    return s * np.asarray(goal) + amplitude * (np.sin(np.pi * s) * c1 + 0.5 * np.sin(2 * np.pi * s) * c2)


def central_difference(f, x, h=1e-6):
    g = np.zeros_like(x)
    for idx in np.ndindex(*x.shape):
        xp, xm = x.copy(), x.copy()
        xp[idx] += h
        xm[idx] -= h
        g[idx] = (f(xp) - f(xm)) / (2 * h)
    return g


def test_inference_names_defaults_and_typed_errors():
    assert lg.Observer(GOALS).inference == "closed_form"
    assert lg.Observer(GOALS, obstacles=WALL).inference == "laplace"
    svi = lg.Observer(GOALS, inference="soft_value_iteration", inference_options=GRID)
    assert svi.inference == "soft_value_iteration" and not svi.has_gradient
    with pytest.raises(lg.InvalidArgumentError, match="inference must be"):
        lg.Observer(GOALS, inference="exact")
    with pytest.raises(lg.InvalidArgumentError, match="inference_options has an unknown key 'iters'"):
        lg.Observer(GOALS, inference="laplace", inference_options={"iters": 3})
    with pytest.raises(lg.InvalidArgumentError, match="inference_options"):
        lg.Observer(GOALS, inference="laplace", inference_options={"max_iterations": 0})
    with pytest.raises(lg.InvalidArgumentError, match="do not apply to inference 'closed_form'"):
        lg.Observer(GOALS, inference="closed_form", inference_options={"resolution": 0.1})
    with pytest.raises(lg.InvalidArgumentError, match="needs inference_options lower and upper"):
        lg.Observer(GOALS, inference="soft_value_iteration")
    with pytest.raises(lg.InvalidArgumentError, match="inference 'closed_form'"):
        lg.Observer(GOALS, inference="closed_form", obstacles=WALL)
    with pytest.raises(lg.InvalidArgumentError, match="obstacle_weight"):
        lg.Observer(GOALS, obstacles=WALL, obstacle_weight=-1.0)
    with pytest.raises(lg.InvalidArgumentError, match="observed space"):
        lg.Observer(GOALS, obstacles=[([0.0, 0.5, 0.0], 0.2)])
    with pytest.raises(lg.InvalidArgumentError, match="2-D observed space"):
        lg.Observer(np.eye(3), inference="soft_value_iteration", inference_options=GRID)


def test_laplace_equals_closed_form_without_obstacles_and_svi_is_close():
    xi = bumpy(GOALS[0], 30)
    closed = lg.Observer(GOALS, weights=[2.0, 1.0])
    laplace = lg.Observer(GOALS, weights=[2.0, 1.0], inference="laplace")
    svi = lg.Observer(GOALS, weights=[2.0, 1.0], inference="soft_value_iteration", inference_options=GRID)
    np.testing.assert_allclose(laplace.goal_probabilities(xi), closed.goal_probabilities(xi), atol=1e-12)
    np.testing.assert_allclose(laplace.legibility_gradient(xi, 0), closed.legibility_gradient(xi, 0), atol=1e-9)
    assert np.abs(svi.goal_probabilities(xi) - closed.goal_probabilities(xi)).max() < 2e-3


def test_laplace_gradient_matches_finite_differences_on_the_wam_end_effector():
    # A 3-D observed space through forward kinematics, with an obstacle the observer expects
    # the hand to avoid: the chain rule through the Jacobian on top of the Laplace gradient.
    robot = lg.robots.wam7()
    q0 = np.zeros(7)
    obs_plain = lg.Observer([[0.5, 0.3, 0.6], [0.5, -0.3, 0.6]], space="end_effector", robot=robot)
    xi = np.linspace(q0, q0 + np.array([0.3, 0.4, 0.0, 0.5, 0.0, 0.2, 0.0]), 10)
    y = obs_plain.observe(xi)
    centre = 0.5 * (y[4] + y[6]) + np.array([0.05, 0.0, 0.0])
    obs = lg.Observer([[0.5, 0.3, 0.6], [0.5, -0.3, 0.6]], space="end_effector", robot=robot,
                      obstacles=[(centre, 0.3)], obstacle_weight=1.0)
    g = obs.legibility_gradient(xi, 0)
    fd = central_difference(lambda x: obs.legibility(x, 0), xi)
    assert np.abs(g - fd).max() < 1e-6 * max(1.0, np.abs(fd).max())
    assert np.abs(obs.goal_probabilities(xi) - obs_plain.goal_probabilities(xi)).max() > 1e-3


@pytest.mark.parametrize("inference", ["closed_form", "laplace"])
def test_plan_legible_uses_the_selected_inference(inference):
    robot = lg.robots.PointRobot(2)
    obs = lg.Observer(GOALS, inference=inference)
    res = lg.plan_legible(robot, [0.0, 0.0], GOALS, 0, observer=obs, n_waypoints=25)
    line = np.linspace([0.0, 0.0], GOALS[0], 25)
    assert res.scores["legibility"] > obs.legibility(line, 0) + 0.05
    # Both inferences are the same maths here (U = 0): the same optimum.
    ref = lg.plan_legible(robot, [0.0, 0.0], GOALS, 0, n_waypoints=25)
    np.testing.assert_allclose(res.trajectory, ref.trajectory, atol=1e-6)


def test_planners_refuse_an_inference_without_gradient():
    robot = lg.robots.PointRobot(2)
    obs = lg.Observer(GOALS, inference="soft_value_iteration", inference_options=GRID)
    with pytest.raises(lg.InvalidArgumentError, match="inference 'soft_value_iteration' has no gradient"):
        lg.plan_legible(robot, [0.0, 0.0], GOALS, 0, observer=obs, n_waypoints=25)
    with pytest.raises(lg.InvalidArgumentError, match="inference"):
        obs.legibility_gradient(np.linspace([0.0, 0.0], GOALS[0], 25), 0)
    # Scores need no gradient.
    assert 0.0 < obs.legibility(np.linspace([0.0, 0.0], GOALS[0], 25), 0) < 1.0


def test_obstacle_aware_predictable_bends_around_the_obstacle():
    # Eq. 3.10 with C' = C + U_obs: plan_predictable(observer=...) minimises the observer's own
    # cost, so the obstacle-aware observer's predictable motion keeps clear of the obstacle it
    # expects avoided, and has lower C' than the plain predictable motion (the straight line).
    robot = lg.robots.PointRobot(2)
    aware = lg.Observer(GOALS, obstacles=WALL, obstacle_weight=6.0)
    bent = lg.plan_predictable(robot, [0.0, 0.0], GOALS, 0, observer=aware, n_waypoints=30)
    plain = lg.plan_predictable(robot, [0.0, 0.0], GOALS, 0, n_waypoints=30)
    assert bent.status == "converged"
    centre = np.array(WALL[0][0])
    assert np.linalg.norm(plain.trajectory - centre, axis=1).min() < 0.12
    assert np.linalg.norm(bent.trajectory - centre, axis=1).min() > 0.3
    assert aware.cost(bent.trajectory) < 0.6 * aware.cost(plain.trajectory)
    assert bent.scores["cost"] == pytest.approx(aware.cost(bent.trajectory))


def test_legible_motion_for_the_obstacle_aware_observer():
    # Fig. 6.8: legibility under C' starts from the bent predictable trajectory and raises the
    # obstacle-aware observer's legibility above it.
    robot = lg.robots.PointRobot(2)
    aware = lg.Observer(GOALS, obstacles=WALL, obstacle_weight=6.0)
    pred = lg.plan_predictable(robot, [0.0, 0.0], GOALS, 0, observer=aware, n_waypoints=25)
    res = lg.plan_legible(robot, [0.0, 0.0], GOALS, 0, observer=aware, n_waypoints=25,
                          options=dict(max_iterations=60))
    assert res.scores["legibility"] > aware.legibility(pred.trajectory, 0) + 0.02
    assert np.all(np.isfinite(res.trajectory))


def test_obstacles_from_a_scene():
    # Each scene object becomes a bump on its bounding box (centre, bounding-sphere radius) in
    # the observed space: the x-y plane of a planar point robot, world positions for the hand.
    scene = lg.Scene()
    scene.add_sphere(0.1, [0.3, 0.5, 0.0])
    robot = lg.robots.PointRobot(2)
    from_scene = lg.Observer(GOALS, obstacles=scene, obstacle_weight=6.0)
    by_hand = lg.Observer(GOALS, obstacles=[([0.3, 0.5], 0.1 * np.sqrt(2.0))], obstacle_weight=6.0)
    xi = bumpy(GOALS[0], 20)
    np.testing.assert_allclose(from_scene.goal_probabilities(xi), by_hand.goal_probabilities(xi), atol=1e-12)
    assert from_scene.cost(xi) == pytest.approx(by_hand.cost(xi), rel=1e-12)
    bent = lg.plan_predictable(robot, [0.0, 0.0], GOALS, 0, observer=from_scene, n_waypoints=30)
    assert np.linalg.norm(bent.trajectory - [0.3, 0.5], axis=1).min() > 0.2
    wam = lg.robots.wam7()
    goals3 = [[0.5, 0.3, 0.6], [0.5, -0.3, 0.6]]
    box = lg.Scene()
    box.add_box([0.2, 0.2, 0.2], [0.5, 0.0, 0.6])
    hand = lg.Observer(goals3, space="end_effector", robot=wam, obstacles=box)
    assert hand.inference == "laplace"
    cam = lg.Camera.look_at([2.0, 0.0, 1.0], [0.5, 0.0, 0.6])
    with pytest.raises(lg.InvalidArgumentError, match="world positions"):
        lg.Observer(goals3, space="camera", robot=wam, camera=cam, obstacles=box)
    with pytest.raises(lg.InvalidArgumentError, match="world positions"):
        lg.Observer(np.zeros((2, 7)) + np.arange(2)[:, None], obstacles=box)
    with pytest.raises(lg.InvalidArgumentError, match="no objects"):
        lg.Observer(GOALS, obstacles=lg.Scene())
