"""lg.familiarity: learning the observer's C_W (Eq. 5.20) from its goal reports under Eq. 3.18,
and familiarization (§5.3) of a learning observer, over repeated trials."""
import numpy as np
import pytest

import legible as lg
from legible import familiarity as fam

TIMES = np.linspace(0.1, 0.9, 9)


def _perturbed_lines(tasks, seed, n=30):
    rng = np.random.default_rng(seed)
    s = np.linspace(0, 1, n)[:, None]
    for task in tasks:
        bump = np.sin(np.pi * s) * rng.normal(0, 0.3, task.start.size)
        yield task, task.start + s * (task.goals[task.goal_index] - task.start) + bump


def xi_line():
    return lg.straight_line([0, 0], [1, 0.5], 30)


def _data(true_w, n_tasks, seed, rationality=1.0):
    person = fam.SimulatedObserver(true_w, seed=seed, rationality=rationality)
    data = fam.PredictionData(len(true_w))
    d = len(true_w)
    tasks = fam.random_tasks(n_tasks, seed=seed, start=np.zeros(d), low=[0.5] + [-0.6] * (d - 1),
                             high=[1.2] + [0.6] * (d - 1))
    for task, xi in _perturbed_lines(tasks, seed):
        data.add(lg.Observer(task.goals), xi, TIMES, person.report(task.goals, xi, TIMES))
    return data


def test_features_reproduce_the_observers_belief():
    # The logit a_H = log P(H) - w . phi_H of the module doc is Eq. 3.18 as the C++ observer computes it.
    w = np.array([0.4, 2.5])
    task, xi = next(_perturbed_lines(fam.random_tasks(1, seed=5), 5))
    obs = lg.Observer(task.goals, weights=w)
    data = fam.PredictionData(2)
    data.add(obs, xi, TIMES, np.zeros(TIMES.size, dtype=int))
    p = obs.goal_probabilities(xi)
    idx = np.rint(TIMES * (len(xi) - 1)).astype(int)
    for k, phi in enumerate(data.phi):
        a = data.log_prior[k] - phi @ w
        np.testing.assert_allclose(np.exp(a - np.logaddexp.reduce(a)), p[idx[k]], atol=1e-10)


def test_features_reproduce_the_wam_end_effector_belief():
    robot = lg.robots.wam7()
    q0 = np.array([0.0, 0.5, 0.0, 1.5, 0.0, 0.0, 0.0])
    p0 = robot.fk(q0)[:3, 3]
    goals = p0 + np.array([[0.0, 0.3, -0.1], [0.1, -0.05, -0.1], [0.15, -0.2, -0.1]])
    w = np.array([2.0, 5.0, 0.5])
    obs = lg.Observer(goals, weights=w, space="end_effector", robot=robot)
    xi = lg.plan_predictable(robot, q0, goals, 1, n_waypoints=30, space="end_effector").trajectory
    data = fam.PredictionData(3)
    data.add(obs, xi, TIMES, np.ones(TIMES.size, dtype=int))
    p = obs.goal_probabilities(xi)
    for k, i in enumerate(np.rint(TIMES * 29).astype(int)):
        a = data.log_prior[k] - data.phi[k] @ w
        np.testing.assert_allclose(np.exp(a - np.logaddexp.reduce(a)), p[i], atol=1e-9)


@pytest.mark.parametrize("prior_strength", [0.0, 0.5])
@pytest.mark.parametrize("true_w", [[0.5, 2.0], [3.0, 0.2, 1.0]])
def test_log_likelihood_gradient_matches_central_differences(prior_strength, true_w):
    data = _data(true_w, 6, seed=2)
    d = len(true_w)
    rng = np.random.default_rng(0)
    for _ in range(3):
        lw = rng.normal(0, 1, d)
        _, g = fam.prediction_log_likelihood(lw, data, np.ones(d), prior_strength)
        h = 1e-6
        fd = [(fam.prediction_log_likelihood(lw + h * e, data, np.ones(d), prior_strength)[0]
               - fam.prediction_log_likelihood(lw - h * e, data, np.ones(d), prior_strength)[0]) / (2 * h)
              for e in np.eye(d)]
        np.testing.assert_allclose(g, fd, rtol=1e-5, atol=1e-6)


def test_ml_recovers_weight_ratios():
    # 200 trials x 9 reports, true ratio w_y / w_x = 4: the ML log-ratio is within 0.3 (a factor
    # 1.35). Seeded; over seeds 3-8 at 300 trials five estimates fall within 0.13 and one at 0.85
    # (the small weight is the weakly identified one), so the tolerance is not a guarantee per seed.
    true_w = np.array([0.5, 2.0])
    est = fam.estimate_weights(_data(true_w, 200, seed=5), [1.0, 1.0], prior_strength=0.0)
    assert est.success and not est.at_bound
    assert abs(np.log(est.weights[1] / est.weights[0] / 4.0)) < 0.3
    # Rationality 3 multiplies the whole W (module doc): the scale moves, the ratio does not.
    est3 = fam.estimate_weights(_data(true_w, 150, seed=5, rationality=3.0), [1.0, 1.0], prior_strength=0.0)
    assert abs(np.log(est3.weights[1] / est3.weights[0] / 4.0)) < 0.4
    assert np.prod(est3.weights) > 4 * np.prod(est.weights)


