"""lg.regions (continuous goal regions) and lg.observers (several observers), thesis Ch. 9."""
import numpy as np
import pytest

import legible as lg
from legible import observers as mo
from legible import regions as rg

WAM_START = np.array([0.0, -0.6, 0.0, 1.9, 0.0, 0.0, 0.0])


def _line(a, b, n=30, bump=0.2):
    t = np.linspace(0, 1, n)[:, None]
    xi = (1 - t) * np.asarray(a, float) + t * np.asarray(b, float)
    xi[:, 0] += bump * np.sin(np.pi * t[:, 0])
    return xi


def test_collapsed_regions_give_the_discrete_observer_back():
    goals = np.array([[1.0, 1.0], [-0.5, 1.2]])
    obs = lg.Observer(goals, weights=[1.0, 2.0], occluders=[([0.1, 0.4], [1.0, 0.6])])
    ro = rg.region_observer([rg.box(goals[0], goals[0]), rg.sampled(goals[1])], base=obs)
    xi = _line([0, 0], goals[0])
    np.testing.assert_allclose(ro.goal_probabilities(xi), obs.goal_probabilities(xi), atol=1e-9)
    leg, grad = ro.legibility_gradient(xi, 0)
    np.testing.assert_allclose(leg, obs.legibility(xi, 0), atol=1e-9)
    np.testing.assert_allclose(grad, obs.legibility_gradient(xi, 0), atol=1e-9)


def test_closed_form_and_quadrature_agree_and_rows_sum_to_one():
    lo, hi = np.array([0.6, 0.2]), np.array([1.0, 0.7])
    w = np.array([1.0, 3.0])
    closed, quad = rg.box(lo, hi), rg.gauss_legendre_box(lo, hi, 32)
    for tau in (0.9, 0.5, 0.2):
        a, ma = closed.log_marginal([0.3, 0.1], [0, 0], tau, w)
        b, mb = quad.log_marginal([0.3, 0.1], [0, 0], tau, w)
        assert a == pytest.approx(b, abs=1e-9)
        np.testing.assert_allclose(ma, mb, atol=1e-9)
    ro = rg.region_observer([closed, rg.segment([-1.0, 0.5], [-0.5, 1.0])], weights=w)
    p = ro.goal_probabilities(_line([0, 0], [0.8, 0.5]))
    np.testing.assert_allclose(p.sum(axis=1), 1.0, atol=1e-12)
    assert p[-1, 0] == 1.0 and p[0, 0] == pytest.approx(0.5)


def test_wam_grasp_circles_legible_end_moves_away_from_the_other_bottle():
    robot = lg.robots.wam7()
    a, b = np.array([0.75, -0.25, -0.2]), np.array([0.75, 0.2, -0.2])
    ro = rg.region_observer([rg.circle(a, 0.1), rg.circle(b, 0.1)], space="end_effector", robot=robot)
    pred = rg.plan_predictable_region(robot, WAM_START, ro, 1, n_waypoints=40)
    leg = rg.plan_legible_region(robot, WAM_START, ro, 1, trust_ratio=1.4, n_waypoints=40)
    assert pred.success and leg.success
    ep, el = robot.fk(pred.trajectory[-1])[:3, 3], robot.fk(leg.trajectory[-1])[:3, 3]
    for e in (ep, el):  # both end on the grasp circle around b
        assert np.linalg.norm(e[:2] - b[:2]) == pytest.approx(0.1, abs=1e-4) and e[2] == pytest.approx(b[2], abs=1e-4)
    assert np.linalg.norm(el - a) > np.linalg.norm(ep - a) + 0.02
    assert leg.scores["region_legibility"] > pred.scores["region_legibility"]
    assert leg.scores["cost"] <= 1.4 * pred.scores["cost"] * (1 + 1e-5)


def test_region_errors():
    ro = rg.region_observer([rg.box([0, 0], [1, 1]), rg.box([2, 2], [3, 3])])
    with pytest.raises(lg.InvalidArgumentError, match="region_index"):
        rg.plan_legible_region(lg.PointRobot(2), [0, 0], ro, 2)
    with pytest.raises(lg.InvalidArgumentError, match="trust_ratio"):
        rg.plan_legible_region(lg.PointRobot(2), [0, 0], ro, 0, trust_ratio=0.5)
    with pytest.raises(lg.InvalidArgumentError, match="lower"):
        rg.box([1, 0], [0, 1])
    with pytest.raises(TypeError):
        rg.region_observer([np.zeros(2)])
    with pytest.raises(lg.InvalidArgumentError):
        rg.region_observer([rg.box([0, 0, 0], [1, 1, 1])], weights=[1.0, 1.0])
    res = rg.plan_legible_region(lg.PointRobot(2), [0, 0], ro, 1, trust_region=1e-3, n_waypoints=20)
    assert res.status == "trust_region_infeasible" and not res.success


