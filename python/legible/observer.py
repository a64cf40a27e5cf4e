"""The observer's model (thesis §3.2-3.3, §8.1): goal inference, predictability, legibility.

``Observer(goals, prior=None, space="configuration", robot=None, weighting="linear",
weights=None, camera=None, occluders=None, link=None, extra_joints=None, discount=3.0,
inference=None, inference_options=None, obstacles=None, obstacle_weight=1.0,
orientation_scale=0.0, orientation_axis=None)``

- ``goals``: (n_goals, dim) candidate goals. Configurations for ``space="configuration"``;
  3-D tip positions (plus the values of ``extra_joints``, e.g. a hand aperture, Figs. 8.3-8.4)
  for ``space="end_effector"`` and ``space="camera"`` (the camera projects them itself).
- ``orientation_scale`` s > 0 (``space="end_effector"``): the observer also sees where the hand
  points: y = (tip position, s R a, extra joints) with R the tip's rotation and a the unit
  ``orientation_axis`` in the tip frame (default z, the approach axis). Goals are then
  ``(x, y, z, ax, ay, az)`` (+ extra joints): a position and the direction the axis should point
  (normalised). s is metres per unit of direction: with s = 0.1 a 90 degree turn of the hand
  weighs like 14 cm of travel. Roll about the axis is not observed; the goal configuration is
  found by full-pose IK over 8 rolls about the goal's axis.
- ``prior``: P(G), uniform by default. ``weights``: C_W, one positive weight per observed
  dimension (Eq. 5.20).
- ``weighting``: the f(t) of Eq. 3.19: ``"linear"`` (1 - t), ``"exponential"``
  (exp(-discount t)), ``"constant"``, or an array of N weights.
- ``camera``: a :class:`Camera` (``Camera.look_at(eye, target)``) for a viewpoint observer,
  which assumes C(T(xi)) on its image plane (§8.1).
- ``occluders``: a list of ``(lower, upper)`` box corners in the occlusion space (the
  configuration for a configuration observer, the tip's world position otherwise). Hidden
  waypoints are not observed; for the quadratic C the belief stays where the last visible
  waypoint put it (§8.1).

- ``inference``: how P(G | snippet) is computed: ``"closed_form"`` (Eq. 3.18, the default),
  ``"laplace"`` (Eq. 3.17 for C' = C + U, the default with ``obstacles``; options
  ``max_iterations``, ``tolerance``) or ``"soft_value_iteration"`` (the exact Eq. 3.13 on a grid,
  2-D observed spaces; options ``lower``, ``upper`` required, ``resolution``; no gradient, so the
  planners refuse it). ``inference_options`` is a dict of those options.
- ``obstacles``: ``[(centre, radius), ...]`` in the observed space, or a :class:`Scene` (each
  object a bump on its bounding box; for observed spaces of world positions: end effector, a
  point robot's configuration): the observer expects the robot to avoid them (Fig. 6.8),
  C' = C + U_obs with a Gaussian bump of height ``obstacle_weight`` per obstacle. ``cost`` is then C', so ``plan_predictable(observer=...)`` bends around them.

Discretisation: t_i = i/(N-1), C[xi] = 1/2 sum ||y_{i+1} - y_i||_W^2 (N-1), and the value
function V_G(y, t) = ||G - y||_W^2 / (2 (1 - t)) is the cost of the optimal discrete path to
G; at the last waypoint (t = 1) the belief is the limit, all mass on the nearest goal.
"""

from . import _core

Observer = _core.Observer
Camera = _core.Camera

__all__ = ["Observer", "Camera"]
