"""Adapting over repeated interactions (thesis Ch. 9 open problem, §5.3 familiarization).

The observer of Eq. 3.18 assumes the weighted cost C_W of Eq. 5.20 in the space it watches,
C_W[xi] = 1/2 sum_i ||y_{i+1} - y_i||_W^2 (N-1), W = diag(w) > 0. Its belief at waypoint i
(t = i/(N-1) < 1) about the goal is, with the value function V_G(y, t) = ||G - y||_W^2 / (2(1-t)),

    log P_W(G | xi_{S->xi(t)}) = a_G - logsumexp_H a_H,   a_H = log P(H) - w . phi_H(t),
    phi_{H,d}(t) = (H_d - y_d(t))^2 / (2 (1 - t)) - (H_d - S_d)^2 / 2,

(the snippet's own cost C[xi_{S->Q}] is common to every goal and cancels). The belief is a
multinomial logit that is *linear in w*: this is what makes W learnable from predictions.

Two directions of adaptation, simulated with seeded observers:

- **The robot learns the observer** (:func:`estimate_weights`). After each trial the observer
  says which goal it predicts at a few times t_q. Report model (documented, not derived from the
  thesis): the report is a sample from the observer's tempered belief,
  P(report = H) ∝ P_W(H | snippet)^lambda. lambda = 1 is probability matching, lambda -> inf the
  argmax of Eq. 3.11 with Boltzmann noise. For a uniform prior the tempered belief is the
  belief of lambda W, so the estimate recovers lambda W: the *ratios* of W are identifiable, its
  scale is confounded with the report's rationality. The estimate maximises
  L(w) = sum_q log P_w(report_q | snippet_q) - k/2 ||log w - log w_0||^2 (k = 0: maximum likelihood;
  k > 0: a Gaussian prior on log w that keeps the estimate finite when every report agrees with
  the most likely goal, where the likelihood grows without bound in the scale of w). The
  gradient is analytic in log w: dL/dlog w_d = w_d sum_q (E_{P_w}[phi_{.,d}] - phi_{report,d})
  - k (log w_d - log w_0,d); L-BFGS-B (scipy) over bounded log w.
- **The observer learns the robot** (:class:`LearningObserver`, familiarization of §5.3). After
  each trial the goal is revealed; the observer refits its W by the same MAP estimate with the
  *actual* goal as the label at every query time (it learns to predict this robot), centred on its
  initial W, and moves its W a fraction ``rate`` of the way there in log space. Whether its W
  approaches the robot's C is an outcome of the experiment, not built in. A second rule,
  ``labels="robot_model"``, labels each query with a sample from the robot's own model
  P_{W_R}(G | snippet): the person learns to infer as the robot's C says; the fit is consistent
  for W_R, so with enough trials its W converges to the robot's C (strategy ``"familiarize_c"``). (Learning W from the
  demonstrated trajectories themselves, by the trajectory density exp(-C_W[xi]) of Eq. 3.13, does
  not work in this model: the optimum of C_W is the straight line for every diagonal W, so W only
  enters through how far the motion deviates from it.)

:func:`simulate` runs trials of either strategy, of both at once (co-adaptation), of a fixed
baseline and of an oracle robot that knows the true W, and reports, per trial,
LEGIBILITY (Eq. 3.19) under the observer's *true* current C and the confidence time (first t with
P(correct goal) > 0.8) on held-out tasks.
"""

from dataclasses import dataclass, field

import numpy as np

from . import _core, log
from .observer import Observer
from .optimization import ChompOptions

__all__ = ["PredictionData", "WeightEstimate", "prediction_log_likelihood", "estimate_weights",
           "SimulatedObserver", "LearningObserver", "Task", "random_tasks", "simulate", "STRATEGIES"]

STRATEGIES = ("fixed", "adapt", "familiarize", "familiarize_c", "both", "oracle")
_LOG_W_BOUNDS = (-12.0, 12.0)


def _err(msg):
    return _core.InvalidArgumentError(msg)


def _positive_weights(weights, dim, name="weights"):
    w = np.asarray(weights, dtype=float).reshape(-1)
    if w.shape != (dim,):
        raise _err(f"{name} must have {dim} entries (one per observed dimension), got shape {np.shape(weights)}")
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise _err(f"{name} must be finite and > 0, got {w.tolist()}")
    return w


