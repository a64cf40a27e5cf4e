"""The sphere checker against FCL (the reference) from Python: a hand-built scene, every
MotionBenchMaker Panda scenario with 10,000 random configurations each (when `make bench-data`
has fetched the data; skipped with a message otherwise), the automatic choice, and planning
through it with an independent check of the returned path."""

import os

import numpy as np
import pytest

import legible as lg
from legible import motion_bench_maker as mbm

SCENARIOS = ["bookshelf_small", "bookshelf_tall", "bookshelf_thin", "box", "cage", "table_pick",
             "table_under_pick"]
# Disagreements with FCL are allowed only within this distance of contact (m): FCL's
# sphere-box and sphere-cylinder tests go through libccd's GJK with a tolerance.
MARGIN = 1e-6


def _mbm_missing():
    """Why the MotionBenchMaker Panda data is unavailable, or None."""
    try:
        folder = os.path.join(mbm.motion_bench_maker_dir(), "panda")
    except lg.FileError as e:
        return str(e)
    return None if os.path.isdir(folder) else f"no panda folder in {os.path.dirname(folder)}: run `make bench-data`"


needs_mbm = pytest.mark.skipif(_mbm_missing() is not None, reason=str(_mbm_missing()))


def random_configurations(robot, n, seed):
    lo, hi = robot.joint_limits
    return np.random.default_rng(seed).uniform(lo, hi, size=(n, robot.dof))


def disagreements(robot, scene, qs):
    """Configurations where the two checkers differ, with the sphere checker's distance there."""
    spheres = lg.SphereCollisionChecker(robot, scene)
    fcl = lg.CollisionChecker(robot, scene)
    a = spheres.in_collision_batch(qs)
    b = fcl.in_collision_batch(qs)
    return a, [spheres.distance(q) for q in qs[a != b]]


def mixed_scene():
    scene = lg.Scene()
    scene.add_box(size=(0.8, 1.2, 0.05), position=(0.6, 0.0, -0.05), name="table")
    scene.add_box(size=(0.1, 0.3, 0.4), position=(0.5, 0.3, 0.3), orientation=(0.2, -0.1, 0.3, np.sqrt(0.86)))
    scene.add_sphere(radius=0.1, position=(0.3, -0.4, 0.5))
    scene.add_cylinder(radius=0.04, length=0.3, position=(0.45, -0.15, 0.15))
    scene.add_capsule(radius=0.05, length=0.4, position=(0.0, 0.5, 0.6), orientation=(np.sqrt(0.5), 0, 0, np.sqrt(0.5)))
    return scene


def test_point_robot_agrees_with_fcl_on_every_primitive():
    robot = lg.PointRobot(3, radius=0.05, bound=1.0)
    scene = mixed_scene()
    qs = random_configurations(robot, 4000, 0)
    hits, near = disagreements(robot, scene, qs)
    assert 0.02 < hits.mean() < 0.5
    assert all(abs(d) < MARGIN for d in near), near


def test_choice_and_errors():
    wam = lg.robots.wam7()
    point = lg.PointRobot(3)
    scene = mixed_scene()
    assert lg.uses_sphere_checker(point, scene)
    assert not lg.uses_sphere_checker(wam, scene)  # cylinders: FCL unless asked
    assert lg.uses_sphere_checker(wam, scene, "spheres")
    assert not lg.uses_sphere_checker(point, scene, "fcl")
    assert isinstance(lg.collision_checker(point, scene), lg.SphereCollisionChecker)
    assert isinstance(lg.collision_checker(wam, scene), lg.CollisionChecker)
    assert lg.SphereCollisionChecker(wam, scene).kind == "covering"
    with pytest.raises(ValueError, match="collision_checker"):
        lg.uses_sphere_checker(point, scene, "vamp")
    with pytest.raises(ValueError, match="q"):
        lg.SphereCollisionChecker(point, scene).in_collision([0.0, 0.0])
    meshy = lg.Scene()
    meshy.add_mesh(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]]),
                   np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]))
    with pytest.raises(ValueError, match="mesh"):
        lg.SphereCollisionChecker(point, meshy)
    assert not lg.uses_sphere_checker(point, meshy)
    with pytest.raises(ValueError, match="mesh"):
        lg.plan_functional(point, meshy, [0.5, 0.5, 0.5], [0.6, 0.5, 0.5], collision_checker="spheres")
    with pytest.raises(ValueError, match="collision_checker"):
        lg.plan_functional(point, scene, [0.5, 0.5, 0.5], [0.6, 0.5, 0.5], collision_checker="x")


