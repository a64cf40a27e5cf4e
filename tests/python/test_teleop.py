"""Assistive teleoperation (thesis §8.4): blending, arbitration, the observer's prediction,
the theorem of §8.4.2 as a property test, and seeded simulated users."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import legible as lg

T = lg.teleop
START = np.array([0.0, -0.5, 0.0, 2.0, 0.0, 0.5, 0.0])
GOALS = np.array([[0.4, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0], [-0.4, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0]])


@pytest.fixture(scope="module")
def wam():
    return lg.robots.wam7()


def test_blend_and_confidence():
    u, p = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    np.testing.assert_allclose(T.blend(u, p, 0.25), [0.75, 0.25])
    assert T.distance_confidence(0.15, 0.3) == pytest.approx(0.5)
    assert T.distance_confidence(1.0, 0.3) == 0.0
    with pytest.raises(ValueError, match="alpha"):
        T.blend(u, p, 1.5)
    with pytest.raises(ValueError, match="max_distance"):
        T.distance_confidence(0.1, 0.0)


def test_arbitration_functions_of_fig_8_22():
    timid, aggressive = T.make_arbitration("timid"), T.make_arbitration("aggressive")
    cs = np.linspace(0, 1, 51)
    at, aa = np.array([timid(c) for c in cs]), np.array([aggressive(c) for c in cs])
    assert np.all(np.diff(at) >= 0) and np.all(np.diff(aa) >= 0)
    assert at.max() == pytest.approx(timid.plateau) and at.max() < 1.0  # never fully in charge
    assert np.all(aa[cs < aggressive.threshold] == 0.0) and aa.max() == 1.0
    # The aggressive mode reaches a higher maximum earlier.
    first_max = cs[np.argmax(aa >= at.max())]
    assert first_max < cs[np.argmax(at >= at.max())]
    custom = T.make_arbitration(lambda c: c ** 2)
    assert custom(0.5) == pytest.approx(0.25)
    assert T.make_arbitration(0.3)(0.9) == pytest.approx(0.3)
    bad = T.make_arbitration(lambda c: 2 * c)
    with pytest.raises(ValueError, match="alpha"):
        bad(0.9)
    with pytest.raises(ValueError, match="arbitration"):
        T.make_arbitration("bold")


@pytest.mark.parametrize("space", ["configuration", "end_effector"])
def test_observer_prediction_agrees_with_the_observer(wam, space):
    rng = np.random.default_rng(0)
    traj = START + np.cumsum(rng.normal(scale=0.05, size=(21, 7)), axis=0)
    traj[0] = START
    goals = GOALS if space == "configuration" else np.array([wam.fk(g)[:3, 3] for g in GOALS])
    obs = lg.Observer(goals, space=space, robot=wam)
    predictor = T.make_predictor(obs, wam, GOALS)
    expected = obs.goal_probabilities(traj)
    for i in range(20):
        np.testing.assert_allclose(predictor.predict(traj[0], traj[i], i / 20), expected[i], atol=1e-12)


def test_amnesic_prediction_and_the_controller_use_it(wam):
    ctrl = T.controller(wam, GOALS, predictor="amnesic", arbitration="aggressive", confidence_distance=0.5)
    ctrl.reset(START)
    report = ctrl.tick(GOALS[1])
    tips = np.array([wam.fk(g)[:3, 3] for g in GOALS])
    closest = int(np.argmin(np.linalg.norm(tips - wam.fk(GOALS[1])[:3, 3], axis=1)))
    assert report["predicted_goal"] == closest == 1
    assert report["probabilities"].tolist() == [0.0, 1.0]


def test_bad_controller_inputs_are_named(wam):
    with pytest.raises(ValueError, match="goal_configurations"):
        T.controller(wam, np.zeros((2, 3)))
    with pytest.raises(ValueError, match="predictor"):
        T.controller(wam, GOALS, predictor="psychic")
    ctrl = T.controller(wam, GOALS)
    with pytest.raises(lg.PlanningError, match="reset"):
        ctrl.tick(START)
    ctrl.reset(START)
    with pytest.raises(ValueError, match="user_input"):
        ctrl.tick(np.zeros(3))
    with pytest.raises(ValueError, match="max_time"):
        T.run_episode(ctrl, lambda r: START, START, 0, max_time=0)


# ---------------------------------------------------------------- the theorem of §8.4.2

def _blended(u, policy, arbitration):
    return T.blend(u, policy(u), arbitration(u))


def _adversarial(policy, arbitration, inputs, tol=1e-9):
    """The theorem's exception: p = -k u with alpha = 1/(k+1) (k >= 0; or p = 0, alpha = 1)."""
    for u in inputs:
        p, a = policy(u), arbitration(u)
        if a < tol:
            return False
        k = (1 - a) / a
        if np.linalg.norm(p + k * u) > tol * (1 + np.linalg.norm(u)):
            return False
    return True


