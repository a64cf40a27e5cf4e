"""Legible pointing (thesis §8.3): the 2-D surfaces of Figs. 8.14-8.15, the §8.3.2 result
that legibility does not depend on S, Fig. 8.16 (equal R_G, different legibility), and the
WAM pointing at one of two bottles."""

import numpy as np
import pytest

import legible as lg
from legible import pointing as lp

GOAL, OTHER, RADIUS = np.array([0.5, 0.3]), np.array([0.5, 0.0]), 0.08
START = np.array([-0.6, -0.6])


def example_2d(start=START, lam=1.0, **kw):
    """Two spheres in the plane z = 0 and a point pointer aimed at the goal (Figs. 8.14-8.16)."""
    robot = lg.PointRobot(2, radius=0.05, bound=1.0)
    scene = lg.Scene()
    scene.add_sphere(RADIUS, position=(*GOAL, 0.0), name="goal")
    scene.add_sphere(RADIUS, position=(*OTHER, 0.0), name="other")
    opts = dict(aim="goal", half_angle=0.8, concentration=4.0, lam=lam)
    opts.update(kw)
    return lp.PointingModel(robot, scene, ["goal", "other"], start, **opts)


XS = np.linspace(-1.0, 1.0, 41)


def reflect(p, a, b):
    """Reflection of p across the line through a and b (keeps |p - a| and |p - b|)."""
    d = (b - a) / np.linalg.norm(b - a)
    v = p - a
    return a + 2 * np.dot(v, d) * d - v


def test_cost_surface_rises_where_the_other_object_blocks_the_rays():
    # Fig. 8.14: "a large increase in cost around the other object, because this object starts
    # blocking the rays". Compare each point behind the other object with its mirror image
    # across the line S-G: same distance to S (same proximity term), same distance to the goal.
    model = example_2d()
    for t in (0.6, 1.0, 1.5):
        behind = OTHER + t * (OTHER - GOAL) / np.linalg.norm(OTHER - GOAL) * 0.25
        mirror = reflect(behind, START, GOAL)
        cb, cm = model.evaluate(behind).cost[0], model.evaluate(mirror).cost[0]
        assert model.evaluate(behind).ray_value[0] == 0.0  # fully blocked
        assert model.evaluate(mirror).ray_value[0] > 0.02
        assert cb > cm + 0.02
    cost, leg = lp.surface(model, "goal", XS, XS)
    # The cheapest pointers are near the goal, and C_G grows with the distance from S far from it.
    iy, ix = np.unravel_index(np.nanargmin(cost), cost.shape)
    assert np.hypot(XS[ix] - GOAL[0], XS[iy] - GOAL[1]) < 0.35
    far = cost[0, :10]  # bottom-left row, far from the goal: R_G ~ 0, cost ~ 1 + proximity
    assert np.all(np.isfinite(far)) and np.all(far > 0.95)


def test_legibility_surface_peaks_where_only_the_goal_is_seen():
    # Fig. 8.15: P(G | P) is high where the rays reach the goal and not the other object, and
    # below 1/2 behind the other object, where the observer would read the other object.
    model = example_2d()
    cost, leg = lp.surface(model, "goal", XS, XS)
    iy, ix = np.unravel_index(np.nanargmax(leg), leg.shape)
    best = model.evaluate((XS[ix], XS[iy]))
    assert best.ray_value[1] == 0.0 and best.ray_value[0] > 0.5
    behind = OTHER + 0.3 * (OTHER - GOAL) / np.linalg.norm(OTHER - GOAL)
    assert model.evaluate(behind).probability[0] < 0.5
    assert np.nanmax(leg) <= 1.0 / (1.0 + np.exp(-1.0)) + 1e-12  # the two-object bound, R = (1, 0)
    # The maximiser of legibility is not the minimiser of C_G (§8.3.2): with lambda = 3 the
    # cheapest pointer stays at S, while legibility, unchanged, still peaks by the goal.
    cost3, leg3 = lp.surface(example_2d(lam=3.0), "goal", XS, XS)
    np.testing.assert_allclose(leg3, leg, atol=1e-12)
    iy, ix = np.unravel_index(np.nanargmin(cost3), cost3.shape)
    assert np.hypot(XS[ix] - START[0], XS[iy] - START[1]) < 0.1
    assert leg3[iy, ix] < np.nanmax(leg3) - 0.1


