"""The collaboration study of thesis Ch. 7, with simulated people.

**A study with simulated people is not a user study.** It measures what the planners do to
explicit models of a person; the thesis's finding (legible < predictable << functional in
coordination time, §7.4.1) was measured with 18 people and is what we compare against.

The task (§7.3.1): the robot (the WAM) reaches for one of several cups on a table; the person,
across the table, must take another one and starts as soon as they are confident which cup the
robot is going for. The person infers the robot's goal with a model that is NOT the planner's
observer (the planner assumes the quadratic C of Eq. 3.7 in the tip's workspace):

- :class:`DistanceBoltzmannPerson`: P(G | x_{0..t}) proportional to
  P(G) exp(-beta (L(x_{0..t}) + |x_t - G|)) / exp(-beta |x_0 - G|) with L the path length so far
  (which cancels) and beta a rationality in 1/m: the goal the hand made most progress toward.
- :class:`HeadingPerson`: a leaky evidence accumulator on the hand's heading,
  s_G(t) = memory s_G(t - dt) + kappa cos(angle(v_t, G - x_t)), P = softmax(s); it ignores
  distance and reads only where the hand points.

Both commit when the top probability exceeds ``threshold``, start moving ``reaction_time``
later, and switch (a *wrong start*) if they later become confident in another cup; when the
robot stops at its cup the goal is plain to all. Motions (§7.1, §7.3.3), all with the same
duration: ``"functional"`` (RRT-Connect without shortcutting, the thesis's bi-directional
RRT; the least legible of ``k`` seeded runs for the planner's observer, §7.3.3; in this
obstacle-free table scene a shortcut RRT path would be the straight joint-space line, i.e. the
predictable motion), ``"predictable"`` (``lg.plan_predictable``), ``"legible"``
(``lg.plan_legible`` with a trust region ``trust_factor`` times the predictable C).

Measures per trial: ``coordination_time`` (from the robot's start until the person's final,
correct inference), ``task_time`` (until the person's hand reaches their cup), ``wrong_starts``,
``min_distance`` between the person's arm (a moving capsule: forearm segment + radius) and the
robot's body spheres, ``near_miss`` (< ``near_miss_distance``) and ``collision`` (< 0).
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Optional

import numpy as np

from . import _core, log

__all__ = ["CollaborationScene", "make_scene", "MOTION_TYPES", "plan_motion", "PersonModel",
           "DistanceBoltzmannPerson", "HeadingPerson", "sample_people", "simulate_trial", "study",
           "StudyResult", "bootstrap_ci"]

#: The motion types of §7.1.
MOTION_TYPES = ("functional", "predictable", "legible")
_START = np.array([0.0, -0.2, 0.0, 2.2, 0.0, 0.3, 0.0])
_TABLE_TOP = -0.35
_HAND_HEIGHT = 0.15  # the tip's target height above the table top (a pre-grasp over the cup)


@dataclasses.dataclass
class CollaborationScene:
    """One situation: the WAM at ``start``, a table ``scene``, cup targets ``cups`` (K, 3) (the
    tip positions over the cups), the robot's cup ``robot_goal``, and the person across the
    table: hand at rest ``person_rest`` (3,), shoulder ``person_shoulder`` (3,)."""

    robot: object
    scene: object
    start: np.ndarray
    cups: np.ndarray
    robot_goal: int
    person_rest: np.ndarray
    person_shoulder: np.ndarray
    seed: int


@functools.lru_cache(maxsize=1)
def _robot():
    return _core.wam7()


def make_scene(seed: int = 0, n_cups: int = 2) -> CollaborationScene:
    """A seeded ambiguous situation (as the thesis's test order #3: cups far from the robot and
    close together): ``n_cups`` cups at x in [0.65, 0.8] m, spread 0.2-0.32 m apart in y."""
    if int(n_cups) < 2:
        raise _core.InvalidArgumentError(f"n_cups must be >= 2, got {n_cups!r}")
    rng = np.random.default_rng(seed)
    robot = _robot()
    scene = _core.Scene()
    scene.add_box(size=(0.8, 1.4, 0.05), position=(0.75, 0.0, _TABLE_TOP - 0.025), name="table")
    spread = rng.uniform(0.2, 0.32)  # between neighbouring cups
    ys = (np.arange(n_cups) - (n_cups - 1) / 2) * spread + rng.uniform(-0.1, 0.1)
    xs = rng.uniform(0.65, 0.8, size=n_cups)
    cups = np.column_stack([xs, ys, np.full(n_cups, _TABLE_TOP + _HAND_HEIGHT)])
    person_y = rng.uniform(-0.2, 0.2)
    return CollaborationScene(robot, scene, _START.copy(), cups, int(rng.integers(n_cups)),
                              np.array([1.3, person_y, _TABLE_TOP + 0.1]), np.array([1.6, person_y, 0.1]), int(seed))


def _planner_observer(cs, weight):
    return _core.Observer(cs.cups, space="end_effector", robot=cs.robot, weights=[weight] * 3)


def plan_motion(cs: CollaborationScene, motion: str, n_waypoints: int = 60, k_functional: int = 4,
                trust_factor: float = 2.0, planner_weight: float = 10.0, time_limit: float = 0.5, seed: int = 0):
    """The robot's trajectory (n_waypoints, 7) of ``motion`` toward cup ``cs.robot_goal`` and the
    planner's ``Result``. The planner's observer watches the tip with weights ``planner_weight``
    (C_W of Eq. 5.20, in 1/m^2, so that probabilities move over centimetre-scale differences).
    All motions end at the predictable plan's goal configuration. Raises PlanningError if a
    planner fails."""
    from .functional import plan_functional
    from .planning import plan_legible, plan_predictable

    if motion not in MOTION_TYPES:
        raise _core.InvalidArgumentError(f"motion must be one of {MOTION_TYPES}, got {motion!r}")
    obs = _planner_observer(cs, planner_weight)
    pred = plan_predictable(cs.robot, cs.start, cs.cups, cs.robot_goal, scene=cs.scene, space="end_effector",
                            n_waypoints=n_waypoints)
    if not pred.success:
        raise _core.PlanningError(f"scene {cs.seed}: no predictable plan ({pred.status})")
    if motion == "predictable":
        return pred.trajectory, pred
    if motion == "legible":
        res = plan_legible(cs.robot, cs.start, cs.cups, cs.robot_goal, scene=cs.scene, observer=obs,
                           trust_region=trust_factor * obs.cost(pred.trajectory), n_waypoints=n_waypoints)
    else:
        res = plan_functional(cs.robot, cs.scene, cs.start, pred.trajectory[-1], planner="rrt_connect",
                              time_limit=time_limit, seed=seed, n_waypoints=n_waypoints, simplify=False,
                              select_least_legible=int(k_functional), observer=obs, goal_index=cs.robot_goal)
    if not res.success:
        raise _core.PlanningError(f"scene {cs.seed}: {motion} planner failed ({res.status})")
    return np.asarray(res.trajectory), res


# ----------------------------------------------------------------------------- people

@dataclasses.dataclass(frozen=True)
class PersonModel:
    """Base of the simulated collaborators: ``threshold`` (confidence to commit),
    ``reaction_time`` (s from inference to moving), ``hand_speed`` (m/s). Subclasses define
    ``beliefs(tips, dt) -> (T, K)`` for hand positions ``tips`` (T, 3) seen every ``dt`` s."""

    threshold: float = 0.8
    reaction_time: float = 0.3
    hand_speed: float = 0.6

    def __post_init__(self):
        if not 0.5 <= self.threshold < 1:
            raise _core.InvalidArgumentError(f"threshold must be in [0.5, 1), got {self.threshold!r}")
        if not (self.reaction_time >= 0 and self.hand_speed > 0):
            raise _core.InvalidArgumentError("reaction_time must be >= 0 and hand_speed > 0")

    @property
    def name(self) -> str:
        return type(self).__name__

    def beliefs(self, tips, cups, dt):
        raise NotImplementedError


def _softmax_rows(s):
    s = s - s.max(axis=1, keepdims=True)
    e = np.exp(s)
    return e / e.sum(axis=1, keepdims=True)


@dataclasses.dataclass(frozen=True)
class DistanceBoltzmannPerson(PersonModel):
    """P(G | x_{0..t}) proportional to exp(beta (|x_0 - G| - |x_t - G|)), beta in 1/m."""

    beta: float = 10.0

    def beliefs(self, tips, cups, dt):
        d = np.linalg.norm(tips[:, None, :] - cups[None, :, :], axis=2)
        return _softmax_rows(self.beta * (d[0][None, :] - d))


@dataclasses.dataclass(frozen=True)
class HeadingPerson(PersonModel):
    """Leaky accumulation of kappa cos(heading error) per second of motion (``memory`` per
    second); the heading is the hand's velocity over ``window`` s; a hand within ``arrived`` of
    a cup counts as pointing at it."""

    kappa: float = 3.0
    memory: float = 0.5
    window: float = 0.1
    arrived: float = 0.02  # m: a hand this close to a cup points at it

    def beliefs(self, tips, cups, dt):
        lag = max(1, int(round(self.window / dt)))
        keep = self.memory ** dt
        s = np.zeros(len(cups))
        out = np.empty((len(tips), len(cups)))
        for i, x in enumerate(tips):
            v = x - tips[max(0, i - lag)]
            speed = np.linalg.norm(v)
            if speed > 1e-4 * lag:
                to = cups - x
                dist = np.linalg.norm(to, axis=1)
                cos = np.where(dist < self.arrived, 1.0, (to @ v) / (dist * speed + 1e-12))
                s = keep * s + self.kappa * cos * dt
            out[i] = s
        return _softmax_rows(out)


def sample_people(n_per_model: int = 4, seed: int = 0) -> list:
    """Seeded people of both models: thresholds 0.7-0.9, reaction 0.2-0.5 s, hand speed
    0.4-0.8 m/s; Boltzmann beta 6-20 1/m; heading kappa 2-6, memory 0.3-0.8 per s."""
    rng = np.random.default_rng(seed)
    people = []
    for _ in range(int(n_per_model)):
        common = dict(threshold=rng.uniform(0.7, 0.9), reaction_time=rng.uniform(0.2, 0.5),
                      hand_speed=rng.uniform(0.4, 0.8))
        people.append(DistanceBoltzmannPerson(beta=rng.uniform(6, 20), **common))
        common = dict(threshold=rng.uniform(0.7, 0.9), reaction_time=rng.uniform(0.2, 0.5),
                      hand_speed=rng.uniform(0.4, 0.8))
        people.append(HeadingPerson(kappa=rng.uniform(2, 6), memory=rng.uniform(0.3, 0.8), **common))
    return people


# ----------------------------------------------------------------------------- one trial

def _segment_distance(points, a, b):
    """Distance of each of points (M, 3) to the segment a-b."""
    ab = b - a
    t = np.clip(((points - a) @ ab) / max(ab @ ab, 1e-12), 0.0, 1.0)
    return np.linalg.norm(points - (a + t[:, None] * ab), axis=1)


def _other_cup(cs, believed_robot_cup):
    """The person's cup: the one nearest to them among those the robot is (believed) not taking."""
    others = [k for k in range(len(cs.cups)) if k != believed_robot_cup]
    return min(others, key=lambda k: np.linalg.norm(cs.cups[k] - cs.person_rest))


