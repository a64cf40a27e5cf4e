"""Learners that choose the goal to initialise Goal Set CHOMP at (thesis §4.3.2).

Every learner has the same interface: ``fit(situations)`` on a list of :class:`Situation`
(raw goal features, final costs of the goal-set CHOMP run started at each goal), then
``choose_goal(problem, goals=None) -> index`` on a new situation (its features are computed by
:func:`legible.learning.goal_features`), or ``choose(features, ...)`` on precomputed raw
features. ``choice_probabilities`` gives the distribution a choice is drawn from (one-hot for
the arg-min learners, uniform over the predicted-optimal goals for the classifiers), so
experiments can report the expected loss exactly.

- :class:`GoalClassifier`: SVM (``sklearn.svm.SVC``) predicting "optimal" (vanilla) or "within
  a validated percent of the minimum" (data-efficient); a random predicted-optimal goal.
- :class:`MaxMarginIOC`: maximum margin planning, Eqs. 4.22-4.24, structured margin
  ``|f_g - f_g'|^2`` (vanilla) or the true-cost margin (data-efficient); our own vectorised
  subgradient descent (no library implements MMP for a discrete choice).
- :class:`CostRegressor`: arg-min regression of the final cost: linear (``w = F^+ C``), a
  Gaussian process with a wide RBF kernel, a one-hidden-layer network (``MLPRegressor``, size and
  weight decay chosen on a validation set); data-efficient: costs truncated at a threshold
  chosen on a validation set (Fig. 4.23).
- Baselines: :class:`RandomGoal` (uniform over the collision-free candidates),
  :class:`NearestNeighborSituation` (the best goal of the most similar training situation).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import _core, log
from .features import FEATURE_NAMES, FeatureScaler, goal_features

__all__ = ["Situation", "percent_loss", "expected_percent_loss", "GoalLearner", "GoalClassifier",
           "MaxMarginIOC", "CostRegressor", "RandomGoal", "NearestNeighborSituation",
           "ioc_objective", "ioc_subgradient", "make_learner", "LEARNER_NAMES"]

_Invalid = _core.InvalidArgumentError


@dataclasses.dataclass
class Situation:
    """Experience from one situation: ``features`` (k, 6) raw goal features, ``costs`` (k,) the
    final cost of the goal-set CHOMP run started at each goal, optionally the ``goals`` (k, dof),
    a situation ``descriptor`` (for the nearest-neighbour baseline), the goals' coordinates along
    the region's free axis ``goal_params`` (k,) and the suite's labels ``info``."""

    features: np.ndarray
    costs: np.ndarray
    goals: np.ndarray = None
    descriptor: np.ndarray = None
    name: str = ""
    goal_params: np.ndarray = None
    info: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        self.features = _raw(self.features, f"situation {self.name!r} features")
        c = np.asarray(self.costs, dtype=float)
        if c.ndim != 1 or c.shape[0] != self.features.shape[0]:
            raise _Invalid(f"situation {self.name!r}: costs must have one entry per goal "
                           f"({self.features.shape[0]}), got shape {c.shape}")
        if not np.all(np.isfinite(c)):
            raise _Invalid(f"situation {self.name!r}: costs must be finite (NaN or inf found)")
        self.costs = c
        if self.goals is not None:
            g = np.asarray(self.goals, dtype=float)
            if g.ndim != 2 or g.shape[0] != c.shape[0]:
                raise _Invalid(f"situation {self.name!r}: goals must have one row per goal, got {g.shape}")
            self.goals = g
        if self.descriptor is not None:
            self.descriptor = np.asarray(self.descriptor, dtype=float).ravel()


def _raw(features, name="features"):
    f = np.asarray(features, dtype=float)
    if f.ndim != 2 or f.shape[0] == 0 or f.shape[1] != len(FEATURE_NAMES):
        raise _Invalid(f"{name} must be a non-empty (n_goals, {len(FEATURE_NAMES)}) array, got shape {f.shape}")
    if not np.all(np.isfinite(f)):
        raise _Invalid(f"{name} must be finite (it contains NaN or inf)")
    return f


def _check_situations(situations):
    situations = list(situations)
    if not situations:
        raise _Invalid("situations must not be empty")
    for i, s in enumerate(situations):
        if not isinstance(s, Situation):
            raise _Invalid(f"situations[{i}] must be a legible.learning.Situation, got {type(s).__name__}")
    return situations


def percent_loss(costs, index):
    """100 (c[index] - min c) / |min c|: the loss over the best achievable cost (Fig. 4.25)."""
    c = np.asarray(costs, dtype=float)
    best = c.min()
    return 100.0 * (c[index] - best) / max(abs(best), 1e-12)


def expected_percent_loss(costs, probabilities):
    """Expected :func:`percent_loss` of a choice drawn from ``probabilities``."""
    c = np.asarray(costs, dtype=float)
    best = c.min()
    return 100.0 * (float(np.dot(probabilities, c)) - best) / max(abs(best), 1e-12)


def _split(n, fraction, seed):
    """Indices of a (train, validation) split of n situations; validation gets >= 1 if n >= 2."""
    rng = np.random.default_rng(seed)
    order = rng.permutation(n)
    n_val = int(round(fraction * n))
    n_val = min(max(n_val, 1 if n >= 2 else 0), n - 1)
    return np.sort(order[n_val:]), np.sort(order[:n_val])


class GoalLearner:
    """The shared interface. Subclasses implement ``_fit(situations)`` and
    ``choice_probabilities(features, ...)``."""

    #: whether fit needs goals and descriptors
    needs_goals = False

    def __init__(self, columns=None, seed=0):
        self.columns = columns
        self.seed = seed
        self._rng = np.random.default_rng(seed)
        self.scaler = None

    def fit(self, situations):
        """Learns from a list of :class:`Situation`; returns self."""
        situations = _check_situations(situations)
        self.scaler = FeatureScaler(self.columns).fit([s.features for s in situations])
        self._fit(situations)
        return self

    def _x(self, features):
        return self.scaler.transform(features)

    def _require_fitted(self):
        if self.scaler is None:
            raise RuntimeError(f"{type(self).__name__} is not fitted; call fit(situations) first")

    def choice_probabilities(self, features, goals=None, descriptor=None):
        raise NotImplementedError

    def choose(self, features, goals=None, descriptor=None):
        """Index of the chosen goal given raw (k, 6) features (drawn from
        :meth:`choice_probabilities` with the learner's seeded generator)."""
        p = self.choice_probabilities(_raw(features), goals, descriptor)
        if np.count_nonzero(p) == 1:
            return int(np.argmax(p))
        return int(self._rng.choice(len(p), p=p))

    def choose_goal(self, problem, goals=None, **feature_options):
        """Index into ``goals`` (default ``problem.goals``) of the goal to initialise at; the
        features come from :func:`goal_features` (``feature_options`` are passed on)."""
        goals = problem.goals if goals is None else goals
        f = goal_features(problem, goals, **feature_options)
        return self.choose(f, np.asarray(goals, dtype=float), getattr(problem, "descriptor", None))


def _one_hot(k, index):
    p = np.zeros(k)
    p[index] = 1.0
    return p


class RandomGoal(GoalLearner):
    """Baseline: a uniformly random candidate goal (the candidates are collision-free IK
    solutions by construction, so this is the thesis's random collision-free goal)."""

    def _fit(self, situations):
        pass

    def choice_probabilities(self, features, goals=None, descriptor=None):
        self._require_fitted()
        k = _raw(features).shape[0]
        return np.full(k, 1.0 / k)


class NearestNeighborSituation(GoalLearner):
    """Baseline: find the training situation with the nearest standardised descriptor and start
    at the candidate goal nearest (in configuration space) to its best goal — reusing a past
    solution instead of predicting attributes (Fig. 4.24). Needs ``goals`` and ``descriptor``
    in the training situations and at choice time."""

    needs_goals = True

    def _fit(self, situations):
        for s in situations:
            if s.goals is None or s.descriptor is None:
                raise _Invalid(f"NearestNeighborSituation needs goals and a descriptor (situation {s.name!r})")
        d = np.vstack([s.descriptor for s in situations])
        self._d_mean = d.mean(axis=0)
        std = d.std(axis=0)
        self._d_scale = np.where(std > 1e-12, std, 1.0)
        self._descriptors = (d - self._d_mean) / self._d_scale
        self._best_goals = [s.goals[int(np.argmin(s.costs))] for s in situations]

    def choice_probabilities(self, features, goals=None, descriptor=None):
        self._require_fitted()
        if goals is None or descriptor is None:
            raise _Invalid("NearestNeighborSituation.choose needs goals and a descriptor")
        d = (np.asarray(descriptor, dtype=float).ravel() - self._d_mean) / self._d_scale
        nearest = int(np.argmin(np.linalg.norm(self._descriptors - d, axis=1)))
        g = np.asarray(goals, dtype=float)
        return _one_hot(len(g), int(np.argmin(np.linalg.norm(g - self._best_goals[nearest], axis=1))))


class GoalClassifier(GoalLearner):
    """SVM goal classifier (§4.3.2, classification). Vanilla: label 1 for each situation's best
    goal. Data-efficient: label 1 for every goal within ``percent`` of the minimum, ``percent``
    chosen from ``percents`` by the expected loss on a validation split of the training
    situations. Choice: uniform among the goals predicted optimal, all goals if none is. The
    classes are weighted inversely to their frequency (one positive per situation otherwise
    teaches the SVM to answer 0 everywhere)."""

    def __init__(self, data_efficient=False, percent=None, percents=(5.0, 10.0, 20.0, 40.0),
                 kernel="linear", C=1.0, validation_fraction=0.25, columns=None, seed=0):
        super().__init__(columns, seed)
        self.data_efficient = data_efficient
        self.percent = percent
        self.percents = tuple(percents)
        self.kernel, self.C = kernel, C
        self.validation_fraction = validation_fraction

    def _labels(self, situations, percent):
        y = []
        for s in situations:
            best = s.costs.min()
            if percent is None:
                y.append((np.arange(len(s.costs)) == np.argmin(s.costs)).astype(int))
            else:
                y.append((s.costs <= best + percent / 100.0 * abs(best)).astype(int))
        return np.concatenate(y)

    def _train(self, situations, percent):
        from sklearn.svm import SVC

        x = np.vstack([self._x(s.features) for s in situations])
        y = self._labels(situations, percent)
        if y.min() == y.max():
            return int(y[0])  # one class only: a constant prediction
        return SVC(kernel=self.kernel, C=self.C, class_weight="balanced").fit(x, y)

    def _fit(self, situations):
        if not self.data_efficient:
            self.percent_ = None
        elif self.percent is not None:
            self.percent_ = float(self.percent)
        else:
            train, val = _split(len(situations), self.validation_fraction, self.seed)
            best = None
            for pct in log.progress(self.percents, desc="validating percents", unit="fit"):
                self.model_ = self._train([situations[i] for i in train], pct)
                loss = np.mean([expected_percent_loss(situations[i].costs,
                                                      self.choice_probabilities(situations[i].features))
                                for i in val])
                if best is None or loss < best[0]:
                    best = (loss, pct)
            self.percent_ = best[1]
        self.model_ = self._train(situations, self.percent_)

    def choice_probabilities(self, features, goals=None, descriptor=None):
        self._require_fitted()
        x = self._x(features)
        pred = np.full(len(x), self.model_) if isinstance(self.model_, int) else self.model_.predict(x)
        chosen = pred == 1
        if not chosen.any():
            chosen[:] = True
        return chosen / chosen.sum()


def _pad(situations_x, values):
    """Stacks per-situation (k_s, d) arrays into (S, K, d) with a (S, K) mask."""
    s, k = len(situations_x), max(len(x) for x in situations_x)
    d = situations_x[0].shape[1]
    F = np.zeros((s, k, d))
    V = np.zeros((s, k))
    mask = np.zeros((s, k), dtype=bool)
    for i, (x, v) in enumerate(zip(situations_x, values)):
        F[i, :len(x)], V[i, :len(x)], mask[i, :len(x)] = x, v, True
    return F, V, mask


def ioc_objective(w, F, margin, expert, mask, lam):
    """Eq. 4.22: sum_s (w·f_exp - min_i (w·f_i - l_i)) + lam/2 |w|^2 over padded situations
    F (S, K, d), margins (S, K), expert indices (S,), mask (S, K) of real goals."""
    scores = F @ w
    aug = np.where(mask, scores - margin, np.inf)
    s = np.arange(len(expert))
    return float(np.sum(scores[s, expert] - aug.min(axis=1)) + 0.5 * lam * w @ w)


def ioc_subgradient(w, F, margin, expert, mask, lam):
    """A subgradient of :func:`ioc_objective` (Eqs. 4.23-4.24): sum_s (f_exp - f_{g*}) + lam w
    with g* = arg min_i (w·f_i - l_i)."""
    scores = F @ w
    aug = np.where(mask, scores - margin, np.inf)
    s = np.arange(len(expert))
    star = aug.argmin(axis=1)
    return (F[s, expert] - F[s, star]).sum(axis=0) + lam * w


class MaxMarginIOC(GoalLearner):
    """Maximum margin planning over goals (Eqs. 4.22-4.24): a linear cost ``w·f`` under which
    each situation's best goal (the expert) beats every other goal by a margin; choice: the
    arg-min of ``w·f``.

    Margins: vanilla ``l(g, g_exp) = |f_g - f_exp|^2`` (standardised features); data-efficient
    the true-cost margin, the cost gap to the expert relative to the expert's cost,
    ``(U_g - U_exp) / |U_exp|`` (the thesis writes ``U_exp - U_g``, which is <= 0 and would
    not be a margin; we use the gap, made relative so that scenes of different difficulty weigh
    alike). Optimisation: ``iterations`` subgradient steps ``alpha_t = step / sqrt(t)`` on the
    objective averaged over situations (Eq. 4.23), keeping the iterate of lowest objective."""

    def __init__(self, data_efficient=False, lam=1e-2, iterations=2000, step=0.5, columns=None, seed=0):
        super().__init__(columns, seed)
        self.data_efficient = data_efficient
        self.lam, self.iterations, self.step = lam, int(iterations), step

    def margins(self, x, costs):
        expert = int(np.argmin(costs))
        if self.data_efficient:
            return (costs - costs[expert]) / max(abs(costs[expert]), 1e-12)
        return np.sum((x - x[expert]) ** 2, axis=1)

    def _fit(self, situations):
        xs = [self._x(s.features) for s in situations]
        F, L, mask = _pad(xs, [self.margins(x, s.costs) for x, s in zip(xs, situations)])
        expert = np.array([int(np.argmin(s.costs)) for s in situations])
        n = len(situations)
        lam = self.lam * n  # the objective below is divided by n
        w = np.zeros(F.shape[2])
        best = (ioc_objective(w, F, L, expert, mask, lam), w.copy())
        for t in log.progress(range(1, self.iterations + 1), desc="IOC subgradient", unit="step"):
            w = w - self.step / np.sqrt(t) * ioc_subgradient(w, F, L, expert, mask, lam) / n
            obj = ioc_objective(w, F, L, expert, mask, lam)
            if obj < best[0]:
                best = (obj, w.copy())
        self.objective_, self.w_ = best[0] / n, best[1]

    def choice_probabilities(self, features, goals=None, descriptor=None):
        self._require_fitted()
        return _one_hot(len(features), int(np.argmin(self._x(features) @ self.w_)))


class CostRegressor(GoalLearner):
    """Arg-min regression (§4.3.2): predict each goal's final cost, choose the smallest.

    model : 'linear' (least squares with an intercept, ``w = F^+ C``), 'gp' (Gaussian process,
        a wide RBF kernel: length scale >= ``gp_min_length_scale`` in standardised feature
        units, plus white noise) or 'mlp' (``MLPRegressor``, one hidden layer; its size and
        weight decay are chosen from ``mlp_sizes`` x ``mlp_decays`` by the validation error).
    data_efficient : truncate the training costs at a threshold (``min(C, tau)``, Fig. 4.23)
        chosen from quantiles ``threshold_quantiles`` of the training costs by the fit error on
        the validation split's low- and medium-cost examples (those below its median cost).
    """

    def __init__(self, model="linear", data_efficient=False, threshold=None,
                 threshold_quantiles=(0.2, 0.35, 0.5, 0.65, 0.8, 1.0), mlp_sizes=(4, 16),
                 mlp_decays=(1e-3, 1e-1, 1.0), gp_length_scale=3.0, gp_noise=0.05, validation_fraction=0.25,
                 columns=None, seed=0):
        super().__init__(columns, seed)
        if model not in ("linear", "gp", "mlp"):
            raise _Invalid(f"model must be 'linear', 'gp' or 'mlp', got {model!r}")
        self.model = model
        self.data_efficient = data_efficient
        self.threshold = threshold
        self.threshold_quantiles = tuple(threshold_quantiles)
        self.mlp_sizes, self.mlp_decays = tuple(mlp_sizes), tuple(mlp_decays)
        self.gp_length_scale, self.gp_noise = gp_length_scale, gp_noise
        self.validation_fraction = validation_fraction

    def _regressor(self, size=None, decay=None):
        if self.model == "linear":
            return _PseudoInverse()
        if self.model == "gp":
            from sklearn.gaussian_process import GaussianProcessRegressor
            from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

            kernel = ConstantKernel(1.0) * RBF(length_scale=self.gp_length_scale) + WhiteKernel(self.gp_noise)
            return GaussianProcessRegressor(kernel, optimizer=None, normalize_y=True)
        from sklearn.neural_network import MLPRegressor

        return _ScaledTarget(MLPRegressor(hidden_layer_sizes=(size,), alpha=decay, max_iter=1000,
                                          early_stopping=False, random_state=self.seed))

    @staticmethod
    def _stack(situations, xs):
        return np.vstack(xs), np.concatenate([s.costs for s in situations])

    def _fit(self, situations):
        import warnings

        from sklearn.exceptions import ConvergenceWarning

        xs = [self._x(s.features) for s in situations]
        x, c = self._stack(situations, xs)
        self.size_, self.decay_, self.threshold_ = None, None, None
        need_validation = self.model == "mlp" or (self.data_efficient and self.threshold is None)
        if need_validation and len(situations) >= 2:
            tr, va = _split(len(situations), self.validation_fraction, self.seed)
            xt, ct = self._stack([situations[i] for i in tr], [xs[i] for i in tr])
            xv, cv = self._stack([situations[i] for i in va], [xs[i] for i in va])
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ConvergenceWarning)
                if self.model == "mlp":
                    grid = [(h, a) for h in self.mlp_sizes for a in self.mlp_decays]
                    errors = [np.mean((self._regressor(h, a).fit(xt, ct).predict(xv) - cv) ** 2) for h, a in log.progress(grid, desc="MLP validation grid", unit="fit")]
                    self.size_, self.decay_ = grid[int(np.argmin(errors))]
                if self.data_efficient and self.threshold is None:
                    low = cv <= np.median(cv)
                    taus = np.quantile(ct, self.threshold_quantiles)
                    self.threshold_errors_ = []
                    for tau in taus:
                        pred = self._regressor(self.size_, self.decay_).fit(xt, np.minimum(ct, tau)).predict(xv)
                        self.threshold_errors_.append(float(np.sqrt(np.mean((pred[low] - cv[low]) ** 2))))
                    self.threshold_candidates_ = taus
                    self.threshold_ = float(taus[int(np.argmin(self.threshold_errors_))])
        elif self.model == "mlp":
            self.size_, self.decay_ = self.mlp_sizes[0], self.mlp_decays[0]
        if self.data_efficient and self.threshold is not None:
            self.threshold_ = float(self.threshold)
        target = np.minimum(c, self.threshold_) if self.threshold_ is not None else c
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            self.regressor_ = self._regressor(self.size_, self.decay_).fit(x, target)

    def predict_costs(self, features):
        """Predicted final cost of each goal, (k,)."""
        self._require_fitted()
        return np.asarray(self.regressor_.predict(self._x(_raw(features))), dtype=float).ravel()

    def choice_probabilities(self, features, goals=None, descriptor=None):
        return _one_hot(len(features), int(np.argmin(self.predict_costs(features))))


