"""Robot models: URDF loading, the built-in robots and their data files.

``Robot`` is the compiled model (``legible._core.Robot``): ``Robot.from_urdf(path_or_xml,
base=, tip=)`` and the built-ins below all share one interface (``dof``, ``joint_limits``,
``fk``, ``link_pose``, ``jacobian``, ``body_spheres``, ``ik``, ...).
"""

from __future__ import annotations

import os
from typing import Sequence

from . import _core
from ._core import IkResult, Robot

__all__ = ["Robot", "IkResult", "PointRobot", "PlanarArm", "wam7", "dual_wam", "data_path"]

_DATA_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")


def data_path(name: str) -> str:
    """Absolute path of a file shipped in ``legible/data`` (e.g. ``"wam7.urdf"``).

    Raises FileNotFoundError naming the file and the directory if it is not there.
    """
    path = os.path.join(_DATA_DIR, name)
    if not os.path.isfile(path):
        available = ", ".join(sorted(os.listdir(_DATA_DIR))) if os.path.isdir(_DATA_DIR) else "none"
        raise FileNotFoundError(f"no data file {name!r} in {_DATA_DIR} (available: {available})")
    return path


def PointRobot(dim: int = 2, radius: float = 0.05, bound: float = 10.0) -> Robot:
    """A point robot: configuration = position in 2-D or 3-D within ``[-bound, bound]``.

    One body sphere of ``radius`` at the point (link ``"point"``, base ``"base"``).
    """
    return _core.point_robot(int(dim), float(radius), float(bound))


def PlanarArm(link_lengths: Sequence[float], link_radius: float = 0.03) -> Robot:
    """A planar arm with revolute z joints (limits [-pi, pi]) and cylinder links in the x-y plane.

    Links ``link1..linkN``; the tip ``"tip"`` sits at the end of the last link.
    """
    return _core.planar_arm([float(v) for v in link_lengths], float(link_radius))


def wam7() -> Robot:
    """The project's 7-DOF Barrett WAM (``data/wam7.urdf``): base ``wam_base`` at the shoulder
    centre, links ``wam_link1..7``, tip ``wam_hand`` 0.13 m beyond the flange. Self-collision
    between the shoulder housing (``wam_link1``) and the upper arm (``wam_link3``) is not checked:
    the arm swings over the housing, but their primitive cylinders touch with the arm horizontal."""
    return _core.wam7()


def dual_wam(**options) -> Robot:
    """Two WAMs on a torso (``data/dual_wam.urdf``): base ``torso``, tips ``left_wam_hand`` and
    ``right_wam_hand``, 14 joints (left arm first). ``options`` go to ``Robot.from_urdf``."""
    # As in wam7(): each upper arm may pass over its shoulder housing.
    options.setdefault("disabled_collision_pairs",
                       [("left_wam_link1", "left_wam_link3"), ("right_wam_link1", "right_wam_link3")])
    return Robot.from_urdf(data_path("dual_wam.urdf"), base="torso",
                           tips=["left_wam_hand", "right_wam_hand"], **options)