def test_covering_spheres_plan_the_wam_conservatively():
    wam = lg.robots.wam7()
    scene = lg.table_clutter_scene(6, seed=3)
    start = np.array([0.0, -1.0, 0.0, 1.5, 0.0, 0.5, 0.0])
    goal = np.array([0.8, 0.4, 0.2, 1.2, 0.3, 0.6, 0.0])
    fcl = lg.CollisionChecker(wam, scene)
    assert not fcl.in_collision(start) and not fcl.in_collision(goal)
    res = lg.plan_functional(wam, scene, start, goal, time_limit=2.0, seed=1, collision_checker="spheres")
    if res.status in (lg.PlanStatus.START_IN_COLLISION, lg.PlanStatus.GOAL_IN_COLLISION):
        assert "covering spheres" in res.message
        return
    assert res.scores["sphere_checker"] == 1.0
    if res.success:
        assert fcl.check_path(res.trajectory, resolution=0.002)["collision_free"]


@needs_mbm
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_mbm_scenarios_agree_with_fcl(scenario):
    problem = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=1)
    robot = problem.robot
    assert lg.SphereCollisionChecker(robot, problem.scene).kind == "exact"
    qs = random_configurations(robot, 10_000, SCENARIOS.index(scenario))
    hits, near = disagreements(robot, problem.scene, qs)
    assert 0.01 < hits.mean() < 0.99
    assert all(abs(d) < MARGIN for d in near), f"{len(near)} disagreements, distances {near[:5]}"


@needs_mbm
def test_mbm_plan_uses_spheres_and_the_path_is_free_under_fcl():
    p = lg.scenes.motion_bench_maker(robot="panda", scenario="bookshelf_small", index=2)
    res = lg.plan_functional(p.robot, p.scene, p.start, p.goal, time_limit=5.0, seed=0)
    assert res.scores["sphere_checker"] == 1.0
    assert res.success, res.message
    assert lg.CollisionChecker(p.robot, p.scene).check_path(res.trajectory, resolution=0.002)["collision_free"]
    assert res.min_clearance >= 0.0


def random_motions(robot, checker, n, reach, seed):
    """n straight motions from free random configurations, up to `reach` rad per joint."""
    lo, hi = robot.joint_limits
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        q0 = rng.uniform(lo, hi)
        if checker.in_collision(q0):
            continue
        out.append((q0, np.clip(q0 + rng.uniform(-reach, reach, robot.dof), lo, hi)))
    return out


@needs_mbm
@pytest.mark.parametrize("scenario", ["cage", "bookshelf_thin"])
def test_swept_motions_proven_free_are_free_under_fcl_at_a_fine_step(scenario):
    p = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=3)
    spheres = lg.SphereCollisionChecker(p.robot, p.scene)
    fcl = lg.CollisionChecker(p.robot, p.scene)
    proven = fine_free = 0
    for q0, q1 in random_motions(p.robot, spheres, 40, 0.6, 1):
        swept = spheres.check_motion(q0, q1, step=1 / 16)
        fine = fcl.check_segment(q0, q1, resolution=0.001)
        if swept["collision_free"]:
            assert fine["collision_free"]
        elif not fine["collision_free"]:
            assert swept["first_colliding_fraction"] <= fine["first_colliding_fraction"] + 1e-9
        proven += swept["collision_free"]
        fine_free += fine["collision_free"]
    assert fine_free > 5 and proven >= 0.8 * fine_free
    path = np.array([q for q0, q1 in random_motions(p.robot, spheres, 3, 0.3, 2) for q in (q0, q1)])
    report = spheres.check_path_swept(path, step=0.1)
    if report["collision_free"]:
        assert fcl.check_path(path, resolution=0.001)["collision_free"]
    margins = spheres.sweep_margins(p.start, np.full(p.robot.dof, 0.01))
    assert margins.shape == (spheres.num_spheres,) and np.all(margins >= 0) and margins.max() > 0
    with pytest.raises(ValueError, match="step"):
        spheres.check_motion(q0, q1, step=0.0)
    with pytest.raises(ValueError, match="tolerance"):
        spheres.check_motion(q0, q1, step=0.1, tolerance=float("nan"))
    with pytest.raises(ValueError, match="h"):
        spheres.sweep_margins(p.start, -np.ones(p.robot.dof))