def _query_indices(n_waypoints, times):
    t = np.asarray(times, dtype=float).reshape(-1)
    if t.size == 0 or not np.all(np.isfinite(t)) or np.any(t <= 0) or np.any(t >= 1):
        raise _err(f"times must be a non-empty list of query times in (0, 1), got {np.asarray(times).tolist()}")
    return np.clip(np.rint(t * (n_waypoints - 1)).astype(int), 1, n_waypoints - 2)


def _features(observer, trajectory, idx):
    """phi (n_queries, n_goals, observed_dim) of the module doc for the waypoints ``idx``."""
    xi = np.asarray(trajectory, dtype=float)
    if not np.all(observer.visibility(xi)):
        raise _err("the trajectory passes behind an occluder: prediction learning needs an observer that sees "
                   "every waypoint (no occluders)")
    y = np.asarray(observer.observe(xi))
    g = np.asarray(observer.observed_goals)
    n = y.shape[0]
    t = idx / (n - 1)
    q = y[idx]  # (Q, d)
    phi = (g[None] - q[:, None]) ** 2 / (2 * (1 - t))[:, None, None] - ((g - y[0]) ** 2 / 2)[None]
    return phi


@dataclass
class PredictionData:
    """Goal reports collected over trials: per query, the features phi (n_goals, d), the log
    prior and the reported goal's index. Tasks may have different goal counts."""
    dim: int
    phi: list = field(default_factory=list)
    log_prior: list = field(default_factory=list)
    label: list = field(default_factory=list)

    def add(self, observer, trajectory, times, reports):
        """Record the goal indices ``reports`` the observer gave at ``times`` while watching
        ``trajectory``; ``observer`` supplies the goals, space and prior (its weights are unused)."""
        if observer.observed_dim != self.dim:
            raise _err(f"observer watches {observer.observed_dim} dimensions, this data set has {self.dim}")
        idx = _query_indices(np.asarray(trajectory).shape[0], times)
        r = np.asarray(reports).reshape(-1)
        if r.shape != idx.shape or not np.issubdtype(r.dtype, np.integer) or np.any(r < 0) or \
                np.any(r >= observer.n_goals):
            raise _err(f"reports must be {idx.size} goal indices in [0, {observer.n_goals}), got {r.tolist()}")
        phi = _features(observer, trajectory, idx)
        lp = np.log(np.asarray(observer.prior, dtype=float))
        for k in range(idx.size):
            self.phi.append(phi[k])
            self.log_prior.append(lp)
            self.label.append(int(r[k]))

    def __len__(self):
        return len(self.label)


def prediction_log_likelihood(log_weights, data, prior_mean=None, prior_strength=0.0):
    """(L, dL/dlog w) of the module doc: the log-likelihood of the reports in ``data`` under
    Eq. 3.18 with weights exp(log_weights), minus the Gaussian prior term on log w."""
    lw = np.asarray(log_weights, dtype=float).reshape(-1)
    if lw.shape != (data.dim,) or not np.all(np.isfinite(lw)):
        raise _err(f"log_weights must be {data.dim} finite numbers, got {np.asarray(log_weights).tolist()}")
    w = np.exp(lw)
    value, grad_w = 0.0, np.zeros(data.dim)
    for phi, lp, r in zip(data.phi, data.log_prior, data.label):
        a = lp - phi @ w
        m = a.max()
        lse = m + np.log(np.exp(a - m).sum())
        p = np.exp(a - lse)
        value += a[r] - lse
        grad_w += p @ phi - phi[r]
    grad = w * grad_w
    if prior_strength > 0:
        mu = np.zeros(data.dim) if prior_mean is None else np.log(np.asarray(prior_mean, dtype=float))
        value -= 0.5 * prior_strength * np.sum((lw - mu) ** 2)
        grad -= prior_strength * (lw - mu)
    return value, grad


@dataclass
class WeightEstimate:
    weights: np.ndarray
    log_likelihood: float
    success: bool
    at_bound: bool
    iterations: int
    message: str