def test_legibility_does_not_depend_on_the_start():
    # §8.3.2: the proximity term lambda/M ||S - P||^2 is common to all candidates and cancels
    # in Eq. 8.8; it also makes legibility independent of lambda.
    a = example_2d(start=np.array([-0.6, -0.6]))
    b = example_2d(start=np.array([0.9, -0.9]), lam=4.0)
    ca, la = lp.surface(a, 0, XS[::4], XS[::4])
    cb, lb = lp.surface(b, 0, XS[::4], XS[::4])
    np.testing.assert_allclose(la, lb, atol=1e-12)
    assert np.nanmax(np.abs(ca - cb)) > 0.3


def test_equal_ray_value_different_legibility_fig_8_16():
    # Fig. 8.16: pointers at a fixed distance from the goal, aimed at it; where the other
    # object blocks none of the goal's rays R_G is the same, yet P(G | P) differs because the
    # other object may still catch rays of its own.
    model = example_2d()
    angles = np.linspace(0, 2 * np.pi, 72, endpoint=False)
    pts = GOAL + 0.3 * np.c_[np.cos(angles), np.sin(angles)]
    evs = [model.evaluate(p) for p in pts]
    r_goal = np.array([e.ray_value[0] for e in evs])
    r_other = np.array([e.ray_value[1] for e in evs])
    p_goal = np.array([e.probability[0] for e in evs])
    full = np.isclose(r_goal, r_goal.max(), atol=1e-12)
    assert full.sum() >= 10
    assert np.ptp(p_goal[full]) > 0.01
    lo_i, hi_i = np.flatnonzero(full)[np.argmin(p_goal[full])], np.flatnonzero(full)[np.argmax(p_goal[full])]
    assert r_other[lo_i] > r_other[hi_i] + 0.02
    assert r_goal[lo_i] == pytest.approx(r_goal[hi_i], abs=1e-12)
    # With two candidates and equal proximity, Eq. 8.8 is a logistic function of R_G - R_other.
    np.testing.assert_allclose(p_goal, 1 / (1 + np.exp(r_other - r_goal)), atol=1e-12)


def test_independent_ray_count_and_weight_agree_with_the_model_on_2d():
    model = example_2d()
    indep = model.with_options(n_rays=2560, weight="vmf", concentration=6.0, seed=11)
    leg = lp.legible_pointing(model, "goal")
    pred = lp.predictable_pointing(model, "goal")
    assert leg.success and pred.success
    assert indep.probabilities(leg.q)[0] > 0.6


@pytest.fixture(scope="module")
def wam_case():
    robot = lg.robots.wam7()
    scene, names = lp.table_scene([(0.55, 0.05), (0.80, 0.12)])
    model = lp.PointingModel(robot, scene, names, lp.WAM_START, **lp.WAM_OPTIONS)
    pred = lp.predictable_pointing(model, "bottle_1")
    leg = lp.legible_pointing(model, "bottle_1")
    return robot, scene, model, pred, leg


def test_wam_legible_pointing_beats_predictable_under_an_independent_ray_model(wam_case):
    # Fig. 8.12: the far bottle behind the near one. The legible pointer must be more legible
    # than the predictable one also for an observer with 10x the rays and von Mises-Fisher
    # weights (not the model it was optimised for).
    robot, scene, model, pred, leg = wam_case
    assert pred.success and leg.success, (pred.message, leg.message)
    checker = lg.CollisionChecker(robot, scene)
    lo, hi = robot.joint_limits
    for r in (pred, leg):
        assert not checker.in_collision(r.q)
        assert np.all(r.q >= lo - 1e-12) and np.all(r.q <= hi + 1e-12)
    assert leg.objective > np.exp(pred.evaluation.log_probability[1]) + 0.01
    assert pred.evaluation.cost[1] < leg.evaluation.cost[1]
    indep = model.with_options(n_rays=10 * model.options["n_rays"], weight="vmf", concentration=8.0, seed=5)
    assert indep.probabilities(leg.q, 1)[1] > indep.probabilities(pred.q, 1)[1] + 0.01
    rays = model.cast_rays(leg.q, 1)
    hit = rays["object"] >= 0
    names = np.array(rays["object_names"])
    assert "bottle_1" in set(names[rays["object"][hit]])
    assert rays["directions"].shape == (model.options["n_rays"], 3)


