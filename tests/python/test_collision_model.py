"""CollisionChecker over a shared FCL model: the Python checker still behaves, its copies agree
across threads, and ``path_distance`` equals the per-waypoint minimum of ``distance`` exactly
(the value CHOMP reports as ``min_clearance``), also on MotionBenchMaker's Panda with meshes and
spherized (skipped without the data of ``make bench-data``)."""

import threading

import numpy as np
import pytest

import legible as lg
from legible import motion_bench_maker as mbm


def _wam_case(seed=0, n=16):
    robot = lg.robots.wam7()
    scene = lg.world.table_clutter_scene(12, seed=3)
    rng = np.random.default_rng(seed)
    lo, hi = robot.joint_limits
    return robot, scene, lo + (hi - lo) * rng.random((n, robot.dof))


def _brute(checker, trajectory):
    d = [checker.distance(q) for q in trajectory]
    return min(d), int(np.argmin(d))


def test_checker_still_checks_measures_and_sees_scene_edits():
    robot, scene, qs = _wam_case()
    checker = lg.CollisionChecker(robot, scene)
    flags = checker.in_collision_batch(qs)
    assert flags.tolist() == [checker.in_collision(q) for q in qs]
    assert any(flags) and not all(flags)
    # Without the per-pair sphere pre-tests (FCL on every pair whose boxes overlap): same verdicts.
    assert lg.CollisionChecker(robot, scene, pair_spheres=False).in_collision_batch(qs).tolist() == flags.tolist()
    for q, f in zip(qs, flags):
        assert (checker.distance(q) < 0) == f
    free = qs[~flags][0]
    d0 = checker.distance(free)
    closest = checker.closest(free)
    assert closest["distance"] == d0 and closest["link"]
    # An edit of the scene is seen by the next call: a ball on the closest point on the link.
    scene.add_sphere(0.05, closest["points"][0], name="probe")
    assert checker.in_collision(free) and checker.distance(free) < 0
    scene.remove("probe")
    assert checker.distance(free) == d0
    with pytest.raises(lg.InvalidArgumentError, match="trajectory"):
        checker.path_distance(np.zeros((3, 6)))


def test_path_distance_equals_the_minimum_of_distance_over_the_rows():
    robot, scene, qs = _wam_case(seed=1)
    for self_collision in (True, False):
        checker = lg.CollisionChecker(robot, scene, self_collision=self_collision)
        for k in range(0, len(qs) - 1, 2):
            t = np.linspace(qs[k], qs[k + 1], 25)
            brute, row = _brute(checker, t)
            r = checker.path_distance(t)
            assert r["distance"] == brute
            assert checker.distance(t[r["waypoint"]]) == brute
            assert r["exact_pairs"] <= r["pairs"]
    empty = lg.CollisionChecker(robot, lg.Scene(), self_collision=False)
    r = empty.path_distance(np.linspace(qs[0], qs[1], 5))
    assert r["distance"] == np.inf and r["waypoint"] == -1 and r["pairs"] == 0


def test_copies_in_threads_agree_with_one_thread():
    robot, scene, qs = _wam_case(seed=2, n=24)
    checker = lg.CollisionChecker(robot, scene)
    expected = [checker.distance(q) for q in qs]
    expected_path = checker.path_distance(qs)["distance"]
    results, errors = {}, []

    def work(k, c):
        try:
            results[k] = ([c.distance(q) for q in qs], c.path_distance(qs)["distance"], c.num_checks)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    copies = [checker.copy() for _ in range(4)]
    threads = [threading.Thread(target=work, args=(k, c)) for k, c in enumerate(copies)]
    # Two more threads share the original (its lock serialises them).
    threads += [threading.Thread(target=work, args=(10 + k, checker)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for k in range(4):
        distances, path, checks = results[k]
        assert distances == expected and path == expected_path
        assert checks == 2 * len(qs)  # a copy counts its own checks from zero
    for k in (10, 11):
        assert results[k][0] == expected and results[k][1] == expected_path
    import copy
    assert copy.copy(checker).distance(qs[0]) == expected[0]


@pytest.fixture(scope="module")
def mbm_data():
    try:
        mbm.motion_bench_maker_dir()
    except lg.FileError as e:
        pytest.skip(str(e))


@pytest.mark.parametrize("spherized", [False, True])
@pytest.mark.parametrize("scenario,index", [("bookshelf_small", 1), ("cage", 3), ("table_pick", 2)])
def test_mbm_panda_path_distance_equals_brute_force(mbm_data, spherized, scenario, index):
    p = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=index, spherized=spherized)
    checker = lg.CollisionChecker(p.robot, p.scene)
    t = np.linspace(p.start, p.goal, 30)  # the straight line usually penetrates the shelves
    brute, _ = _brute(checker, t)
    r = checker.path_distance(t)
    assert r["distance"] == brute
    plain = lg.CollisionChecker(p.robot, p.scene, pair_spheres=False)
    assert plain.check_path(t, 0.02) == checker.check_path(t, 0.02)
    assert plain.in_collision_batch(t).tolist() == checker.in_collision_batch(t).tolist()
    # And on an empty scene (self pairs only).
    alone = lg.CollisionChecker(p.robot, lg.Scene())
    assert alone.path_distance(t)["distance"] == _brute(alone, t)[0]


@pytest.mark.parametrize("scenario,index", [("bookshelf_small", 1), ("box", 2), ("table_pick", 2)])
def test_mbm_panda_check_path_after_path_distance_is_the_same_check(mbm_data, scenario, index):
    """check_path on the trajectory of a positive path_distance reuses its per-(waypoint, pair)
    bounds; the reports equal those of a checker that never measured the clearance, on paths of
    free waypoints whose long segments may cross the shelves and on short free paths."""
    p = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=index, spherized=False)
    rng = np.random.default_rng(index)
    paths = [np.linspace(p.start, p.goal, n) for n in (2, 3, 4)]
    paths += [np.linspace(q, q + 0.05 * rng.standard_normal(p.robot.dof), 12) for q in (p.start, p.goal)]
    reused = 0
    for t in paths:
        checker = lg.CollisionChecker(p.robot, p.scene)
        clearance = checker.path_distance(t)["distance"]
        reused += clearance > 1e-5
        assert checker.check_path(t, 0.01) == lg.CollisionChecker(p.robot, p.scene).check_path(t, 0.01)
    assert reused >= 2
