"""Python bindings of robot models: shapes and dtypes of every query, agreement with finite
differences and between calls, the built-in robots, IK, and bad input raising typed errors."""

import math
import os
import pathlib

import numpy as np
import pytest

import legible as lg
from legible import robots

FIXTURES = os.path.join(os.path.dirname(__file__), "..", "..", "cpp", "tests", "data")


def _random_q(robot, rng):
    lo, hi = robot.joint_limits
    lo = np.where(np.isfinite(lo), lo, -math.pi)
    hi = np.where(np.isfinite(hi), hi, math.pi)
    return rng.uniform(lo, hi)


def test_wam_interface_shapes():
    wam = robots.wam7()
    assert wam.dof == 7 and wam.name == "wam7"
    assert wam.joint_names == [f"wam_joint{i}" for i in range(1, 8)]
    assert wam.tip_links == ["wam_hand"] and wam.link_names[0] == "wam_base"
    lo, hi = wam.joint_limits
    np.testing.assert_allclose(lo, [-2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0])
    np.testing.assert_allclose(hi, [2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0])
    q = np.zeros(7)
    T = wam.fk(q)
    assert T.shape == (4, 4) and T.flags.c_contiguous
    np.testing.assert_allclose(T[:3, 3], [0, 0, 0.9109 + 0.13], atol=1e-12)  # wam7.md's q = 0 check
    poses = wam.link_poses(q)
    assert poses.shape == (len(wam.link_names), 4, 4)
    np.testing.assert_allclose(poses[wam.link_names.index("wam_hand")], T)
    np.testing.assert_allclose(wam.link_pose(q, "wam_hand"), T)
    assert wam.jacobian(q).shape == (6, 7)
    assert wam.jacobian(q, link="wam_link4", point=[0, 0, 0.6]).shape == (3, 7)
    s0, s = wam.body_spheres(), wam.body_spheres(q)
    assert s.shape == s0.shape and s.shape[1] == 4 and s.flags.c_contiguous
    assert len(wam.body_sphere_links) == s.shape[0]
    assert np.all(s[:, 3] > 0)
    geoms = wam.collision_geometry
    assert {g["type"] for g in geoms} >= {"box", "cylinder", "sphere"}
    assert all(g["origin"].shape == (4, 4) for g in geoms)
    assert "Robot(name='wam7', dof=7" in repr(wam)