@needs_mbm
@pytest.mark.parametrize("scenario", ["cage", "table_under_pick"])
def test_advancement_is_sound_and_agrees_with_the_pieces_on_panda_motions(scenario):
    """Conservative advancement (check_motion(method="advance"), the planner's swept test): no
    motion proven free has a colliding sample at 1 mrad, also for motions stopped just before
    or just after a contact; where the fine samples collide both methods refuse the motion."""
    p = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=5)
    spheres = lg.SphereCollisionChecker(p.robot, p.scene)
    proven = fine_free = near = 0
    for q0, q1 in random_motions(p.robot, spheres, 60, 1.0, 3):
        motions = [(q0, q1)]
        if spheres.in_collision(q1):  # near contact: bisect the first contact to 1e-9
            lo, hi = 0.0, 1.0
            for _ in range(30):
                mid = 0.5 * (lo + hi)
                if spheres.in_collision(q0 + mid * (q1 - q0)):
                    hi = mid
                else:
                    lo = mid
            motions += [(q0, q0 + lo * (q1 - q0)), (q0, q0 + hi * (q1 - q0))]
            near += 1
        for k, (a, b) in enumerate(motions):
            advance = spheres.check_motion(a, b, step=0.125, method="advance")
            pieces = spheres.check_motion(a, b, step=1 / 64, method="pieces")
            fine = spheres.check_segment(a, b, resolution=0.001)
            if advance["collision_free"]:
                assert fine["collision_free"]
            if not fine["collision_free"]:
                assert not advance["collision_free"] and not pieces["collision_free"]
                assert advance["first_colliding_fraction"] <= fine["first_colliding_fraction"] + 1e-9
            if k == 0:
                proven += advance["collision_free"]
                fine_free += fine["collision_free"]
    assert near > 5 and fine_free > 5 and proven >= 0.9 * fine_free
    path = np.array([q for q0, q1 in random_motions(p.robot, spheres, 3, 0.3, 2) for q in (q0, q1)])
    if spheres.check_path_swept(path, step=0.125, method="advance")["collision_free"]:
        assert spheres.check_path(path, resolution=0.001)["collision_free"]
    with pytest.raises(ValueError, match="method"):
        spheres.check_motion(q0, q1, method="bisect")


@needs_mbm
def test_planner_default_paths_are_proven_free_on_panda():
    """plan_functional's default (swept by advancement) on MBM problems: every returned path
    is free at 1 mrad under the exact sphere check and under FCL."""
    for scenario, index in [("bookshelf_thin", 7), ("cage", 8), ("box", 9)]:
        p = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=index)
        res = lg.plan_functional(p.robot, p.scene, p.start, p.goal, planner="rrt_connect", time_limit=2.0,
                                 seed=index, simplify=False)
        assert res.scores["swept_motion_check"] == 1.0
        assert res.success, res.message
        spheres = lg.SphereCollisionChecker(p.robot, p.scene)
        assert spheres.check_path(res.trajectory, resolution=0.001)["collision_free"]
        fcl = lg.CollisionChecker(p.robot, p.scene)
        assert fcl.check_path(res.trajectory, resolution=0.001)["collision_free"]