def simulate_trial(cs: CollaborationScene, trajectory, person: PersonModel, duration: float = 4.0,
                   dt: float = 0.02, arm_radius: float = 0.05, forearm: float = 0.3,
                   near_miss_distance: float = 0.05, max_time: float = 15.0) -> dict:
    """Runs one trial of the §7.3.1 task; returns the measures (see the module docs)."""
    xi = np.asarray(trajectory, dtype=float)
    if xi.ndim != 2 or xi.shape[1] != cs.robot.dof or xi.shape[0] < 2:
        raise _core.InvalidArgumentError(f"trajectory must have shape (N >= 2, {cs.robot.dof}), got {xi.shape}")
    times = np.arange(0.0, max_time + 1e-9, dt)
    s = np.clip(times / duration, 0.0, 1.0) * (len(xi) - 1)
    lo = np.minimum(np.floor(s).astype(int), len(xi) - 2)
    frac = (s - lo)[:, None]
    q = (1 - frac) * xi[lo] + frac * xi[lo + 1]
    moving = times <= duration
    tips = np.array([cs.robot.fk(qi)[:3, 3] for qi in q[moving]])
    belief = person.beliefs(tips, cs.cups, dt)
    truth = cs.robot_goal
    # Decisions: commit on confidence, switch on confident disagreement; when the robot stops
    # at its cup the goal is plain (a decision for the truth at t = duration if still needed).
    committed, decisions = None, []
    for i, p in enumerate(belief):
        g = int(np.argmax(p))
        if p[g] >= person.threshold and g != committed:
            committed = g
            decisions.append((times[i], g))
    if committed != truth:
        decisions.append((duration, truth))
    coordination = decisions[-1][0]  # the last decision is the final, correct one
    wrong_starts = sum(1 for _, g in decisions if g != truth)
    # Hand motion: from rest toward the cup chosen by each decision, turning at each new one.
    hand = np.tile(cs.person_rest, (len(times), 1))
    target = None
    plan = [(t + person.reaction_time, _other_cup(cs, g)) for t, g in decisions]
    x = cs.person_rest.copy()
    arrival = float("nan")
    k = 0
    for i, t in enumerate(times):
        while k < len(plan) and t >= plan[k][0]:
            target = cs.cups[plan[k][1]]
            k += 1
        if target is not None:
            d = target - x
            n = np.linalg.norm(d)
            step = person.hand_speed * dt
            x = target.copy() if n <= step else x + d * (step / n)
            if n <= step and k == len(plan) and np.isnan(arrival):
                arrival = t
        hand[i] = x
    end = int(np.searchsorted(times, arrival if np.isfinite(arrival) else max_time)) + 1
    # Arm capsule: the forearm from the hand back toward the shoulder.
    dmin = np.inf
    for i in range(0, min(end, len(times))):
        back = cs.person_shoulder - hand[i]
        elbow = hand[i] + forearm * back / max(np.linalg.norm(back), 1e-9)
        spheres = cs.robot.body_spheres(q[i])
        d = _segment_distance(spheres[:, :3], hand[i], elbow) - spheres[:, 3] - arm_radius
        dmin = min(dmin, float(d.min()))
    return dict(coordination_time=float(coordination), start_time=float(coordination + person.reaction_time),
                task_time=float(arrival), wrong_starts=int(wrong_starts), min_distance=dmin,
                near_miss=bool(dmin < near_miss_distance), collision=bool(dmin < 0.0),
                confident_during_motion=bool(decisions[0][0] < duration))


