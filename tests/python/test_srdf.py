"""SRDF: disabled collision pairs, planning groups and named states (Robot.from_urdf(srdf=))."""

import itertools
import os

import numpy as np
import pytest

import legible as lg
from legible import _core

ARM_SRDF = """<?xml version="1.0"?>
<robot name="planar_arm4">
  <group name="arm"><joint name="joint1"/><joint name="joint2"/><joint name="joint3"/><joint name="joint4"/></group>
  <group name="forearm"><chain base_link="link2" tip_link="tip"/></group>
  <group name="upper"><joint name="joint1"/><joint name="joint2"/></group>
  <group name="everything"><group name="arm"/></group>
  <group_state name="folded" group="arm">
    <joint name="joint1" value="0.1"/><joint name="joint2" value="3.0"/>
    <joint name="joint3" value="-3.0"/><joint name="joint4" value="1.5"/>
  </group_state>
  <group_state name="half" group="upper"><joint name="joint1" value="0.5"/><joint name="joint2" value="0.5"/></group_state>
  <disable_collisions link1="link1" link2="link3" reason="Never"/>
  <disable_collisions link1="link1" link2="gripper" reason="Never"/>
</robot>
"""


def _arm_urdf():
    return _core.planar_arm_urdf([0.4, 0.3, 0.3, 0.2])


def _checked_pairs(robot):
    links = sorted(set(g["link"] for g in robot.collision_geometry))
    return {(a, b) for a, b in itertools.combinations(links, 2) if not robot.self_collision_disabled(a, b)}


def test_group_of_joints_gives_base_tip_states_and_pairs():
    robot = lg.Robot.from_urdf(_arm_urdf(), srdf=ARM_SRDF, group="arm")
    assert robot.base_link == "base" and robot.tip_links == ["link4"] and robot.dof == 4
    assert set(robot.named_states) == {"folded"}  # "half" does not set every joint
    np.testing.assert_array_equal(robot.named_states["folded"], [0.1, 3.0, -3.0, 1.5])
    assert robot.self_collision_disabled("link1", "link3")
    plain = lg.Robot.from_urdf(_arm_urdf(), base="base", tip="link4")
    assert not plain.self_collision_disabled("link1", "link3")
    assert plain.named_states == {}
    assert _checked_pairs(plain) - _checked_pairs(robot) == {("link1", "link3")}


def test_folded_state_self_collides_only_without_the_matrix():
    folded = np.array([0.1, 3.0, -3.0, 1.5])
    plain = lg.Robot.from_urdf(_arm_urdf(), base="base", tip="link4")
    with_srdf = lg.Robot.from_urdf(_arm_urdf(), srdf=ARM_SRDF, group="arm")
    # Folded flat, link 3 lies back over link 1: a real contact that the SRDF declares unchecked.
    assert lg.CollisionChecker(plain, lg.Scene()).in_collision(folded)
    assert not lg.CollisionChecker(with_srdf, lg.Scene()).in_collision(folded)


def test_chain_group_and_subgroups():
    forearm = lg.Robot.from_urdf(_arm_urdf(), srdf=ARM_SRDF, group="forearm")
    assert forearm.base_link == "link2" and forearm.tip_links == ["tip"] and forearm.dof == 2
    everything = lg.Robot.from_urdf(_arm_urdf(), srdf=ARM_SRDF, group="everything")
    assert everything.joint_names == ["joint1", "joint2", "joint3", "joint4"]
    # SRDF without group: base/tip as before, the matrix and states still apply.
    robot = lg.Robot.from_urdf(_arm_urdf(), base="base", tip="tip", srdf=ARM_SRDF)
    assert robot.self_collision_disabled("link1", "link3") and "folded" in robot.named_states


def test_srdf_file_path(tmp_path):
    path = tmp_path / "arm.srdf"
    path.write_text(ARM_SRDF)
    robot = lg.Robot.from_urdf(_arm_urdf(), srdf=path, group="upper")
    assert robot.joint_names == ["joint1", "joint2"]
    # "folded" sets these two joints too (its other values are ignored).
    assert set(robot.named_states) == {"folded", "half"}
    np.testing.assert_array_equal(robot.named_states["folded"], [0.1, 3.0])


