"""Continuous goal regions (thesis Ch. 9 open problem; docs/open_problems/regions.md).

The observer's candidate goals become regions in its observed space (configuration, or the
tip's position for an end-effector observer): a box or a segment (closed form: Gaussian
integrals of the Laplace/quadratic likelihood of Eq. 3.18, erf with diagonal W), a circle of
grasps (trapezoidal rule), a tensor Gauss-Legendre box or any sampled set of goals (quadrature).
P(R | snippet) marginalises the single-goal likelihood over the region's uniform density:

    log P(R | xi_{S->y(t)}) = log P(R) + log E_{g~R}[exp(V_g(S, 0) - V_g(y, t))] - logsumexp(...)

LEGIBILITY over regions is Eq. 3.19 with these probabilities, with its exact gradient (the
point-goal gradient with the goal replaced by the region's posterior mean).
:func:`plan_legible_region` chooses where in the region to end: the last waypoint is free and
projected onto the region (the goal sets of §4.2.3) together with the trust region.

Example::

    obs = lg.regions.region_observer([lg.regions.circle((-.4, 1), .25), lg.regions.circle((.4, 1), .25)])
    res = lg.regions.plan_legible_region(lg.PointRobot(2), (0, 0), obs, 1, trust_ratio=1.4)
"""

import numpy as np

from . import _core

ObserverRegion = _core.ObserverRegion
BoxRegion = _core.BoxRegion
SampledRegion = _core.SampledRegion
CircleRegion = _core.CircleRegion
RegionObserver = _core.RegionObserver
gauss_legendre = _core.gauss_legendre
gauss_legendre_box = _core.gauss_legendre_box

__all__ = ["ObserverRegion", "BoxRegion", "SampledRegion", "CircleRegion", "RegionObserver", "box", "segment",
           "circle", "sampled", "tsr", "gauss_legendre", "gauss_legendre_box", "region_observer", "region_goal_configuration",
           "plan_predictable_region", "plan_legible_region"]


def box(lower, upper):
    """The axis-aligned box [lower, upper] (closed form; zero-width axes allowed)."""
    return BoxRegion.box(np.asarray(lower, float), np.asarray(upper, float))


def segment(a, b):
    """The segment from a to b (closed form)."""
    return BoxRegion.segment(np.asarray(a, float), np.asarray(b, float))


def circle(centre, radius, axes=None, nodes=64):
    """A circle of goals: ``centre`` + ``radius`` (cos a u + sin a v). ``axes=(u, v)``
    orthonormal, default the first two coordinate axes (a grasp circle around an upright object
    in a tip-position space is the horizontal one). ``nodes``-point trapezoidal rule."""
    c = np.asarray(centre, float)
    if axes is None:
        if c.size < 2:
            raise _core.InvalidArgumentError("circle centre needs at least 2 entries")
        u, v = np.eye(c.size)[0], np.eye(c.size)[1]
    else:
        u, v = (np.asarray(a, float) for a in axes)
    return CircleRegion(c, u, v, float(radius), int(nodes))


def sampled(points, weights=None):
    """A set of goals (e.g. sampled goal configurations of a TSR) with quadrature weights
    (default equal)."""
    return SampledRegion(np.atleast_2d(np.asarray(points, float)), None if weights is None else np.asarray(weights, float))


def tsr(goal_region, n=64, seed=0):
    """The tip positions of a ``legible.GoalRegion`` (a TSR) as a SampledRegion for an
    end-effector observer: ``n`` seeded uniform samples of its bounded axes (free rotations
    included; the observer watches positions, so orientations only move the offset tip).
    Quadrature by equal weights: a Monte Carlo estimate of the marginal, error O(n^-1/2)."""
    from .goals import GoalRegion
    if not isinstance(goal_region, GoalRegion):
        raise TypeError(f"goal_region must be a legible.GoalRegion, got {type(goal_region).__name__}")
    if int(n) < 1:
        raise _core.InvalidArgumentError(f"n must be >= 1, got {n}")
    if goal_region.empty:
        raise _core.InvalidArgumentError("goal_region is empty (a lower bound exceeds its upper bound)")
    u = np.random.default_rng(int(seed)).uniform(0.0, 1.0, (int(n), 6))
    return SampledRegion(np.array([np.asarray(goal_region.sample(x))[:3, 3] for x in u]), None)