def test_jacobian_matches_finite_differences():
    wam = robots.wam7()
    rng = np.random.default_rng(0)
    h = 1e-6
    for _ in range(5):
        q = _random_q(wam, rng)
        J = wam.jacobian(q)
        num = np.zeros_like(J)
        for j in range(7):
            dq = np.zeros(7)
            dq[j] = h
            Tp, Tm = wam.fk(q + dq), wam.fk(q - dq)
            num[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
            W = (Tp[:3, :3] @ Tm[:3, :3].T - Tm[:3, :3] @ Tp[:3, :3].T) / 2  # skew(w) * 2h, to O(h^3)
            num[3:, j] = np.array([W[2, 1], W[0, 2], W[1, 0]]) / (2 * h)
        assert np.linalg.norm(J - num) / max(1.0, np.linalg.norm(J)) < 1e-5


def test_body_spheres_follow_links():
    wam = robots.wam7()
    q = _random_q(wam, np.random.default_rng(1))
    local, world = wam.body_spheres(), wam.body_spheres(q)
    for k, link in enumerate(wam.body_sphere_links):
        T = wam.link_pose(q, link)
        np.testing.assert_allclose(T[:3, :3] @ local[k, :3] + T[:3, 3], world[k, :3], atol=1e-12)


def test_builtin_robots():
    p2, p3 = lg.PointRobot(2, radius=0.1), robots.PointRobot(3)
    assert p2.dof == 2 and p3.dof == 3
    np.testing.assert_allclose(p2.fk([0.3, -0.4])[:3, 3], [0.3, -0.4, 0.0])
    np.testing.assert_allclose(p2.body_spheres([0.3, -0.4]), [[0.3, -0.4, 0.0, 0.1]])
    arm = lg.PlanarArm([1.0, 0.5])
    q = np.array([0.4, -1.1])
    tip = arm.fk(q)[:3, 3]
    np.testing.assert_allclose(tip[:2], [math.cos(0.4) + 0.5 * math.cos(-0.7), math.sin(0.4) + 0.5 * math.sin(-0.7)])
    np.testing.assert_allclose(arm.joint_limits[1], [math.pi, math.pi])


def test_dual_wam_two_tips():
    robot = robots.dual_wam()
    assert robot.dof == 14 and robot.tip_links == ["left_wam_hand", "right_wam_hand"]
    q = np.zeros(14)
    np.testing.assert_allclose(robot.fk(q, tip=0)[:3, 3], [0.22, 0.14, 0.346 + 1.0409], atol=1e-12)
    np.testing.assert_allclose(robot.fk(q, tip=1)[:3, 3], [0.22, -0.14, 0.346 + 1.0409], atol=1e-12)
    J = robot.jacobian(_random_q(robot, np.random.default_rng(2)), link="right_wam_hand")
    assert np.all(J[:, :7] == 0) and np.any(J[:, 7:] != 0)  # the left arm does not move the right hand
    assert not robot.self_collision_disabled("left_wam_hand", "right_wam_hand")


def test_from_urdf_file_xml_and_options():
    path = robots.data_path("wam7.urdf")
    a = lg.Robot.from_urdf(pathlib.Path(path), base="wam_base", tip="wam_hand")
    assert a.link_names[a.link_index("wam_link4")] == "wam_link4"
    with open(path) as f:
        b = lg.Robot.from_urdf(f.read(), base="wam_base", tip="wam_hand",
                               disabled_collision_pairs=[("wam_link1", "wam_link3")],
                               body_spheres={"wam_link3": [[0, 0, 0.2, 0.07], [0, 0, 0.4, 0.07]]})
    q = np.linspace(-0.5, 0.5, 7)
    np.testing.assert_allclose(a.fk(q), b.fk(q))
    assert b.self_collision_disabled("wam_link3", "wam_link1") and not a.self_collision_disabled("wam_link3", "wam_link1")
    assert b.body_sphere_links == ["wam_link3", "wam_link3"]
    c = lg.Robot.from_urdf(path, base="wam_base", tip="wam_hand", body_spheres=[("wam_hand", (0, 0, 0), 0.05)])
    np.testing.assert_allclose(c.body_spheres(q)[0, :3], a.fk(q)[:3, 3])


def test_meshes_and_package_dirs():
    urdf = os.path.join(FIXTURES, "every_joint.urdf")
    robot = lg.Robot.from_urdf(urdf, base="base", tips=["l_hand", "r_tip"], package_dirs=[FIXTURES])
    assert robot.dof == 6
    meshes = [g for g in robot.collision_geometry if g["type"] == "mesh"]
    assert len(meshes) == 2
    hand = next(g for g in meshes if g["link"] == "l_hand")
    np.testing.assert_allclose(hand["vertices"].max(axis=0), [0.025, 0.025, 0.05])  # scale honoured
    # The package directory itself is accepted when its basename is the package name.
    again = lg.Robot.from_urdf(urdf, base="base", tip="l_hand",
                               package_dirs=os.path.join(FIXTURES, "fixture_pkg"))
    assert again.dof == 4
    with pytest.raises(lg.FileError, match="package://fixture_pkg"):
        lg.Robot.from_urdf(urdf, base="base", tip="l_hand")


def test_ik_reaches_pose_and_position():
    wam = robots.wam7()
    rng = np.random.default_rng(5)
    q_true = _random_q(wam, rng)
    target = wam.fk(q_true)
    res = wam.ik(target, seed=3)
    assert res.success, res
    q, ok = res
    assert ok and q.shape == (7,)
    lo, hi = wam.joint_limits
    assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
    T = wam.fk(q)
    assert np.linalg.norm(T[:3, 3] - target[:3, 3]) < 1e-4
    R = T[:3, :3].T @ target[:3, :3]
    assert math.acos(min(1.0, (np.trace(R) - 1) / 2)) < 1e-3
    again = wam.ik(target, seed=3)
    np.testing.assert_array_equal(again.q, res.q)  # deterministic for a seed
    pos = wam.ik(target[:3, 3], seed=1)  # a position implies position_only
    assert pos.success and np.linalg.norm(wam.fk(pos.q)[:3, 3] - target[:3, 3]) < 1e-4
    far = np.eye(4)
    far[:3, 3] = [3.0, 0, 0]
    miss = wam.ik(far, restarts=2)
    assert not miss.success and miss.position_error > 1.0 and "success=False" in repr(miss)


@pytest.mark.parametrize("call, exc, match", [
    (lambda: lg.Robot.from_urdf("<robot name='x'><link", base="a", tip="b"), lg.ModelError, "malformed"),
    (lambda: lg.Robot.from_urdf("/no/such/file.urdf", base="a", tip="b"), lg.FileError, "no/such/file"),
    (lambda: lg.Robot.from_urdf(robots.data_path("wam7.urdf"), base="nope", tip="wam_hand"), lg.ModelError, "known links"),
    (lambda: lg.Robot.from_urdf(robots.data_path("wam7.urdf"), base="wam_link5", tip="wam_link2"), lg.ModelError, "not below"),
    (lambda: lg.Robot.from_urdf(robots.data_path("wam7.urdf"), base="wam_base"), ValueError, "tip"),
    (lambda: lg.Robot.from_urdf(robots.data_path("wam7.urdf"), base="wam_base", tip="wam_hand",
                                body_spheres=[("wam_link3", (0, 0, 0), -0.1)]), ValueError, "radius"),
    (lambda: robots.wam7().fk(np.zeros(6)), lg.InvalidArgumentError, "7 entries"),
    (lambda: robots.wam7().fk(np.zeros((7, 1))), ValueError, "1-D"),
    (lambda: robots.wam7().fk([0, 0, float("nan"), 0, 0, 0, 0]), ValueError, "NaN"),
    (lambda: robots.wam7().fk(np.zeros(7), tip=1), ValueError, "tip"),
    (lambda: robots.wam7().link_pose(np.zeros(7), "elbow"), lg.ModelError, "unknown link"),
    (lambda: robots.wam7().jacobian(np.zeros(7), point=[0, 0]), ValueError, "point"),
    (lambda: robots.wam7().check_configuration([0, 0, 0, 3.2, 0, 0, 0]), ValueError, "wam_joint4"),
    (lambda: robots.wam7().ik(np.ones((3, 3))), ValueError, "4, 4"),
    (lambda: robots.wam7().ik(2 * np.eye(4)), ValueError, "rotation"),
    (lambda: robots.wam7().ik(np.eye(4), q0=np.zeros(3)), ValueError, "q0"),
    (lambda: lg.PointRobot(4), ValueError, "dim"),
    (lambda: lg.Robot.from_urdf(3, base="a", tip="b"), ValueError, "path_or_xml"),
    (lambda: lg.PlanarArm([]), ValueError, "link_lengths"),
    (lambda: lg.PlanarArm([1.0, -0.2]), ValueError, "link_lengths\\[1\\]"),
    (lambda: robots.data_path("nothing.urdf"), FileNotFoundError, "nothing.urdf"),
])
def test_bad_input_raises_typed_errors(call, exc, match):
    with pytest.raises(exc, match=match):
        call()