def estimate_weights(data, initial, prior_strength=0.1, fix_scale=False, max_iterations=200):
    """MAP (``prior_strength`` > 0, prior centred on ``initial``) or ML (``prior_strength`` = 0)
    estimate of the observer's weights W from ``data`` (:class:`PredictionData`), by L-BFGS-B on
    log w with the analytic gradient. ``fix_scale`` keeps the geometric mean of W at that of
    ``initial`` (only the ratios are fitted: log w = u - mean(u) + mean(log w_0), gradient
    projected the same way). ``at_bound`` flags an estimate on the log-weight bounds (+-12), i.e.
    the likelihood had no finite maximiser along some direction."""
    if not isinstance(data, PredictionData):
        raise TypeError("data must be a legible.familiarity.PredictionData")
    if len(data) == 0:
        raise _err("data holds no reports: record at least one trial before estimating W")
    w0 = _positive_weights(initial, data.dim, "initial")
    if not (np.isfinite(prior_strength) and prior_strength >= 0):
        raise _err(f"prior_strength must be finite and >= 0, got {prior_strength}")

    from scipy.optimize import minimize  # imported on use: it costs half a second at `import legible`

    mean0 = float(np.mean(np.log(w0)))

    def to_log_w(u):
        return u - np.mean(u) + mean0 if fix_scale else u

    def f(u):
        v, g = prediction_log_likelihood(to_log_w(u), data, w0, prior_strength)
        return -v, -(g - np.mean(g) if fix_scale else g)

    res = minimize(f, np.log(w0), jac=True, method="L-BFGS-B", bounds=[_LOG_W_BOUNDS] * data.dim,
                   options=dict(maxiter=int(max_iterations)))
    lw = to_log_w(res.x)
    at_bound = bool(np.any(np.abs(res.x) >= _LOG_W_BOUNDS[1] - 1e-6))
    return WeightEstimate(np.exp(lw), float(-res.fun), bool(res.success), at_bound, int(res.nit), str(res.message))


def _tempered_sample(rng, p, rationality):
    lp = rationality * np.log(np.maximum(p, 1e-300))
    q = np.exp(lp - lp.max())
    return int(rng.choice(p.size, p=q / q.sum()))


class SimulatedObserver:
    """A seeded person with weights W who reports the goal it predicts: a sample from
    P_W(G | snippet)^rationality (module doc). ``weights`` has one entry per observed dimension."""

    def __init__(self, weights, seed=0, rationality=1.0):
        w = np.asarray(weights, dtype=float).reshape(-1)
        self.weights = _positive_weights(w, w.size)
        if not (np.isfinite(rationality) and rationality > 0):
            raise _err(f"rationality must be finite and > 0, got {rationality}")
        self.rationality = float(rationality)
        self.rng = np.random.default_rng(seed)

    def observer(self, goals, space="configuration", robot=None):
        return Observer(goals, weights=self.weights, space=space, robot=robot)

    def report(self, goals, trajectory, times, space="configuration", robot=None):
        obs = self.observer(goals, space, robot)
        p = obs.goal_probabilities(trajectory)
        idx = _query_indices(p.shape[0], times)
        return np.array([_tempered_sample(self.rng, p[i], self.rationality) for i in idx], dtype=int)


class LearningObserver(SimulatedObserver):
    """A :class:`SimulatedObserver` that familiarizes itself with the robot (module doc): after
    each trial it refits W (MAP centred on its initial W, strength ``prior_strength``) and moves
    its log W a fraction ``rate`` toward that fit. The labels of the fit:

    - ``labels="goal"``: the revealed actual goal at every query time (the person learns to
      predict this robot's goals);
    - ``labels="robot_model"``: a sample from the robot's own model of inference,
      P_{W_R}(G | snippet) (the person learns to infer as the robot's C says; the robot shows
      what it expects to be understood). The fit is then consistent for W_R, so with enough
      trials the person's W converges to the robot's C.

    ``learn_scale`` (default: False for ``"goal"``, True for ``"robot_model"``): False keeps the
    geometric mean of W and learns only the ratios. Fitting the scale to a legible robot's
    revealed goals only makes the person ever more confident (every label agrees with the most
    likely goal), a change of rationality, not of C; the robot-model labels are samples of a
    proper belief, whose scale is identifiable (and fixing a scale other than W_R's would bend
    the fitted ratios away from W_R's)."""

    def __init__(self, weights, seed=0, rationality=1.0, rate=0.5, prior_strength=0.1, learn_scale=None,
                 labels="goal"):
        super().__init__(weights, seed, rationality)
        if not 0 < rate <= 1:
            raise _err(f"rate must be in (0, 1], got {rate}")
        if labels not in ("goal", "robot_model"):
            raise _err(f"labels must be 'goal' or 'robot_model', got {labels!r}")
        if learn_scale is None:
            learn_scale = labels == "robot_model"
        self.rate, self.prior_strength, self.learn_scale = float(rate), float(prior_strength), bool(learn_scale)
        self.labels = labels
        self.initial = self.weights.copy()
        self.data = PredictionData(self.weights.size)

    def familiarize(self, goals, trajectory, goal_index, times, space="configuration", robot=None,
                    robot_weights=None):
        """Update W after watching ``trajectory`` toward ``goals[goal_index]``; ``robot_weights``
        (the robot's C) is needed for ``labels="robot_model"``. Returns the fit."""
        obs = self.observer(goals, space, robot)
        idx = _query_indices(np.asarray(trajectory).shape[0], times)
        if self.labels == "goal":
            labels = np.full(idx.size, int(goal_index))
        else:
            if robot_weights is None:
                raise _err("labels='robot_model' needs robot_weights (the robot's C)")
            w_r = _positive_weights(robot_weights, self.weights.size, "robot_weights")
            p = Observer(goals, weights=w_r, space=space, robot=robot).goal_probabilities(trajectory)
            labels = np.array([_tempered_sample(self.rng, p[i], 1.0) for i in idx], dtype=int)
        self.data.add(obs, trajectory, times, labels)
        fit = estimate_weights(self.data, self.initial, self.prior_strength, fix_scale=not self.learn_scale)
        self.weights = np.exp((1 - self.rate) * np.log(self.weights) + self.rate * np.log(fit.weights))
        return fit


