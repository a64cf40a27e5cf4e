"""Property-based fuzzing of legible's public entry points (issue 17).

Hypothesis draws plain, picklable *specs* (robot names or URDF text, scene object lists,
configurations with NaN/inf/wrong shapes and dtypes, options at and past their bounds); a
worker process builds the objects and makes the call. The parent never imports legible, so a
segfault, an abort or a hang kills only the worker: it is then counted as a finding and the
worker is restarted. Every call is classified as

  ok        returned, and the result keeps its invariants
  rejected  raised one of the project's error types, ValueError or TypeError
  untyped   raised anything else (e.g. pybind11's RuntimeError)
  broken    returned a result that breaks an invariant (NaN in a returned array, success=True
            with a trajectory that violates its own limits or endpoints, a status outside the
            closed set, a time limit overrun by more than 10 % + 10 ms ...)
  crash     the worker died
  hang      the worker did not answer within the timeout
"""

import multiprocessing
import os
import time
import traceback

import numpy as np
from hypothesis import strategies as st

FAILURES = ("untyped", "broken", "crash", "hang")

STATUSES = {"converged", "iteration_limit", "time_limit", "solved", "no_solution",
            "start_in_collision", "goal_in_collision", "goal_unreachable",
            "constraints_infeasible", "trust_region_infeasible", "stalled", "stopped"}

# ------------------------------------------------------------------ strategies (parent side)

EXTREME = [0.0, -0.0, 1e-300, 5e-324, 1e-12, 1e300, -1e300, 1.8e308, float("nan"),
           float("inf"), float("-inf"), 1e154, -1.0]
finite_small = st.floats(-3.0, 3.0, allow_nan=False)
any_float = st.one_of(finite_small, finite_small, finite_small, st.sampled_from(EXTREME),
                      st.floats(allow_nan=True, allow_infinity=True))
size_float = st.one_of(st.floats(0.01, 0.5), st.floats(0.01, 0.5), st.floats(0.01, 0.5), st.sampled_from(EXTREME))

ROBOTS = {"wam7": 7, "point2": 2, "planar3": 3}


def array_like(dof, elements=any_float):
    """A configuration: usually (dof,) floats, sometimes a wrong shape, dtype or type."""
    good = st.lists(elements, min_size=dof, max_size=dof).map(lambda v: np.array(v, dtype=float))
    # one_of flattens nested one_ofs and picks a branch uniformly: weight by a drawn integer.
    return st.integers(0, 9).flatmap(lambda k: good if k < 6 else _malformed(dof))


def _malformed(dof):
    return st.one_of(
        st.lists(finite_small, min_size=0, max_size=dof + 2).map(np.array),
        st.just(np.zeros(())), st.just(np.zeros((1, dof))), st.just(np.zeros(0)),
        st.just(np.zeros(dof, dtype=np.int64)), st.just(np.zeros(dof, dtype=complex) + 1j),
        st.just(np.zeros(dof, dtype=np.float32)), st.just(np.ones(dof, dtype=bool)),
        st.just(np.asfortranarray(np.zeros((dof, 1)))[:, 0]), st.just(np.arange(2 * dof, dtype=float)[::2]),
        st.just(["a"] * dof), st.just(None), st.just("q"), st.just([[0.0] * dof] * 2))


