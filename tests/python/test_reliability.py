"""Reliability (issue 17): inputs that used to hang, crash or skip checks get exact answers
or typed errors; scenes edited during checks; the GIL-free per-call checks."""

import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import legible as lg


def run_isolated(code, timeout=60):
    """Runs code in a fresh interpreter (a hang or crash fails the test instead of the run)."""
    proc = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=timeout)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout


def test_concentric_spheres_give_the_exact_depth():
    # libccd's GJK/EPA never returned for this pair; the closed form gives r + R.
    out = run_isolated("""
        import numpy as np, legible as lg
        s = lg.Scene(); s.add_sphere(1.0)
        c = lg.CollisionChecker(lg.robots.wam7(), s)
        print(c.distance(np.zeros(7)), c.closest(np.zeros(7))["link"])
    """)
    d, link = out.split()
    # wam_link2 carries a 0.1 m sphere centred on the base origin.
    assert float(d) == pytest.approx(-1.1) and link == "wam_link2"


@pytest.mark.parametrize("shape", ["box", "cylinder", "capsule", "sphere"])
def test_sphere_pairs_agree_with_the_distance_to_the_surface(shape):
    wam = lg.robots.wam7()
    s = lg.Scene()
    adders = {"box": lambda: s.add_box([0.2, 0.2, 0.2], position=[0, 0, 1.5]),
              "cylinder": lambda: s.add_cylinder(0.1, 0.2, position=[0, 0, 1.5]),
              "capsule": lambda: s.add_capsule(0.1, 0.0, position=[0, 0, 1.5]),
              "sphere": lambda: s.add_sphere(0.1, position=[0, 0, 1.5])}
    adders[shape]()
    c = lg.CollisionChecker(wam, s, self_collision=False)
    r = c.closest(np.zeros(7))
    # The reported points are `distance` apart, whatever pair is nearest.
    assert np.linalg.norm(r["points"][0] - r["points"][1]) == pytest.approx(abs(r["distance"]), abs=1e-6)
    assert 0.0 < r["distance"] < 1.5


def wall_checker():
    s = lg.Scene()
    s.add_box([0.1, 2.0, 2.0], position=[0.5, 0.0, 0.0], name="wall")
    return lg.CollisionChecker(lg.robots.wam7(), s), s


def test_fine_resolutions_never_skip_checks():
    c, _ = wall_checker()
    q0, q1 = np.zeros(7), np.zeros(7)
    q0[[0, 1]] = [-1.5, 1.0]
    q1[[0, 1]] = [1.5, 1.0]
    assert not c.check_segment(q0, q1, 0.01)["collision_free"]
    assert not c.check_segment(q0, q1, 1e-6)["collision_free"]
    for res in (1e-10, 1e-12, 5e-324):
        with pytest.raises(lg.InvalidArgumentError, match="too fine"):
            c.check_segment(q0, q1, res)
        with pytest.raises(lg.InvalidArgumentError, match="too fine"):
            c.check_path(np.stack([q0, q1]), res)


def test_plan_functional_rejects_a_motion_step_too_fine_to_check():
    with pytest.raises(lg.InvalidArgumentError, match="minimum"):
        lg.plan_functional(lg.robots.wam7(), None, np.zeros(7), np.full(7, 0.1),
                           resolution=1e-9, time_limit=0.1)


def test_scene_edited_while_another_thread_checks():
    c, scene = wall_checker()
    traj = np.linspace(np.zeros(7), np.full(7, 0.5), 40)
    stop = threading.Event()
    results = []

    def check():
        while not stop.is_set():
            results.append(c.check_path(traj, 0.01)["collision_free"])
            results.append(c.distance(traj[-1]))

    worker = threading.Thread(target=check)
    worker.start()
    for k in range(300):
        scene.add_box([0.1, 0.1, 0.1], position=[0.3, 0.3, 0.3 + 0.001 * k], name=f"b{k}")
        if k % 3 == 0:
            scene.remove(f"b{k}")
        scene.set_pose("wall", position=[0.5 + 0.001 * (k % 7), 0, 0])
    stop.set()
    worker.join()
    assert results
    # After the edits, a check sees the final scene.
    assert c.in_collision(np.zeros(7)) == lg.CollisionChecker(lg.robots.wam7(), scene).in_collision(np.zeros(7))


