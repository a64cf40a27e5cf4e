"""Legible sequences of goals (thesis Ch. 9: beyond one goal-directed reach).

A task visits every goal of G = {G_1..G_m} once, in an order pi the robot chooses (pick A, then
B, ...). Segment k runs from where segment k-1 ended (the start S for k = 1) to G_pi(k).

Observer model (documented choice): the observer knows which goals are already done; during
segment k it infers the current goal among the remaining ones R_k = G minus {G_pi(1..k-1)} with
Eq. 3.18, the snippet starting at the segment's own start (it restarts its inference when the
robot reaches a goal). The legibility of the whole plan is the mean of the segments'
LEGIBILITY (Eq. 3.19) over the m-1 segments with |R_k| >= 2 (the last segment has one candidate
and is trivially legible; it is planned predictably):

    LEG[pi, xi_1..xi_m] = 1/(m-1) sum_{k<m} LEGIBILITY_{R_k}[xi_k, G_pi(k)].

Budget: segment k has the trust region C[xi_k] <= (1 + rho_k) C[xi_k^pred] in the observer's C
(rho_k = 0 is the predictable segment). The whole plan may spend rho_u sum_k C[xi_k^pred]
(sum over the informative segments), rho_u = trust_ratio - 1.

Methods (:func:`plan_sequence`):

- ``"greedy"``: segment by segment, the next goal is the remaining one whose own legible segment
  (at rho_u) is most legible; every segment gets rho_u.
- ``"best_order"``: every order (m! <= 120) at rho_u each; the order of highest LEG.
- ``"optimal"``: every order and every allocation rho_k in ``levels`` with
  sum_k rho_k C[xi_k^pred] <= rho_u sum_k C[xi_k^pred]; the highest LEG. The uniform allocation is
  one of them, so optimal >= best_order >= greedy holds exactly for the tabulated segments.

Every segment is a real ``plan_legible`` solve (configuration or end-effector observer, with the
scene), memoised on (start configuration, remaining goals, target, rho); exhaustive enumeration
is bounded to ``MAX_GOALS`` goals. A legible solve that fails falls back to the predictable
segment and is listed in ``fallbacks``.
"""

import itertools
from dataclasses import dataclass, field

import numpy as np

from . import _core, log
from .observer import Observer

__all__ = ["SequencePlan", "SegmentTable", "plan_sequence", "METHODS", "MAX_GOALS"]

METHODS = ("greedy", "best_order", "optimal")
MAX_GOALS = 5
DEFAULT_LEVELS = (0.0, 0.25, 0.5, 1.0, 2.0)


@dataclass
class Segment:
    trajectory: np.ndarray
    legibility: float  # nan for a single remaining goal
    predictable_cost: float
    cost: float


@dataclass
class SequencePlan:
    method: str
    order: list
    levels: list
    segments: list
    legibility: float
    cost: float
    plans: int
    fallbacks: list = field(default_factory=list)

    @property
    def trajectories(self):
        return [s.trajectory for s in self.segments]

    @property
    def segment_legibility(self):
        return [s.legibility for s in self.segments]


class SegmentTable:
    """Memoised segment solves for one task (robot, goals, scene, observer space)."""

    def __init__(self, robot, goals, scene=None, space="configuration", n_waypoints=30, weights=None):
        self.robot, self.goals, self.scene, self.space, self.n = robot, goals, scene, space, int(n_waypoints)
        self.weights = weights
        self.memo, self.plans, self.fallbacks = {}, 0, []

    def _observer(self, remaining):
        return Observer(self.goals[list(remaining)], weights=self.weights, space=self.space,
                        robot=None if self.space == "configuration" else self.robot)

    def segment(self, start, remaining, target, rho):
        """The segment from configuration ``start`` to goal ``target`` (an index into goals) when
        ``remaining`` (sorted tuple, contains target) are left, with trust level ``rho``."""
        key = (np.asarray(start).tobytes(), remaining, target, float(rho))
        if key in self.memo:
            return self.memo[key]
        from .planning import plan_legible, plan_predictable
        idx = remaining.index(target)
        obs = self._observer(remaining)
        pkey = (key[0], remaining, target, 0.0)
        if pkey not in self.memo:
            pred = plan_predictable(self.robot, start, self.goals[list(remaining)], idx, scene=self.scene,
                                    n_waypoints=self.n, space=self.space)
            self.plans += 1
            if not pred.success:
                raise _core.PlanningError(f"no predictable segment to goal {target} from {np.asarray(start).tolist()}:"
                                          f" {pred.status}")
            xi = pred.trajectory
            c = obs.cost(xi)
            leg = obs.legibility(xi, idx) if len(remaining) > 1 else float("nan")
            self.memo[pkey] = Segment(xi, leg, c, c)
        pred_seg = self.memo[pkey]
        if rho == 0.0 or len(remaining) == 1:
            self.memo[key] = pred_seg
            return pred_seg
        res = plan_legible(self.robot, start, self.goals[list(remaining)], idx, scene=self.scene, observer=obs,
                           trust_region=pred_seg.predictable_cost * (1 + rho), n_waypoints=self.n)
        self.plans += 1
        if res.success:
            seg = Segment(res.trajectory, obs.legibility(res.trajectory, idx), pred_seg.predictable_cost,
                          obs.cost(res.trajectory))
        else:
            self.fallbacks.append((remaining, target, float(rho), res.status))
            seg = pred_seg
        self.memo[key] = seg
        return seg