@st.composite
def urdf_text(draw):
    """A chain (or tree, or a graph with cycles) of 1-5 links, then maybe a textual mutation."""
    n = draw(st.integers(1, 5))
    links, joints = ['<link name="l0"/>'], []
    for i in range(1, n + 1):
        geom = draw(st.sampled_from(["", "box", "sphere", "cylinder"]))
        a, b, c = draw(size_float), draw(size_float), draw(size_float)
        g = {"": "", "box": f'<box size="{a} {b} {c}"/>', "sphere": f'<sphere radius="{a}"/>',
             "cylinder": f'<cylinder radius="{a}" length="{b}"/>'}[geom]
        body = f"<collision><geometry>{g}</geometry></collision>" if g else ""
        links.append(f'<link name="l{i}">{body}</link>')
        # Mostly well-formed (so that loading gets past urdfdom), sometimes hostile.
        hostile = draw(st.integers(0, 3)) == 0
        parent = draw(st.integers(0, n)) if hostile else i - 1  # a random parent may close a cycle
        jtype = draw(st.sampled_from(["revolute", "prismatic", "continuous", "fixed", "floating", "bogus"]
                                     if hostile else ["revolute", "revolute", "prismatic", "continuous", "fixed"]))
        lo, hi = draw(st.sampled_from([(1, -1), (0, 0), (-1e300, 1e300), ("nan", 1)] if hostile else [(-1, 1), (-2, 0.5)]))
        axis = draw(st.sampled_from(["0 0 0", "nan 0 1", "1e300 0 0"] if hostile else ["0 0 1", "1 0 0", "0 1 1"]))
        xyz = draw(st.sampled_from(["0 0 0", "1e300 0 0", "nan 0 0"] if hostile else ["0 0 0.2", "0.1 0 0.3"]))
        joints.append(f'<joint name="j{i}" type="{jtype}"><parent link="l{parent}"/>'
                      f'<child link="l{i}"/><origin xyz="{xyz}"/><axis xyz="{axis}"/>'
                      f'<limit lower="{lo}" upper="{hi}" effort="1" velocity="1"/></joint>')
    text = f'<robot name="fz">{"".join(links)}{"".join(joints)}</robot>'
    for _ in range(draw(st.sampled_from([0, 0, 0, 1, 2]))):
        if not text:
            break
        pos = draw(st.integers(0, len(text) - 1))
        op = draw(st.sampled_from(["delete", "insert", "duplicate"]))
        if op == "delete":
            text = text[:pos] + text[pos + draw(st.integers(1, 12)):]
        elif op == "insert":
            text = text[:pos] + draw(st.sampled_from(['"', "<", ">", "/>", "<a>", "&", "\x00", "é"])) + text[pos:]
        else:
            text = text[:pos] + text[pos:pos + 40] + text[pos:]
    tip = f"l{draw(st.one_of(st.just(n), st.integers(0, n + 1)))}"
    return text, tip


@st.composite
def scene_spec(draw, max_objects=4):
    objects = []
    for _ in range(draw(st.integers(0, max_objects))):
        kind = draw(st.sampled_from(["box", "sphere", "cylinder", "capsule", "mesh", "mesh_degenerate"]))
        sizes = [draw(size_float) for _ in range(3)]
        position = draw(st.lists(st.one_of(st.floats(-1.0, 1.0), st.sampled_from(EXTREME)), min_size=3, max_size=3))
        orientation = draw(st.sampled_from([None, [0, 0, 0, 1], [0, 0, 0.7071068, 0.7071068],
                                            [0, 0, 0, 2], [float("nan")] * 4, [0, 0, 0, 0]]))
        objects.append((kind, sizes, position, orientation))
    return objects


def options_value(good, bad):
    return st.one_of(*[st.just(g) for g in good], st.sampled_from(bad))


# ------------------------------------------------------------------ worker side

_cache = {}


def _robot(spec):
    import legible as lg
    if spec not in _cache:
        _cache[spec] = {"wam7": lg.robots.wam7, "point2": lambda: lg.robots.PointRobot(2),
                        "planar3": lambda: lg.robots.PlanarArm([0.5, 0.4, 0.3])}[spec]()
    return _cache[spec]


def _scene(objects):
    import legible as lg
    s = lg.Scene()
    for kind, sizes, position, orientation in objects:
        a, b, c = sizes
        try:
            if kind == "box":
                s.add_box([a, b, c], position=position, orientation=orientation)
            elif kind == "sphere":
                s.add_sphere(a, position=position)
            elif kind == "cylinder":
                s.add_cylinder(a, b, position=position, orientation=orientation)
            elif kind == "capsule":
                s.add_capsule(a, b, position=position, orientation=orientation)
            elif kind == "mesh":
                v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
                s.add_mesh(v, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], scale=a,
                           position=position, orientation=orientation)
            else:
                s.add_mesh(np.zeros((3, 3)), [[0, 1, 2]], position=position)
        except (ValueError, TypeError):
            pass  # rejected objects are left out; the scene stays usable
    return s


