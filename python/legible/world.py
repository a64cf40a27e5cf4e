"""The world: scenes of FCL objects, collision checking and the signed distance field.

``Scene`` holds named, posed boxes, spheres, cylinders, capsules and meshes;
``CollisionChecker(robot, scene)`` checks configurations against it and the robot itself
(FCL); ``DistanceField(scene, bounds=(lo, hi), resolution=)`` samples the signed distance
that the CHOMP obstacle cost (thesis Eq. 4.1) reads. All three are compiled classes of
``legible._core``; this module re-exports them and adds the seeded clutter scene.
"""

from __future__ import annotations

from ._core import CollisionChecker, DistanceField, Scene
from ._core import table_clutter_scene as _table_clutter_scene

__all__ = ["Scene", "CollisionChecker", "DistanceField", "table_clutter_scene"]


def table_clutter_scene(n_clutter: int = 19, seed: int = 0) -> Scene:
    """The grasping-in-clutter setting of the thesis (Sec. 4.1.4, Fig. 4.5).

    A table (0.8 x 1.2 m, top at z = -0.25 in the WAM's base frame, 0.35-1.15 m in front of
    it) with ``n_clutter`` boxes and upright cylinders ("bottles") at seeded positions;
    the default 19 gives the 20-object scene of the foundation benchmark. Object names are
    ``"table"`` and ``"clutter_0"``, ``"clutter_1"``, ...
    """
    return _table_clutter_scene(int(n_clutter), int(seed))
