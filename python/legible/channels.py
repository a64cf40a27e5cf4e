"""Choosing and combining channels: motion, pointing, words (thesis Ch. 9 open problem;
docs/open_problems/channels.md).

Joint observer. Given the goal G the three signals are independent, so their likelihoods
multiply (add in log space) with the prior counted once:

    log P(G | snippet, gesture, utterance) = log P_motion(G | xi_{S->xi(t)})     (Eq. 3.18, prior included)
                                           + log P_point(G | P)                   (Eq. 8.8, uniform prior)
                                           + log P_word(G | Lambda)               (§8.5 listener, uniform prior)
                                           - logsumexp over G of the same sum.

P_point and P_word are posteriors under a uniform prior, i.e. likelihoods up to a constant, which
the normalisation removes.

Timeline (documented model, :class:`ChannelCosts`): the reach takes ``motion_duration`` seconds and
its waypoint i is seen at offset + i/(N-1) T; an utterance of L words is spoken from t = 0 and its
evidence arrives when it ends, L ``seconds_per_word`` later; a pointing gesture is made *before*
the reach (the arm cannot point and reach at once), takes ``point_duration`` seconds, its evidence
arrives when the pointing pose is held, and delays the reach by as much (offset). The motion of the
gesture itself is not used as evidence (conservative). The joint belief is piecewise constant
between these events, so the time to confidence t_conf(S) (first time P(target) > ``threshold``)
is found exactly among the event times. The robot picks the channel set S (motion is always used:
the robot must reach) minimising

    J(S) = t_conf(S) + sum_{c in S} effort_c      (seconds; effort in seconds-equivalent),

ties to the smaller set. :func:`random_table_scene` and :func:`evaluate_scene` run the experiment
of ``benchmarks/bench_channels.py`` on the WAM: bottles on a table, legible reaching motion (end-
effector observer, trust region), legible pointing (ray model, §8.3) and the legible referring
expression (§8.5).
"""

from dataclasses import dataclass, field

import numpy as np

from . import _core

__all__ = ["ChannelCosts", "CHANNEL_SETS", "joint_log_posterior", "confidence_time", "choose_channels",
           "random_table_scene", "evaluate_scene"]

CHANNEL_SETS = (("motion",), ("motion", "word"), ("motion", "point"), ("motion", "word", "point"))


@dataclass(frozen=True)
class ChannelCosts:
    """Durations (s) and per-channel effort (s-equivalent) of the channel choice."""
    motion_duration: float = 2.0
    seconds_per_word: float = 0.3  # ~200 words per minute
    point_duration: float = 1.5
    effort: dict = field(default_factory=lambda: {"motion": 0.0, "word": 0.4, "point": 0.8})
    threshold: float = 0.8

    def __post_init__(self):
        for name in ("motion_duration", "seconds_per_word", "point_duration"):
            v = getattr(self, name)
            if not np.isfinite(v) or v <= 0:
                raise _core.InvalidArgumentError(f"{name} must be a finite number > 0, got {v}")
        if not 0 < self.threshold < 1:
            raise _core.InvalidArgumentError(f"threshold must be in (0, 1), got {self.threshold}")
        for c in ("motion", "word", "point"):
            e = self.effort.get(c)
            if e is None or not np.isfinite(e) or e < 0:
                raise _core.InvalidArgumentError(f"effort[{c!r}] must be a finite number >= 0, got {e}")


def _log_dist(p, k, name):
    p = np.asarray(p, float).reshape(-1)
    if p.shape != (k,) or not np.all(np.isfinite(p)) or np.any(p < 0) or p.sum() <= 0:
        raise _core.InvalidArgumentError(f"{name} must be {k} finite probabilities >= 0 with a positive sum, got {p.tolist()}")
    with np.errstate(divide="ignore"):
        return np.log(p / p.sum())


def joint_log_posterior(motion_log_p, pointing_p=None, word_p=None):
    """log P(G | evidence) (module doc) for each row of ``motion_log_p`` (N, K) (the motion
    observer's log P(G | snippet)), adding the pointing and word distributions (K,) when given."""
    m = np.atleast_2d(np.asarray(motion_log_p, float))
    k = m.shape[1]
    s = m.copy()
    if pointing_p is not None:
        s = s + _log_dist(pointing_p, k, "pointing_p")
    if word_p is not None:
        s = s + _log_dist(word_p, k, "word_p")
    mx = np.max(s, axis=1, keepdims=True)
    if not np.all(np.isfinite(mx)):
        raise _core.InvalidArgumentError("the channels contradict each other: every goal has probability 0")
    return s - (mx + np.log(np.sum(np.exp(s - mx), axis=1, keepdims=True)))


def confidence_time(channels, motion_log_p, target, pointing_p=None, word_p=None, n_words=0, costs=ChannelCosts()):
    """First time (s) at which the joint P(target) exceeds ``costs.threshold`` when the robot
    uses ``channels`` (a subset of motion/word/point, motion included), on the module's
    timeline; ``inf`` if never. ``n_words``: length of the utterance."""
    channels = tuple(channels)
    if "motion" not in channels or not set(channels) <= {"motion", "word", "point"}:
        raise _core.InvalidArgumentError(f"channels must contain 'motion' and only motion/word/point, got {channels}")
    m = np.atleast_2d(np.asarray(motion_log_p, float))
    n = m.shape[0]
    use_point, use_word = "point" in channels, "word" in channels
    if use_point and pointing_p is None or use_word and word_p is None:
        raise _core.InvalidArgumentError("a pointing or word channel needs its distribution (pointing_p / word_p)")
    offset = costs.point_duration if use_point else 0.0
    t_motion = offset + np.linspace(0.0, costs.motion_duration, n)
    t_word = costs.seconds_per_word * int(n_words) if use_word else np.inf
    t_point = costs.point_duration if use_point else np.inf
    events = np.unique(np.concatenate([[0.0], t_motion, [t_word, t_point]]))
    events = events[np.isfinite(events)]
    for tau in events:
        i = max(int(np.searchsorted(t_motion, tau, side="right")) - 1, 0)
        lp = joint_log_posterior(m[i:i + 1], pointing_p if tau >= t_point else None,
                                 word_p if tau >= t_word else None)[0]
        if np.exp(lp[target]) > costs.threshold:
            return float(tau)
    return float("inf")


