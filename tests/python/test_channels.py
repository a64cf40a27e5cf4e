"""lg.channels: the joint motion + pointing + word observer and the channel choice (thesis Ch. 9)."""
import numpy as np
import pytest

import legible as lg
from legible import channels as ch


def _motion(n=21, k=3, reach=0.9):
    """A synthetic motion belief: uniform until `reach` of the way, then certain of goal 0."""
    p = np.full((n, k), 1.0 / k)
    t = np.linspace(0, 1, n)
    p[t >= reach] = np.eye(k)[0]
    with np.errstate(divide="ignore"):
        return np.log(p)


def test_joint_posterior_multiplies_likelihoods_and_counts_the_prior_once():
    m = np.log(np.array([[0.5, 0.3, 0.2]]))
    lp = ch.joint_log_posterior(m, [0.6, 0.2, 0.2], [0.5, 0.25, 0.25])
    ref = np.array([0.5 * 0.6 * 0.5, 0.3 * 0.2 * 0.25, 0.2 * 0.2 * 0.25])
    np.testing.assert_allclose(np.exp(lp[0]), ref / ref.sum())
    with pytest.raises(lg.InvalidArgumentError, match="pointing_p"):
        ch.joint_log_posterior(m, [0.5, 0.5])
    with pytest.raises(lg.InvalidArgumentError, match="contradict"), np.errstate(divide="ignore"):
        ch.joint_log_posterior(np.log([[1.0, 0.0, 0.0]]), [0.0, 1.0, 0.0])


def test_timeline_and_choice():
    costs = ch.ChannelCosts()
    m = _motion()
    assert ch.confidence_time(("motion",), m, 0, costs=costs) == pytest.approx(0.9 * costs.motion_duration)
    # A clear word of 3 words is heard at 0.9 s; pointing delays the reach by its duration.
    assert ch.confidence_time(("motion", "word"), m, 0, word_p=[0.9, 0.05, 0.05], n_words=3) == pytest.approx(0.9)
    assert ch.confidence_time(("motion", "point"), m, 0, pointing_p=[0.9, 0.05, 0.05]) == pytest.approx(1.5)
    # Two weak cues together pass the threshold where neither does alone.
    weak = [0.6, 0.2, 0.2]
    assert ch.confidence_time(("motion", "word", "point"), m, 0, weak, weak, 2) == pytest.approx(1.5)
    best, table = ch.choose_channels(m, 0, weak, [0.9, 0.05, 0.05], 3, costs)
    assert best == ("motion", "word") and table[best] == (pytest.approx(0.9), pytest.approx(1.3))
    # Motion that is confident early needs nothing else.
    best, _ = ch.choose_channels(_motion(reach=0.2), 0, weak, [0.9, 0.05, 0.05], 3, costs)
    assert best == ("motion",)
    with pytest.raises(lg.InvalidArgumentError, match="motion"):
        ch.confidence_time(("word",), m, 0, word_p=weak)
    with pytest.raises(lg.InvalidArgumentError, match="threshold"):
        ch.ChannelCosts(threshold=1.5)


def test_wam_scene_far_objects_motion_alone_close_objects_another_channel():
    rng = np.random.default_rng(3)
    far = ch.evaluate_scene(*ch.random_table_scene(rng, 0.45))
    close = ch.evaluate_scene(*ch.random_table_scene(rng, 0.08))
    assert far["motion_time"] < close["motion_time"]
    for r in (far, close):
        assert r["chosen_time"] <= r["motion_time"]
        assert np.isclose(r["word_p"].sum(), 1.0)
    assert far["choice"] == ("motion",)
    assert close["choice"] != ("motion",) and close["chosen_time"] < close["motion_time"]
