"""Demonstrations (thesis §5.2): adapt, norms, DMP, plotting, bad input."""

import numpy as np
import pytest

import legible as lg
from legible import norms


def bumpy_demo(n=30, dof=2):
    t = np.linspace(0.0, 1.0, n)[:, None]
    return np.hstack([t + 0.3 * np.sin(np.pi * t) * (j + 1) for j in range(dof)])


def straight(s, g, n):
    t = np.linspace(0.0, 1.0, n)[:, None]
    return (1 - t) * np.asarray(s) + t * np.asarray(g)


ALL_NORMS = [
    norms.velocity(), norms.velocity(free_translations=True), norms.acceleration(),
    norms.jerk(), norms.jerk(free_translations=True),
    norms.reweighted(lambda t: 0.2 + np.sin(np.pi * t) ** 2),
    norms.coupled(pairs=[(0.25, 0.75, 30.0)]),
    norms.coupled(pairs=[(3, 20)], joint_coupling=[[2.0, 0.5], [0.5, 1.0]]),
]


@pytest.mark.parametrize("norm", ALL_NORMS, ids=repr)
def test_adapt_hits_endpoints_and_is_closest(norm):
    rng = np.random.default_rng(0)
    demo = bumpy_demo()
    s, g = rng.normal(size=2), rng.normal(size=2)
    out = lg.adapt(demo, s, g, norm=norm)
    assert out.shape == demo.shape and out.flags.c_contiguous
    assert np.array_equal(out[0], s) and np.array_equal(out[-1], g)
    compiled = norm.build(len(demo), 2)
    best = compiled.squared_distance(out, demo)
    for _ in range(20):
        other = out + 0.05 * rng.normal(size=out.shape)
        other[0], other[-1] = s, g
        assert compiled.squared_distance(other, demo) > best


def test_default_norm_is_velocity_and_lemmas_hold():
    # Lemma 3: straight lines adapt to straight lines; Theorem 1: deviations are kept.
    n = 40
    line = straight([0, 0], [1, 2], n)
    dev = 0.3 * np.sin(np.pi * np.linspace(0, 1, n))[:, None] * np.array([1.0, -1.0])
    out = lg.adapt(line + dev, [1, -1], [-2, 4])
    np.testing.assert_allclose(out, straight([1, -1], [-2, 4], n) + dev, atol=1e-11)
    np.testing.assert_allclose(out, lg.adapt(line + dev, [1, -1], [-2, 4], norms.velocity()))


def test_custom_norms_time_and_joint_coupled():
    rng = np.random.default_rng(1)
    n, dof = 12, 3
    b = rng.normal(size=(n, n))
    m = b @ b.T + n * np.eye(n)
    demo = rng.normal(size=(n, dof))
    s, g = rng.normal(size=dof), rng.normal(size=dof)
    out = lg.adapt(demo, s, g, norms.custom(m))
    # Eq. 5.5: the change is M^-1 (lambda, 0, ..., 0, gamma)^T.
    change = np.linalg.solve(np.linalg.inv(m)[:, [0, -1]][[0, -1]],
                             np.vstack([s - demo[0], g - demo[-1]]))
    np.testing.assert_allclose(out, demo + np.linalg.inv(m)[:, [0, -1]] @ change, atol=1e-10)
    big = rng.normal(size=(n * dof, n * dof))
    general = norms.custom(big @ big.T + np.eye(n * dof), dof=dof)
    out = lg.adapt(demo, s, g, general)
    assert np.array_equal(out[0], s) and np.array_equal(out[-1], g)
    assert general.matrix(n).shape == (n * dof, n * dof)


def test_bad_input_raises_value_errors():
    demo = bumpy_demo()
    with pytest.raises(ValueError, match="at least 3"):
        lg.adapt(demo[:2], [0, 0], [1, 1])
    with pytest.raises(ValueError, match="NaN"):
        bad = demo.copy()
        bad[4, 1] = np.nan
        lg.adapt(bad, [0, 0], [1, 1])
    with pytest.raises(ValueError, match="start"):
        lg.adapt(demo, [0, 0, 0], [1, 1])
    with pytest.raises(ValueError, match="goal"):
        lg.adapt(demo, [0, 0], [1])
    with pytest.raises(ValueError, match="2-D"):
        lg.adapt(np.zeros(5), [0], [1])
    with pytest.raises(lg.InvalidArgumentError, match="positive definite"):
        lg.adapt(demo, [0, 0], [1, 1], norms.custom(-np.eye(len(demo))))
    with pytest.raises(ValueError, match="symmetric"):
        m = np.eye(len(demo))
        m[0, 3] = 1.0
        norms.custom(m)
    with pytest.raises(ValueError, match="waypoints"):
        lg.adapt(demo, [0, 0], [1, 1], norms.custom(np.eye(len(demo) + 1)))
    with pytest.raises(ValueError, match="joints|columns"):
        lg.adapt(bumpy_demo(dof=3), [0] * 3, [1] * 3, norms.custom(np.eye(60), dof=2))
    with pytest.raises(ValueError, match="weights"):
        lg.adapt(demo, [0, 0], [1, 1], norms.reweighted(lambda t: t - 0.5))
    with pytest.raises(ValueError):
        norms.coupled(pairs=[(0, 0)]).build(10)