# ----------------------------------------------------------------------------- the study

def bootstrap_ci(values, n_resamples: int = 2000, level: float = 0.95, seed: int = 0, groups=None):
    """Mean and percentile bootstrap confidence interval. Without ``groups``: scipy.stats.bootstrap
    over the values. With ``groups`` (one label per value, e.g. the scene): a cluster bootstrap
    that resamples whole groups, for values that are not independent within a group."""
    v = np.asarray(values, dtype=float)
    if v.size < 2 or np.all(v == v[0]):
        return float(np.mean(v)), float(np.mean(v)), float(np.mean(v))
    alpha = (1 - level) / 2
    if groups is None:
        from scipy import stats

        res = stats.bootstrap((v,), np.mean, n_resamples=n_resamples, confidence_level=level, method="percentile",
                              random_state=np.random.default_rng(seed))
        return float(np.mean(v)), float(res.confidence_interval.low), float(res.confidence_interval.high)
    labels = np.asarray(groups)
    if labels.shape != v.shape:
        raise _core.InvalidArgumentError(f"groups must have one label per value, got {labels.shape} for {v.shape}")
    keys = np.unique(labels)
    sums = np.array([v[labels == k].sum() for k in keys])
    counts = np.array([np.sum(labels == k) for k in keys])
    pick = np.random.default_rng(seed).integers(len(keys), size=(n_resamples, len(keys)))
    means = sums[pick].sum(axis=1) / counts[pick].sum(axis=1)
    return float(np.mean(v)), float(np.quantile(means, alpha)), float(np.quantile(means, 1 - alpha))