def region_observer(regions, prior=None, base=None, **observer_options):
    """A :class:`RegionObserver` over ``regions``. It watches as ``base`` (a
    :class:`legible.Observer`) does; without ``base`` one is built from ``observer_options``
    (``space``, ``robot``, ``weights``, ``occluders``, ``weighting`` ... of legible.Observer) with
    the first region's centre as its (unused) goal. Regions live in the observed space, so a
    camera observer needs an explicit ``base`` and image-plane regions."""
    from .observer import Observer
    regions = list(regions)
    if not regions:
        raise _core.InvalidArgumentError("regions must contain at least one region, got none")
    for i, r in enumerate(regions):
        if not isinstance(r, ObserverRegion):
            raise TypeError(f"regions[{i}] must be a legible.regions region, got {type(r).__name__}")
    if base is None:
        if observer_options.get("space") == "camera":
            raise _core.InvalidArgumentError("a camera region observer needs base= (an Observer with that camera)")
        base = Observer(np.asarray(regions[0].centre)[None, :], **observer_options)
    elif observer_options:
        raise _core.InvalidArgumentError("give either base= or Observer options, not both")
    return RegionObserver(regions, base, None if prior is None else np.asarray(prior, float))


def region_goal_configuration(robot, start, observer, region_index, scene=None, seed=0):
    """A configuration at the point of region ``region_index`` nearest the start's observation
    (the predictable end for a configuration observer): that point itself in configuration
    space, position IK seeded at ``start`` for an end-effector observer."""
    from .planning import goal_configuration
    base = observer.base
    start = np.asarray(start, float)
    y0 = np.asarray(base.observe(np.stack([start, start])))[0]
    r = observer.regions[int(region_index)]
    target = np.asarray(r.closest_point(y0, np.asarray(base.weights)))
    return goal_configuration(robot, target, base.space, start, seed, scene)


def _plan(strategy, robot, start, observer, region_index, scene, trust_region, trust_ratio, n_waypoints, goal,
          options, predictable_options):
    if not isinstance(observer, RegionObserver):
        raise TypeError("observer must be a legible.regions.RegionObserver (see region_observer)")
    if not isinstance(region_index, (int, np.integer)) or not 0 <= int(region_index) < observer.n_regions:
        raise _core.InvalidArgumentError(f"region_index must be an integer in [0, {observer.n_regions}), got {region_index!r}")
    if trust_region is not None and trust_ratio is not None:
        raise _core.InvalidArgumentError("give trust_region (beta) or trust_ratio, not both")
    start = np.asarray(start, float)
    q_goal = region_goal_configuration(robot, start, observer, region_index, scene) if goal is None \
        else np.asarray(goal, float)
    from .planning import _options
    if trust_ratio is not None:
        ratio = float(trust_ratio)
        if not np.isfinite(ratio) or ratio < 1:
            raise _core.InvalidArgumentError(f"trust_ratio must be finite and >= 1, got {trust_ratio}")
        pred = _core._plan_region(robot, scene, start, q_goal, observer, int(region_index), "predictable",
                                  int(n_waypoints), None, None, _options(predictable_options))
        trust_region = ratio * pred.scores["cost"]
    return _core._plan_region(robot, scene, start, q_goal, observer, int(region_index), strategy, int(n_waypoints),
                              None if trust_region is None else float(trust_region), _options(options),
                              _options(predictable_options))


def plan_predictable_region(robot, start, observer, region_index, scene=None, n_waypoints=60, goal=None,
                            predictable_options=None):
    """argmin C over trajectories that end anywhere in region ``region_index`` (free last
    waypoint projected onto the region, §4.2.3). ``goal``: the initial end configuration
    (default :func:`region_goal_configuration`). Returns a ``Result`` with ``scores``
    region_legibility, cost, confident_time."""
    return _plan("predictable", robot, start, observer, region_index, scene, None, None, n_waypoints, goal, None,
                 predictable_options)


def plan_legible_region(robot, start, observer, region_index, scene=None, trust_region=None, trust_ratio=None,
                        n_waypoints=60, goal=None, options=None, predictable_options=None):
    """Legible motion into region ``region_index`` that also chooses where in it to end:
    argmax LEGIBILITY over regions, last waypoint free in the region, inside the trust region
    C <= beta (``trust_region``) or C <= ``trust_ratio`` x C[predictable]. Status
    ``trust_region_infeasible`` (with the predictable trajectory) for a beta below it."""
    return _plan("legible", robot, start, observer, region_index, scene, trust_region, trust_ratio, n_waypoints,
                 goal, options, predictable_options)