def test_dmp_reproduces_demo_and_adapts():
    demo = bumpy_demo(100)
    dmp = lg.DMP(n_basis=50).fit(demo)
    np.testing.assert_allclose(dmp.rollout(demo[0], demo[-1]), demo, atol=1e-2)
    traj, times = dmp.rollout([1.0, -1.0], [0.0, 2.0], tau=2.0, return_times=True)
    assert traj.shape == (199, 2) and times[-1] == pytest.approx(2.0)
    np.testing.assert_array_equal(traj[0], [1.0, -1.0])
    assert np.linalg.norm(traj[-1] - [0.0, 2.0]) < 0.2
    # Aside 1: the target under another norm still shifts its endpoints with the new ones.
    jerky = lg.DMP(n_basis=50, norm=norms.jerk()).fit(demo)
    t_default = dmp.target([1.0, -1.0], [0.0, 2.0])
    t_jerk = jerky.target([1.0, -1.0], [0.0, 2.0])
    np.testing.assert_allclose(t_jerk[[0, -1]], t_default[[0, -1]], atol=1e-12)
    assert np.abs(t_jerk - t_default).max() > 1e-3
    assert "fitted" in repr(dmp)


def test_dmp_bad_input():
    with pytest.raises(ValueError):
        lg.DMP(n_basis=0)
    with pytest.raises(ValueError):
        lg.DMP(alpha=-1.0)
    with pytest.raises(ValueError, match="not fitted"):
        lg.DMP().rollout([0, 0], [1, 1])
    dmp = lg.DMP().fit(bumpy_demo())
    with pytest.raises(ValueError, match="start"):
        dmp.rollout([0, 0, 0], [1, 1])
    with pytest.raises(ValueError, match="at least 3"):
        lg.DMP().fit(bumpy_demo()[:2])


def test_plotting_draws_demo_and_adaptations():
    import matplotlib
    matplotlib.use("Agg")
    from legible.plotting.demonstrations import plot_adaptations
    demo = bumpy_demo()
    adapted = [lg.adapt(demo, [0.5, 0.0], [1.5, 1.0]), lg.adapt(demo, [0.0, 0.5], [2.0, 2.0])]
    ax = plot_adaptations(demo, adapted, labels=["A", "B"])
    assert len(ax.lines) >= 3


def test_adapt_with_obstacles_is_the_adaptation_without_obstacles_and_avoids_them():
    robot = lg.PointRobot(2, radius=0.05)
    n = 40
    t = np.linspace(0, 1, n)[:, None]
    demo = np.hstack([t, 0.3 * np.sin(np.pi * t)])
    s, g = np.array([0.0, -0.5]), np.array([2.0, -0.5])
    free = lg.adapt_with_obstacles(robot, lg.Scene(), demo, s, g, norm=norms.jerk())
    assert free.success
    np.testing.assert_allclose(free.trajectory, lg.adapt(demo, s, g, norms.jerk()), atol=1e-9)
    scene = lg.Scene()
    scene.add_sphere(0.25, (1.0, -0.3, 0.0))
    checker = lg.CollisionChecker(robot, scene)
    assert any(checker.in_collision(q) for q in lg.adapt(demo, s, g))
    res = lg.adapt_with_obstacles(robot, scene, demo, s, g, obstacle_weight=10.0)
    assert res.success and res.collision_free
    assert not any(checker.in_collision(q) for q in res.trajectory)
    np.testing.assert_array_equal(res.trajectory[[0, -1]], np.vstack([s, g]))
    with pytest.raises(ValueError):
        lg.adapt_with_obstacles(robot, scene, np.zeros((n, 3)), [0] * 3, [1] * 3)