finite = st.floats(-2.0, 2.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(dim=st.integers(1, 7), data=st.data())
def test_the_user_can_always_escape_unless_the_arbitration_is_adversarial(dim, data):
    """Random linear-affine policies p(u) = A u + b and random arbitrations alpha(u) in [0, 1]
    (a sigmoid of a random linear score): some next input among +-e_j moves the robot, or the
    pair is the adversarial exception of the theorem."""
    A = np.array(data.draw(st.lists(finite, min_size=dim * dim, max_size=dim * dim))).reshape(dim, dim)
    b = np.array(data.draw(st.lists(finite, min_size=dim, max_size=dim)))
    w = np.array(data.draw(st.lists(finite, min_size=dim, max_size=dim)))
    c = data.draw(st.floats(-3, 3))
    scale = data.draw(st.sampled_from([1e-3, 1.0, 1e3]))
    policy = lambda u: A @ u + b  # noqa: E731
    arbitration = lambda u: float(0.5 * (1 + np.tanh(0.5 * (w @ u + c))))  # noqa: E731
    inputs = [s * scale * e for e in np.eye(dim) for s in (1.0, -1.0)]
    moves = any(np.linalg.norm(_blended(u, policy, arbitration)) > 1e-12 * scale for u in inputs)
    assert moves or _adversarial(policy, arbitration, inputs)


@settings(max_examples=100, deadline=None)
@given(k=st.floats(0.0, 50.0), dim=st.integers(1, 7), seed=st.integers(0, 2**31 - 1))
def test_the_adversarial_exception_traps_the_user(k, dim, seed):
    """p = -k u and alpha = 1/(k+1): every input leaves the robot where it is."""
    rng = np.random.default_rng(seed)
    for u in rng.normal(size=(20, dim)) * rng.choice([1e-3, 1.0, 1e3]):
        step = T.blend(u, -k * u, 1.0 / (k + 1.0))
        assert np.linalg.norm(step) <= 1e-12 * (1 + k) * np.linalg.norm(u)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), a0=st.floats(0, 1), a1=st.floats(0, 1),
       confidence=st.sampled_from(["distance", "probability"]))
def test_the_controller_never_traps_the_user(wam, seed, a0, a1, confidence):
    """The same theorem on the real controller: from a random configuration with random goals,
    observer prediction and an arbitrary (non-adversarial) arbitration, some axis input moves it."""
    rng = np.random.default_rng(seed)
    lo, hi = wam.joint_limits
    goals = rng.uniform(lo, hi, size=(3, 7))
    q = rng.uniform(lo + 0.1, hi - 0.1)
    ctrl = T.controller(wam, goals, predictor="observer", confidence=confidence,
                        arbitration=lambda c: min(1.0, a0 + a1 * abs(np.sin(9 * c))))
    moved = False
    for j in range(7):
        for s in (1.0, -1.0):
            ctrl.reset(q)
            u = q.copy()
            u[j] += 0.3 * s
            moved = moved or np.abs(ctrl.tick(u)["step"]).max() > 0
    assert moved