def _finite_arrays(obj, where, out):
    """Appends a violation for every NaN in a returned array (inf is allowed: 'no pair')."""
    if isinstance(obj, np.ndarray) and obj.dtype.kind == "f" and np.isnan(obj).any():
        out.append(f"NaN in returned array {where}")
    elif isinstance(obj, float) and np.isnan(obj):
        out.append(f"NaN returned as {where}")
    elif isinstance(obj, dict):
        for k, v in obj.items():
            _finite_arrays(v, f"{where}[{k!r}]", out)
    elif isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            _finite_arrays(v, f"{where}[{i}]", out)


# The target, 1.1 x limit + 10 ms, is a measurement: the long profile (run_long.py,
# which sets STRICT_TIME before its worker forks) records overruns of it as findings. The short
# profile in `make test` runs on loaded machines, so there a time limit is only a hang guard.
STRICT_TIME = False


def allowed_time(time_limit):
    return 1.1 * time_limit + 0.010 if STRICT_TIME else time_limit + 2.0


def _check_result(res, robot, start, goal, time_limit, out, check_limits=True):
    """Invariants every planner's Result must keep."""
    if res.status not in STATUSES:
        out.append(f"status {res.status!r} outside the closed set")
    traj = np.asarray(res.trajectory)
    _finite_arrays(traj, "trajectory", out)
    for name in ("time_s", "path_length", "constraint_violation"):
        v = getattr(res, name)
        if np.isnan(v):
            out.append(f"NaN in result.{name}")
    if time_limit is not None and res.time_s > allowed_time(time_limit):
        out.append(f"time limit {time_limit} s overrun: {res.time_s:.3f} s")
    if res.success:
        if traj.ndim != 2 or traj.shape[0] < 2 or not np.isfinite(traj).all():
            out.append("success=True with an empty or non-finite trajectory")
            return
        if start is not None and not np.allclose(traj[0], start, atol=1e-9):
            out.append("success=True but the trajectory does not start at start")
        goals = None if goal is None else np.asarray(goal, float).reshape(-1, traj.shape[1])
        if goals is not None and not any(np.allclose(traj[-1], g, atol=1e-6) for g in goals):
            out.append("success=True but the trajectory does not end at the goal (or any goal of the set)")
        if check_limits:
            lo, hi = (np.asarray(x) for x in robot.joint_limits)
            if traj.shape[1] == lo.size and ((traj < lo - 1e-9) | (traj > hi + 1e-9)).any():
                out.append("success=True with a trajectory outside the joint limits")
        if not res.collision_free:
            out.append("success=True but collision_free=False")


