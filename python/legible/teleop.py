"""Assistive teleoperation by policy blending (thesis §8.4), and simulated operators.

The robot predicts the user's goal from their ongoing input, computes its own policy toward
that goal, and moves by the blend ``(1 - alpha) U + alpha P`` with ``alpha = arbitration(c)``
for a confidence ``c`` in its prediction. The per-tick work runs in C++
(``TeleopController``); this module adds the friendly constructors, episodes driven by a
simulated user, and the §8.4.3 study.

- Prediction (``predictor=``): ``"observer"`` runs the legibility formalism's goal inference
  (Eq. 3.18, a :class:`legible.Observer`, end-effector space by default) on the user's input
  trajectory; ``"amnesic"`` picks the goal closest to the tip in workspace distance (the
  baseline of §8.4.3); an integer is a goal the robot is told (the study's "right" conditions).
- Robot policy: the next step of the predictable trajectory to the predicted goal from the
  current configuration. We use the thesis's study policy, the path of minimum length in
  configuration space, i.e. the straight line to the goal configuration, stepped at the speed
  limit.
- Confidence (``confidence=``): ``"distance"``, c = max(0, 1 - d / D) with d the tip's distance to
  the predicted goal (§8.4.2); ``"probability"``, c = P(predicted goal).
- Arbitration (``arbitration=``): ``"timid"`` (plateau), ``"aggressive"`` (threshold), Fig. 8.22;
  a number (constant alpha), an ``Arbitration``, or any Python callable ``c -> alpha``.
- User input: a target configuration per tick (the skeleton-tracking interface of §8.4.3).
  Each blended step is clipped to the joint limits and collision-checked against ``scene``.

Simulated users are explicit, seeded, swappable model classes (:class:`NoisyDelayedOperator`,
which aims its input at its goal, and :class:`LeadingOperator`, which commands relative to the
robot it sees; both with a :class:`UserSkill` and a :class:`ReachLimit`). **A study with simulated users is not a user
study**: it shows what the algorithm does to a model of a person, never what people prefer.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Callable

import numpy as np

from . import _core, log

__all__ = [
    "TeleopController", "TeleopOptions", "GoalPredictor", "ObserverGoalPredictor",
    "AmnesicGoalPredictor", "KnownGoalPredictor", "Arbitration", "TimidArbitration",
    "AggressiveArbitration", "ConstantArbitration", "FunctionArbitration", "blend",
    "distance_confidence", "make_arbitration", "make_predictor", "controller", "Episode",
    "run_episode", "SimulatedUser", "UserSkill", "ReachLimit", "NoisyDelayedOperator", "LeadingOperator",
    "StudyLayout", "study_layouts", "assistance_study", "StudyResult",
]

TeleopController = _core.TeleopController
TeleopOptions = _core.TeleopOptions
GoalPredictor = _core.GoalPredictor
ObserverGoalPredictor = _core.ObserverGoalPredictor
AmnesicGoalPredictor = _core.AmnesicGoalPredictor
KnownGoalPredictor = _core.KnownGoalPredictor
Arbitration = _core.Arbitration
TimidArbitration = _core.TimidArbitration
AggressiveArbitration = _core.AggressiveArbitration
ConstantArbitration = _core.ConstantArbitration
FunctionArbitration = _core.FunctionArbitration
blend = _core._teleop_blend
distance_confidence = _core._teleop_distance_confidence


def make_arbitration(spec) -> Arbitration:
    """An ``Arbitration`` from ``"timid"``, ``"aggressive"``, a number in [0, 1] (constant), an
    ``Arbitration`` or a Python callable ``c -> alpha`` (checked to return values in [0, 1])."""
    if isinstance(spec, Arbitration):
        return spec
    if isinstance(spec, str):
        if spec == "timid":
            return TimidArbitration()
        if spec == "aggressive":
            return AggressiveArbitration()
        raise _core.InvalidArgumentError(f"arbitration must be 'timid', 'aggressive', a number or a callable, got {spec!r}")
    if isinstance(spec, (int, float, np.floating)) and not isinstance(spec, bool):
        return ConstantArbitration(float(spec))
    if callable(spec):
        return FunctionArbitration(lambda c: float(spec(c)), getattr(spec, "__name__", "custom"))
    raise _core.InvalidArgumentError(f"arbitration must be 'timid', 'aggressive', a number or a callable, got {spec!r}")


def _tip_positions(robot, configurations):
    """Tip positions of (n_goals, dof) goal configurations (the shape is checked here because
    FK runs before the controller sees them)."""
    configurations = np.asarray(configurations, dtype=float)
    if configurations.ndim != 2 or configurations.shape[0] < 1 or configurations.shape[1] != robot.dof:
        raise _core.InvalidArgumentError(
            f"goal_configurations must have shape (n_goals >= 1, {robot.dof}), got {configurations.shape}")
    return np.array([robot.fk(q)[:3, 3] for q in configurations])


def make_predictor(spec, robot, goal_configurations, goal_positions=None, space="end_effector") -> GoalPredictor:
    """A ``GoalPredictor`` from ``"observer"`` (Eq. 3.18 of a ``legible.Observer`` over the goals
    in ``space``: ``"end_effector"`` watches the tip and uses ``goal_positions``,
    ``"configuration"`` uses the goal configurations), ``"amnesic"``, an int (known goal), a
    ``legible.Observer`` or a ``GoalPredictor``."""
    goal_configurations = np.asarray(goal_configurations, dtype=float)
    if goal_positions is None:
        goal_positions = _tip_positions(robot, goal_configurations)
    if isinstance(spec, GoalPredictor):
        return spec
    if isinstance(spec, _core.Observer):
        return ObserverGoalPredictor(spec)
    if isinstance(spec, (int, np.integer)) and not isinstance(spec, bool):
        return KnownGoalPredictor(goal_configurations.shape[0], int(spec), robot.dof)
    if spec == "amnesic":
        return AmnesicGoalPredictor(robot, goal_positions)
    if spec == "observer":
        goals = goal_configurations if space == "configuration" else goal_positions
        return ObserverGoalPredictor(_core.Observer(goals, space=space, robot=robot))
    raise _core.InvalidArgumentError(
        f"predictor must be 'observer', 'amnesic', a goal index, an Observer or a GoalPredictor, got {spec!r}")


def controller(robot, goal_configurations, *, predictor="observer", arbitration="timid", scene=None,
               goal_positions=None, space="end_effector", rate_hz=100.0, max_joint_speed=1.0,
               confidence="distance", confidence_distance=0.3, horizon=4.0,
               collision_resolution=0.01) -> TeleopController:
    """A ``TeleopController`` for ``robot`` assisting toward one of ``goal_configurations``
    (n_goals, dof); see the module docs for ``predictor``, ``arbitration`` and ``confidence``.
    ``goal_positions`` (n_goals, 3) default to the tip at each goal configuration."""
    goal_configurations = np.ascontiguousarray(goal_configurations, dtype=float)
    if goal_positions is None:
        goal_positions = _tip_positions(robot, goal_configurations)
    options = TeleopOptions()
    options.rate_hz = float(rate_hz)
    options.max_joint_speed = float(max_joint_speed)
    options.confidence = confidence
    options.confidence_distance = float(confidence_distance)
    options.horizon = float(horizon)
    options.collision_resolution = float(collision_resolution)
    return TeleopController(robot, scene, goal_configurations,
                            make_predictor(predictor, robot, goal_configurations, goal_positions, space),
                            make_arbitration(arbitration), options, goal_positions)


@dataclasses.dataclass
class Episode:
    """One teleoperation run: ``time_to_goal`` (s, NaN when the goal was not reached in time),
    per tick ``q`` (ticks + 1, dof), ``inputs`` (ticks, dof), ``alpha``, ``confidence``,
    ``predicted_goal``, ``blocked``, the tip path ``tip`` (ticks + 1, 3) and ``compute_us``."""

    time_to_goal: float
    reached: bool
    q: np.ndarray
    inputs: np.ndarray
    alpha: np.ndarray
    confidence: np.ndarray
    predicted_goal: np.ndarray
    blocked: np.ndarray
    tip: np.ndarray
    compute_us: np.ndarray


def run_episode(ctrl: TeleopController, user, start, goal_index: int, max_time: float = 30.0,
                tolerance: float = 0.03, realtime: bool = False) -> Episode:
    """Runs ``ctrl`` from ``start`` with ``user`` (a :class:`SimulatedUser`, or any callable
    ``report -> U``, where ``report`` is the previous tick's dict or ``None`` first) until the
    tip is within ``tolerance`` metres of goal ``goal_index``'s position or ``max_time``
    seconds of control time have passed. ``realtime`` paces the loop at the controller's rate."""
    start = np.asarray(start, dtype=float)
    if not 0 <= int(goal_index) < ctrl.n_goals:
        raise _core.InvalidArgumentError(f"goal_index must be in [0, {ctrl.n_goals}), got {goal_index!r}")
    if not max_time > 0:
        raise _core.InvalidArgumentError(f"max_time must be > 0, got {max_time!r}")
    target = np.asarray(ctrl.goal_positions[int(goal_index)])
    ctrl.reset(start)
    if isinstance(user, SimulatedUser):
        user.reset(start, 1.0 / ctrl.options.rate_hz)
    ticks = max(1, int(round(max_time * ctrl.options.rate_hz)))

    def stop(report):
        return float(np.linalg.norm(ctrl.tip_position(report["q"]) - target)) < tolerance

    log = _core._teleop_run_fixed_rate(ctrl, user, ticks, realtime, stop)
    q = np.asarray(log["q"])
    reached = bool(log["ticks"] > 0 and stop({"q": q[-1]}))
    return Episode(
        time_to_goal=log["ticks"] / ctrl.options.rate_hz if reached else float("nan"), reached=reached, q=q,
        inputs=np.asarray(log["inputs"]), alpha=np.asarray(log["alpha"]), confidence=np.asarray(log["confidence"]),
        predicted_goal=np.asarray(log["predicted_goal"]), blocked=np.asarray(log["blocked"]),
        tip=np.array([ctrl.tip_position(x) for x in q]), compute_us=np.asarray(log["compute_us"]))


# ----------------------------------------------------------------------------- simulated users

class SimulatedUser:
    """A model of a teleoperator: ``reset(start, dt)`` then one call per tick with the previous
    tick's report (``None`` first) returning the input U, a target configuration. Subclass it to
    swap in another model; everything random must come from the seed given at construction."""

    def reset(self, start, dt):
        raise NotImplementedError

    def __call__(self, report):
        raise NotImplementedError


class _GoalDirectedUser(SimulatedUser):
    """What the two operator models share: a goal, a skill, an optional reach, a seed, and the
    correlated Gaussian jitter added to the intended input (clipped to the reach)."""

    def __init__(self, goal, skill: "UserSkill", reach: "ReachLimit | None" = None, seed: int = 0):
        self.goal = np.asarray(goal, dtype=float)
        self.skill = skill
        self.reach = reach
        self.seed = int(seed)

    def _see(self, report):
        """Records the robot's configuration of this tick (the start before the first report)
        and keeps the last delay_ticks + 1 of them: seen[0] is what the user sees now."""
        self.seen.append(self.start if report is None else np.asarray(report["q"]))
        if len(self.seen) > self.delay_ticks + 1:
            self.seen.pop(0)
        self.tick += 1

    def _jittered(self, u):
        s = self.skill
        innovation = self.rng.standard_normal(u.shape) * s.noise * np.sqrt(1 - s.noise_memory ** 2)
        self.jitter = s.noise_memory * self.jitter + innovation
        out = u + self.jitter
        if self.reach is not None:
            out = np.clip(out, self.reach.lower, self.reach.upper)
        return out


@dataclasses.dataclass(frozen=True)
class UserSkill:
    """Skill parameters of a simulated operator.

    speed: how fast the user moves their input (rad/s, max-norm); noise: standard deviation
    (rad) of the input's tracking jitter (an AR(1) process with correlation ``noise_memory``
    per tick); delay: reaction and perception delay (s): the user starts after it and sees
    the robot that long ago; compensation: how much the user over-reaches when the robot lags
    (the input aims at goal + compensation (goal - q_seen)); strain: speed factor beyond the
    comfortable reach (§8.4.3's hard goals lie there)."""

    speed: float = 0.4
    noise: float = 0.01
    delay: float = 0.25
    compensation: float = 1.0
    strain: float = 0.25
    noise_memory: float = 0.95

    def __post_init__(self):
        for name in ("speed", "compensation", "strain"):
            if not getattr(self, name) > 0:
                raise _core.InvalidArgumentError(f"UserSkill.{name} must be > 0, got {getattr(self, name)!r}")
        if not (self.noise >= 0 and self.delay >= 0 and 0 <= self.noise_memory < 1):
            raise _core.InvalidArgumentError("UserSkill needs noise >= 0, delay >= 0 and 0 <= noise_memory < 1")

    @classmethod
    def sample(cls, rng: np.random.Generator) -> "UserSkill":
        """A seeded random operator: speed 0.3-0.6 rad/s, noise 0.005-0.025 rad, delay
        0.15-0.4 s, compensation 0.5-1.5, strain 0.15-0.4."""
        return cls(speed=rng.uniform(0.3, 0.6), noise=rng.uniform(0.005, 0.025), delay=rng.uniform(0.15, 0.4),
                   compensation=rng.uniform(0.5, 1.5), strain=rng.uniform(0.15, 0.4))


@dataclasses.dataclass(frozen=True)
class ReachLimit:
    """What the interface lets the user command: inside [comfort_lower, comfort_upper] the
    input moves at full speed, beyond it at ``UserSkill.strain`` times that speed, and never
    past [lower, upper] (the interface's reach)."""

    comfort_lower: np.ndarray
    comfort_upper: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


class NoisyDelayedOperator(_GoalDirectedUser):
    """A noisy, delayed operator moving their input toward their own goal configuration.

    Each tick the user aims at ``goal + compensation (goal - q_seen)`` (q_seen: the robot as
    seen ``delay`` seconds ago, so a lagging or misled robot makes the user push further),
    moves the input toward it at ``speed`` (slowed by ``strain`` outside the comfortable
    reach, clipped to the reach), and adds correlated Gaussian jitter."""

    def reset(self, start, dt):
        self.dt = float(dt)
        self.rng = np.random.default_rng(self.seed)
        self.start = np.asarray(start, dtype=float)
        self.u = self.start.copy()
        self.jitter = np.zeros_like(self.u)
        self.delay_ticks = int(round(self.skill.delay / self.dt))
        self.seen = [self.start.copy()]
        self.tick = 0

    def __call__(self, report):
        s = self.skill
        self._see(report)
        q_seen = self.seen[0]
        if self.tick > self.delay_ticks:
            aim = self.goal + s.compensation * (self.goal - q_seen)
            step = aim - self.u
            largest = np.max(np.abs(step))
            limit = s.speed * self.dt
            if largest > limit:
                step *= limit / largest
            if self.reach is not None:
                outward = ((self.u >= self.reach.comfort_upper) & (step > 0)) | ((self.u <= self.reach.comfort_lower) & (step < 0))
                step = np.where(outward, s.strain * step, step)
            self.u = self.u + step
            if self.reach is not None:
                self.u = np.clip(self.u, self.reach.lower, self.reach.upper)
        return self._jittered(self.u)


class LeadingOperator(_GoalDirectedUser):
    """An operator who commands *relative to the robot*: the input leads the robot they see
    (``delay`` seconds ago) by a lead of ``speed * delay`` rad toward their goal, and while the
    robot is not getting closer to the goal they push harder, growing the lead at ``speed``
    rad/s (relaxing back when it progresses). Beyond the comfortable reach only ``strain`` of
    the lead gets through; the input stays within the reach. Correlated jitter as
    :class:`NoisyDelayedOperator`. A misled robot under aggressive assistance therefore costs
    this user the time to push far enough to change the robot's mind."""

    def reset(self, start, dt):
        self.dt = float(dt)
        self.rng = np.random.default_rng(self.seed)
        self.start = np.asarray(start, dtype=float)
        self.jitter = np.zeros_like(self.start)
        self.delay_ticks = max(1, int(round(self.skill.delay / self.dt)))
        self.seen = [self.start.copy()]
        self.base_lead = self.skill.speed * max(self.skill.delay, self.dt)
        self.lead = self.base_lead
        self.tick = 0

    def __call__(self, report):
        s = self.skill
        self._see(report)
        q_seen, q_before = self.seen[0], self.seen[min(1, len(self.seen) - 1)]
        u = q_seen.copy()
        if self.tick > self.delay_ticks:
            error = self.goal - q_seen
            progressing = np.linalg.norm(error) < np.linalg.norm(self.goal - q_before) - 1e-9
            if progressing:
                self.lead = max(self.base_lead, self.lead - s.speed * self.dt)
            else:
                self.lead += s.speed * self.dt
            largest = np.max(np.abs(error))
            if largest > 0:
                u = q_seen + error * min(1.0, self.lead / largest)
            if self.reach is not None:
                hi, lo = self.reach.comfort_upper, self.reach.comfort_lower
                u = np.where(u > hi, np.maximum(hi, q_seen) + s.strain * (u - np.maximum(hi, q_seen)), u)
                u = np.where(u < lo, np.minimum(lo, q_seen) + s.strain * (u - np.minimum(lo, q_seen)), u)
        return self._jittered(u)


# ----------------------------------------------------------------------------- the §8.4.3 study

@dataclasses.dataclass(frozen=True)
class StudyLayout:
    """Two graspable objects for the WAM: ``intended`` (the user's goal, always the farther from
    the start, as in §8.4.3) and ``other``; ``difficulty`` "easy" or "hard" (the intended goal at
    the limit of the interface's reach)."""

    difficulty: str
    start: np.ndarray
    goal_configurations: np.ndarray  # row 0 intended, row 1 other
    goal_positions: np.ndarray
    scene: object = None  # the table the objects stand on (each blended step is checked against it)


_STUDY_START = np.array([0.0, -0.5, 0.0, 2.0, 0.0, 0.5, 0.0])
_TABLE_TOP = -0.35  # m in the WAM base frame, as lg.scenes.TABLE_HEIGHT
# Tip positions (m, WAM base frame) of the objects: (intended, other) per difficulty.
# The other object sits off the way to the intended one, so that the amnesic prediction is
# wrong for the first ~60% of a straight reach (the "wrong yet rectifiable" setup of §8.4.3).
_STUDY_OBJECTS = {"easy": ((0.55, 0.3, 0.05), (0.45, -0.05, 0.15)),
                  "hard": ((0.8, -0.4, -0.2), (0.5, -0.05, 0.1))}


@functools.lru_cache(maxsize=1)
def _study_layouts_cached():
    robot = _core.wam7()
    table = _core.Scene()
    table.add_box(size=(0.8, 1.4, 0.05), position=(0.75, 0.0, _TABLE_TOP - 0.025), name="table")
    layouts = {}
    for name, objects in _STUDY_OBJECTS.items():
        qs = []
        for p in objects:
            ik = robot.ik(np.array(p), position_only=True, seed=0, q0=_STUDY_START)
            if not ik.success:
                raise _core.PlanningError(f"study layout {name}: no IK for object at {p}")
            qs.append(np.asarray(ik.q))
        layouts[name] = StudyLayout(name, _STUDY_START.copy(), np.array(qs), np.array(objects, dtype=float), table)
    return layouts


def study_layouts() -> dict:
    """The easy and hard layouts of the simulated §8.4.3 study (WAM over a table, goals by
    position IK)."""
    return dict(_study_layouts_cached())


def _reach_for(robot, layouts, margin):
    """The interface's comfortable reach: the box around the start and every goal except the
    hard intended one, widened by ``margin`` rad; its outer reach is the joint limits."""
    easy = [layouts["easy"].start, *layouts["easy"].goal_configurations, layouts["hard"].goal_configurations[1]]
    lo, hi = np.min(easy, axis=0) - margin, np.max(easy, axis=0) + margin
    lower, upper = robot.joint_limits
    return ReachLimit(lo, hi, np.asarray(lower), np.asarray(upper))


@dataclasses.dataclass
class StudyResult:
    """The simulated study: ``trials`` (one dict per user x condition: user, difficulty,
    correctness, mode, time, reached), ``cell_means`` {(difficulty, correctness, mode): mean s},
    ``effects`` (main effects and the correctness x aggressiveness interaction as per-user
    contrasts with t and p of a one-sample t-test, i.e. F(1, n-1) = t^2 of the 2x2x2
    repeated-measures ANOVA), ``break_even_wrong_rate`` (overall and per difficulty),
    ``skills`` per user."""

    trials: list
    cell_means: dict
    effects: dict
    break_even_wrong_rate: dict
    skills: list
    max_time: float


def _contrast(times, weights):
    """Per-user contrast sum_c w_c T[user, c] (mean of the +1 cells minus mean of the -1 cells)."""
    return np.array([sum(w * t[c] for c, w in weights.items()) for t in times])


def assistance_study(n_users: int = 8, seed: int = 0, max_time: float = 40.0, rate_hz: float = 100.0,
                     tolerance: float = 0.03, timid=None, aggressive=None, users=None,
                     confidence_distance: float = 0.6, robot_speed: float = 0.5,
                     operator=NoisyDelayedOperator) -> StudyResult:
    """The §8.4.3 design with simulated users: {easy, hard} x {prediction right, wrong} x
    {timid, aggressive}, ``n_users`` operators with seeded skills (``users`` may supply a list
    of ``(UserSkill, comfort_margin)``), time to grasp as the measure (an unreached goal counts
    as ``max_time``, a censored value; the trial table says which). Right: the robot is told the
    goal; wrong: the amnesic predictor, which picks the closer (other) object until the input
    comes closer to the intended one. Confidence is distance-based (D = ``confidence_distance`` m,
    large enough that the robot assists toward the other object from the start). ``operator``:
    the simulated-user class (``NoisyDelayedOperator``, ``LeadingOperator`` or any
    ``SimulatedUser`` subclass taking ``(goal, skill, reach, seed)``)."""
    from scipy import stats

    robot = _core.wam7()
    layouts = study_layouts()
    rng = np.random.default_rng(seed)
    if users is None:
        users = [(UserSkill.sample(rng), rng.uniform(0.05, 0.2)) for _ in range(int(n_users))]
    modes = {"timid": make_arbitration(timid or "timid"), "aggressive": make_arbitration(aggressive or "aggressive")}
    trials, times = [], []
    for ui, (skill, margin) in enumerate(log.progress(users, desc="assistance study users", unit="user")):
        reach = _reach_for(robot, layouts, margin)
        per_user = {}
        for difficulty, layout in layouts.items():
            for correctness in ("right", "wrong"):
                predictor = 0 if correctness == "right" else "amnesic"
                for mode, arbitration in modes.items():
                    ctrl = controller(robot, layout.goal_configurations, predictor=predictor, arbitration=arbitration,
                                      goal_positions=layout.goal_positions, rate_hz=rate_hz, scene=layout.scene,
                                      max_joint_speed=robot_speed, confidence_distance=confidence_distance)
                    user = operator(layout.goal_configurations[0], skill, reach,
                                                seed=seed * 1000 + ui * 10 + (difficulty == "hard"))
                    ep = run_episode(ctrl, user, layout.start, 0, max_time=max_time, tolerance=tolerance)
                    t = ep.time_to_goal if ep.reached else max_time
                    per_user[(difficulty, correctness, mode)] = t
                    trials.append(dict(user=ui, difficulty=difficulty, correctness=correctness, mode=mode,
                                       time=t, reached=ep.reached, blocked_ticks=int(np.sum(ep.blocked))))
        times.append(per_user)
    cells = list(times[0])
    cell_means = {c: float(np.mean([t[c] for t in times])) for c in cells}

    def effect(name, sign, scale=4.0):
        w = {c: sign(c) / scale for c in cells}
        d = _contrast(times, w)
        res = stats.ttest_1samp(d, 0.0) if len(d) > 1 and np.std(d) > 0 else None
        return dict(name=name, difference_s=float(np.mean(d)), t=float(res.statistic) if res else float("nan"),
                    p=float(res.pvalue) if res else float("nan"), n=len(d))

    effects = {
        "difficulty": effect("hard - easy", lambda c: 1 if c[0] == "hard" else -1),
        "correctness": effect("wrong - right", lambda c: 1 if c[1] == "wrong" else -1),
        "aggressiveness": effect("aggressive - timid", lambda c: 1 if c[2] == "aggressive" else -1),
        "correctness_x_aggressiveness": effect(
            "(aggressive - timid | wrong) - (aggressive - timid | right)",
            lambda c: (1 if c[1] == "wrong" else -1) * (1 if c[2] == "aggressive" else -1), scale=2.0),
    }
    # Break-even: with a wrong-prediction rate w the expected gain of aggressive over timid is
    # (1 - w) G_right + w G_wrong, G = T_timid - T_aggressive; it is zero at w* = G_r / (G_r - G_w).
    def break_even(difficulties):
        g_r = np.mean([cell_means[(d, "right", "timid")] - cell_means[(d, "right", "aggressive")] for d in difficulties])
        g_w = np.mean([cell_means[(d, "wrong", "timid")] - cell_means[(d, "wrong", "aggressive")] for d in difficulties])
        if g_r <= 0:
            return 0.0  # aggressive never pays off
        if g_w >= 0:
            return 1.0  # aggressive always pays off
        return float(g_r / (g_r - g_w))

    be = {"overall": break_even(("easy", "hard")), "easy": break_even(("easy",)), "hard": break_even(("hard",))}
    return StudyResult(trials, cell_means, effects, be, [dataclasses.asdict(s) | {"comfort_margin": m} for s, m in users],
                       float(max_time))