def _walk(table, start, order, levels):
    segs, q, remaining = [], np.asarray(start, dtype=float), tuple(range(len(table.goals)))
    for g, rho in zip(order, levels):
        s = table.segment(q, remaining, g, rho)
        segs.append(s)
        q = s.trajectory[-1].copy()
        remaining = tuple(r for r in remaining if r != g)
    return segs


def _score(segs):
    return float(np.mean([s.legibility for s in segs[:-1]])), float(sum(s.cost for s in segs))


def plan_sequence(robot, start, goals, method="optimal", scene=None, space="configuration", trust_ratio=1.5,
                  levels=DEFAULT_LEVELS, n_waypoints=30, weights=None, table=None):
    """Order and plan a legible visit of every goal (module doc). ``goals``: (m, dim), 2 <= m <=
    ``MAX_GOALS`` for the enumerating methods; configurations, or tip positions for
    ``space="end_effector"``. ``weights``: the observer's C_W (Eq. 5.20); with non-uniform weights
    this session's ``plan_legible`` trust-region solve may stop at the predictable segment (it then
    reports ``iteration_limit``; see docs/open_problems/sequences.md). Pass a
    :class:`SegmentTable` as ``table`` to share solves between methods. Returns a
    :class:`SequencePlan`."""
    if method not in METHODS:
        raise _core.InvalidArgumentError(f"method must be one of {METHODS}, got {method!r}")
    g = np.asarray(goals, dtype=float)
    if g.ndim != 2 or g.shape[0] < 2 or not np.all(np.isfinite(g)):
        raise _core.InvalidArgumentError(f"goals must be a finite (m, dim) array with m >= 2, got shape {g.shape}")
    if method != "greedy" and g.shape[0] > MAX_GOALS:
        raise _core.InvalidArgumentError(f"method {method!r} enumerates orders: at most {MAX_GOALS} goals, got {g.shape[0]}")
    rho_u = float(trust_ratio) - 1.0
    if not np.isfinite(rho_u) or rho_u < 0:
        raise _core.InvalidArgumentError(f"trust_ratio must be finite and >= 1, got {trust_ratio}")
    lv = sorted(set(float(v) for v in levels) | {rho_u})
    if lv[0] < 0 or not np.all(np.isfinite(lv)):
        raise _core.InvalidArgumentError(f"levels must be finite and >= 0, got {list(levels)}")
    if table is None:
        table = SegmentTable(robot, g, scene, space, n_waypoints, weights)
    elif not isinstance(table, SegmentTable) or table.goals.shape != g.shape or not np.array_equal(table.goals, g):
        raise _core.InvalidArgumentError("table must be a SegmentTable built for these goals")
    m = g.shape[0]
    start = np.asarray(start, dtype=float)
    plans0 = table.plans

    if method == "greedy":
        order, q, remaining = [], start, tuple(range(m))
        while len(remaining) > 1:
            best = max(remaining, key=lambda t: (table.segment(q, remaining, t, rho_u).legibility, -t))
            order.append(best)
            q = table.segment(q, remaining, best, rho_u).trajectory[-1].copy()
            remaining = tuple(r for r in remaining if r != best)
        order.append(remaining[0])
        best_levels = [rho_u] * (m - 1) + [0.0]
    else:
        combos = [tuple([rho_u] * (m - 1))] if method == "best_order" else list(itertools.product(lv, repeat=m - 1))
        best_val, order, best_levels = -np.inf, None, None
        for perm in log.progress(list(itertools.permutations(range(m))), desc=f"goal orders ({method})", unit="order"):
            pred = _walk(table, start, perm, [0.0] * m)
            c = np.array([s.predictable_cost for s in pred[:-1]])
            budget = rho_u * c.sum() * (1 + 1e-12)
            for combo in combos:
                if np.dot(combo, c) > budget:
                    continue
                val, _ = _score(_walk(table, start, perm, list(combo) + [0.0]))
                if val > best_val + 1e-12:
                    best_val, order, best_levels = val, list(perm), list(combo) + [0.0]
    segs = _walk(table, start, order, best_levels)
    leg, cost = _score(segs)
    return SequencePlan(method, [int(o) for o in order], best_levels, segs, leg, cost, table.plans - plans0,
                        list(table.fallbacks))