def test_checks_release_the_gil():
    # A Python thread keeps running while another one is inside long checks: with the GIL held
    # it would get control only between calls (a handful of ticks), not every millisecond.
    import time
    c, _ = wall_checker()
    traj = np.linspace(np.full(7, -0.2), np.full(7, 0.2), 2000)
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    calls, t0 = 0, time.monotonic()
    while time.monotonic() - t0 < 0.3:
        # Free segment (about 4e4 checks, tens of milliseconds per call).
        assert c.check_segment(traj[0], traj[-1], 1e-5)["collision_free"]
        c.distance(np.zeros(7))
        calls += 1
    done.set()
    t.join()
    assert len(ticks) > 3 * calls + 20, (len(ticks), calls)


@pytest.mark.parametrize("kind", ["self_parent", "loop"])
def test_urdf_cycles_are_rejected_naming_the_joint(kind):
    joints = {
        "self_parent": '<joint name="j_bad" type="revolute"><parent link="b"/><child link="b"/>'
                       '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
                       '<joint name="j_c" type="revolute"><parent link="a"/><child link="c"/>'
                       '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>',
        "loop": '<joint name="j_bad" type="revolute"><parent link="c"/><child link="b"/>'
                '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
                '<joint name="j_c" type="revolute"><parent link="b"/><child link="c"/>'
                '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>',
    }[kind]
    links = '<link name="a"/><link name="b"/><link name="c"/><link name="d"/>'
    base = ('<joint name="j_d" type="revolute"><parent link="a"/><child link="d"/>'
            '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    xml = f'<robot name="cyc">{links}{base}{joints}</robot>'
    out = run_isolated(f"""
        import legible as lg
        try:
            lg.Robot.from_urdf({xml!r}, base="a", tip="d")
            print("loaded")
        except lg.ModelError as e:
            print("ModelError", e)
    """)
    assert out.startswith("ModelError") and "cycle" in out and "j_" in out, out


def test_deeply_nested_xml_is_rejected_fast():
    xml = '<robot name="deep">' + "<a>" * 20000 + "</a>" * 20000 + "</robot>"
    with pytest.raises(lg.ModelError, match="nest"):
        lg.Robot.from_urdf(xml, base="a", tip="b")


@pytest.mark.parametrize("add", [
    lambda s: s.add_box([1e300, 1, 1]),
    lambda s: s.add_sphere(1e4),
    lambda s: s.add_sphere(0.1, position=[1e6, 0, 0]),
    lambda s: s.add_mesh(np.eye(3), [[0, 1, 2]], scale=1e299),
    lambda s: s.add_mesh(np.zeros((3, 3)), [[0, 1, 2]]),
    lambda s: s.add_mesh(np.zeros((0, 3)), np.zeros((0, 3), dtype=int)),
])
def test_scene_rejects_absurd_and_degenerate_shapes_naming_the_object(add):
    s = lg.Scene()
    with pytest.raises(lg.InvalidArgumentError, match="scene object|triangles|mesh"):
        add(s)
    assert len(s) == 0


def test_degenerate_triangles_are_left_out_of_the_model():
    # A tetrahedron plus a zero-area triangle: the checker measures the tetrahedron.
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float) * 0.2
    tris = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3], [0, 0, 1]]
    s = lg.Scene()
    s.add_mesh(v, tris, position=[0.0, 0.0, 1.6])
    d = lg.CollisionChecker(lg.robots.wam7(), s, self_collision=False).distance(np.zeros(7))
    assert 0.0 < d < 1.6