class _PseudoInverse:
    """Linear regression with an intercept by the pseudo-inverse, w = [F 1]^+ C."""

    def fit(self, x, c):
        self.w = np.linalg.pinv(np.hstack([x, np.ones((len(x), 1))])) @ c
        return self

    def predict(self, x):
        return np.hstack([x, np.ones((len(x), 1))]) @ self.w


class _ScaledTarget:
    """Standardises the regression target around a regressor (the network trains on O(1) values)."""

    def __init__(self, regressor):
        self.regressor = regressor

    def fit(self, x, c):
        self.mean, self.scale = float(np.mean(c)), float(np.std(c)) or 1.0
        self.regressor.fit(x, (c - self.mean) / self.scale)
        return self

    def predict(self, x):
        return self.regressor.predict(x) * self.scale + self.mean


#: The learners of Fig. 4.26 (and the baselines) by name.
LEARNER_NAMES = ("random", "nearest_neighbor", "svm", "ioc", "linear", "gp", "mlp")


def make_learner(name, data_efficient=False, **kwargs):
    """A learner by its name in :data:`LEARNER_NAMES` (vanilla or data-efficient)."""
    if name == "random":
        return RandomGoal(**kwargs)
    if name == "nearest_neighbor":
        return NearestNeighborSituation(**kwargs)
    if name == "svm":
        return GoalClassifier(data_efficient=data_efficient, **kwargs)
    if name == "ioc":
        return MaxMarginIOC(data_efficient=data_efficient, **kwargs)
    if name in ("linear", "gp", "mlp"):
        return CostRegressor(model=name, data_efficient=data_efficient, **kwargs)
    raise _Invalid(f"unknown learner {name!r}; expected one of {LEARNER_NAMES}")
