"""Legible pointing (thesis §8.3, Eqs. 8.4-8.8) over the C++ ray model.

A pointer is a frame on one link of any robot (``link``, default the first tip) with a
pointing ``axis`` and an ``offset`` in that link's frame; ``aim="goal"`` instead aims the axis
from the pointer's origin at the goal object's centre (the restricted space of §8.3.3 and of
the 2-D example of Figs. 8.14-8.16). Rays leave the pointer in a cone of ``half_angle`` as a
fixed spherical Fibonacci set of ``n_rays`` directions (seeded by ``seed``), weighted by
``weight="cos"`` (cos(theta)^k, k = ``concentration``) or ``"vmf"`` (von Mises-Fisher,
exp(kappa (cos(theta) - 1)), kappa = ``concentration``). A ray counts for candidate g when the
first scene object it hits is g: every other object, candidates included, blocks it.
``standoff`` (m) keeps the pointer origin that far from every candidate's bounding sphere (a
pointer pressed against an object catches every ray: a reach, not a point).

- ``R_g(P)`` (Eq. 8.4): weighted fraction of rays whose first hit is g.
- ``C_g(P) = (1 - R_g(P)) + lam / M ||S - P||^2`` (Eqs. 8.5-8.6, M from the joint limits).
- ``P(g | P) = exp(-C_g) / sum_h exp(-C_h)`` (Eqs. 8.7-8.8, in log space); the proximity
  term cancels, so legibility does not depend on S (§8.3.2).

``predictable_pointing`` minimises C_G and ``legible_pointing`` maximises P(G | P) over
collision-free configurations within the joint limits, by a seeded derivative-free search
(compass search with screened restarts, see ``cpp/include/legible/pointing/pointing_search.hpp``:
R_G is piecewise constant in P, so there is no useful gradient). ``plan_motion`` then plans the
gesture from S to the chosen configuration with the existing planners.

Example::

    robot = lg.robots.wam7()
    model = lg.pointing.PointingModel(robot, scene, ["bottle_left", "bottle_right"], start)
    leg = lg.pointing.legible_pointing(model, "bottle_right")
    res = lg.pointing.plan_motion(model, "bottle_right", leg, strategy="legible")
"""

from __future__ import annotations

import numpy as np

from . import _core

PointingStatus = _core.PointingStatus
PointingResult = _core.PointingResult
PointingEvaluation = _core.PointingEvaluation

__all__ = ["PointingModel", "PointingStatus", "PointingResult", "PointingEvaluation", "predictable_pointing",
           "legible_pointing", "pointing_goals", "plan_motion", "surface", "table_scene", "WAM_START", "WAM_OPTIONS"]


class PointingModel:
    """The ray model of pointing for ``robot`` in ``scene`` over the named ``candidates``
    (scene objects), starting from configuration ``start`` (S). The scene is read when the
    model is built: build a new model after editing it."""

    def __init__(self, robot, scene, candidates, start, link=None, axis=(0.0, 0.0, 1.0), offset=(0.0, 0.0, 0.0),
                 aim="axis", n_rays=256, half_angle=0.5, weight="cos", concentration=8.0, seed=0, lam=1.0,
                 standoff=0.0):
        if isinstance(candidates, str):
            raise TypeError("candidates must be a list of scene object names, not one string")
        self.robot = robot
        self.scene = scene
        self._model = _core.PointingModel(robot, scene, [str(c) for c in candidates], start,
                                          "" if link is None else str(link), axis, offset, str(aim), int(n_rays),
                                          float(half_angle), str(weight), float(concentration), int(seed), float(lam),
                                          float(standoff))
        self.options = dict(link=link, axis=tuple(np.asarray(axis, float)), offset=tuple(np.asarray(offset, float)),
                            aim=aim, n_rays=int(n_rays), half_angle=float(half_angle), weight=weight,
                            concentration=float(concentration), seed=int(seed), lam=float(lam),
                            standoff=float(standoff))

    def with_options(self, **changes) -> "PointingModel":
        """A model of the same robot, scene, candidates and start with some options changed
        (e.g. ``n_rays=2560, weight="vmf"`` for an independent evaluation)."""
        changes = dict(changes)
        start = changes.pop("start", None)
        opts = dict(self.options)
        opts.update(changes)
        return PointingModel(self.robot, self.scene, self.candidates, self.start if start is None else start, **opts)

    @property
    def candidates(self):
        return list(self._model.candidates)

    @property
    def start(self):
        return np.array(self._model.start)

    @property
    def normalizer(self) -> float:
        """M of Eq. 8.6."""
        return self._model.normalizer

    def goal_index(self, goal) -> int:
        """Index of a candidate given by index or name."""
        if isinstance(goal, str):
            names = self.candidates
            if goal not in names:
                raise _core.InvalidArgumentError(f"goal {goal!r} is not a candidate (candidates: {names})")
            return names.index(goal)
        return int(goal)

    def evaluate(self, q, goal=0) -> PointingEvaluation:
        """R_g, C_g, P(g | P) of configuration ``q`` (``goal`` picks the aim for ``aim="goal"``)."""
        return self._model.evaluate(np.asarray(q, float), self.goal_index(goal))

    def probabilities(self, q, goal=0) -> np.ndarray:
        """P(g | P) over the candidates at ``q`` (Eq. 8.8)."""
        return np.asarray(self.evaluate(q, goal).probability)

    def evaluate_pointer(self, origin, axis, proximity=0.0) -> PointingEvaluation:
        """The ray model of a pointer frame given directly (origin, axis), with a given
        proximity term lam / M ||S - P||^2."""
        return self._model.evaluate_pointer(np.asarray(origin, float), np.asarray(axis, float), float(proximity))

    def cast_rays(self, q, goal=0) -> dict:
        """Every ray at ``q``: ``origin``, ``axis``, ``directions`` (n, 3), ``object`` (first-hit
        object index, -1 for none), ``distance``, ``weights``, ``object_names``."""
        return self._model.cast_rays(np.asarray(q, float), self.goal_index(goal))