def choose_channels(motion_log_p, target, pointing_p=None, word_p=None, n_words=0, costs=ChannelCosts()):
    """The channel set of ``CHANNEL_SETS`` (those whose evidence is given) minimising
    J = t_conf + effort (module doc). Returns ``(best, table)`` with ``table`` a dict
    set -> (t_conf, J)."""
    table = {}
    for s in CHANNEL_SETS:
        if "point" in s and pointing_p is None or "word" in s and word_p is None:
            continue
        t = confidence_time(s, motion_log_p, target, pointing_p, word_p, n_words, costs)
        table[s] = (t, t + sum(costs.effort[c] for c in s))
    best = min(table, key=lambda s: (table[s][1], len(s)))
    return best, table


COLOURS = ("red", "blue", "green")
CATEGORIES = ("bottle", "cup")


def random_table_scene(rng, separation, n_objects=3):
    """Bottle positions (n, 2) on the WAM's table with the target (index 0) and its nearest
    distractor ``separation`` metres apart, the others at least 0.15 m from both, and random
    categories/colours. Returns ``(positions, attributes)``."""
    if not 0.05 <= separation <= 0.6:
        raise _core.InvalidArgumentError(f"separation must be in [0.05, 0.6] m, got {separation}")
    for _ in range(1000):
        c = np.array([rng.uniform(0.6, 0.85), rng.uniform(-0.3, 0.3)])
        a = rng.uniform(0, 2 * np.pi)
        d = c + separation * np.array([np.cos(a), np.sin(a)])
        if not (0.55 <= d[0] <= 0.95 and -0.45 <= d[1] <= 0.45):
            continue
        pos = [c, d]
        for _ in range(200):
            if len(pos) == n_objects:
                break
            p = np.array([rng.uniform(0.55, 0.95), rng.uniform(-0.45, 0.45)])
            if min(np.linalg.norm(p - q) for q in pos) >= max(0.15, separation):
                pos.append(p)
        if len(pos) == n_objects:
            attrs = [dict(category=str(rng.choice(CATEGORIES)), colour=str(rng.choice(COLOURS)))
                     for _ in range(n_objects)]
            return np.array(pos), attrs
    raise _core.PlanningError(f"no table layout with separation {separation} m found")


def evaluate_scene(positions, attributes, target=0, costs=ChannelCosts(), n_waypoints=40, trust_ratio=1.3,
                   weights=30.0, robot=None):
    """One scene of the experiment (module doc) on the WAM: returns a dict with the channels'
    distributions, the choice, its table, the time to confidence of motion alone, and the choice
    when no word channel is available (``choice_without_words``). The motion
    observer watches the tip with C_W, W = ``weights`` (m^-2) per axis (Eq. 5.20): the scale of
    C sets how sharply the observer tells goals apart (W = 1 barely separates bottles 0.45 m apart
    from a 0.9 m reach; the benchmark reports W = 10 and 30)."""
    from . import language, pointing, robots
    from .observer import Observer
    from .planning import plan_legible, plan_predictable
    robot = robots.wam7() if robot is None else robot
    scene, names = pointing.table_scene(positions)
    start = pointing.WAM_START
    tips = np.array([[x, y, pointing.TABLE_HEIGHT + pointing.BOTTLE_HEIGHT + 0.12] for x, y in np.asarray(positions)])
    obs = Observer(tips, space="end_effector", robot=robot, weights=[float(weights)] * 3)
    pred = plan_predictable(robot, start, tips, target, scene=scene, n_waypoints=n_waypoints, observer=obs)
    if not pred.success:
        raise _core.PlanningError(f"no predictable reach in this scene: {pred.status}")
    leg = plan_legible(robot, start, tips, target, scene=scene, observer=obs, n_waypoints=n_waypoints,
                       trust_region=trust_ratio * obs.cost(pred.trajectory), initial=pred.trajectory)
    motion = leg if leg.success else pred
    motion_log_p = np.asarray(obs.log_goal_probabilities(motion.trajectory))
    model = pointing.PointingModel(robot, scene, names, start, **pointing.WAM_OPTIONS)
    gesture = pointing.legible_pointing(model, names[target])
    pointing_p = model.probabilities(gesture.q, target) if gesture.success else None
    attrs = {n: a for n, a in zip(names, attributes)}
    said = language.describe(scene, names[target], attributes=attrs)
    word_p = language.listener(language.LanguageScene.from_scene(scene, attrs), said["expression"])
    n_words = said["expression"].length
    best, table = choose_channels(motion_log_p, target, pointing_p, word_p, n_words, costs)
    # Without a shared vocabulary (no word channel): motion alone or with the gesture.
    best_nw, table_nw = choose_channels(motion_log_p, target, pointing_p, None, 0, costs)
    return dict(choice=best, table=table, motion_time=table[("motion",)][0], chosen_time=table[best][0],
                choice_without_words=best_nw, chosen_time_without_words=table_nw[best_nw][0],
                pointing_p=pointing_p, word_p=np.asarray(word_p), utterance=said["text"], n_words=n_words,
                motion_success=bool(leg.success), motion_trajectory=motion.trajectory, motion_log_p=motion_log_p)
