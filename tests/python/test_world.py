"""legible.Scene, CollisionChecker and DistanceField from Python: numpy in and out, the API of
DESIGN.md, thesis-backed behaviour (Eq. 4.1 reads D(x) from the field) and bad input."""

import math

import numpy as np
import pytest

import legible as lg


def box_mesh(size):
    h = np.asarray(size, float) / 2
    v = np.array([[(h[0] if i & 1 else -h[0]), (h[1] if i & 2 else -h[1]), (h[2] if i & 4 else -h[2])]
                  for i in range(8)])
    t = np.array([[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
                  [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]])
    return v, t


def write_ascii_stl(path, vertices, triangles):
    with open(path, "w") as f:
        f.write("solid crate\n")
        for tri in triangles:
            a, b, c = vertices[tri]
            n = np.cross(b - a, c - a)
            n = n / np.linalg.norm(n)
            f.write(f"facet normal {n[0]} {n[1]} {n[2]}\n outer loop\n")
            for p in (a, b, c):
                f.write(f"  vertex {p[0]} {p[1]} {p[2]}\n")
            f.write(" endloop\nendfacet\n")
        f.write("endsolid crate\n")


def test_scene_api_and_repr(tmp_path):
    s = lg.Scene()
    assert len(s) == 0 and "x" not in s
    assert s.add_box(size=(0.6, 1.0, 0.05), position=(0.6, 0, -0.3), name="table") == "table"
    s.add_sphere(0.1, (0, 1, 0), name="ball")
    s.add_cylinder(0.05, 0.3, (0, 0, 1), orientation=(0, 0, 0, 1))
    s.add_capsule(0.05, 0.2, position=(-1, 0, 0))
    pose = np.eye(4)
    pose[:3, 3] = (2, 0, 0)
    s.add_box((0.1, 0.1, 0.1), pose=pose, name="posed")
    v, t = box_mesh((0.2, 0.2, 0.2))
    s.add_mesh(v, t, position=(0, -1, 0), name="crate")
    stl = tmp_path / "crate.stl"
    write_ascii_stl(stl, v, t)
    s.add_mesh(str(stl), position=(0, -2, 0), scale=2.0, name="big_crate")
    assert len(s) == 7 and "crate" in s and s.names[0] == "table"
    assert s.object("big_crate")["vertices"].max() == pytest.approx(0.2)
    assert "Scene(7 objects" in repr(s) and "table (box)" in repr(s)
    lo, hi = s.bounds()
    assert lo.shape == (3,) and hi[0] == pytest.approx(2.05) and lo[1] == pytest.approx(-2.2)
    version = s.version
    s.set_pose("ball", position=(0, 3, 0))
    assert s.object("ball")["pose"][1, 3] == 3 and s.version > version
    s.remove("ball")
    assert "ball" not in s


def test_quaternions_normalise_near_unit_and_reject_others():
    s = lg.Scene()
    c = math.sqrt(0.5)
    s.add_box((0.4, 0.1, 0.1), orientation=(0, 0, c * (1 + 5e-7), c), name="yawed")
    rot = s.object("yawed")["pose"][:3, :3]
    np.testing.assert_allclose(rot @ rot.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(rot[:, 0], (0, 1, 0), atol=1e-6)
    with pytest.raises(ValueError, match="unit quaternion"):
        s.add_box((1, 1, 1), orientation=(0, 0, 0, 2))
    with pytest.raises(ValueError, match="orientation"):
        s.add_box((1, 1, 1), orientation=(0, 0, 1))
    with pytest.raises(ValueError, match="either pose"):
        s.add_box((1, 1, 1), position=(0, 0, 0), pose=np.eye(4))
    bad = np.eye(4)
    bad[0, 0] = 2
    with pytest.raises(ValueError, match="rotation"):
        s.add_sphere(0.1, pose=bad)


def test_scene_bad_input_is_a_value_error_naming_it(tmp_path):
    s = lg.Scene()
    s.add_sphere(0.1, name="a")
    with pytest.raises(lg.InvalidArgumentError, match="'a' is already used"):
        s.add_sphere(0.1, name="a")
    with pytest.raises(ValueError, match="box size"):
        s.add_box((1, -1, 1))
    with pytest.raises(ValueError, match="sphere radius"):
        s.add_sphere(0.0)
    with pytest.raises(ValueError, match="position"):
        s.add_sphere(0.1, (0, float("nan"), 0))
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        s.add_box((1, 1))
    with pytest.raises(ValueError, match="unknown scene object 'nope'"):
        s.remove("nope")
    with pytest.raises(ValueError, match="unknown scene object"):
        s.set_pose("nope", position=(0, 0, 0))
    with pytest.raises(ValueError, match="triangles"):
        s.add_mesh(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="out of range"):
        s.add_mesh(np.zeros((3, 3)), [[0, 1, 5]])
    with pytest.raises(ValueError, match="scale"):
        s.add_mesh(*box_mesh((1, 1, 1)), scale=0.0)
    with pytest.raises(OSError):
        s.add_mesh(str(tmp_path / "missing.stl"))
    with pytest.raises(ValueError, match="empty scene"):
        lg.Scene().bounds()
    assert len(s) == 1


def test_checker_matches_the_geometry_of_a_point_robot():
    robot = lg.PointRobot(3, radius=0.05)
    s = lg.Scene()
    checker = lg.CollisionChecker(robot, s)
    assert math.isinf(checker.distance([0, 0, 0]))  # nothing to measure
    s.add_box((0.2, 0.2, 0.2), name="cube")  # seen without rebuilding the checker
    assert checker.distance([0.3, 0, 0]) == pytest.approx(0.15, abs=1e-6)
    assert checker.in_collision([0.14, 0, 0]) and not checker.in_collision([0.16, 0, 0])
    closest = checker.closest((0.3, 0.0, 0.0))
    assert closest["other"] == "cube" and closest["link"] == "point" and not closest["self"]
    assert closest["points"].shape == (2, 3) and closest["points"][1, 0] == pytest.approx(0.1, abs=1e-6)
    flags = checker.in_collision_batch([[0.14, 0, 0], [1, 0, 0]])
    assert flags.dtype == bool and flags.tolist() == [True, False]
    seg = checker.check_segment([-1, 0, 0], [1, 0, 0], resolution=0.01)
    assert not seg["collision_free"] and seg["first_colliding_fraction"] == pytest.approx(0.43, abs=0.006)
    path = checker.check_path(np.array([[-1, 1, 0], [-1, 0, 0], [1, 0, 0]]), resolution=0.05)
    assert path["first_colliding_segment"] == 1
    assert checker.num_checks > 0
    checker.reset_counters()
    assert checker.num_checks == 0
    assert "CollisionChecker(robot=" in repr(checker)


def test_wam_in_clutter_agrees_with_the_distance_field_sign():
    robot = lg.wam7()
    scene = lg.table_clutter_scene(19, seed=7)
    assert len(scene) == 20
    checker = lg.CollisionChecker(robot, scene, self_collision=False)
    loop = lg.CollisionChecker(robot, scene, broadphase="loop", self_collision=False)
    field = lg.DistanceField(scene, bounds=((-1.2, -1.2, -1.0), (1.2, 1.2, 1.2)), resolution=0.02)
    lower, upper = robot.joint_limits
    rng = np.random.default_rng(0)
    qs = lower + (upper - lower) * rng.random((150, 7))
    flags = checker.in_collision_batch(qs)
    assert flags.tolist() == loop.in_collision_batch(qs).tolist()
    decided = 0
    for q, flag in zip(qs, flags):
        spheres = robot.body_spheres(q)
        d = field.value(spheres[:, :3])
        if d.min() < -field.resolution:  # a sphere centre deep inside an obstacle
            assert flag
            decided += 1
        elif (d - spheres[:, 3]).min() > field.resolution:  # every sphere clear
            assert not flag
            decided += 1
        if abs(checker.distance(q)) > 1e-6:
            assert (checker.distance(q) < 0) == flag
    assert decided > 50
    assert not lg.CollisionChecker(robot, lg.Scene()).in_collision(np.zeros(7))


def test_checker_bad_input():
    checker = lg.CollisionChecker(lg.wam7(), lg.table_clutter_scene(3))
    with pytest.raises(ValueError, match="7 entries"):
        checker.in_collision(np.zeros(6))
    with pytest.raises(ValueError, match="NaN"):
        checker.distance([0, 0, float("nan"), 0, 0, 0, 0])
    with pytest.raises(ValueError, match="resolution"):
        checker.check_segment(np.zeros(7), np.ones(7), resolution=0.0)
    with pytest.raises(ValueError, match=r"\(N, 7\)"):
        checker.check_path(np.zeros((4, 3)))
    with pytest.raises(ValueError, match=r"\(N, 7\)"):
        checker.in_collision_batch(np.zeros(7))
    with pytest.raises(ValueError, match="broadphase"):
        lg.CollisionChecker(lg.wam7(), lg.Scene(), broadphase="octree")
    with pytest.raises(ValueError, match="robot must be"):
        lg.CollisionChecker(None, lg.Scene())
    with pytest.raises(TypeError):
        lg.CollisionChecker(lg.wam7(), "not a scene")
    assert checker.num_checks == 0


def test_distance_field_values_gradients_and_extension():
    s = lg.Scene()
    s.add_sphere(0.1, (0, 0, 0))
    s.add_box((0.2, 0.2, 0.2), position=(0.5, 0, 0), orientation=(0, 0, math.sin(0.3), math.cos(0.3)))
    field = lg.DistanceField(s, bounds=((-0.4, -0.4, -0.4), (0.8, 0.4, 0.4)), resolution=0.02)
    assert field.shape == (61, 41, 41) and field.resolution == 0.02
    lo, hi = field.bounds
    np.testing.assert_allclose(hi, (0.8, 0.4, 0.4))
    assert "DistanceField(shape=(61, 41, 41)" in repr(field)
    assert field.build_time >= 0.0
    # The sphere's exact signed distance, within a voxel, and its sign.
    rng = np.random.default_rng(1)
    pts = rng.uniform(-0.25, 0.25, size=(200, 3))
    pts = pts[pts[:, 0] < 0.2]
    exact = np.linalg.norm(pts, axis=1) - 0.1
    values = field.value(pts)
    assert values.shape == (len(pts),) and values.flags["C_CONTIGUOUS"]
    np.testing.assert_allclose(values, exact, atol=0.02)
    assert isinstance(field.value((0, 0, 0)), float) and field.value((0, 0, 0)) < 0
    # The gradient is the derivative of the interpolant (central differences).
    p = np.array([0.213, -0.117, 0.051])
    eps = 1e-7
    fd = [(field.value(p + eps * e) - field.value(p - eps * e)) / (2 * eps) for e in np.eye(3)]
    np.testing.assert_allclose(field.gradient(p), fd, rtol=1e-5, atol=1e-7)
    v, g = field.value_and_gradient(pts)
    assert g.shape == (len(pts), 3)
    np.testing.assert_allclose(v, values)
    np.testing.assert_allclose(g, field.gradient(pts))
    # Outside the grid: value at the nearest grid point plus the distance, gradient outward.
    far = np.array([3.0, 0.0, 0.0])
    assert field.value(far) == pytest.approx(field.value((0.8, 0, 0)) + 2.2, abs=1e-6)
    assert field.gradient(far)[0] == pytest.approx(1.0)


def test_distance_field_bad_input():
    s = lg.table_clutter_scene(3)
    box = ((0, 0, 0), (1, 1, 1))
    for res in (0.0, -0.1, float("nan")):
        with pytest.raises(ValueError, match="resolution"):
            lg.DistanceField(s, bounds=box, resolution=res)
    with pytest.raises(ValueError, match="bounds"):
        lg.DistanceField(s, bounds=((0, 0, 0), (1, 0, 1)))
    with pytest.raises(ValueError, match="bounds"):
        lg.DistanceField(s, bounds=((0, 0, 0),))
    with pytest.raises(ValueError, match="bounds are required"):
        lg.DistanceField(lg.Scene())
    field = lg.DistanceField(s, resolution=0.05)  # the scene's padded bounds
    with pytest.raises(ValueError, match="NaN or inf"):
        field.value([0, float("inf"), 0])
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        field.gradient(np.zeros((4, 2)))
    empty = lg.DistanceField(lg.Scene(), bounds=box, resolution=0.1)
    assert empty.value((0.5, 0.5, 0.5)) == pytest.approx(1e3)


def test_plotting_draws_every_shape_type(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from legible.plotting.scene import draw_robot_spheres, draw_scene, plot_sdf_slice

    s = lg.Scene()
    s.add_box((0.2, 0.2, 0.2), position=(0.5, 0, 0))
    s.add_sphere(0.1, (0, 0.5, 0))
    s.add_cylinder(0.05, 0.2, (0, -0.5, 0))
    s.add_capsule(0.05, 0.2, (-0.5, 0, 0))
    s.add_mesh(*box_mesh((0.1, 0.1, 0.1)), position=(0, 0, 0.5))
    fig = plt.figure()
    ax = draw_scene(fig.add_subplot(1, 2, 1, projection="3d"), s)
    draw_robot_spheres(ax, lg.wam7(), np.zeros(7))
    field = lg.DistanceField(s, resolution=0.05)
    plot_sdf_slice(fig.add_subplot(1, 2, 2), field, 0.0, samples=40, levels=(0.1,))
    fig.savefig(tmp_path / "scene.png")
    plt.close(fig)
    assert (tmp_path / "scene.png").stat().st_size > 1000
    with pytest.raises(ValueError):
        draw_scene(None, None)


def test_foundation_demo_writes_its_figure(tmp_path):
    from legible.demos import foundation

    numbers = foundation.run(str(tmp_path))
    assert (tmp_path / "foundation_wam_scene.png").stat().st_size > 10000
    assert numbers["body_spheres"] == len(lg.wam7().body_spheres())
    assert not numbers["in_collision"] and numbers["min_clearance_m"] > 0
    # The body spheres over-cover the links, so their SDF clearance is below the exact one.
    assert numbers["min_sphere_clearance_sdf_m"] <= numbers["min_clearance_m"] + 0.01
    assert numbers["sdf_shape"] == [151, 151, 151]
