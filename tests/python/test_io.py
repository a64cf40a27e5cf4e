"""MoveIt PlanningScene / MotionPlanRequest YAML: reading, writing, round trips and errors."""

import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation

import legible as lg
from legible import io


def _scene():
    scene = lg.Scene()
    scene.add_box(size=(0.3, 0.2, 0.1), position=(0.5, -0.1, 0.2),
                  orientation=Rotation.from_euler("xyz", [0.3, -0.2, 1.1]).as_quat(), name="crate")
    scene.add_sphere(radius=0.07, position=(0.1, 0.6, 0.4), name="ball")
    scene.add_cylinder(radius=0.03, length=0.25, position=(0.6, 0.3, 0.1),
                       orientation=Rotation.from_euler("y", 0.4).as_quat(), name="can")
    vertices = np.array([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]], dtype=float)
    triangles = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    scene.add_mesh(vertices, triangles, position=(0.2, 0.2, 0.5), name="wedge")
    return scene


def _assert_same_scene(a, b, atol=1e-12):
    assert a.names == b.names
    for oa, ob in zip(a.objects, b.objects):
        assert oa["type"] == ob["type"]
        np.testing.assert_allclose(oa["pose"], ob["pose"], atol=atol)
        for key in ("size", "radius", "length", "vertices", "triangles"):
            if key in oa:
                np.testing.assert_array_equal(oa[key], ob[key])


def _write(tmp_path, name, data):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_scene_round_trip(tmp_path):
    scene = _scene()
    path = tmp_path / "scene.yaml"
    io.save_moveit_scene(path, scene)
    again = io.load_moveit_scene(path)
    _assert_same_scene(scene, again)
    # Writing what was read and reading it again changes nothing beyond rounding.
    io.save_moveit_scene(tmp_path / "again.yaml", again)
    _assert_same_scene(scene, io.load_moveit_scene(tmp_path / "again.yaml"))


def test_scene_round_trip_keeps_collision_answers(tmp_path):
    robot = lg.robots.wam7()
    scene = _scene()
    io.save_moveit_scene(tmp_path / "s.yaml", scene)
    again = io.load_moveit_scene(tmp_path / "s.yaml")
    a, b = lg.CollisionChecker(robot, scene), lg.CollisionChecker(robot, again)
    rng = np.random.default_rng(0)
    lo, hi = robot.joint_limits
    qs = rng.uniform(lo, hi, size=(200, robot.dof))
    assert [a.in_collision(q) for q in qs] == [b.in_collision(q) for q in qs]


def test_capsule_cannot_be_written(tmp_path):
    scene = lg.Scene()
    scene.add_capsule(radius=0.1, length=0.2, name="pill")
    with pytest.raises(ValueError, match="pill"):
        io.save_moveit_scene(tmp_path / "s.yaml", scene)


def _object(**extra):
    obj = {"id": "thing", "primitives": [{"type": "box", "dimensions": [0.1, 0.2, 0.3]}],
           "primitive_poses": [{"position": [1.0, 0.0, 0.0], "orientation": [0, 0, 0, 1]}]}
    obj.update(extra)
    return obj


def _scene_doc(*objects, **extra):
    doc = {"world": {"collision_objects": list(objects)}}
    doc.update(extra)
    return doc