def _call(entry, args):
    """Runs one entry point in the worker; returns a list of invariant violations."""
    import legible as lg
    out = []
    if entry == "robot.from_urdf":
        text, tip = args
        r = lg.Robot.from_urdf(text, base="l0", tip=tip)
        q = np.zeros(r.dof)
        _finite_arrays(np.asarray(r.fk(q)), "fk", out)
        if r.dof < 1:
            out.append("a robot without joints loaded")
    elif entry == "scene.add":
        s = _scene(args)
        if len(s):
            lo, hi = s.bounds()
            if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
                out.append("non-finite scene bounds")
    elif entry == "robot.kinematics":
        spec, q, link = args
        r = _robot(spec)
        _finite_arrays(r.link_pose(q, link), "link_pose", out)
        _finite_arrays(r.jacobian(q), "jacobian", out)
    elif entry == "robot.ik":
        spec, target, restarts = args
        r = _robot(spec)
        res = r.ik(target, restarts=restarts, position_only=np.ndim(target) == 1)
        q, ok = res
        _finite_arrays(np.asarray(q), "ik q", out)
        if ok and not res.position_error <= 1e-4:
            out.append("ik success with a large position error")
    elif entry in ("checker.in_collision", "checker.distance", "checker.closest"):
        spec, objects, q, self_collision = args
        c = lg.CollisionChecker(_robot(spec), _scene(objects), self_collision=self_collision)
        method = entry.split(".")[1]
        _finite_arrays(getattr(c, method)(q), method, out)
    elif entry == "checker.check_path":
        spec, objects, traj, resolution = args
        c = lg.CollisionChecker(_robot(spec), _scene(objects))
        rep = c.check_path(traj, resolution)
        if rep["collision_free"]:
            if any(c.in_collision(row) for row in np.asarray(traj, float)):
                out.append("check_path says collision_free but a waypoint collides")
    elif entry == "plan_functional":
        spec, objects, start, goal, opts = args
        r = _robot(spec)
        res = lg.plan_functional(r, _scene(objects), start, goal, **opts)
        _check_result(res, r, start, goal, opts.get("time_limit"), out)
        if res.success:
            c = lg.CollisionChecker(r, _scene(objects))
            if not c.check_path(res.trajectory, 0.02)["collision_free"]:
                out.append("plan_functional success=True with a colliding trajectory")
    elif entry == "chomp":
        spec, objects, start, goal, opts = args
        r = _robot(spec)
        res = lg.chomp(r, _scene(objects), start, goal, **opts)
        _check_result(res, r, start, goal, opts.get("time_limit_s"), out)
    elif entry == "observer":
        goals, traj, goal_index, prior = args
        obs = lg.Observer(goals, prior=prior)
        _finite_arrays(obs.goal_probabilities(traj), "goal_probabilities", out)
        _finite_arrays(obs.legibility(traj, goal_index), "legibility", out)
    elif entry == "resample_uniform":
        path, n = args
        res = lg.resample_uniform(path, n)
        _finite_arrays(np.asarray(res), "resample_uniform", out)
    elif entry == "distance_field":
        objects, resolution = args
        s = _scene(objects)
        if len(s):
            f = lg.DistanceField(s, resolution=resolution)
            _finite_arrays(f.value(np.zeros(3)), "field value", out)
    elif entry == "orientation_constraint":
        spec, tip_axis, world_axis, traj = args
        c = lg.OrientationConstraint(_robot(spec), tip_axis, world_axis)
        _finite_arrays(c.value(traj), "constraint value", out)
    else:
        import fuzz_files
        return fuzz_files.call(entry, args)
    return out


def _typed(exc):
    import legible as lg
    return isinstance(exc, (lg.InvalidArgumentError, lg.ModelError, lg.FileError, lg.PlanningError,
                            ValueError, TypeError))


def _serve(conn, quiet=True):
    if quiet:  # urdfdom and OMPL print every parse error to stderr
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 2)
    import legible  # noqa: F401  (imported once per worker)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    while True:
        try:
            entry, args = conn.recv()
        except EOFError:
            return
        try:
            broken = _call(entry, args)
            reply = ("broken", "; ".join(broken)) if broken else ("ok", "")
        except Exception as e:  # classified, not swallowed: the parent records it
            kind = "rejected" if _typed(e) else "untyped"
            detail = f"{type(e).__module__}.{type(e).__name__}: {e}"[:400]
            if kind == "untyped":
                detail += "\n" + traceback.format_exc(limit=4)[-600:]
            reply = (kind, detail)
        conn.send(reply)