def test_package_uri_cannot_leave_its_package(tmp_path):
    (tmp_path / "pkg").mkdir()
    (tmp_path / "x.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    xml = ('<robot name="r"><link name="a"/><link name="b"><collision><geometry>'
           '<mesh filename="package://pkg/../x.obj"/></geometry></collision></link>'
           '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
           '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    with pytest.raises(lg.FileError, match="leaves its package"):
        lg.Robot.from_urdf(xml, base="a", tip="b", package_dirs=[str(tmp_path)])


@pytest.mark.parametrize("planner", ["informed_rrt_star", "bit_star", "kpiece", "bkpiece"])
def test_planners_brought_back_solve_the_wam_around_a_wall(planner):
    # They crashed in round 1 (libompl bound to the module's exported Eigen code); the module
    # now exports PyInit__core only. Each runs in a fresh interpreter so a crash fails here.
    out = run_isolated(f"""
        import numpy as np, legible as lg
        wam = lg.robots.wam7()
        s = lg.Scene()
        s.add_box([0.1, 0.6, 0.6], position=[0.55, 0.0, 0.3], name="wall")
        start, goal = np.zeros(7), np.zeros(7)
        start[[0, 1]] = [-0.9, 1.0]
        goal[[0, 1]] = [0.9, 1.0]
        runs = [lg.plan_functional(wam, s, start, goal, planner={planner!r}, time_limit=1.5,
                                   seed=2, n_waypoints=30) for _ in range(2)]
        r = runs[0]
        c = lg.CollisionChecker(wam, s)
        assert c.in_collision(0.5 * (start + goal)), "the straight line must hit the wall"
        ok = r.success and len(r.trajectory) == 30
        print(r.success, r.status, c.check_path(r.trajectory, 0.002)["collision_free"] if ok else None,
              ok and np.array_equal(r.trajectory[0], start), ok and np.array_equal(r.trajectory[-1], goal))
    """, timeout=120)
    success, status, free, starts, ends = out.split()
    assert success == "True" and status == "solved" and free == "True", out
    assert starts == "True" and ends == "True"


def test_informed_planners_refuse_continuous_joints():
    xml = ('<robot name="wheel"><link name="a"/><link name="b"><collision><geometry>'
           '<box size="0.1 0.1 0.1"/></geometry></collision></link>'
           '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
           '<origin xyz="0.3 0 0"/><axis xyz="0 0 1"/></joint></robot>')
    wheel = lg.Robot.from_urdf(xml, base="a", tip="b")
    for planner in ("bit_star", "informed_rrt_star"):
        with pytest.raises(lg.InvalidArgumentError, match="continuous"):
            lg.plan_functional(wheel, None, np.zeros(1), np.full(1, 0.5), planner=planner, time_limit=0.2)


def test_coincident_boxes_of_a_folded_chain_have_a_distance():
    # Four boxes, folded so that links 1 and 3 coincide exactly: libccd's EPA threw an untyped
    # RuntimeError ("degenerate (zero-area) triangle") for that pair.
    links = ['<link name="l0"/>']
    joints = []
    for i in range(1, 5):
        links.append(f'<link name="l{i}"><collision><origin xyz="0 0 0.1"/><geometry>'
                     '<box size="0.1 0.1 0.2"/></geometry></collision></link>')
        axis = "0 1 0" if i % 2 else "1 0 0"
        joints.append(f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/>'
                      f'<origin xyz="0 0 0.2"/><axis xyz="{axis}"/>'
                      '<limit lower="-3.2" upper="3.2" effort="1" velocity="1"/></joint>')
    xml = f'<robot name="boxes">{"".join(links)}{"".join(joints)}</robot>'
    robot = lg.Robot.from_urdf(xml, base="l0", tip="l4")
    c = lg.CollisionChecker(robot, lg.Scene())
    q = np.array([0.0, 0.0, np.pi, np.pi])
    d = c.distance(q)
    assert d < 0.0 and c.in_collision(q)


def test_four_threads_of_mixed_planners_match_sequential_runs():
    # Shared robot and scene; every job is seeded and not time-bound, so results are bitwise
    # reproducible and must not depend on what the other threads do.
    wam = lg.robots.wam7()
    scene = lg.Scene()
    scene.add_box([0.1, 0.6, 0.6], position=[0.55, 0.0, 0.3], name="wall")
    start, goal = np.zeros(7), np.zeros(7)
    start[[0, 1]] = [-0.9, 1.0]
    goal[[0, 1]] = [0.9, 1.0]
    checker = lg.CollisionChecker(wam, scene)
    traj = np.linspace(start, goal, 50)

    def job(k):
        kind = k % 4
        if kind == 0:
            r = lg.plan_functional(wam, scene, start, goal, seed=k, time_limit=5.0, simplify=False,
                                   n_waypoints=20)
            return r.trajectory
        if kind == 1:
            return np.array([checker.distance(q) for q in traj])
        if kind == 2:
            q, _ = wam.ik(wam.link_pose(goal, None)[:3, 3], seed=k, restarts=2)
            return np.asarray(q)
        return np.array(list(checker.in_collision_batch(traj)), dtype=float)

    sequential = [job(k) for k in range(8)]
    parallel = [None] * 8

    def worker(w):
        for k in range(w, 8, 4):
            parallel[k] = job(k)

    threads = [threading.Thread(target=worker, args=(w,)) for w in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(8):
        np.testing.assert_array_equal(parallel[k], sequential[k])