@dataclasses.dataclass
class StudyResult:
    """``trials``: one dict per scene x person x motion; ``summary``: per motion type the mean
    and 95% CI of each measure (a cluster bootstrap over scenes, since the trials of one scene
    share its motions); ``differences``: paired (same scene and person) coordination-time
    differences with CIs and the share of pairs where the first motion is strictly faster;
    ``failures``: scenes a planner failed on."""

    trials: list
    summary: dict
    differences: dict
    failures: list


def study(n_scenes: int = 6, people=None, seed: int = 0, n_cups: int = 2, motions=MOTION_TYPES,
          duration: float = 4.0, progress: Optional[bool] = None, **plan_options) -> StudyResult:
    """The simulated Ch. 7 study over ``n_scenes`` seeded scenes and ``people`` (default
    :func:`sample_people` (4 per model)); ``plan_options`` go to :func:`plan_motion`."""
    people = sample_people(seed=seed) if people is None else list(people)
    trials, failures = [], []
    scenes = range(seed * 1000, seed * 1000 + int(n_scenes))
    for sid in log.progress(scenes, desc="collaboration scenes", unit="scene", progress=progress):
        cs = make_scene(sid, n_cups)
        paths = {}
        try:
            for m in motions:
                paths[m] = plan_motion(cs, m, seed=sid, **plan_options)[0]
        except _core.PlanningError as e:
            failures.append(dict(scene=sid, error=str(e)))
            continue
        for pi, person in enumerate(people):
            for m in motions:
                r = simulate_trial(cs, paths[m], person, duration=duration)
                trials.append(dict(scene=sid, person=pi, model=person.name, motion=m, **r))
    measures = ("coordination_time", "task_time", "wrong_starts", "min_distance", "near_miss", "collision")
    summary = {}
    for m in motions:
        rows = [t for t in trials if t["motion"] == m]
        scenes_of = [t["scene"] for t in rows]
        summary[m] = {k: bootstrap_ci([float(t[k]) for t in rows], seed=seed, groups=scenes_of) for k in measures}
        summary[m]["n"] = len(rows)
    differences = {}
    key = lambda t: (t["scene"], t["person"])  # noqa: E731
    by = {m: {key(t): t["coordination_time"] for t in trials if t["motion"] == m} for m in motions}
    for a, b in (("legible", "predictable"), ("predictable", "functional"), ("legible", "functional")):
        if a in by and b in by:
            pairs = [k for k in by[a] if k in by[b]]
            d = [by[a][k] - by[b][k] for k in pairs]
            differences[f"{a} - {b}"] = bootstrap_ci(d, seed=seed, groups=[k[0] for k in pairs]) + (
                float(np.mean(np.array(d) < 0)) if d else float("nan"),)
    return StudyResult(trials, summary, differences, failures)