@dataclass(frozen=True)
class Task:
    start: np.ndarray
    goals: np.ndarray
    goal_index: int


def random_tasks(n, seed=0, n_goals=3, start=(0.0, 0.0), low=(0.5, -0.6), high=(1.2, 0.6), min_separation=0.25):
    """``n`` seeded reaching tasks from ``start`` (a configuration): goals uniform in the box
    [low, high] (configurations for a point robot, tip positions for an end-effector observer),
    at least ``min_separation`` apart, the target chosen uniformly."""
    rng = np.random.default_rng(seed)
    low, high, start = (np.asarray(v, dtype=float) for v in (low, high, start))
    if low.ndim != 1 or low.shape != high.shape or np.any(high <= low) or start.ndim != 1:
        raise _err("low and high must be vectors of one length with low < high, start a vector")
    if n_goals < 2:
        raise _err(f"n_goals must be >= 2, got {n_goals}")
    tasks = []
    for _ in range(int(n)):
        for _attempt in range(1000):
            g = rng.uniform(low, high, size=(n_goals, low.size))
            d = np.linalg.norm(g[:, None] - g[None], axis=-1) + np.eye(n_goals) * 1e9
            if d.min() >= min_separation:
                break
        else:
            raise _err("could not place goals min_separation apart in the box; lower min_separation")
        tasks.append(Task(start, g, int(rng.integers(n_goals))))
    return tasks


class _Planner:
    """Legible motion for an assumed W inside a budget in the robot's *own* cost.

    The planner's own trust region C_W[xi] <= beta is in the cost of the observer it plans for, so
    a robot that changed its belief W would also change what "efficient" means to it; and with
    weights of a few units the trust-region solve of ``plan_legible`` stops at the predictable
    trajectory (reported to the core room). So the robot instead follows the unconstrained
    legibility ascent of ``plan_legible`` under its belief W, stopped after each of ``_CAPS``
    iterations, and keeps the candidate most legible under W among those with
    C_own[xi] <= trust_ratio x C_own[pred] (C_own: the observed-space cost with the robot's own
    weights), or the predictable trajectory if none qualifies: a trust region in the robot's C,
    enforced by selection along the ascent path.
    """

    _CAPS = (2, 4, 8, 16, 32, 64, 128)

    def __init__(self, robot, space, own_weights, trust_ratio, n_waypoints):
        self.robot, self.space, self.own, self.trust_ratio, self.n = robot, space, own_weights, trust_ratio, n_waypoints
        self.pred, self.cache = {}, {}

    def _observer(self, task, weights):
        return Observer(task.goals, weights=weights, space=self.space,
                        robot=None if self.space == "configuration" else self.robot)

    def plan(self, key, task, weights):
        ck = (key, tuple(np.round(np.log(weights), 10)))
        if ck in self.cache:
            return self.cache[ck]
        from .planning import plan_legible, plan_predictable
        if key not in self.pred:
            self.pred[key] = plan_predictable(self.robot, task.start, task.goals, task.goal_index,
                                              n_waypoints=self.n, space=self.space).trajectory
        pred = self.pred[key]
        belief, own = self._observer(task, weights), self._observer(task, self.own)
        budget = self.trust_ratio * own.cost(pred)
        best, best_leg = pred, belief.legibility(pred, task.goal_index)
        for cap in self._CAPS:
            res = plan_legible(self.robot, task.start, task.goals, task.goal_index, observer=belief,
                               n_waypoints=self.n, options=ChompOptions(max_iterations=cap))
            if not res.success or own.cost(res.trajectory) > budget:
                break
            leg = belief.legibility(res.trajectory, task.goal_index)
            if leg > best_leg:
                best, best_leg = res.trajectory, leg
        self.cache[ck] = best
        return best