@pytest.mark.parametrize("kwargs, error, match", [
    (dict(srdf=ARM_SRDF, group="legs"), lg.ModelError, "no group 'legs'.*groups: arm, forearm"),
    (dict(group="arm"), ValueError, "give srdf"),
    (dict(srdf=ARM_SRDF, group="arm", base="base", tip="link4"), ValueError, "not both"),
    (dict(srdf="<robot><group name='a'><group name='a'/></group></robot>", base="base", tip="tip"),
     lg.ModelError, "includes itself"),
    (dict(srdf="<robot><group_state name='s'/></robot>", base="base", tip="tip"), lg.ModelError,
     "line 1: missing attribute 'group'"),
    (dict(srdf="<robot><group_state name='s' group='g'/></robot>", base="base", tip="tip"), lg.ModelError,
     "group state 's'"),
    (dict(srdf="<robot><group name='g'><joint name='elbow'/></group></robot>", group="g"), lg.ModelError,
     "joint 'elbow'"),
    (dict(srdf="<robot><group name='g'><joint name='joint1'/><joint name='joint3'/></group></robot>", group="g"),
     lg.ModelError, "also move joint2"),
    (dict(srdf="<robot><group_state name='s' group='g'><joint name='joint1' value='up'/></group_state>"
               "<group name='g'/></robot>", base="base", tip="tip"), lg.ModelError, "non-numeric value 'up'"),
    (dict(srdf="<robot><group name='g'>", base="base", tip="tip"), lg.ModelError, "malformed SRDF"),
    (dict(srdf="<urdf/>", base="base", tip="tip"), lg.ModelError, "root element must be <robot>"),
    (dict(srdf="/nonexistent/arm.srdf", base="base", tip="tip"), lg.FileError, "arm.srdf"),
])
def test_errors(kwargs, error, match):
    with pytest.raises(error, match=match):
        lg.Robot.from_urdf(_arm_urdf(), **kwargs)


# ---------------------------------------------------------------- the MBM robots (real SRDFs)

def _mbm_dir():
    try:
        return lg.motion_bench_maker.motion_bench_maker_dir()
    except lg.FileError as e:
        pytest.skip(str(e))


def test_spherized_panda_with_and_without_its_srdf():
    folder = os.path.join(_mbm_dir(), "panda")
    urdf, srdf = os.path.join(folder, "panda_spherized.urdf"), os.path.join(folder, "panda.srdf")
    plain = lg.Robot.from_urdf(urdf, base="panda_link0", tip="panda_link8")
    panda = lg.Robot.from_urdf(urdf, srdf=srdf, group="panda_arm")
    assert panda.base_link == "panda_link0" and panda.tip_links == ["panda_link8"] and panda.dof == 7
    assert set(panda.named_states) == {"ready", "extended", "transport"}
    np.testing.assert_array_equal(panda.named_states["ready"], [0, -0.785, 0, -2.356, 0, 1.571, 0.785])
    for q in panda.named_states.values():
        panda.check_configuration(q)
    for a, b in [("panda_link0", "panda_link2"), ("panda_link3", "panda_link7"), ("panda_link2", "panda_link6")]:
        assert panda.self_collision_disabled(a, b) and not plain.self_collision_disabled(a, b)
    assert _checked_pairs(plain) - _checked_pairs(panda) == {
        (a, b) for a, b in _checked_pairs(plain) if panda.self_collision_disabled(a, b)}
    a, b = lg.CollisionChecker(plain, lg.Scene()), lg.CollisionChecker(panda, lg.Scene())
    assert "self pairs=1050" in repr(a) and "self pairs=690" in repr(b)  # sphere pairs
    # The named states are free either way (the closest spheres, of links 5 and 7, are 1.5 cm
    # apart and the SRDF keeps that pair). Spheres over-approximate the links: in these two
    # configurations (from 2000 seeded random ones, the only ones where the verdicts differ)
    # spheres of links 2 and 6 overlap, a pair whose meshes can never touch ("Never").
    for q in panda.named_states.values():
        assert not a.in_collision(q) and not b.in_collision(q)
    for q in ([-2.708, 0.031, 2.004, -3.047, 1.988, 3.67, -2.397], [-1.646, -1.469, 2.046, -2.993, -2.843, 3.069, 2.525]):
        closest = a.closest(q)
        assert a.in_collision(q) and {closest["link"], closest["other"]} == {"panda_link2", "panda_link6"}
        assert not b.in_collision(q)


def test_joint_list_and_subgroup_groups_of_real_srdfs():
    root = _mbm_dir()
    fetch = lg.Robot.from_urdf(os.path.join(root, "fetch", "fetch_spherized.urdf"),
                               srdf=os.path.join(root, "fetch", "fetch.srdf"), group="arm_with_torso")
    assert fetch.dof == 8 and fetch.joint_names[0] == "torso_lift_joint"
    baxter = lg.Robot.from_urdf(os.path.join(root, "baxter", "baxter_spherized.urdf"),
                                srdf=os.path.join(root, "baxter", "baxter.srdf"), group="both_arms")
    assert baxter.dof == 14 and len(baxter.tip_links) == 2
    assert {"both_ready", "both_neutral"} <= set(baxter.named_states)


def test_group_base_climbs_fixed_joints_to_the_root():
    urdf = _arm_urdf().replace('<link name="base"/>', '<link name="pedestal"/><joint name="mount" type="fixed">'
                               '<parent link="pedestal"/><child link="base"/><origin xyz="0 0 0.9" rpy="0 0 1.57"/>'
                               '</joint><link name="base"/>', 1)
    robot = lg.Robot.from_urdf(urdf, srdf=ARM_SRDF, group="arm")
    assert robot.base_link == "pedestal" and robot.dof == 4
    assert robot.fk(np.zeros(4))[2, 3] == pytest.approx(0.9)
    # A chain starting below a moving joint keeps its base.
    assert lg.Robot.from_urdf(urdf, srdf=ARM_SRDF, group="forearm").base_link == "link2"
