"""Seeded, reproducible planning problems from the thesis (§4.1.4).

- ``grasp_in_clutter()``: the WAM reaching a pre-grasp pose for a bottle on a table among
  clutter (none/low/medium/high boxes and cylinders), varied starts and target locations, goals
  from IK, and a train/test split in which no test problem shares a start, target or clutter
  layout with a training problem (as in the thesis's experiment).
- ``two_basins()``: the toy world of Fig. 4.15, a point robot and one obstacle with a left and
  a right basin of attraction.
- ``microwave_in_corner()``: the narrow problem of Fig. 4.7, reaching into the back of a
  microwave placed in a corner, 8 start/goal pairs.
- ``motion_bench_maker(robot="panda", scenario=, index=)``: the field's standard problems, from
  the local data that ``make bench-data`` fetches (see ``legible.motion_bench_maker``).

Every problem is a ``Problem`` with ``robot, scene, start, goal, name, split, features``.
Generation is deterministic; IK results are cached in-process.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from . import _core

__all__ = ["Problem", "grasp_in_clutter", "two_basins", "microwave_in_corner", "CLUTTER_LEVELS",
           "TABLE_HEIGHT", "motion_bench_maker", "motion_bench_maker_problems", "motion_bench_maker_scenarios"]

#: Number of clutter objects per level.
CLUTTER_LEVELS = {"none": 0, "low": 3, "medium": 6, "high": 10}
#: Height of the table top in the WAM base frame (the shoulder is at the origin).
TABLE_HEIGHT = -0.35
_TABLE_CENTER = (0.75, 0.0)
_TABLE_SIZE = (0.8, 1.4)
_BOTTLE_RADIUS, _BOTTLE_HEIGHT = 0.035, 0.22
_PREGRASP_OFFSET = 0.12

# Start hand positions: low over other parts of the table (as after placing another object),
# so that reaching the target sweeps across the clutter. Indices 0-3 train, 4-5 test.
_START_HANDS = np.array([
    [0.45, -0.55, -0.15], [0.8, 0.35, -0.1], [0.45, 0.55, -0.2], [0.85, -0.3, -0.15],
    [0.6, 0.55, -0.12], [0.65, -0.55, -0.18],
])
_TRAIN_STARTS, _TEST_STARTS = (0, 1, 2, 3), (4, 5)
# Target bottle locations (x, y) on the table. Indices 0-5 train, 6-9 test.
_TARGETS = np.array([
    [0.60, -0.30], [0.70, 0.05], [0.55, 0.30], [0.80, -0.10], [0.65, 0.40], [0.75, -0.40],
    [0.62, -0.15], [0.72, 0.25], [0.58, 0.10], [0.78, -0.28],
])
_TRAIN_TARGETS, _TEST_TARGETS = (0, 1, 2, 3, 4, 5), (6, 7, 8, 9)


@dataclasses.dataclass
class Problem:
    """One planning problem: plan from ``start`` to ``goal`` for ``robot`` in ``scene``."""

    robot: object
    scene: object
    start: np.ndarray
    goal: np.ndarray
    name: str
    split: str = "all"
    features: dict = dataclasses.field(default_factory=dict)

    def __repr__(self):
        return f"Problem({self.name!r}, split={self.split!r}, features={self.features})"


def _start(index):
    """Start configuration `index` of the grasp suite (hand position _START_HANDS[index])."""
    return _configuration_at(tuple(_START_HANDS[index]))


@functools.lru_cache(maxsize=None)
def _configuration_at(hand, scene_key="table"):
    """Position-only IK for a hand position, collision-free in the table scene (or the
    microwave scene), from elbow-up initial guesses facing the hand, then random restarts."""
    robot = _wam()
    checker = _checker(robot, _table_scene() if scene_key == "table" else _microwave_scene())
    hand = np.asarray(hand)
    for seed in range(20):
        q0 = np.array([np.arctan2(hand[1], hand[0]), 0.8, 0.0, 1.6, 0.0, 0.5 - 0.1 * seed, 0.0])
        result = robot.ik(hand, seed=seed, restarts=4, q0=np.clip(q0, *robot.joint_limits))
        if result.success and not checker.in_collision(result.q):
            return np.asarray(result.q)
    raise RuntimeError(f"no collision-free configuration with the hand at {hand.tolist()}")


@functools.lru_cache(maxsize=1)
def _wam():
    from . import robots
    return robots.wam7() if hasattr(robots, "wam7") else _core.wam7()


def _approach_pose(position, approach, pitch=0.0, roll=0.0):
    """Hand pose at `position` with its z axis along the horizontal `approach` direction tilted
    down by `pitch`, rotated by `roll` about that axis."""
    a = np.array([approach[0], approach[1], 0.0])
    a /= np.linalg.norm(a)
    z = np.cos(pitch) * a + np.sin(pitch) * np.array([0.0, 0.0, -1.0])
    side = np.cross(np.array([0.0, 0.0, 1.0]), a)
    x0 = np.cross(side, z)  # "down" in the approach plane
    x = np.cos(roll) * x0 + np.sin(roll) * side
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = x, y, z, position
    return pose


# Grasp approaches tried in order: horizontal first, then tilted down; hand rolls about the axis.
_APPROACHES = [(pitch, roll) for pitch in (0.0, 0.35, 0.7) for roll in (0.0, np.pi, 0.5 * np.pi, -0.5 * np.pi)]


@functools.lru_cache(maxsize=None)
def _pregrasp_ik(x, y, choice):
    """IK of the `choice`-th pre-grasp pose for a bottle at (x, y) (cached): the hand
    _PREGRASP_OFFSET behind the bottle's axis at mid-height, approaching along the line from
    the robot base, with the tilt and roll of _APPROACHES[choice % len]."""
    robot = _wam()
    pitch, roll = _APPROACHES[choice % len(_APPROACHES)]
    bottle = np.array([x, y, TABLE_HEIGHT + 0.5 * _BOTTLE_HEIGHT])
    approach = bottle[:2] / np.linalg.norm(bottle[:2])
    pose = _approach_pose(bottle, approach, pitch, roll)
    pose[:3, 3] = bottle - _PREGRASP_OFFSET * pose[:3, 2]
    result = robot.ik(pose, seed=choice, restarts=4)
    return tuple(result.q) if result.success else None


def _table_scene():
    scene = _core.Scene() if hasattr(_core, "Scene") else __import__("legible").Scene()
    cx, cy = _TABLE_CENTER
    scene.add_box(size=(_TABLE_SIZE[0], _TABLE_SIZE[1], 0.05), position=(cx, cy, TABLE_HEIGHT - 0.025),
                  name="table")
    return scene


def _clutter(rng, count, target_xy):
    """`count` boxes and cylinders on the table around the bottle (0.1-0.35 m from it, as
    clutter surrounds a grasp target), clear of the bottle and of each other."""
    items, placed = [], [np.asarray(target_xy)]
    cx, cy = _TABLE_CENTER
    lo = np.array([cx - 0.5 * _TABLE_SIZE[0] + 0.05, cy - 0.5 * _TABLE_SIZE[1] + 0.05])
    hi = np.array([cx + 0.5 * _TABLE_SIZE[0] - 0.05, cy + 0.5 * _TABLE_SIZE[1] - 0.05])
    attempts = 0
    while len(items) < count and attempts < 500:
        attempts += 1
        angle, dist = rng.uniform(-np.pi, np.pi), rng.uniform(0.1, 0.35)
        xy = np.asarray(target_xy) + dist * np.array([np.cos(angle), np.sin(angle)])
        if np.any(xy < lo) or np.any(xy > hi) or any(np.linalg.norm(xy - p) < 0.1 for p in placed):
            continue
        height = rng.uniform(0.1, 0.35)
        if rng.uniform() < 0.5:
            size = (rng.uniform(0.04, 0.1), rng.uniform(0.04, 0.1), height)
            items.append(("box", size, (xy[0], xy[1], TABLE_HEIGHT + 0.5 * height)))
        else:
            items.append(("cylinder", (rng.uniform(0.02, 0.045), height),
                          (xy[0], xy[1], TABLE_HEIGHT + 0.5 * height)))
        placed.append(xy)
    return items


def _build_scene(target_xy, clutter_items):
    scene = _table_scene()
    x, y = target_xy
    scene.add_cylinder(radius=_BOTTLE_RADIUS, length=_BOTTLE_HEIGHT,
                       position=(x, y, TABLE_HEIGHT + 0.5 * _BOTTLE_HEIGHT), name="bottle")
    for k, (kind, dims, pos) in enumerate(clutter_items):
        if kind == "box":
            scene.add_box(size=dims, position=pos, name=f"clutter_{k}")
        else:
            scene.add_cylinder(radius=dims[0], length=dims[1], position=pos, name=f"clutter_{k}")
    return scene


def _checker(robot, scene):
    cls = getattr(_core, "CollisionChecker", None) or __import__("legible").CollisionChecker
    return cls(robot, scene)


def _goal_for(robot, scene, target_xy):
    """A collision-free pre-grasp configuration for the target, or None."""
    checker = _checker(robot, scene)
    for choice in range(2 * len(_APPROACHES)):
        q = _pregrasp_ik(float(target_xy[0]), float(target_xy[1]), choice)
        if q is not None and not checker.in_collision(np.array(q)):
            return np.array(q)
    return None


def grasp_in_clutter(split="all", levels=("none", "low", "medium", "high"), layouts=1, seed=0):
    """The §4.1.4 grasp-in-clutter problems for the WAM.

    Training problems combine training starts (4), targets (6) and clutter layouts; test
    problems the other starts (2), targets (4) and layouts, so no feature is shared across the
    split. Each (start, target, level) gets ``layouts`` clutter layouts drawn from a generator
    seeded by ``seed``, the split, the level and the layout index. Clutter that would touch the
    start or the pre-grasp goal is dropped (and counted in ``features['dropped']``).

    split : "train", "test" or "all"; levels: subset of CLUTTER_LEVELS.
    Returns a list of Problem (features: start, target, clutter, layout, n_clutter, dropped).
    """
    if split not in ("train", "test", "all"):
        raise ValueError(f"split must be 'train', 'test' or 'all', got {split!r}")
    for level in levels:
        if level not in CLUTTER_LEVELS:
            raise ValueError(f"unknown clutter level {level!r}; expected one of {list(CLUTTER_LEVELS)}")
    robot = _wam()
    problems = []
    for part in (("train", "test") if split == "all" else (split,)):
        starts = _TRAIN_STARTS if part == "train" else _TEST_STARTS
        targets = _TRAIN_TARGETS if part == "train" else _TEST_TARGETS
        for level in levels:
            for layout in range(layouts):
                layout_id = f"{part}-{level}-{layout}"
                for t in targets:
                    target_xy = _TARGETS[t]
                    # The layout depends on the target only through the keep-out disc around it.
                    rng = np.random.default_rng([seed, 0 if part == "train" else 1,
                                                 list(CLUTTER_LEVELS).index(level), layout])
                    items = _clutter(rng, CLUTTER_LEVELS[level], target_xy)
                    goal = _goal_for(robot, _build_scene(target_xy, []), target_xy)
                    if goal is None:
                        continue
                    for s in starts:
                        start = _start(s)
                        kept = _keep_clear(robot, target_xy, items, (start, goal))
                        scene = _build_scene(target_xy, kept)
                        problems.append(Problem(
                            robot=robot, scene=scene, start=start.copy(), goal=goal.copy(),
                            name=f"grasp-{part}-s{s}-t{t}-{level}-{layout}", split=part,
                            features={"start": int(s), "target": int(t), "clutter": level,
                                      "layout": layout_id, "n_clutter": len(kept),
                                      "dropped": len(items) - len(kept)}))
    return problems


def _keep_clear(robot, target_xy, items, configurations):
    """The clutter items that collide with none of `configurations`."""
    kept = []
    for item in items:
        scene = _build_scene(target_xy, kept + [item])
        checker = _checker(robot, scene)
        if not any(checker.in_collision(np.asarray(q)) for q in configurations):
            kept.append(item)
    return kept


def two_basins(n_waypoints=50, bend=0.25):
    """The toy world of Fig. 4.15: a 2-D point robot (radius 0.05) from (-1, 0) to (1, 0) past a
    disc obstacle (radius 0.3) centred slightly above the straight line, at (0, 0.04). Going
    left (above) of it costs more than going right (below).

    Returns (problem, inits) with inits = {"left": traj, "right": traj}: straight lines bent by
    ``bend`` towards either side, each in its own basin of attraction.
    """
    robot = _core.point_robot(2, 0.05, 10.0)
    scene = _core.Scene() if hasattr(_core, "Scene") else __import__("legible").Scene()
    scene.add_sphere(radius=0.3, position=(0.0, 0.04, 0.0), name="obstacle")
    start, goal = np.array([-1.0, 0.0]), np.array([1.0, 0.0])
    t = np.linspace(0.0, 1.0, n_waypoints)
    line = (1 - t)[:, None] * start + t[:, None] * goal
    inits = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        xi = line.copy()
        xi[:, 1] += sign * bend * np.sin(np.pi * t)
        inits[side] = xi
    problem = Problem(robot=robot, scene=scene, start=start, goal=goal, name="two-basins",
                      features={"obstacle_center": (0.0, 0.04), "obstacle_radius": 0.3})
    return problem, inits


# Microwave of Fig. 4.7: inner cavity 0.34 wide (y), 0.28 deep (x), 0.34 high, walls 0.02 thick,
# in the corner of a back wall and a side wall; its open front faces the robot.
_MW_ORIGIN = (0.62, 0.30)
_MW_DEPTH, _MW_WIDTH, _MW_HEIGHT, _MW_WALL = 0.28, 0.34, 0.34, 0.02
# Start hand positions in the open part of the workspace and targets at the back of the cavity.
_MW_START_HANDS = [(0.5, -0.3, -0.1), (0.55, -0.1, 0.15), (0.35, 0.05, 0.25), (0.7, -0.4, -0.05)]
_MW_TARGETS = [(-0.05, -0.05), (-0.07, 0.05), (-0.06, 0.0), (-0.08, -0.08), (-0.08, 0.08)]


def _microwave_scene():
    x0, y0 = _MW_ORIGIN
    depth, width, height, wall = _MW_DEPTH, _MW_WIDTH, _MW_HEIGHT, _MW_WALL
    z0 = TABLE_HEIGHT
    cx = x0 + depth / 2
    scene = _table_scene()
    scene.add_box(size=(0.05, 1.4, 1.2), position=(x0 + depth + wall + 0.025, 0.0, z0 + 0.6), name="wall_back")
    scene.add_box(size=(0.8, 0.05, 1.2), position=(0.75, y0 + width / 2 + wall + 0.025, z0 + 0.6), name="wall_side")
    scene.add_box(size=(depth, width + 2 * wall, wall), position=(cx, y0, z0 + wall / 2), name="mw_bottom")
    scene.add_box(size=(depth, width + 2 * wall, wall), position=(cx, y0, z0 + 1.5 * wall + height), name="mw_top")
    scene.add_box(size=(wall, width + 2 * wall, height + 2 * wall),
                  position=(x0 + depth + wall / 2, y0, z0 + wall + height / 2), name="mw_back")
    for side, sign in (("left", -1), ("right", 1)):
        scene.add_box(size=(depth, wall, height), position=(cx, y0 + sign * (width / 2 + wall / 2), z0 + wall + height / 2),
                      name=f"mw_{side}")
    return scene


def microwave_in_corner():
    """The narrow problem of Fig. 4.7: the hand must reach the back of a microwave (open
    towards the robot) standing in the corner of two walls on the table. 8 start/goal pairs
    (4 starts x the first 2 targets whose pre-grasp IK is collision-free)."""
    robot = _wam()
    scene = _microwave_scene()
    checker = _checker(robot, scene)
    starts = [_configuration_at(h, "microwave") for h in _MW_START_HANDS]
    x0, y0 = _MW_ORIGIN
    z = TABLE_HEIGHT + _MW_WALL + 0.5 * _MW_HEIGHT
    goals = []
    for dx, dy in _MW_TARGETS:
        tx, ty = x0 + _MW_DEPTH + dx, y0 + dy
        for choice in range(len(_APPROACHES)):
            pitch, roll = _APPROACHES[choice]
            pose = _approach_pose(np.array([tx, ty, z]), (1.0, 0.0), pitch, roll)
            q = _microwave_ik(("mw", tx, ty, choice), pose)
            if q is not None and not checker.in_collision(np.array(q)):
                goals.append(np.array(q))
                break
        if len(goals) == 2:
            break
    problems = []
    for ti, goal in enumerate(goals):
        for si, start in enumerate(starts):
            problems.append(Problem(robot=robot, scene=_microwave_scene(), start=start.copy(), goal=goal.copy(),
                                    name=f"microwave-s{si}-t{ti}", features={"start": si, "target": ti}))
    return problems


_MW_CACHE = {}


def _microwave_ik(key, pose):
    if key not in _MW_CACHE:
        r = _wam().ik(pose, seed=0, restarts=6)
        _MW_CACHE[key] = tuple(r.q) if r.success else None
    return _MW_CACHE[key]


from .motion_bench_maker import (  # noqa: E402  (the loader builds Problem objects of this module)
    motion_bench_maker, motion_bench_maker_problems, motion_bench_maker_scenarios)