class Worker:
    """One fuzzing worker process, restarted after a crash or a hang."""

    def __init__(self, timeout):
        self.timeout = timeout
        self._ctx = multiprocessing.get_context("fork")
        self.proc = None
        self._start()

    def _start(self):
        self.conn, child = self._ctx.Pipe()
        self.proc = self._ctx.Process(target=_serve, args=(child,), daemon=True)
        self.proc.start()
        child.close()

    def _restart(self):
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join()
        self._start()

    def call(self, entry, args):
        t0 = time.monotonic()
        try:
            self.conn.send((entry, args))
        except (BrokenPipeError, OSError):
            self._restart()
            self.conn.send((entry, args))
        if self.conn.poll(self.timeout):
            try:
                return self.conn.recv() + (time.monotonic() - t0,)
            except EOFError:
                pass
        else:
            self._restart()
            return ("hang", f"no answer within {self.timeout} s", time.monotonic() - t0)
        self.proc.join(5)
        code = self.proc.exitcode
        self._restart()
        return ("crash", f"worker died (exit code {code})", time.monotonic() - t0)

    def close(self):
        if self.proc is not None and self.proc.is_alive():
            self.conn.close()
            self.proc.join(5)
            if self.proc.is_alive():
                self.proc.kill()
                self.proc.join()


# ------------------------------------------------------------------ entry-point strategies


def mostly_valid(dof):
    """A configuration that is usually well-formed (so the planners run), sometimes not."""
    good = st.lists(st.floats(-1.0, 1.0), min_size=dof, max_size=dof).map(np.array)
    return st.integers(0, 9).flatmap(lambda k: good if k < 8 else _malformed(dof))


def option(good, bad):
    """An option value: good four times in five."""
    return st.integers(0, 4).flatmap(lambda k: st.sampled_from(good if k < 4 else bad))


@st.composite
def plan_functional_args(draw):
    spec = draw(st.sampled_from(["point2", "planar3", "wam7"]))
    dof = ROBOTS[spec]
    opts = {"time_limit": draw(option([0.05, 0.2], [0.0, -1.0, float("nan"), 1e-9])),
            "n_waypoints": draw(option([10, 2], [1, 0, -5, 100000])),
            "planner": draw(st.sampled_from(["rrt_connect", "rrt_star", "prm", "rrt", "lazy_prm_star", "bogus"]))}
    if draw(st.booleans()):
        opts["resolution"] = draw(option([0.05], [1e-12, 0.0, -0.1, float("inf"), 5e-324]))
    if draw(st.booleans()):
        opts["goal_tolerance"] = draw(option([1e-6], [0.0, float("nan"), 1e300]))
    start = draw(mostly_valid(dof))
    goal = draw(st.one_of(mostly_valid(dof), mostly_valid(dof),
                          st.lists(st.lists(st.floats(-1.0, 1.0), min_size=dof, max_size=dof),
                                   min_size=0, max_size=3).map(np.array)))
    return spec, draw(scene_spec(3)), start, goal, opts


@st.composite
def chomp_args(draw):
    spec = draw(st.sampled_from(["point2", "planar3", "wam7"]))
    dof = ROBOTS[spec]
    opts = {"n_waypoints": draw(option([10, 3], [2, 0, -1])),
            "max_iterations": draw(option([5, 20], [0, -1, 2**31 - 1])),
            "time_limit_s": draw(option([0.3], [0.0, float("nan"), -1.0]))}
    if draw(st.booleans()):
        opts["eta"] = draw(option([1.0, 10.0], [0.0, 5e-324, float("inf"), -1.0]))
    if draw(st.booleans()):
        opts["collision_check_resolution"] = draw(option([0.02], [1e-12, 0.0, float("nan")]))
    start = draw(mostly_valid(dof))
    goal = draw(mostly_valid(dof))
    return spec, draw(scene_spec(3)), start, goal, opts


@st.composite
def checker_args(draw):
    spec = draw(st.sampled_from(list(ROBOTS)))
    return spec, draw(scene_spec()), draw(array_like(ROBOTS[spec])), draw(st.booleans())


