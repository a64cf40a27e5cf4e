"""Experience datasets: one Goal Set CHOMP run per (situation, initial goal), run in parallel.

Building the training set of §4.3.3 means, for every situation and every candidate goal,
running Goal Set CHOMP from the straight line to that goal (the goal set is the whole region,
so the endpoint may slide) and recording the final cost. The runs are independent tasks:

- ``backend="process"`` (default): a ``concurrent.futures`` process pool on this machine;
- ``backend="ray"``: Ray tasks (``pip install legible[ray]``); ``address=None`` starts a
  local Ray instance, ``address="auto"`` or ``"ray://host:10001"`` joins a cluster;
- ``backend="serial"``: in this process (debugging, tiny sets).

Situations (with their IK) and goal features are built once, in the calling process; a task is
a batch of goals of one situation with a plain payload (scene objects, start, goals, region
arrays, features; the robot by its built-in name), so nothing unpicklable crosses process
boundaries and workers only run CHOMP.
Rows go to a Parquet file (pyarrow), one per run: situation, goal index and parameter, the six
raw goal features, final cost and its terms, status, success, iterations, time, seed, the
spec's configuration key and the library versions. An existing file is resumed (its rows for
the same configuration are kept, only missing runs are computed) and :func:`merge_datasets`
joins files; :func:`load_situations` turns rows into :class:`~legible.learning.Situation`.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import platform

import numpy as np

from .. import _core
from ..log import progress_bar
from .features import FEATURE_NAMES, goal_features
from .learners import Situation

__all__ = ["DatasetSpec", "build_dataset", "read_dataset", "merge_datasets", "load_situations",
           "run_goal", "BACKENDS"]

BACKENDS = ("process", "ray", "serial")
_KEY = ("config", "situation", "goal_index")


@dataclasses.dataclass(frozen=True)
class DatasetSpec:
    """Which situations (:func:`legible.learning.grasp_situations` arguments) and how each run
    is planned (``n_waypoints``, CHOMP ``options`` as a tuple of (name, value) pairs)."""

    split: str = "train"
    levels: tuple = ("low", "medium", "high")
    layouts: int = 1
    n_goals: int = 16
    seed: int = 0
    limit: int = None
    n_waypoints: int = 50
    options: tuple = ()

    def config(self):
        """A key naming everything a row's value depends on (rows resume and merge on it)."""
        return json.dumps(dataclasses.asdict(self), sort_keys=True, default=list)


@functools.lru_cache(maxsize=8)
def _situations(spec):
    from .situations import grasp_situations

    return grasp_situations(split=spec.split, levels=tuple(spec.levels), layouts=spec.layouts,
                            n_goals=spec.n_goals, seed=spec.seed, limit=spec.limit)


def _versions():
    import legible

    return json.dumps({"legible": legible.__version__, "numpy": np.__version__,
                       "python": platform.python_version()}, sort_keys=True)


def run_goal(problem, goal_index, n_waypoints=50, options=None):
    """One Goal Set CHOMP run of ``problem`` from the straight line to ``problem.goals[goal_index]``
    with the region as goal set. Returns (cost, scores dict, result) with cost the final
    ``U = smoothness + obstacle_weight * obstacle`` of the returned trajectory."""
    from ..optimization import ChompOptions, chomp

    opts = ChompOptions(**dict(options or {}))
    r = chomp(problem.robot, problem.scene, problem.start, goal=problem.goals[goal_index],
              goal_set=problem.region, n_waypoints=n_waypoints, options=opts)
    scores = dict(r.scores)
    cost = scores.get("smoothness", 0.0) + opts.obstacle_weight * scores.get("obstacle", 0.0)
    return cost, scores, r