def _score(true_weights, task, xi, space, robot):
    obs = Observer(task.goals, weights=true_weights, space=space, robot=None if space == "configuration" else robot)
    t = obs.first_confident_time(xi, task.goal_index, 0.8)
    return obs.legibility(xi, task.goal_index), (1.0 if t < 0 else t)


def simulate(strategy, robot, tasks, eval_tasks, true_weights, robot_weights, space="configuration", seed=0,
             times=(0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9), rationality=1.0, prior_strength=0.1,
             familiarize_rate=0.5, trust_ratio=1.5, n_waypoints=30):
    """Run ``len(tasks)`` trials of ``strategy`` and return a dict of per-trial lists.

    Strategies: ``"fixed"`` (nobody adapts), ``"adapt"`` (the robot refits W from the observer's
    reports after each trial), ``"familiarize"`` (a :class:`LearningObserver` moves its W after
    each trial from the revealed goals, the robot keeps ``robot_weights``), ``"familiarize_c"``
    (the same person learning from samples of the robot's own model P_{W_R}, ``labels="robot_model"``),
    ``"oracle"`` (the robot plans with the true
    W), ``"both"`` (co-adaptation: the robot refits from the reports of a person who is itself
    familiarizing; the robot's fit pools every trial as if the person were stationary). Before trial k's update the robot's plans for ``eval_tasks`` are scored under the
    observer's current true W: ``legibility`` (mean LEGIBILITY, Eq. 3.19) and ``confident_time``
    (mean first t with P(correct goal) > 0.8; never = 1). Also returned: the weights each side
    held (``robot_weights``, ``observer_weights``) and the trial task's own scores."""
    if strategy not in STRATEGIES:
        raise _err(f"strategy must be one of {STRATEGIES}, got {strategy!r}")
    if len(tasks) == 0 or len(eval_tasks) == 0:
        raise _err("tasks and eval_tasks must not be empty")
    dim = np.asarray(true_weights).size
    w_true = _positive_weights(true_weights, dim, "true_weights")
    w_robot = _positive_weights(robot_weights, dim, "robot_weights")
    if not (np.isfinite(trust_ratio) and trust_ratio >= 1):
        raise _err(f"trust_ratio must be finite and >= 1, got {trust_ratio}")
    if strategy in ("familiarize", "familiarize_c", "both"):
        person = LearningObserver(w_true, seed, rationality, familiarize_rate, prior_strength,
                                  labels="robot_model" if strategy == "familiarize_c" else "goal")
    else:
        person = SimulatedObserver(w_true, seed, rationality)
    planner = _Planner(robot, space, w_robot, trust_ratio, n_waypoints)
    data = PredictionData(dim)
    belief = w_true.copy() if strategy == "oracle" else w_robot.copy()
    rob = None if space == "configuration" else robot
    out = dict(legibility=[], confident_time=[], trial_legibility=[], trial_confident_time=[], robot_weights=[],
               observer_weights=[], strategy=strategy)
    for k, task in enumerate(log.progress(tasks, desc=f"familiarity trials ({strategy})", unit="trial")):
        scores = [_score(person.weights, e, planner.plan(("eval", j), e, belief), space, robot)
                  for j, e in enumerate(eval_tasks)]
        out["legibility"].append(float(np.mean([s[0] for s in scores])))
        out["confident_time"].append(float(np.mean([s[1] for s in scores])))
        out["robot_weights"].append(belief.tolist())
        out["observer_weights"].append(person.weights.tolist())
        xi = planner.plan(("trial", k), task, belief)
        leg, ct = _score(person.weights, task, xi, space, robot)
        out["trial_legibility"].append(float(leg))
        out["trial_confident_time"].append(float(ct))
        if strategy in ("adapt", "both"):
            reports = person.report(task.goals, xi, times, space, rob)
            data.add(Observer(task.goals, space=space, robot=rob), xi, times, reports)
            belief = estimate_weights(data, w_robot, prior_strength).weights
        if strategy in ("familiarize", "familiarize_c", "both"):
            person.familiarize(task.goals, xi, task.goal_index, times, space, rob, robot_weights=w_robot)
    return out