@st.composite
def check_path_args(draw):
    spec = draw(st.sampled_from(list(ROBOTS)))
    dof = ROBOTS[spec]
    n = draw(st.integers(0, 6))
    traj = draw(st.one_of(
        st.lists(st.lists(st.floats(-2, 2), min_size=dof, max_size=dof), min_size=n, max_size=n).map(np.array),
        st.just(np.full((3, dof), np.nan)), st.just(np.zeros((2, dof + 1))), st.just(np.zeros(dof))))
    res = draw(options_value([0.05, 0.01], [1e-12, 0.0, -1.0, float("nan"), float("inf"), 5e-324, 1e-7]))
    return spec, draw(scene_spec()), traj, res


@st.composite
def kinematics_args(draw):
    spec = draw(st.sampled_from(list(ROBOTS)))
    link = draw(st.one_of(st.integers(-3, 12), st.sampled_from([2**40, -2**40, 2**63 - 1, "wam_hand", "nope", "\udcff", None, 1.5])))
    return spec, draw(array_like(ROBOTS[spec])), link


@st.composite
def ik_args(draw):
    spec = draw(st.sampled_from(["planar3", "wam7"]))
    target = draw(st.one_of(st.lists(st.floats(-1.2, 1.2), min_size=3, max_size=3).map(np.array),
                            st.lists(any_float, min_size=3, max_size=3).map(np.array),
                            st.just(np.eye(4)), st.just(np.full((4, 4), np.nan)), st.just(np.zeros((4, 4)))))
    restarts = draw(options_value([0, 2], [-1, 10**9]))
    return spec, target, restarts


@st.composite
def observer_args(draw):
    k = draw(st.integers(0, 3))
    dim = draw(st.integers(1, 3))
    goals = np.array(draw(st.lists(st.lists(any_float, min_size=dim, max_size=dim), min_size=k, max_size=k)))
    n = draw(st.integers(0, 6))
    traj = np.array(draw(st.lists(st.lists(any_float, min_size=dim, max_size=dim), min_size=n, max_size=n)))
    prior = draw(st.one_of(st.none(), st.lists(any_float, min_size=k, max_size=k)))
    return goals, traj, draw(st.integers(-1, 3)), prior


@st.composite
def resample_args(draw):
    n_rows = draw(st.integers(0, 5))
    dof = draw(st.integers(1, 3))
    path = np.array(draw(st.lists(st.lists(any_float, min_size=dof, max_size=dof), min_size=n_rows, max_size=n_rows)))
    return path, draw(st.one_of(st.integers(-2, 20), st.just(10**7)))


@st.composite
def distance_field_args(draw):
    return draw(scene_spec(2)), draw(options_value([0.05, 0.1], [1e-6, 0.0, -1.0, float("nan"), 1e-3]))


@st.composite
def constraint_args(draw):
    spec = draw(st.sampled_from(["planar3", "wam7"]))
    axis = st.lists(any_float, min_size=3, max_size=3)
    dof = ROBOTS[spec]
    n = draw(st.integers(0, 5))
    traj = np.array(draw(st.lists(st.lists(any_float, min_size=dof, max_size=dof), min_size=n, max_size=n)))
    return spec, draw(axis), draw(axis), traj


ENTRY_POINTS = {
    "robot.from_urdf": urdf_text(),
    "scene.add": scene_spec(6),
    "robot.kinematics": kinematics_args(),
    "robot.ik": ik_args(),
    "checker.in_collision": checker_args(),
    "checker.distance": checker_args(),
    "checker.closest": checker_args(),
    "checker.check_path": check_path_args(),
    "plan_functional": plan_functional_args(),
    "chomp": chomp_args(),
    "observer": observer_args(),
    "resample_uniform": resample_args(),
    "distance_field": distance_field_args(),
    "orientation_constraint": constraint_args(),
}

# The file loaders and the CLI (tests/fuzz/fuzz_files.py).
import fuzz_files  # noqa: E402

ENTRY_POINTS.update(fuzz_files.ENTRY_POINTS)

# Entry points whose code belongs to the planning-core rooms (chomp, observer): their findings
# are reported, not fixed here.
CORE_ROOMS = {"chomp", "observer"}
