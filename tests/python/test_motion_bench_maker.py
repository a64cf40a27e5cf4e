"""MotionBenchMaker problems from the local data of `make bench-data` (skipped without it)."""

import numpy as np
import pytest
import yaml

import legible as lg
from legible import io
from legible import motion_bench_maker as mbm

SCENARIOS = ["bookshelf_small", "bookshelf_tall", "bookshelf_thin", "box", "cage", "table_pick",
             "table_under_pick"]


@pytest.fixture(scope="module", autouse=True)
def _data():
    try:
        mbm.motion_bench_maker_dir()
    except lg.FileError as e:
        pytest.skip(str(e))


def test_listing_has_the_seven_panda_scenarios_of_100_problems():
    assert lg.scenes.motion_bench_maker_scenarios("panda") == {s: 100 for s in SCENARIOS}


@pytest.mark.parametrize("scenario", SCENARIOS)
@pytest.mark.parametrize("index", [1, 77])  # (table_pick 41 is the set's one invalid problem: its goal collides)
def test_problem_loads_collision_free_and_matches_its_files(scenario, index):
    p = lg.scenes.motion_bench_maker(robot="panda", scenario=scenario, index=index)
    assert p.name == f"mbm-panda-{scenario}-{index:04d}"
    robot = p.robot
    assert robot.dof == 7 and robot.joint_names == [f"panda_joint{i}" for i in range(1, 8)]
    # The files read independently: object count, start and goal by joint name.
    with open(p.features["scene_file"]) as f:
        scene_doc = yaml.safe_load(f)
    with open(p.features["request_file"]) as f:
        request_doc = yaml.safe_load(f)
    assert len(p.scene) == len(scene_doc["world"]["collision_objects"]) == p.features["n_objects"]
    js = request_doc["start_state"]["joint_state"]
    np.testing.assert_array_equal(p.start, [js["position"][js["name"].index(n)] for n in robot.joint_names])
    goal = {c["joint_name"]: c["position"] for c in request_doc["goal_constraints"][0]["joint_constraints"]}
    np.testing.assert_array_equal(p.goal, [goal[n] for n in robot.joint_names])
    robot.check_configuration(p.start)
    robot.check_configuration(p.goal)
    checker = lg.CollisionChecker(robot, p.scene)
    assert not checker.in_collision(p.start)
    assert not checker.in_collision(p.goal)
    # MBM goals are grasps and placements: the hand ends next to an object (at most 3.0 cm away
    # over every third problem of the set), so a scene read in a wrong frame shows here.
    assert lg.CollisionChecker(robot, p.scene, self_collision=False).distance(p.goal) < 0.04


@pytest.mark.parametrize("robot, scenario, dof, base, tips", [
    ("ur5", "box", 6, "offset_link", ["ee_link"]), ("fetch", "cage", 8, "base_link", ["wrist_roll_link"]),
    ("baxter", "bookshelf_tall_both_arms_easy", 14, "base", ["right_gripper", "left_gripper"])])
def test_other_robots_load_with_their_srdf_groups(robot, scenario, dof, base, tips):
    # (Baxter's problem 2 is invalid under the spheres: its forearms overlap by 2.2 cm at the
    # goal, while the meshes keep 1.5 cm apart.) The UR5's base is the URDF root: its arm stands
    # on a fixed 0.91 m pedestal link, and the scenes are written in the root frame.
    p = lg.scenes.motion_bench_maker(robot=robot, scenario=scenario, index=3)
    assert p.robot.dof == dof and p.robot.base_link == base and p.robot.tip_links == tips
    checker = lg.CollisionChecker(p.robot, p.scene)
    assert not checker.in_collision(p.start) and not checker.in_collision(p.goal)


def test_problems_share_one_robot_and_its_srdf():
    a = lg.scenes.motion_bench_maker(scenario="box", index=3)
    b = lg.scenes.motion_bench_maker(scenario="cage", index=4)
    assert a.robot is b.robot
    assert set(a.robot.named_states) == {"ready", "extended", "transport"}
    assert a.robot.self_collision_disabled("panda_link0", "panda_link3")


def test_scene_and_request_round_trip(tmp_path):
    p = lg.scenes.motion_bench_maker(scenario="table_pick", index=5)
    io.save_moveit_scene(tmp_path / "scene.yaml", p.scene)
    io.save_request(tmp_path / "request.yaml", p.start, p.goal, robot=p.robot, group_name="panda_arm")
    scene = io.load_moveit_scene(tmp_path / "scene.yaml")
    start, goal = io.load_request(tmp_path / "request.yaml", robot=p.robot)
    assert scene.names == p.scene.names
    for a, b in zip(scene.objects, p.scene.objects):
        np.testing.assert_allclose(a["pose"], b["pose"], atol=1e-12)
    np.testing.assert_array_equal(start, p.start)
    np.testing.assert_array_equal(goal, p.goal)


def test_problem_list_and_errors():
    problems = lg.scenes.motion_bench_maker_problems(scenarios="box", indices=[1, 2, 3])
    assert [p.features["index"] for p in problems] == [1, 2, 3]
    with pytest.raises(ValueError, match="scenario must be one of"):
        lg.scenes.motion_bench_maker(scenario="kitchen")
    with pytest.raises(ValueError, match=r"in \[1, 100\], got 0"):
        lg.scenes.motion_bench_maker(scenario="box", index=0)
    with pytest.raises(ValueError, match="robot must be one of"):
        lg.scenes.motion_bench_maker(robot="pr2")


def test_missing_data_folder_says_what_to_do(monkeypatch, tmp_path):
    monkeypatch.setenv("LEGIBLE_MBM_DIR", str(tmp_path / "nowhere"))
    with pytest.raises(lg.FileError, match="make bench-data"):
        mbm.motion_bench_maker_dir()
