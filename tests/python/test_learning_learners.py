"""Learners of thesis §4.3.2 on synthetic experience whose best goal is a known function of the
features; IOC's subgradient (Eqs. 4.23-4.24) against finite differences of Eq. 4.22."""

import numpy as np
import pytest

import legible as lg
from legible import learning as L

TRUE_W = np.array([0.0, 2.0, 0.0, -0.25, -3.0, 4.0])  # goal cost, radius, elbow room, target hits


def _raw_features(rng, k):
    f = np.empty((k, 6))
    f[:, 0] = rng.uniform(0.5, 3.0, k)
    f[:, 1] = rng.exponential(0.3, k)
    f[:, 2] = rng.exponential(1.0, k)
    f[:, 3] = rng.integers(0, 9, k)
    f[:, 4] = rng.uniform(0.0, 0.3, k)
    f[:, 5] = rng.integers(0, 11, k) / 10.0
    return f


def synthetic(n, k=8, seed=0, outliers=0.0):
    """Situations with cost = 5 + TRUE_W . f (a known function of the features); a fraction
    ``outliers`` of the goals (never a situation's best) gets a huge extra cost."""
    rng = np.random.default_rng(seed)
    out = []
    for s in range(n):
        f = _raw_features(rng, k)
        c = 5.0 + f @ TRUE_W
        if outliers:
            hit = rng.uniform(size=k) < outliers
            hit[np.argmin(c)] = False
            c = c + hit * rng.uniform(50.0, 500.0, k)
        goals = rng.normal(size=(k, 3))
        out.append(L.Situation(features=f, costs=c, goals=goals, descriptor=f.mean(axis=0), name=f"s{s}"))
    return out


def mean_loss(learner, situations):
    return np.mean([L.expected_percent_loss(s.costs, learner.choice_probabilities(s.features, s.goals, s.descriptor))
                    for s in situations])


LEARNERS = [("svm", False), ("svm", True), ("ioc", False), ("ioc", True), ("linear", False), ("linear", True),
            ("gp", False), ("gp", True), ("mlp", False), ("mlp", True)]


@pytest.fixture(scope="module")
def data():
    return synthetic(60, seed=1), synthetic(30, seed=2)


@pytest.mark.parametrize("name,efficient", LEARNERS)
def test_every_learner_recovers_a_known_best_goal(data, name, efficient):
    train, test = data
    learner = L.make_learner(name, data_efficient=efficient).fit(train)
    random = mean_loss(L.RandomGoal().fit(train), test)
    loss = mean_loss(learner, test)
    assert random > 30.0
    # The classifier picks uniformly among its predicted-optimal goals, so it is looser.
    assert loss < (0.25 * random if name == "svm" else 3.0), (name, efficient, loss, random)


def test_arg_min_learners_pick_the_exact_best_goal(data):
    train, test = data
    for name in ("ioc", "linear"):
        learner = L.make_learner(name).fit(train)
        hits = np.mean([learner.choose(s.features) == int(np.argmin(s.costs)) for s in test])
        assert hits >= 0.9, (name, hits)


@pytest.mark.parametrize("model", ["linear", "gp"])
def test_truncated_costs_beat_vanilla_regression_with_heavy_outliers(model):
    train, test = synthetic(50, seed=3, outliers=0.3), synthetic(40, seed=4, outliers=0.3)
    vanilla = mean_loss(L.CostRegressor(model).fit(train), test)
    efficient_learner = L.CostRegressor(model, data_efficient=True).fit(train)
    efficient = mean_loss(efficient_learner, test)
    assert efficient_learner.threshold_ < max(c for s in train for c in s.costs)
    assert efficient < 0.5 * vanilla, (model, efficient, vanilla)


def test_data_efficient_classifier_beats_vanilla_with_outliers():
    train, test = synthetic(50, seed=5, outliers=0.3), synthetic(40, seed=6, outliers=0.3)
    vanilla = mean_loss(L.GoalClassifier().fit(train), test)
    efficient = mean_loss(L.GoalClassifier(data_efficient=True).fit(train), test)
    assert efficient <= vanilla, (efficient, vanilla)


def test_nearest_neighbour_reuses_the_best_goal_of_the_closest_situation():
    train = synthetic(5, seed=7)
    nn = L.NearestNeighborSituation().fit(train)
    s = train[3]
    assert nn.choose(s.features, s.goals, s.descriptor) == int(np.argmin(s.costs))


def _padded_problem(seed):
    rng = np.random.default_rng(seed)
    sizes = [5, 3, 7, 4]
    F = np.zeros((4, 7, 5))
    mask = np.zeros((4, 7), dtype=bool)
    for i, k in enumerate(sizes):
        F[i, :k] = rng.normal(size=(k, 5))
        mask[i, :k] = True
    margin = np.where(mask, rng.uniform(0.0, 2.0, (4, 7)), 0.0)
    expert = np.array([1, 0, 6, 2])
    margin[np.arange(4), expert] = 0.0
    return F, margin, expert, mask


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ioc_subgradient_matches_central_differences_of_eq_4_22(seed):
    F, margin, expert, mask = _padded_problem(seed)
    w = np.random.default_rng(seed + 10).normal(size=5)
    g = L.ioc_subgradient(w, F, margin, expert, mask, 0.3)
    h = 1e-6
    fd = np.array([(L.ioc_objective(w + h * e, F, margin, expert, mask, 0.3)
                    - L.ioc_objective(w - h * e, F, margin, expert, mask, 0.3)) / (2 * h) for e in np.eye(5)])
    np.testing.assert_allclose(g, fd, rtol=1e-5, atol=1e-7)


def test_ioc_objective_is_zero_margin_hinge_at_w_zero():
    F, margin, expert, mask = _padded_problem(0)
    # At w = 0 each term is max_i l_i (the largest margin in the situation), Eq. 4.22.
    expected = sum(margin[s][mask[s]].max() for s in range(4))
    assert L.ioc_objective(np.zeros(5), F, margin, expert, mask, 1.0) == pytest.approx(expected)


def test_bad_experience_gets_typed_errors():
    f = np.ones((3, 6))
    with pytest.raises(lg.InvalidArgumentError, match="costs must be finite"):
        L.Situation(features=f, costs=[1.0, np.nan, 2.0])
    with pytest.raises(lg.InvalidArgumentError, match="one entry per goal"):
        L.Situation(features=f, costs=[1.0, 2.0])
    with pytest.raises(lg.InvalidArgumentError, match=r"\(n_goals, 6\)"):
        L.Situation(features=np.ones((3, 5)), costs=[1.0, 2.0, 3.0])
    with pytest.raises(lg.InvalidArgumentError, match="non-empty"):
        L.Situation(features=np.ones((0, 6)), costs=[])
    with pytest.raises(lg.InvalidArgumentError, match="situations must not be empty"):
        L.MaxMarginIOC().fit([])
    learner = L.CostRegressor("linear").fit(synthetic(4))
    with pytest.raises(lg.InvalidArgumentError, match=r"\(n_goals, 6\)"):
        learner.choose(np.ones((4, 7)))
    with pytest.raises(lg.InvalidArgumentError, match="non-empty"):
        learner.choose(np.ones((0, 6)))
    with pytest.raises(lg.InvalidArgumentError, match="unknown learner"):
        L.make_learner("svr")
    with pytest.raises(RuntimeError, match="not fitted"):
        L.MaxMarginIOC().choose(np.ones((3, 6)))