def _payload(spec, index, situation):
    """What a worker needs for the runs of one situation, as plain picklable values (the
    situations are built, with their IK, once in the calling process)."""
    if situation.robot.name != "wam7":
        raise _core.InvalidArgumentError("parallel dataset backends rebuild the robot by name; only wam7 is supported")
    region = situation.region
    return {"spec": spec, "index": index, "name": situation.name, "robot": "wam7",
            "scene": situation.scene.objects, "start": np.asarray(situation.start),
            "goals": np.asarray(situation.goals), "goal_params": np.asarray(situation.goal_params),
            "region": (np.asarray(region.pose), np.asarray(region.bounds), np.asarray(region.offset)),
            "descriptor": np.asarray(situation.descriptor), "info": json.dumps(situation.info, sort_keys=True),
            "features": goal_features(situation, situation.goals)}


@functools.lru_cache(maxsize=1)
def _robot(name):
    from .. import robots

    return getattr(robots, name)()


def _scene(objects):
    from ..world import Scene

    scene = Scene()
    for o in objects:
        if o["type"] == "box":
            scene.add_box(size=o["size"], pose=o["pose"], name=o["name"])
        elif o["type"] == "sphere":
            scene.add_sphere(radius=o["radius"], pose=o["pose"], name=o["name"])
        elif o["type"] == "cylinder":
            scene.add_cylinder(radius=o["radius"], length=o["length"], pose=o["pose"], name=o["name"])
        elif o["type"] == "capsule":
            scene.add_capsule(radius=o["radius"], length=o["length"], pose=o["pose"], name=o["name"])
        else:
            raise _core.InvalidArgumentError(f"parallel dataset backends cannot ship a {o['type']} object")
    return scene


def _run_batch(payload, goal_indices):
    """Runs goals ``goal_indices`` of one situation payload; returns their rows."""
    from ..constraints import GoalRegion
    from .situations import GoalSetProblem

    spec = payload["spec"]
    pose, bounds, offset = payload["region"]
    problem = GoalSetProblem(robot=_robot(payload["robot"]), scene=_scene(payload["scene"]), start=payload["start"],
                             region=GoalRegion(pose, bounds, offset), goals=payload["goals"],
                             goal_params=payload["goal_params"], name=payload["name"])
    rows = []
    for g in goal_indices:
        cost, scores, r = run_goal(problem, g, spec.n_waypoints, spec.options)
        row = {"config": spec.config(), "situation": payload["name"], "situation_index": int(payload["index"]),
               "goal_index": int(g), "goal_param": float(payload["goal_params"][g]),
               "goal": [float(v) for v in payload["goals"][g]],
               "descriptor": [float(v) for v in payload["descriptor"]], "info": payload["info"]}
        row.update({f"f_{name}": float(v) for name, v in zip(FEATURE_NAMES, payload["features"][g])})
        row.update({"cost": float(cost), "smoothness": float(scores.get("smoothness", np.nan)),
                    "obstacle": float(scores.get("obstacle", np.nan)), "status": str(r.status),
                    "success": bool(r.success), "iterations": int(r.iterations), "time_s": float(r.time_s),
                    "seed": int(spec.seed), "versions": _versions()})
        rows.append(row)
    return rows


def read_dataset(path):
    """The rows of a dataset file as a list of dicts ([] if the file does not exist)."""
    if not os.path.exists(path):
        return []
    import pyarrow.parquet as pq

    return pq.read_table(path).to_pylist()