def test_wam_pointing_motion_ends_at_the_pointing_configuration(wam_case):
    robot, scene, model, pred, leg = wam_case
    res = lp.plan_motion(model, "bottle_1", leg, strategy="predictable", n_waypoints=30)
    np.testing.assert_allclose(res.trajectory[0], lp.WAM_START, atol=1e-12)
    np.testing.assert_allclose(res.trajectory[-1], leg.q, atol=1e-9)
    assert res.collision_free
    # The legible gesture (Eq. 6.10 over the candidates' pointing configurations) ends at the
    # same configuration and is at least as legible as the predictable gesture.
    leg_motion = lp.plan_motion(model, "bottle_1", leg, strategy="legible", n_waypoints=30)
    assert leg_motion.success and leg_motion.collision_free
    np.testing.assert_allclose(leg_motion.trajectory[-1], leg.q, atol=1e-9)
    assert leg_motion.scores["legibility"] >= res.scores["legibility"] - 1e-9
    goals = lp.pointing_goals(model, "bottle_1", leg)
    assert goals.shape == (2, robot.dof)
    np.testing.assert_allclose(goals[1], leg.q)


def test_search_status_is_honest_when_the_goal_is_hidden():
    robot = lg.PointRobot(2, radius=0.05, bound=1.0)
    scene = lg.Scene()
    scene.add_sphere(0.05, position=(0.5, 0, 0), name="goal")
    scene.add_box(size=(0.3, 0.3, 0.3), position=(0.5, 0, 0), name="crate")
    model = lp.PointingModel(robot, scene, ["goal"], (-0.5, 0.0), aim="goal")
    res = lp.legible_pointing(model, "goal")
    assert not res.success and str(res.status) == "goal_not_hit"
    with pytest.raises(lg.PlanningError):
        lp.plan_motion(model, "goal", res)


def test_bad_input_is_rejected_with_the_argument_named():
    robot = lg.PointRobot(2)
    scene = lg.Scene()
    scene.add_sphere(0.1, position=(1, 0, 0), name="a")
    with pytest.raises(lg.InvalidArgumentError, match="candidates"):
        lp.PointingModel(robot, scene, ["b"], (0, 0))
    with pytest.raises(TypeError):
        lp.PointingModel(robot, scene, "a", (0, 0))
    with pytest.raises(lg.InvalidArgumentError, match="weight"):
        lp.PointingModel(robot, scene, ["a"], (0, 0), weight="gauss")
    with pytest.raises(lg.InvalidArgumentError, match="standoff"):
        lp.PointingModel(robot, scene, ["a"], (0, 0), standoff=-1)
    with pytest.raises(lg.InvalidArgumentError, match="start"):
        lp.PointingModel(robot, scene, ["a"], (0, 0, 0))
    model = lp.PointingModel(robot, scene, ["a"], (0, 0))
    with pytest.raises(lg.InvalidArgumentError, match="goal"):
        model.evaluate((0, 0), "zzz")
    with pytest.raises(lg.InvalidArgumentError, match="goal"):
        model.evaluate((0, 0), 3)
    with pytest.raises(lg.InvalidArgumentError, match="q"):
        model.evaluate((0, np.nan))
    with pytest.raises(lg.InvalidArgumentError, match="strategy"):
        lp.plan_motion(model, 0, np.zeros(2), strategy="fast")


