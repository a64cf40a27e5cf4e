"""Learning the adaptation norm (thesis §5.2.3-5.2.4, Eqs. 5.16-5.19)."""

import numpy as np
import pytest

import legible as lg
from legible import norms


def random_norm(n, rng, free_translations=True):
    base = norms.velocity(free_translations).matrix(n)
    b = rng.normal(size=(base.shape[0], base.shape[0])) / np.sqrt(base.shape[0])
    m = base / n + b @ b.T + 1e-2 * np.eye(base.shape[0])
    return norms.custom(m, free_translations=free_translations)


def demo_trajectory(n, dof=2):
    t = np.linspace(0.0, 1.0, n)[:, None]
    return np.hstack([t * (j + 1) + 0.4 * np.sin((j + 1) * np.pi * t) for j in range(dof)])


def waypoint_error(learned, true, demo, rng, tests=100):
    errs = []
    for _ in range(tests):
        s, g = rng.normal(size=demo.shape[1]), rng.normal(size=demo.shape[1])
        errs.append(np.linalg.norm(lg.adapt(demo, s, g, learned) - lg.adapt(demo, s, g, true),
                                   axis=1).mean())
    return float(np.mean(errs))


@pytest.mark.parametrize("free_translations,count", [(True, 2), (False, 3)])
def test_ideal_demos_recover_the_norm(free_translations, count):
    rng = np.random.default_rng(3)
    n = 15
    demo = demo_trajectory(n)
    for _ in range(5):
        true = random_norm(n, rng, free_translations)
        demos = [lg.adapt(demo, rng.normal(size=2), rng.normal(size=2), true) for _ in range(count)]
        learned = lg.learn_norm(demos, free_translations=free_translations)
        assert waypoint_error(learned, true, demo, rng) < 1e-5  # data scale ~1
        assert lg.norm_error(learned, true) < 1e-4
        # The default norm does not explain the data: the test is not vacuous.
        assert waypoint_error(norms.velocity(free_translations), true, demo, rng) > 1e-2


def test_joint_coupled_norm_is_learned():
    rng = np.random.default_rng(4)
    n, dof = 8, 2
    size = (n - 1) * dof
    b = rng.normal(size=(size, size)) / np.sqrt(size)
    true = norms.custom(b @ b.T + 0.1 * np.eye(size), free_translations=True, dof=dof)
    demo = demo_trajectory(n, dof)
    demos = [lg.adapt(demo, rng.normal(size=dof), rng.normal(size=dof), true) for _ in range(6)]
    learned = lg.learn_norm(demos, free_translations=True, joint_coupling=True,
                            max_iterations=2000)
    before = waypoint_error(norms.velocity(True), true, demo, rng)
    assert waypoint_error(learned, true, demo, rng) < 1e-3 * before
    assert learned.dof == dof


def test_noisy_demos_learn_better_than_the_noise():
    rng = np.random.default_rng(5)
    n = 20
    demo = demo_trajectory(n)
    true = random_norm(n, rng)
    profile = np.sin(np.pi * np.linspace(0, 1, n))[:, None]  # more noise mid-trajectory
    demos, noise = [], []
    for _ in range(16):
        ideal = lg.adapt(demo, rng.normal(size=2), rng.normal(size=2), true)
        eps = 0.05 * profile * rng.normal(size=ideal.shape)
        demos.append(ideal + eps)
        noise.append(np.linalg.norm(eps, axis=1).mean())
    learned = lg.learn_norm(demos)
    assert waypoint_error(learned, true, demo, rng) < np.mean(noise)


def test_learned_norm_works_in_a_dmp_and_bad_input():
    rng = np.random.default_rng(6)
    n = 12
    demo = demo_trajectory(n)
    true = random_norm(n, rng)
    demos = [lg.adapt(demo, rng.normal(size=2), rng.normal(size=2), true) for _ in range(2)]
    learned = lg.learn_norm(demos)
    assert learned.objective_history[-1] <= 1e-10 * learned.objective_history[0]
    assert "LearnedNorm" in repr(learned)
    lg.DMP(norm=learned).fit(demo).rollout([0, 0], [1, 1])
    with pytest.raises(ValueError, match="at least 2"):
        lg.learn_norm([demo])
    with pytest.raises(ValueError, match="shape"):
        lg.learn_norm([demo, demo[:-1]])
    with pytest.raises(ValueError, match="NaN"):
        bad = demo.copy()
        bad[3, 0] = np.inf
        lg.learn_norm([demo, bad])