# ---------------------------------------------------------------- simulated users

@pytest.mark.parametrize("operator", [T.NoisyDelayedOperator, T.LeadingOperator])
def test_simulated_users_are_deterministic_by_seed(wam, operator):
    skill = T.UserSkill.sample(np.random.default_rng(3))
    assert skill == T.UserSkill.sample(np.random.default_rng(3))

    def inputs(seed):
        user = operator(GOALS[0], skill, seed=seed)
        user.reset(START, 0.01)
        q = START.copy()
        out = []
        for _ in range(60):
            u = user({"q": q})
            q = q + np.clip(u - q, -0.01, 0.01)
            out.append(u)
        return np.array(out)

    np.testing.assert_array_equal(inputs(5), inputs(5))
    assert np.abs(inputs(5) - inputs(6)).max() > 0
    assert np.abs(inputs(5)[-1] - GOALS[0]).max() < np.abs(START - GOALS[0]).max()  # heading for the goal
    with pytest.raises(ValueError, match="speed"):
        T.UserSkill(speed=0.0)


def test_reach_limits_make_hard_goals_slow(wam):
    """Figs. 8.20-8.21: the same operator takes longer for the goal past their comfortable reach."""
    layouts = T.study_layouts()
    skill = T.UserSkill(noise=0.0)
    reach = T._reach_for(wam, layouts, 0.1)
    times = {}
    for name, layout in layouts.items():
        ctrl = T.controller(wam, layout.goal_configurations, predictor=0, arbitration=0.0,
                            goal_positions=layout.goal_positions, max_joint_speed=0.5)
        user = T.NoisyDelayedOperator(layout.goal_configurations[0], skill, reach, seed=0)
        ep = T.run_episode(ctrl, user, layout.start, 0, max_time=40)
        assert ep.reached
        times[name] = ep.time_to_goal
    assert times["hard"] > 1.5 * times["easy"]


def test_assistance_study_is_seeded_and_complete():
    a = T.assistance_study(n_users=2, seed=1, max_time=20)
    b = T.assistance_study(n_users=2, seed=1, max_time=20)
    assert a.cell_means == b.cell_means
    assert len(a.trials) == 2 * 8 and len(a.cell_means) == 8
    assert set(a.effects) == {"difficulty", "correctness", "aggressiveness", "correctness_x_aggressiveness"}
    assert 0.0 <= a.break_even_wrong_rate["overall"] <= 1.0
    # Hard goals take longer whatever the mode (the reach limit), and assistance by a right,
    # aggressive robot is the fastest way to a hard goal.
    assert a.effects["difficulty"]["difference_s"] > 0
    hard = {k[1:]: v for k, v in a.cell_means.items() if k[0] == "hard"}
    assert min(hard, key=hard.get) == ("right", "aggressive")


@pytest.mark.parametrize("goal", [0, 1])
def test_the_observer_prediction_finds_the_users_goal_during_a_reach(wam, goal):
    """Eq. 3.18 run on the user's input: as a simulated operator reaches, the most probable goal
    becomes theirs and the robot's assistance takes them there."""
    layout = T.study_layouts()["easy"]
    ctrl = T.controller(wam, layout.goal_configurations, predictor="observer", arbitration="aggressive",
                        goal_positions=layout.goal_positions, scene=layout.scene, confidence="probability",
                        max_joint_speed=0.5)
    user = T.NoisyDelayedOperator(layout.goal_configurations[goal], T.UserSkill(noise=0.002), seed=0)
    ep = T.run_episode(ctrl, user, layout.start, goal, max_time=20)
    assert ep.reached
    assert np.all(ep.predicted_goal[-20:] == goal)
    assert ep.alpha[-1] > 0.5