def _search(model, goal, objective, samples, approach_samples, restarts, max_evaluations, max_aim_evaluations,
            initial_step, min_step, seed, initial):
    if not isinstance(model, PointingModel):
        raise TypeError("model must be a legible.pointing.PointingModel")
    init = None
    if initial is not None:
        init = np.atleast_2d(np.asarray(initial, float))
    return _core._optimize_pointing(model._model, model.goal_index(goal), objective, int(samples),
                                    int(approach_samples), int(restarts), int(max_evaluations),
                                    int(max_aim_evaluations), float(initial_step), float(min_step), int(seed), init)


def predictable_pointing(model, goal, samples=16, approach_samples=32, restarts=4, max_evaluations=1500,
                         max_aim_evaluations=400, initial_step=0.125, min_step=1e-3, seed=0, initial=None):
    """argmin_P C_G(P) (Eq. 8.5) over collision-free configurations within the limits.

    ``status`` says why the search stopped; ``success`` is False when no aimed start was
    collision-free or the best configuration does not hit the goal with any ray."""
    return _search(model, goal, "predictable", samples, approach_samples, restarts, max_evaluations,
                   max_aim_evaluations, initial_step, min_step, seed, initial)


def legible_pointing(model, goal, samples=16, approach_samples=32, restarts=4, max_evaluations=1500,
                     max_aim_evaluations=400, initial_step=0.125, min_step=1e-3, seed=0, initial=None,
                     from_predictable=True):
    """argmax_P P(G | P) (Eq. 8.8) over collision-free configurations within the limits.

    With ``from_predictable`` the predictable pointing configuration is one of the starts, so
    the result is at least as legible as it (as legible motion starts from the predictable
    trajectory). ``initial`` adds starts of its own ((k, dof) or (dof,))."""
    starts = [] if initial is None else list(np.atleast_2d(np.asarray(initial, float)))
    if from_predictable:
        pred = predictable_pointing(model, goal, samples, approach_samples, restarts, max_evaluations,
                                    max_aim_evaluations, initial_step, min_step, seed)
        if pred.success:
            starts.append(np.asarray(pred.q))
    return _search(model, goal, "legible", samples, approach_samples, restarts, max_evaluations,
                   max_aim_evaluations, initial_step, min_step, seed, starts if starts else None)


def pointing_goals(model, goal, pointing, seed=0):
    """The observer's goals for the pointing gesture, (n_candidates, dof): ``pointing`` (a
    PointingResult or a configuration) for ``goal`` and the predictable pointing configuration
    of every other candidate. Raises PlanningError if ``pointing`` is a failed search."""
    g = model.goal_index(goal)
    if hasattr(pointing, "success") and not pointing.success:
        raise _core.PlanningError(f"pointing configuration was not found ({pointing.status}): {pointing.message}")
    q_goal = np.asarray(pointing.q if hasattr(pointing, "q") else pointing, float)
    goals = [q_goal if h == g else np.asarray(predictable_pointing(model, h, seed=seed).q)
             for h in range(len(model.candidates))]
    return np.asarray(goals)