def _write(rows, path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = sorted(rows, key=lambda r: (r["config"], r["situation_index"], r["goal_index"]))
    tmp = f"{path}.tmp"
    pq.write_table(pa.Table.from_pylist(rows), tmp)
    os.replace(tmp, path)


def merge_datasets(paths, out):
    """Joins dataset files into ``out`` (one row per (config, situation, goal); later files win).
    Returns the number of rows written."""
    merged = {}
    for p in paths:
        for r in read_dataset(p):
            merged[tuple(r[k] for k in _KEY)] = r
    _write(list(merged.values()), out)
    return len(merged)


def build_dataset(spec, path=None, backend="process", workers=None, address=None, batch=8,
                  progress=None):
    """Runs every (situation, goal) of ``spec`` not already in ``path`` and returns all rows of
    the spec's configuration (sorted). ``path`` (Parquet) is rewritten after every finished
    batch of ``batch`` runs, so an interrupted build resumes. ``workers``: pool size (default
    the CPU count); ``address``: the Ray cluster (None starts a local instance); ``progress``:
    a bar on stderr (None: on a terminal only, :func:`legible.log.progress_enabled`)."""
    if backend not in BACKENDS:
        raise _core.InvalidArgumentError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if int(batch) < 1:
        raise _core.InvalidArgumentError(f"batch must be >= 1, got {batch}")
    config = spec.config()
    existing = read_dataset(path) if path else []
    done = {(r["situation_index"], r["goal_index"]) for r in existing if r["config"] == config}
    situations = _situations(spec)
    batches = []
    for i, s in enumerate(situations):
        todo = [g for g in range(len(s.goals)) if (i, g) not in done]
        if todo:
            payload = _payload(spec, i, s)
            batches += [(payload, todo[k:k + int(batch)]) for k in range(0, len(todo), int(batch))]
    n_todo = sum(len(b[1]) for b in batches)
    rows = list(existing)
    bar = progress_bar(total=n_todo, desc=f"goal-set CHOMP runs ({backend})", unit="run", progress=progress)

    def collect(new):
        rows.extend(new)
        bar.update(len(new))
        if path:
            _write(rows, path)

    try:
        if backend == "serial":
            for b in batches:
                collect(_run_batch(*b))
        elif backend == "process":
            import concurrent.futures as cf
            import multiprocessing as mp

            with cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn")) as pool:
                futures = [pool.submit(_run_batch, *b) for b in batches]
                for f in cf.as_completed(futures):
                    collect(f.result())
        else:
            _run_ray(batches, workers, address, collect)
    finally:
        bar.close()
    out = [r for r in rows if r["config"] == config]
    return sorted(out, key=lambda r: (r["situation_index"], r["goal_index"]))


def _run_ray(batches, workers, address, collect):
    try:
        import ray
    except ImportError as e:
        raise ImportError("backend='ray' needs Ray: pip install 'legible[ray]'") from e
    started = not ray.is_initialized()
    if started:
        kwargs = {"address": address} if address else {"num_cpus": workers}
        ray.init(include_dashboard=False, log_to_driver=False, **kwargs)
    try:
        remote = ray.remote(_run_batch)
        pending = [remote.remote(*b) for b in batches]
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            collect(ray.get(ready[0]))
    finally:
        if started:
            ray.shutdown()


def load_situations(rows, failure_factor=2.0):
    """Groups dataset rows into one :class:`~legible.learning.Situation` per situation (goals in
    index order). A run that did not succeed (collision or unmet goal set) is charged
    ``failure_factor`` times the largest successful cost of its situation when that is higher
    than its own cost, as the thesis charges unsuccessful runs the high cost of their last
    feasible trajectory; ``failure_factor=0`` keeps every final cost as reported. Situations
    without any successful run are dropped."""
    by = {}
    for r in rows:
        by.setdefault((r["config"], r["situation_index"]), []).append(r)
    out = []
    for key in sorted(by):
        rs = sorted(by[key], key=lambda r: r["goal_index"])
        ok = [r["cost"] for r in rs if r["success"]]
        if not ok:
            continue
        charge = failure_factor * max(ok)
        costs = [r["cost"] if r["success"] else max(r["cost"], charge) for r in rs]
        out.append(Situation(
            features=np.array([[r[f"f_{n}"] for n in FEATURE_NAMES] for r in rs]),
            costs=np.array(costs), goals=np.array([r["goal"] for r in rs]),
            descriptor=np.array(rs[0]["descriptor"]), name=rs[0]["situation"],
            goal_params=np.array([r["goal_param"] for r in rs]), info=json.loads(rs[0]["info"])))
    return out