# Two people on opposite sides of the table; each sees the target and the distractor on its side.
A = lg.Observer([[0.0, 1.0], [-0.3, 1.0]], occluders=[([-5, 0.75], [5, 5])])
B = lg.Observer([[0.0, 1.0], [0.45, 0.9]])


@pytest.mark.parametrize("mode", mo.MODES)
def test_multi_modes_plan_and_hold_each_trust_region(mode):
    res = mo.plan_legible_multi(lg.PointRobot(2), [0, 0], [A, B], 0, mode=mode, weights=[0.4, 0.6],
                                trust_ratio=1.5, n_waypoints=30)
    assert res.success
    pred = np.linspace([0, 0], [0, 1], 30)
    for k, o in enumerate((A, B)):
        assert res.scores[f"cost_{k}"] <= 1.5 * o.cost(pred) * (1 + 1e-4)
        assert res.scores[f"legibility_{k}"] == pytest.approx(o.legibility(res.trajectory, 0))
    assert res.scores["combined"] > res.scores["predictable_combined"]


def test_pareto_front_trades_one_observer_for_the_other():
    front = mo.pareto_front(lg.PointRobot(2), [0, 0], [A, B], 0, n_points=3, trust_ratio=1.5, n_waypoints=30)
    la = [p["legibility"][0] for p in front]
    lb = [p["legibility"][1] for p in front]
    assert la[-1] > la[0] and lb[0] > lb[-1]  # w = 1 serves A, w = 0 serves B
    with pytest.raises(lg.InvalidArgumentError, match="two observers"):
        mo.pareto_front(lg.PointRobot(2), [0, 0], [A], 0)
    with pytest.raises(lg.InvalidArgumentError, match="mode"):
        mo.plan_legible_multi(lg.PointRobot(2), [0, 0], [A, B], 0, mode="best")
    with pytest.raises(lg.InvalidArgumentError, match="goal_index"):
        mo.plan_legible_multi(lg.PointRobot(2), [0, 0], [A, B], [0])
    with pytest.raises(lg.InvalidArgumentError, match="temperature"):
        mo.plan_legible_multi(lg.PointRobot(2), [0, 0], [A, B], 0, mode="worst", temperature=0)


def _fd(f, x, h=1e-6):
    g = np.zeros_like(x)
    for i in range(x.shape[0]):
        for j in range(x.shape[1]):
            xp, xm = x.copy(), x.copy()
            xp[i, j] += h
            xm[i, j] -= h
            g[i, j] = (f(xp) - f(xm)) / (2 * h)
    return g


@pytest.mark.parametrize("space", ["configuration", "end_effector"])
@pytest.mark.parametrize("weights", ["uniform", "skewed"])
@pytest.mark.parametrize("kind", ["box", "segment", "circle", "sampled"])
def test_region_legibility_gradient_matrix(space, weights, kind):
    """Central differences over spaces x observer weights x region kinds (Eq. 3.19 over regions)."""
    if space == "configuration":
        robot, dim, c = None, 3, np.array([0.9, 0.3, 0.2])
        xi = _line([0, 0, 0], c, n=12, bump=0.15)
    else:
        robot, dim = lg.robots.wam7(), 3
        c = np.array([0.6, 0.2, -0.2])
        xi = _line(WAM_START, WAM_START + np.array([0.4, 0.8, 0, -0.3, 0, 0.4, 0]), n=10, bump=0.1)
    w = np.ones(dim) if weights == "uniform" else np.array([0.5, 2.0, 4.0])
    other = rg.box(c - [0.0, 0.6, 0.0] - 0.05, c - [0.0, 0.6, 0.0] + 0.05)
    target = {"box": rg.box(c - 0.1, c + 0.1), "segment": rg.segment(c - [0.1, 0, 0], c + [0.1, 0.05, 0]),
              "circle": rg.circle(c, 0.1, nodes=24),
              "sampled": rg.sampled(c + np.random.default_rng(0).normal(0, 0.05, (7, 3)))}[kind]
    kwargs = dict(space=space, weights=w) if robot is None else dict(space=space, robot=robot, weights=w)
    ro = rg.region_observer([target, other], **kwargs)
    leg, grad = ro.legibility_gradient(xi, 0)
    fd = _fd(lambda x: ro.legibility(x, 0), xi)
    assert np.max(np.abs(grad - fd)) <= 1e-5 * max(np.max(np.abs(fd)), 1e-3)
    assert 0.0 < leg < 1.0


