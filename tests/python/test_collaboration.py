"""The simulated collaboration study of Ch. 7: person models, one trial's measures, the study."""

import numpy as np
import pytest

import legible as lg

C = lg.collaboration


def _line(a, b, n=50):
    return a + np.linspace(0, 1, n)[:, None] * (b - a)


@pytest.mark.parametrize("person", [C.DistanceBoltzmannPerson(beta=10.0), C.HeadingPerson(kappa=3.0)])
def test_person_models_read_a_reach_toward_a_cup(person):
    cups = np.array([[0.7, 0.15, 0.0], [0.7, -0.15, 0.0]])
    tips = _line(np.array([0.3, 0.0, 0.3]), cups[0])
    p = person.beliefs(tips, cups, 0.08)  # a 4 s reach
    assert p.shape == (50, 2)
    np.testing.assert_allclose(p.sum(axis=1), 1.0)
    assert p[0, 0] == pytest.approx(0.5)
    assert p[-1, 0] > 0.8 and np.all(np.diff(p[:, 0]) >= -1e-12)


def test_people_are_seeded_and_validated():
    assert C.sample_people(2, seed=3) == C.sample_people(2, seed=3)
    assert C.sample_people(2, seed=3) != C.sample_people(2, seed=4)
    with pytest.raises(ValueError, match="threshold"):
        C.DistanceBoltzmannPerson(threshold=0.3)


@pytest.fixture(scope="module")
def scene_and_configs():
    cs = C.make_scene(0)
    qs = [lg.goal_configuration(cs.robot, c, "end_effector", cs.start) for c in cs.cups]
    return cs, qs


def test_a_feint_toward_the_other_cup_makes_a_wrong_start(scene_and_configs):
    cs, qs = scene_and_configs
    truth, other = cs.robot_goal, 1 - cs.robot_goal
    person = C.DistanceBoltzmannPerson(beta=20.0, threshold=0.7, reaction_time=0.2)
    direct = C.simulate_trial(cs, _line(cs.start, qs[truth]), person)
    feint = C.simulate_trial(cs, np.vstack([_line(cs.start, qs[other], 30), _line(qs[other], qs[truth], 30)]), person)
    assert direct["wrong_starts"] == 0
    assert feint["wrong_starts"] >= 1
    assert feint["coordination_time"] > direct["coordination_time"]
    assert direct["task_time"] > direct["coordination_time"]
    assert direct["min_distance"] < np.inf
    with pytest.raises(ValueError, match="trajectory"):
        C.simulate_trial(cs, np.zeros((5, 3)), person)


def test_the_study_runs_and_is_deterministic():
    people = C.sample_people(1, seed=0)
    a = C.study(n_scenes=1, people=people, seed=0, k_functional=2)
    b = C.study(n_scenes=1, people=people, seed=0, k_functional=2)
    assert [t["coordination_time"] for t in a.trials] == [t["coordination_time"] for t in b.trials]
    assert set(a.summary) == set(C.MOTION_TYPES)
    mean, lo, hi = a.summary["legible"]["coordination_time"]
    assert lo <= mean <= hi
    assert len(a.trials) == len(people) * 3


def test_cluster_bootstrap_is_wider_for_clustered_values():
    rng = np.random.default_rng(0)
    cluster_means = rng.normal(size=10)
    values = np.repeat(cluster_means, 20) + 0.01 * rng.normal(size=200)
    groups = np.repeat(np.arange(10), 20)
    m, lo, hi = C.bootstrap_ci(values)
    mc, loc, hic = C.bootstrap_ci(values, groups=groups)
    assert m == pytest.approx(mc) and lo <= m <= hi and loc <= mc <= hic
    assert hic - loc > 2 * (hi - lo)
    with pytest.raises(ValueError, match="groups"):
        C.bootstrap_ci(values, groups=groups[:5])
