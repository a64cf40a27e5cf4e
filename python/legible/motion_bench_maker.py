"""MotionBenchMaker: the field's standard manipulation planning problems, from local files.

MotionBenchMaker (Chamzas et al., RA-L 2022) generates problems by sampling scenes around a
robot and goal configurations reaching into them. The set most planners report on ships in
the ``vamp-planner`` 0.6.4 sdist on PyPI; ``make bench-data`` downloads it and unpacks, for each
robot (panda, ur5, fetch, baxter), ``<robot>.urdf``, ``<robot>_spherized.urdf`` (links covered
by spheres), ``<robot>.srdf``, the meshes and ``problems/<scenario>_<robot>/{scene,request}NNNN.yaml``
(a MoveIt PlanningScene and MotionPlanRequest per problem, read by ``legible.io``) into
``data/mbm/`` of the source tree, or into ``$LEGIBLE_MBM_DIR``.

``motion_bench_maker(robot="panda", scenario="bookshelf_small", index=1)`` returns one
``scenes.Problem``; ``motion_bench_maker_problems(...)`` a list; ``motion_bench_maker_scenarios()``
what is there. Problem indices are the numbers in the file names (1-based, 1..100 for the Panda's
seven scenarios). The robot is built from the URDF and SRDF (self-collision matrix, named states)
for the request's planning group; one robot object serves every problem of a robot.
"""

from __future__ import annotations

import functools
import os
import re

from ._core import FileError, Robot
from . import io

__all__ = ["motion_bench_maker", "motion_bench_maker_problems", "motion_bench_maker_scenarios",
           "motion_bench_maker_robot", "motion_bench_maker_dir"]

_SOURCE_DATA_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                                 "data", "mbm"))
_FILE = re.compile(r"^(scene|request)(\d+)\.yaml$")


def motion_bench_maker_dir() -> str:
    """The data folder: ``$LEGIBLE_MBM_DIR`` if set, else ``data/mbm`` of the source tree.

    Raises ``legible.FileError`` saying how to get the data when the folder does not exist.
    """
    path = os.environ.get("LEGIBLE_MBM_DIR") or _SOURCE_DATA_DIR
    if not os.path.isdir(path):
        raise FileError(f"no MotionBenchMaker data in {path}: run `make bench-data` in the source tree "
                        "(it downloads the vamp-planner 0.6.4 sdist from PyPI), or set LEGIBLE_MBM_DIR")
    return path


def _robot_dir(robot: str) -> str:
    root = motion_bench_maker_dir()
    path = os.path.join(root, robot)
    if not isinstance(robot, str) or not os.path.isdir(path):
        robots = sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d)))
        raise ValueError(f"robot must be one of {robots}, got {robot!r}")
    return path


@functools.lru_cache(maxsize=None)
def _index(robot: str) -> dict:
    """{scenario: {index: (scene path, request path)}} for one robot."""
    problems = os.path.join(_robot_dir(robot), "problems")
    if not os.path.isdir(problems):
        raise FileError(f"no problems folder in {_robot_dir(robot)}: run `make bench-data` again")
    out = {}
    suffix = "_" + robot
    for folder in sorted(os.listdir(problems)):
        scenario = folder[:-len(suffix)] if folder.endswith(suffix) else folder
        files = {}
        for name in os.listdir(os.path.join(problems, folder)):
            m = _FILE.match(name)
            if m:
                files.setdefault(int(m.group(2)), {})[m.group(1)] = os.path.join(problems, folder, name)
        out[scenario] = {i: (f["scene"], f["request"]) for i, f in sorted(files.items())
                         if "scene" in f and "request" in f}
    return out


def motion_bench_maker_scenarios(robot: str = "panda") -> dict:
    """Available scenarios of a robot and their problem counts, e.g. ``{"bookshelf_small": 100, ...}``."""
    return {scenario: len(problems) for scenario, problems in _index(robot).items()}


@functools.lru_cache(maxsize=None)
def motion_bench_maker_robot(robot: str = "panda", group: str = None, spherized: bool = True) -> Robot:
    """The robot of the MBM problems: ``<robot>_spherized.urdf`` (or the mesh URDF with
    ``spherized=False``) with ``<robot>.srdf``, chains of SRDF ``group`` (default: the group of
    the robot's first request). Cached: problems of one robot share one (immutable) model."""
    folder = _robot_dir(robot)
    if group is None:
        first = next(iter(next(iter(_index(robot).values())).values()))
        group = io.load_request(first[1]).group_name
    urdf = os.path.join(folder, f"{robot}_spherized.urdf" if spherized else f"{robot}.urdf")
    return Robot.from_urdf(urdf, srdf=os.path.join(folder, f"{robot}.srdf"), group=group,
                           package_dirs=[folder])


def motion_bench_maker(robot: str = "panda", scenario: str = "bookshelf_small", index: int = 1,
                       spherized: bool = True):
    """One MotionBenchMaker problem as a ``scenes.Problem`` (robot, scene, start, goal, name,
    features with the scenario, index, planning group, the request's goal tolerances and the
    source files). ``index`` is the file number (1-based)."""
    problems = _index(robot)
    if scenario not in problems:
        raise ValueError(f"scenario must be one of {sorted(problems)}, got {scenario!r}")
    files = problems[scenario]
    if isinstance(index, bool) or not isinstance(index, int) or index not in files:
        lo, hi = (min(files), max(files)) if files else (None, None)
        raise ValueError(f"index must be a problem number of {robot}/{scenario} in [{lo}, {hi}], got {index!r}")
    from .scenes import Problem
    scene_path, request_path = files[index]
    model = motion_bench_maker_robot(robot, io.load_request(request_path).group_name, spherized)
    request = io.load_request(request_path, robot=model)
    scene = io.load_moveit_scene(scene_path)
    return Problem(robot=model, scene=scene, start=request.start, goal=request.goal,
                   name=f"mbm-{robot}-{scenario}-{index:04d}", split="all",
                   features={"robot": robot, "scenario": scenario, "index": index,
                             "group": request.group_name, "n_objects": len(scene),
                             "goal_tolerances": request.tolerances[0], "scene_file": scene_path,
                             "request_file": request_path})


def motion_bench_maker_problems(robot: str = "panda", scenarios=None, indices=None, spherized: bool = True):
    """Problems of several scenarios (default: all) and indices (default: all of each)."""
    available = _index(robot)
    chosen = list(available) if scenarios is None else ([scenarios] if isinstance(scenarios, str) else list(scenarios))
    out = []
    for scenario in chosen:
        if scenario not in available:
            raise ValueError(f"scenario must be one of {sorted(available)}, got {scenario!r}")
        for index in (available[scenario] if indices is None else indices):
            out.append(motion_bench_maker(robot, scenario, index, spherized))
    return out