def test_tsr_samples_give_a_sampled_region_of_tip_positions():
    pose = np.eye(4)
    pose[:3, 3] = [0.7, 0.1, -0.2]
    bounds = np.zeros((6, 2))
    bounds[5] = [-np.pi, np.pi]  # free yaw: a grasp circle around the region's z axis
    offset = np.eye(4)
    offset[0, 3] = -0.1
    r = rg.tsr(lg.GoalRegion(pose, bounds, offset), n=40)
    pts = np.asarray(r.points)
    assert pts.shape == (40, 3)
    np.testing.assert_allclose(np.linalg.norm(pts[:, :2] - [0.7, 0.1], axis=1), 0.1, atol=1e-9)
    with pytest.raises(TypeError):
        rg.tsr(pose)


def test_point_regions_plan_the_discrete_legible_trajectory():
    """Collapsed regions: the inference is the discrete one to 1e-9 (above); planning with a free
    end pinned by the point's membership rows (KKT projection) lands on plan_legible's trajectory
    (trust-region step) to the solvers' tolerance."""
    goals = np.array([[-0.4, 1.0], [0.4, 1.0]])
    obs = lg.Observer(goals)
    ro = rg.region_observer([rg.box(g, g) for g in goals], base=obs)
    pred = lg.plan_predictable(lg.PointRobot(2), [0, 0], goals, 1, n_waypoints=40, observer=obs)
    beta = 1.4 * obs.cost(pred.trajectory)
    a = lg.plan_legible(lg.PointRobot(2), [0, 0], goals, 1, observer=obs, trust_region=beta, n_waypoints=40)
    b = rg.plan_legible_region(lg.PointRobot(2), [0, 0], ro, 1, trust_region=beta, n_waypoints=40)
    assert a.success and b.success
    np.testing.assert_allclose(b.trajectory[-1], goals[1], atol=1e-9)
    np.testing.assert_allclose(b.trajectory, a.trajectory, atol=1e-4)
    assert b.scores["region_legibility"] == pytest.approx(obs.legibility(a.trajectory, 1), abs=1e-6)


def test_multi_with_two_camera_viewpoints_on_the_wam():
    robot = lg.robots.wam7()
    goals = [[0.75, -0.25, -0.2], [0.75, 0.0, -0.2], [0.8, 0.25, -0.2]]
    cams = [lg.Camera.look_at([0.75, -1.5, 0.4], [0.75, 0, -0.2]), lg.Camera.look_at([1.8, 0.3, 0.4], [0.75, 0, -0.2])]
    obs = [lg.Observer(goals, space="camera", robot=robot, camera=c) for c in cams]
    res = mo.plan_legible_multi(robot, WAM_START, obs, 2, mode="worst", trust_ratio=1.5, n_waypoints=30)
    assert res.success
    for k, o in enumerate(obs):
        assert res.scores[f"legibility_{k}"] == pytest.approx(o.legibility(res.trajectory, 2))
    assert res.scores["combined"] >= res.scores["predictable_combined"] - 1e-12  # U never rises (safeguarded CHOMP)


@pytest.mark.parametrize("temperature", [0.02, 0.002])
def test_occluded_halves_soft_min_is_within_its_bias_of_every_single_plan(temperature):
    """Both see the same goals, A only the first half of the motion, B only the second. Every
    single-person plan is feasible for the worst-case problem, so at the soft-min optimum
    min_k L_k >= softmin_T >= softmin_T(single) >= min(single), minus the bias T log 2 of the
    soft-min of two equal-weight observers (the committed benchmark shows the claim 'strictly
    above' fails here at T = 0.02: B's own plan is already max-min)."""
    goals = [[0.0, 1.0], [-0.35, 1.0]]
    obs = [lg.Observer(goals, occluders=[([-5, 0.5], [5, 5])]), lg.Observer(goals, occluders=[([-5, -5], [5, 0.5])])]
    robot = lg.PointRobot(2)
    score = mo.MultiObserverLegibility(obs, [0, 0])
    best_single = 0.0
    for o in obs:
        pred = lg.plan_predictable(robot, [0, 0], goals, 0, n_waypoints=40, observer=o)
        r = lg.plan_legible(robot, [0, 0], goals, 0, observer=o, n_waypoints=40, trust_region=1.6 * o.cost(pred.trajectory))
        best_single = max(best_single, float(np.min(score.legibilities(r.trajectory))))
    w = mo.plan_legible_multi(robot, [0, 0], obs, 0, mode="worst", temperature=temperature, trust_ratio=1.6,
                              n_waypoints=40)
    assert w.success
    assert w.scores["min_legibility"] >= best_single - temperature * np.log(2) - 1e-4