def test_object_pose_composes_with_shape_poses_and_names_each_shape(tmp_path):
    yaw = Rotation.from_euler("z", np.pi / 2)
    obj = {"id": "shelf", "pose": {"position": {"x": 0.0, "y": 1.0, "z": 0.0},
                                   "orientation": dict(zip("xyzw", yaw.as_quat().tolist()))},
           "primitives": [{"type": "box", "dimensions": [0.1, 0.1, 0.1]},
                          {"type": "sphere", "dimensions": [0.05]}],
           "primitive_poses": [{"position": [1.0, 0.0, 0.0], "orientation": [0, 0, 0, 0]},
                               {"position": [0.0, 0.0, 0.5], "orientation": [0, 0, 0, 1]}]}
    scene = io.load_moveit_scene(_write(tmp_path, "s.yaml", _scene_doc(obj)))
    assert scene.names == ["shelf/0", "shelf/1"]
    # The box sits 1 m along the object's x axis, which the 90 degree yaw turns onto world y.
    np.testing.assert_allclose(scene.object("shelf/0")["pose"][:3, 3], [0.0, 2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(scene.object("shelf/1")["pose"][:3, 3], [0.0, 1.0, 0.5], atol=1e-12)


def test_cylinder_dimensions_are_height_then_radius(tmp_path):
    obj = _object(primitives=[{"type": "cylinder", "dimensions": [0.4, 0.05]}])
    o = io.load_moveit_scene(_write(tmp_path, "s.yaml", _scene_doc(obj))).object("thing")
    assert o["type"] == "cylinder" and o["length"] == 0.4 and o["radius"] == 0.05


def test_frames_and_robot_root_are_divided_out(tmp_path):
    tf = {"translation": [0.0, 0.0, 0.5], "rotation": [0, 0, 0, 1]}
    doc = _scene_doc(_object(header={"frame_id": "table"}),
                     fixed_frame_transforms=[{"child_frame_id": "table", "header": {"frame_id": "world"},
                                              "transform": tf}],
                     robot_state={"multi_dof_joint_state": {
                         "joint_names": ["virtual_joint"],
                         "transforms": [{"translation": [0.2, 0.0, 0.0], "rotation": [0, 0, 0, 1]}]}})
    scene = io.load_moveit_scene(_write(tmp_path, "s.yaml", doc))
    np.testing.assert_allclose(scene.object("thing")["pose"][:3, 3], [0.8, 0.0, 0.5], atol=1e-12)


def test_planning_frame_is_the_parent_of_the_fixed_frames(tmp_path):
    # As MotionBenchMaker's Fetch scenes: objects in "base_link", the planning frame.
    identity = {"translation": [0, 0, 0], "rotation": [0, 0, 0, 1]}
    doc = _scene_doc(_object(header={"frame_id": "base_link"}),
                     fixed_frame_transforms=[{"child_frame_id": "base_link", "header": {"frame_id": "base_link"},
                                              "transform": identity}])
    scene = io.load_moveit_scene(_write(tmp_path, "s.yaml", doc))
    np.testing.assert_allclose(scene.object("thing")["pose"][:3, 3], [1.0, 0.0, 0.0])
    doc["world"]["collision_objects"][0]["header"]["frame_id"] = "world"
    with pytest.raises(lg.FileError, match="unknown frame 'world'"):
        io.load_moveit_scene(_write(tmp_path, "s.yaml", doc))


def test_inline_mesh_with_ros_style_points(tmp_path):
    mesh = {"vertices": [{"x": 0, "y": 0, "z": 0}, {"x": 1, "y": 0, "z": 0}, [0, 1, 0], [0, 0, 1]],
            "triangles": [{"vertex_indices": [0, 2, 1]}, [0, 1, 3], [0, 3, 2], [1, 2, 3]]}
    obj = {"id": "tet", "meshes": [mesh], "mesh_poses": [{"position": [0, 0, 1], "orientation": [0, 0, 0, 1]}]}
    o = io.load_moveit_scene(_write(tmp_path, "s.yaml", _scene_doc(obj))).object("tet")
    assert o["type"] == "mesh" and len(o["triangles"]) == 4


@pytest.mark.parametrize("obj, field", [
    (_object(primitives=[{"type": "box", "dimensions": [0.1, 0.2]}]), "primitives[0].dimensions"),
    (_object(primitives=[{"type": "cone", "dimensions": [0.1, 0.2]}]), "primitives[0].type"),
    (_object(primitives=[{"type": "sphere", "dimensions": [-0.1]}]), "primitives[0].dimensions"),
    (_object(primitive_poses=[{"position": [0, 0, 0], "orientation": [0, 0, 0.5, 0.5]}]),
     "primitive_poses[0].orientation"),
    (_object(primitive_poses=[{"position": [0, 0], "orientation": [0, 0, 0, 1]}]), "primitive_poses[0].position"),
    (_object(primitive_poses=[]), "primitive_poses"),
    (_object(header={"frame_id": "shelf"}), "header.frame_id"),
    (_object(operation=1), "operation"),
    ({"id": "empty"}, "collision_objects[0] ('empty')"),
])
def test_scene_errors_name_file_and_field(tmp_path, obj, field):
    path = _write(tmp_path, "bad_scene.yaml", _scene_doc(obj))
    with pytest.raises(lg.FileError) as err:
        io.load_moveit_scene(path)
    assert "bad_scene.yaml" in str(err.value) and field in str(err.value)


def test_duplicate_ids_and_unreadable_files(tmp_path):
    with pytest.raises(lg.FileError, match=r"collision_objects\[1\].*thing"):
        io.load_moveit_scene(_write(tmp_path, "s.yaml", _scene_doc(_object(), _object())))
    with pytest.raises(lg.FileError, match="nowhere.yaml"):
        io.load_moveit_scene(tmp_path / "nowhere.yaml")
    (tmp_path / "broken.yaml").write_text("world: [unclosed")
    with pytest.raises(lg.FileError, match="broken.yaml.*YAML"):
        io.load_moveit_scene(tmp_path / "broken.yaml")


def test_request_round_trip(tmp_path):
    robot = lg.robots.wam7()
    rng = np.random.default_rng(1)
    lo, hi = robot.joint_limits
    start, goal = rng.uniform(lo, hi), rng.uniform(lo, hi)
    io.save_request(tmp_path / "r.yaml", start, goal, robot=robot, group_name="arm", tolerance=1e-3)
    req = io.load_request(tmp_path / "r.yaml", robot=robot)
    s, g = req
    np.testing.assert_array_equal(s, start)
    np.testing.assert_array_equal(g, goal)
    assert req.group_name == "arm" and req.joint_names == robot.joint_names
    np.testing.assert_array_equal(req.tolerances, np.full((1, robot.dof, 2), 1e-3))


def test_request_goal_set_and_joint_order(tmp_path):
    names = ["a", "b", "c"]
    goals = np.array([[0.1, 0.2, 0.3], [0.4, 0.5, 0.6]])
    io.save_request(tmp_path / "r.yaml", [1.0, 2.0, 3.0], goals, joint_names=names)
    req = io.load_request(tmp_path / "r.yaml", joint_names=["c", "a", "b"])
    np.testing.assert_array_equal(req.start, [3.0, 1.0, 2.0])
    np.testing.assert_array_equal(req.goals, goals[:, [2, 0, 1]])
    np.testing.assert_array_equal(req.goal, goals[0, [2, 0, 1]])
    # Without names: the goal's joints in file order.
    assert io.load_request(tmp_path / "r.yaml").joint_names == names


def test_request_extra_joints_are_ignored_and_missing_ones_named(tmp_path):
    doc = {"start_state": {"joint_state": {"name": ["j1", "j2", "finger"], "position": [0.1, 0.2, 0.04]}},
           "goal_constraints": [{"joint_constraints": [{"joint_name": "j1", "position": 1.0},
                                                       {"joint_name": "j2", "position": 2.0}]}]}
    path = _write(tmp_path, "req.yaml", doc)
    start, goal = io.load_request(path)
    np.testing.assert_array_equal(start, [0.1, 0.2])
    np.testing.assert_array_equal(goal, [1.0, 2.0])
    with pytest.raises(lg.FileError, match=r"req.yaml: start_state.joint_state: .*j3"):
        io.load_request(path, joint_names=["j1", "j2", "j3"])


@pytest.mark.parametrize("doc, field", [
    ({"start_state": {"joint_state": {"name": ["j"], "position": [0.0]}}}, "goal_constraints"),
    ({"start_state": {"joint_state": {"name": ["j"], "position": [0.0, 1.0]}},
      "goal_constraints": [{"joint_constraints": [{"joint_name": "j", "position": 1.0}]}]},
     "start_state.joint_state.position"),
    ({"start_state": {"joint_state": {"name": ["j"], "position": [0.0]}},
      "goal_constraints": [{"joint_constraints": [{"joint_name": "j", "position": "high"}]}]},
     "goal_constraints[0].joint_constraints[0].position"),
    ({"start_state": {"joint_state": {"name": ["j"], "position": [0.0]}},
      "goal_constraints": [{"position_constraints": [{"link_name": "hand"}], "joint_constraints": []}]},
     "goal_constraints[0].position_constraints"),
])
def test_request_errors_name_file_and_field(tmp_path, doc, field):
    with pytest.raises(lg.FileError) as err:
        io.load_request(_write(tmp_path, "bad_request.yaml", doc))
    assert "bad_request.yaml" in str(err.value) and field in str(err.value)


def test_request_writer_checks_arguments(tmp_path):
    with pytest.raises(ValueError, match="start"):
        io.save_request(tmp_path / "r.yaml", [0.0, np.nan], [0.0, 0.0], joint_names=["a", "b"])
    with pytest.raises(ValueError, match="goal"):
        io.save_request(tmp_path / "r.yaml", [0.0, 0.0], [0.0], joint_names=["a", "b"])
    with pytest.raises(ValueError, match="exactly one"):
        io.save_request(tmp_path / "r.yaml", [0.0], [0.0])


def _pose_request(position=None, orientation=None):
    goal = {}
    if position is not None:
        goal["position_constraints"] = [position]
    if orientation is not None:
        goal["orientation_constraints"] = [orientation]
    return {"start_state": {"joint_state": {"name": [f"wam_j{i}" for i in range(1, 8)], "position": [0.0] * 7}},
            "goal_constraints": [goal]}


def _box(center, quat, dims, link="wam_hand"):
    return {"link_name": link, "constraint_region": {
        "primitives": [{"type": "box", "dimensions": list(dims)}],
        "primitive_poses": [{"position": list(center), "orientation": list(quat)}]}}


def _orientation(quat, tol, link="wam_hand"):
    return {"link_name": link, "orientation": list(quat), "absolute_x_axis_tolerance": tol[0],
            "absolute_y_axis_tolerance": tol[1], "absolute_z_axis_tolerance": tol[2]}


def test_pose_goal_request_round_trip(tmp_path):
    robot = lg.robots.wam7()
    pose = np.eye(4)
    pose[:3, :3] = Rotation.from_euler("xyz", [0.2, -0.4, 1.0]).as_matrix()
    pose[:3, 3] = [0.5, -0.2, 0.1]
    bounds = np.array([[-0.01, 0.01], [-0.02, 0.02], [-0.03, 0.03], [-0.1, 0.1], [-0.2, 0.2], [-np.pi, np.pi]])
    region = lg.GoalRegion(pose, bounds)
    io.save_request(tmp_path / "r.yaml", np.zeros(7), region, robot=robot)
    req = io.load_request(tmp_path / "r.yaml", robot=robot)
    start, goal = req
    assert req.goals is None and req.goal_link == "wam_hand" and isinstance(goal, lg.GoalRegion)
    np.testing.assert_allclose(goal.pose, pose, atol=1e-12)
    np.testing.assert_allclose(goal.bounds, bounds, atol=1e-12)
    # A plain pose is the tight region of lg.pose_goal.
    io.save_request(tmp_path / "p.yaml", np.zeros(7), pose, robot=robot)
    np.testing.assert_allclose(io.load_request(tmp_path / "p.yaml", robot=robot).goal.bounds,
                               lg.pose_goal(pose).bounds, atol=1e-15)


def test_pose_goal_request_regions(tmp_path):
    yaw = Rotation.from_euler("z", np.pi / 2).as_quat().tolist()
    # A box aligned with the target up to an axis permutation: its sides map onto the target axes.
    doc = _pose_request(_box([0.5, 0, 0.2], [0, 0, 0, 1], [0.1, 0.2, 0.3]), _orientation(yaw, [0.1, 0.1, 0.2]))
    region = io.load_request(_write(tmp_path, "a.yaml", doc)).goal
    np.testing.assert_allclose(region.bounds[:3, 1], [0.1, 0.05, 0.15])
    np.testing.assert_allclose(region.bounds[3:, 1], [0.1, 0.1, 0.2])
    # Position only: orientation free, bounds in the box frame.
    region = io.load_request(_write(tmp_path, "b.yaml", _pose_request(_box([0.5, 0, 0.2], yaw, [0.1, 0.2, 0.3])))).goal
    np.testing.assert_allclose(region.bounds[3:, 1], [np.pi] * 3)
    # Orientation only: position unbounded. A sphere: its inscribed cube.
    region = io.load_request(_write(tmp_path, "c.yaml", _pose_request(orientation=_orientation(yaw, [0.1] * 3)))).goal
    assert np.all(np.isinf(region.bounds[:3]))
    sphere = _box([0.5, 0, 0.2], [0, 0, 0, 1], [0.3])
    sphere["constraint_region"]["primitives"][0]["type"] = "sphere"
    region = io.load_request(_write(tmp_path, "d.yaml", _pose_request(sphere))).goal
    np.testing.assert_allclose(region.bounds[:3, 1], [0.3 / np.sqrt(3)] * 3)


def test_pose_goal_request_plans(tmp_path):
    robot = lg.robots.wam7()
    q = np.array([0.3, 0.9, 0.1, 1.5, 0.2, 0.4, 0.1])
    io.save_request(tmp_path / "r.yaml", np.zeros(7), robot.fk(q), robot=robot)
    start, goal = io.load_request(tmp_path / "r.yaml", robot=robot)
    res = lg.chomp(robot, None, start, goal, n_waypoints=30)
    assert res.success and goal.contains(robot.fk(res.trajectory[-1]), 1e-6)


@pytest.mark.parametrize("doc, field, match", [
    (_pose_request(_box([0, 0, 0], [0, 0, 0, 1], [0.1, 0.1, 0.1]),
                   _orientation(Rotation.from_euler("z", 0.3).as_quat().tolist(), [0.1] * 3)),
     "position_constraints[0].constraint_region", "aligned"),
    (_pose_request(_box([0, 0, 0], [0, 0, 0, 1], [0.1, 0.1, 0.1], link="elbow")), "position_constraints[0].link_name",
     "tip is 'wam_hand'"),
    (_pose_request(_box([0, 0, 0], [0, 0, 0, 1], [0.1, 0.1, 0.1]), _orientation([0, 0, 0, 1], [0.1] * 3, link="wrist")),
     "orientation_constraints[0].link_name", "constrains 'wrist'"),
    (_pose_request(_box([0, 0, 0], [0, 0, 0, 1], [0.1, 0.1])), "primitives[0].dimensions", "3 numbers"),
])
def test_pose_goal_request_errors(tmp_path, doc, field, match):
    with pytest.raises(lg.FileError) as err:
        io.load_request(_write(tmp_path, "bad.yaml", doc), robot=lg.robots.wam7())
    assert "bad.yaml" in str(err.value) and field in str(err.value) and match in str(err.value)


def test_pose_goal_writer_errors():
    pose = np.eye(4)
    with pytest.raises(ValueError, match="link_name"):
        io.request_to_moveit([0.0], pose, ["j"])
    asymmetric = lg.GoalRegion(pose, np.array([[0, 0]] * 3 + [[-0.1, 0.2], [0, 0], [0, 0]]))
    with pytest.raises(ValueError, match="asymmetric"):
        io.request_to_moveit([0.0], asymmetric, ["j"], link_name="tip")