def planar_case(weight, n_rays):
    robot = lg.PlanarArm([0.5, 0.4, 0.3])
    scene = lg.Scene()
    scene.add_sphere(0.06, position=(0.9, 0.5, 0.0), name="goal")
    scene.add_sphere(0.06, position=(0.7, 0.3, 0.0), name="other")
    return lp.PointingModel(robot, scene, ["goal", "other"], np.array([0.3, 0.2, 0.1]), axis=(1, 0, 0),
                            weight=weight, n_rays=n_rays, half_angle=0.4, concentration=4.0)


def point3_case(weight, n_rays):
    robot = lg.PointRobot(3, radius=0.05, bound=1.0)
    scene = lg.Scene()
    scene.add_box(size=(0.15, 0.15, 0.15), position=(0.5, 0.3, 0.1), name="goal")
    scene.add_cylinder(0.06, 0.3, position=(0.5, 0.0, 0.1), name="other")
    scene.add_box(size=(2.0, 2.0, 0.05), position=(0.0, 0.0, -0.1), name="floor")
    return lp.PointingModel(robot, scene, ["goal", "other"], np.array([-0.5, -0.5, 0.4]), aim="goal",
                            weight=weight, n_rays=n_rays, half_angle=0.6, concentration=4.0)


def wam_case_model(weight, n_rays):
    scene, names = lp.table_scene([(0.55, 0.05), (0.80, 0.12)])
    # cos^4 ~ exp(-2 theta^2) and vMF kappa = 4 ~ exp(-2 theta^2): comparable torches.
    opts = dict(lp.WAM_OPTIONS, weight=weight, n_rays=n_rays)
    return lp.PointingModel(lg.robots.wam7(), scene, names, lp.WAM_START, **opts)


@pytest.mark.parametrize("make", [planar_case, point3_case, wam_case_model], ids=["planar3", "point3d", "wam7"])
@pytest.mark.parametrize("weight,n_rays", [("cos", 64), ("vmf", 256)])
def test_pointing_matrix_robots_weights_rays(make, weight, n_rays):
    model = make(weight, n_rays)
    checker = lg.CollisionChecker(model.robot, model.scene)
    lo, hi = model.robot.joint_limits
    pred = lp.predictable_pointing(model, 0)
    leg = lp.legible_pointing(model, 0)
    for r in (pred, leg):
        assert r.success, r.message
        assert str(r.status) in ("converged", "evaluation_limit")
        assert not checker.in_collision(r.q)
        assert np.all(r.q >= lo - 1e-12) and np.all(r.q <= hi + 1e-12)
        assert r.evaluation.ray_value[0] > 0
        np.testing.assert_allclose(r.evaluation.probability.sum(), 1.0)
    assert leg.objective >= np.exp(pred.evaluation.log_probability[0]) - 1e-12
    assert pred.evaluation.cost[0] <= leg.evaluation.cost[0] + 1e-12
    again = lp.legible_pointing(model, 0)
    np.testing.assert_array_equal(again.q, leg.q)


@pytest.mark.parametrize("scale", [0.01, 100.0])
def test_the_ray_model_is_invariant_to_the_scale_of_the_world(scale):
    # Rays see angles, and lambda / M ||S - P||^2 is a ratio of squared lengths: scaling the
    # whole 2-D example (objects, robot, start, pointer) leaves C_G and P(G | P) unchanged.
    def scaled(s):
        robot = lg.PointRobot(2, radius=0.05 * s, bound=1.0 * s)
        scene = lg.Scene()
        scene.add_sphere(RADIUS * s, position=(*(GOAL * s), 0.0), name="goal")
        scene.add_sphere(RADIUS * s, position=(*(OTHER * s), 0.0), name="other")
        return lp.PointingModel(robot, scene, ["goal", "other"], START * s, aim="goal", half_angle=0.8,
                                concentration=4.0)

    base, big = scaled(1.0), scaled(scale)
    for q in ([0.0, 0.0], [0.3, 0.25], [-0.5, 0.7], [0.8, -0.2]):
        a, b = base.evaluate(q), big.evaluate(np.array(q) * scale)
        np.testing.assert_allclose(b.cost, a.cost, atol=1e-9)
        np.testing.assert_allclose(b.probability, a.probability, atol=1e-9)