def test_fixed_scale_keeps_geometric_mean():
    est = fam.estimate_weights(_data([0.5, 2.0], 20, seed=4), [2.0, 2.0], prior_strength=0.1, fix_scale=True)
    np.testing.assert_allclose(np.exp(np.mean(np.log(est.weights))), 2.0, rtol=1e-9)


def test_adapting_robot_does_not_lose_legibility_over_trials():
    robot = lg.PointRobot(2)
    tasks, ev = fam.random_tasks(6, seed=1), fam.random_tasks(3, seed=100)
    first, last = [], []
    for seed in range(2):
        out = fam.simulate("adapt", robot, tasks, ev, [0.3, 3.0], [1.0, 1.0], seed=seed)
        first.append(out["legibility"][0])
        last.append(np.mean(out["legibility"][-3:]))
        assert len(out["legibility"]) == 6 and all(0 < v < 1 for v in out["legibility"])
        assert out["robot_weights"][0] == [1.0, 1.0] and out["robot_weights"][-1] != [1.0, 1.0]
    assert np.mean(last) >= np.mean(first) - 1e-3


def test_familiarizing_observer_moves_and_robot_keeps_its_c():
    robot = lg.PointRobot(2)
    out = fam.simulate("familiarize", robot, fam.random_tasks(4, seed=1), fam.random_tasks(2, seed=100),
                       [0.3, 3.0], [1.0, 1.0], seed=0)
    assert all(w == [1.0, 1.0] for w in out["robot_weights"])
    assert out["observer_weights"][-1] != out["observer_weights"][0]
    np.testing.assert_allclose(np.prod(out["observer_weights"][-1]), 0.9, rtol=1e-6)  # ratios only
    # The robot-model rule moves the person's ratios toward the robot's equal weights.
    toc = fam.simulate("familiarize_c", robot, fam.random_tasks(4, seed=1), fam.random_tasks(2, seed=100),
                       [0.3, 3.0], [1.0, 1.0], seed=0)
    ratios = [abs(np.log(w[1] / w[0])) for w in toc["observer_weights"]]
    assert ratios[-1] < 0.75 * ratios[0]
    with pytest.raises(lg.InvalidArgumentError, match="robot_weights"):
        fam.LearningObserver([1, 1], labels="robot_model").familiarize([[1, 0], [1, 1]], xi_line(), 0, TIMES)
    with pytest.raises(lg.InvalidArgumentError, match="labels"):
        fam.LearningObserver([1, 1], labels="teacher")
    both = fam.simulate("both", robot, fam.random_tasks(3, seed=1), fam.random_tasks(2, seed=100),
                        [0.3, 3.0], [1.0, 1.0], seed=0)
    assert both["robot_weights"][-1] != [1.0, 1.0] and both["observer_weights"][-1] != [0.3, 3.0]


def test_bad_input():
    data = fam.PredictionData(2)
    obs = lg.Observer([[1.0, 0.0], [1.0, 1.0]])
    xi = lg.straight_line([0, 0], [1, 0], 20)
    with pytest.raises(lg.InvalidArgumentError, match="no reports"):
        fam.estimate_weights(data, [1, 1])
    with pytest.raises(lg.InvalidArgumentError, match="times"):
        data.add(obs, xi, [0.0, 0.5], [0, 1])
    with pytest.raises(lg.InvalidArgumentError, match="reports"):
        data.add(obs, xi, [0.5], [2])
    with pytest.raises(lg.InvalidArgumentError, match="dimensions"):
        fam.PredictionData(3).add(obs, xi, [0.5], [0])
    data.add(obs, xi, [0.5], [0])
    with pytest.raises(lg.InvalidArgumentError, match="initial"):
        fam.estimate_weights(data, [1, -1])
    with pytest.raises(lg.InvalidArgumentError, match="prior_strength"):
        fam.estimate_weights(data, [1, 1], prior_strength=-1)
    with pytest.raises(TypeError):
        fam.estimate_weights([], [1, 1])
    with pytest.raises(lg.InvalidArgumentError, match="strategy"):
        fam.simulate("teach", lg.PointRobot(2), fam.random_tasks(1), fam.random_tasks(1), [1, 1], [1, 1])
    with pytest.raises(lg.InvalidArgumentError, match="trust_ratio"):
        fam.simulate("fixed", lg.PointRobot(2), fam.random_tasks(1), fam.random_tasks(1), [1, 1], [1, 1], trust_ratio=0.5)
    with pytest.raises(lg.InvalidArgumentError, match="rationality"):
        fam.SimulatedObserver([1, 1], rationality=0)
    occluded = lg.Observer([[1.0, 0.0], [1.0, 1.0]], occluders=[([0.3, -1.0], [0.6, 1.0])])
    with pytest.raises(lg.InvalidArgumentError, match="occluder"):
        data.add(occluded, xi, [0.5], [0])
