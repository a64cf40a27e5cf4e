"""Choosing a collision checker: FCL's exact ``CollisionChecker`` or the fast
``SphereCollisionChecker`` for robots whose collision model is spheres.

``collision_checker(robot, scene)`` returns the sphere checker when every collision shape
of the robot is a sphere (a spherized URDF such as MotionBenchMaker's ``panda_spherized``)
and the scene holds primitives only; otherwise FCL's checker. Both have the same methods
(``in_collision``, ``distance``, ``closest``, ``in_collision_batch``, ``check_segment``,
``check_path``). ``plan_functional(..., collision_checker=)`` makes the same choice.
"""

from __future__ import annotations

from . import _core
from ._core import SphereCollisionChecker

__all__ = ["SphereCollisionChecker", "collision_checker", "uses_sphere_checker"]


def uses_sphere_checker(robot, scene, collision_checker: str = "auto") -> bool:
    """True if ``collision_checker`` ("auto", "fcl", "spheres") resolves to the sphere checker
    for this robot and scene ("spheres" with a mesh in the scene raises ``InvalidArgumentError``)."""
    return _core.uses_sphere_checker(robot, scene, str(collision_checker))


def collision_checker(robot, scene, method: str = "auto"):
    """A checker for ``robot`` in ``scene``: ``SphereCollisionChecker`` or ``CollisionChecker``.

    method : "auto" (spheres where the robot's collision model is spheres and the scene has no
        mesh), "fcl", or "spheres" (covering spheres for robots of other shapes: a free answer
        implies free under FCL, a collision may be a near miss).
    """
    if uses_sphere_checker(robot, scene, method):
        return SphereCollisionChecker(robot, scene)
    return _core.CollisionChecker(robot, scene)