def plan_motion(model, goal, pointing, strategy="legible", n_waypoints=60, trust_region=None, seed=0, **kwargs):
    """The gesture from S to ``pointing.q`` (a PointingResult or a configuration).

    The observer's goals are ``pointing_goals(model, goal, pointing)``. ``strategy=
    "predictable"`` runs ``lg.plan_predictable`` (CHOMP on the smoothness prior),
    ``"legible"`` runs ``lg.plan_legible`` with ``trust_region``; ``kwargs`` go to the planner.
    Returns the planner's ``Result``."""
    from .planning import plan_legible, plan_predictable

    if strategy not in ("predictable", "legible"):
        raise _core.InvalidArgumentError(f"strategy must be 'predictable' or 'legible', got {strategy!r}")
    g = model.goal_index(goal)
    goals = pointing_goals(model, g, pointing, seed)
    if strategy == "predictable":
        return plan_predictable(model.robot, model.start, goals, g, scene=model.scene, n_waypoints=n_waypoints,
                                **kwargs)
    return plan_legible(model.robot, model.start, goals, g, scene=model.scene, trust_region=trust_region,
                        n_waypoints=n_waypoints, seed=seed, **kwargs)


def surface(model, goal, xs, ys):
    """The 2-D surfaces of Figs. 8.14-8.15 for a 2-D point robot (configuration = pointer
    position; build the model with ``aim="goal"`` for the figures' axis aimed at the goal):
    C_G and P(G | P) at every (x, y) of the grid.

    Returns ``(cost, legibility)``, each (len(ys), len(xs)); configurations in collision are NaN."""
    g = model.goal_index(goal)
    xs = np.asarray(xs, float)
    ys = np.asarray(ys, float)
    if model.start.shape != (2,):
        raise _core.InvalidArgumentError("surface needs a robot with a 2-D configuration (lg.PointRobot(2))")
    from .world import CollisionChecker

    checker = CollisionChecker(model.robot, model.scene)
    cost = np.full((ys.size, xs.size), np.nan)
    leg = np.full((ys.size, xs.size), np.nan)
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            q = np.array([x, y])
            if checker.in_collision(q):
                continue
            e = model.evaluate(q, g)
            cost[i, j] = e.cost[g]
            leg[i, j] = e.probability[g]
    return cost, leg


#: Table of the WAM examples (the grasp scenes' table, lg.scenes.TABLE_HEIGHT below the shoulder).
TABLE_CENTER, TABLE_SIZE, TABLE_HEIGHT = (0.75, 0.0), (0.8, 1.4), -0.35
BOTTLE_RADIUS, BOTTLE_HEIGHT = 0.035, 0.22


def table_scene(bottles, radius=BOTTLE_RADIUS, height=BOTTLE_HEIGHT):
    """A table in front of the WAM with upright cylindrical bottles at the (x, y) positions
    ``bottles`` (named ``bottle_0``, ...). Returns ``(scene, names)``."""
    from .world import Scene

    scene = Scene()
    cx, cy = TABLE_CENTER
    scene.add_box(size=(TABLE_SIZE[0], TABLE_SIZE[1], 0.05), position=(cx, cy, TABLE_HEIGHT - 0.025), name="table")
    names = []
    for k, (x, y) in enumerate(np.asarray(bottles, float).reshape(-1, 2)):
        names.append(f"bottle_{k}")
        scene.add_cylinder(float(radius), float(height), position=(float(x), float(y), TABLE_HEIGHT + 0.5 * height),
                           name=names[-1])
    return scene, names


#: Start configuration of the WAM examples: the hand raised above the shoulder's front.
WAM_START = np.array([0.0, -0.6, 0.0, 1.9, 0.0, 0.0, 0.0])
#: Ray-model options of the WAM examples: a 0.3 rad torch with cos^4 weights, lambda = 5 and the
#: pointer kept 0.2 m from the bottles.
WAM_OPTIONS = dict(half_angle=0.3, weight="cos", concentration=4.0, lam=5.0, standoff=0.2)
