// SRDF parsing, group resolution and application to a RobotModel, on the built-in planar arm.
#include <gtest/gtest.h>

#include "legible/robot/builtin_robots.hpp"
#include "legible/core/errors.hpp"
#include "legible/robot/srdf.hpp"

namespace legible {
namespace {

const char* kSrdf = R"(<?xml version="1.0"?>
<robot name="planar_arm3">
  <group name="arm"><joint name="joint1"/><joint name="joint2"/><joint name="joint3"/></group>
  <group name="wrist"><chain base_link="link2" tip_link="tip"/></group>
  <group name="both"><group name="arm"/></group>
  <group_state name="bent" group="arm">
    <joint name="joint1" value="0.5"/><joint name="joint2" value="-1"/><joint name="joint3" value="1.5"/>
  </group_state>
  <group_state name="shoulder" group="arm"><joint name="joint1" value="0.2"/></group_state>
  <disable_collisions link1="link1" link2="link3" reason="Never"/>
  <disable_collisions link1="link1" link2="camera" reason="Never"/>
</robot>)";

std::string armUrdf() { return robots::planarArmUrdf({0.5, 0.4, 0.3}); }

TEST(Srdf, ParsesGroupsStatesAndPairs) {
  const Srdf s = parseSrdf(kSrdf);
  EXPECT_EQ(s.robot_name, "planar_arm3");
  ASSERT_EQ(s.groups.size(), 3u);
  EXPECT_EQ(s.group("arm").joints.size(), 3u);
  EXPECT_EQ(s.group("wrist").chains.front(), std::make_pair(std::string("link2"), std::string("tip")));
  EXPECT_EQ(s.group("both").subgroups, std::vector<std::string>{"arm"});
  ASSERT_EQ(s.group_states.size(), 2u);
  EXPECT_DOUBLE_EQ(s.group_states[0].values[1].second, -1.0);
  ASSERT_EQ(s.disabled_collisions.size(), 2u);
  EXPECT_EQ(s.disabled_collisions[0].reason, "Never");
  EXPECT_THROW(s.group("legs"), ModelError);
}

TEST(Srdf, ResolvesJointGroupsChainsAndSubgroups) {
  const Srdf s = parseSrdf(kSrdf);
  const auto arm = srdfGroupChains(s, "arm", armUrdf());
  EXPECT_EQ(arm.first, "base");
  EXPECT_EQ(arm.second, std::vector<std::string>{"link3"});
  const auto wrist = srdfGroupChains(s, "wrist", armUrdf());
  EXPECT_EQ(wrist.first, "link2");
  EXPECT_EQ(wrist.second, std::vector<std::string>{"tip"});
  EXPECT_EQ(srdfGroupChains(s, "both", armUrdf()), arm);
}

TEST(Srdf, AppliesPairsAndCompleteStatesOnly) {
  const RobotModel m = robotModelWithSrdf(armUrdf(), kSrdf, "arm", "", {});
  EXPECT_EQ(m.dof(), 3);
  EXPECT_TRUE(m.selfCollisionDisabled(m.linkIndex("link1"), m.linkIndex("link3")));
  ASSERT_EQ(m.namedStates().size(), 1u);  // "shoulder" sets one joint of three
  EXPECT_EQ(m.namedStates()[0].first, "bent");
  EXPECT_DOUBLE_EQ(m.namedStates()[0].second[2], 1.5);
  const RobotModel plain = RobotModel::fromUrdfString(armUrdf(), "base", {"link3"});
  EXPECT_FALSE(plain.selfCollisionDisabled(plain.linkIndex("link1"), plain.linkIndex("link3")));
  EXPECT_TRUE(plain.namedStates().empty());
}

TEST(Srdf, Errors) {
  EXPECT_THROW(parseSrdf("<robot><group name='g'>"), ModelError);
  EXPECT_THROW(parseSrdf("<robot><group><joint name='j'/></group></robot>"), ModelError);
  EXPECT_THROW(parseSrdf("<robot><group name='a'><group name='b'/></group><group name='b'><group name='a'/></group></robot>"),
               ModelError);
  EXPECT_THROW(parseSrdf("/nonexistent/robot.srdf"), FileError);
  EXPECT_THROW(robotModelWithSrdf(armUrdf(), kSrdf, "arm", "base", {"link3"}), InvalidArgument);
  EXPECT_THROW(robotModelWithSrdf(armUrdf(), "<robot><group name='g'><joint name='joint1'/><joint name='joint3'/></group></robot>",
                                  "g", "", {}),
               ModelError);
  EXPECT_THROW(srdfGroupChains(parseSrdf("<robot><group name='g'><link name='hand'/></group></robot>"), "g", armUrdf()),
               ModelError);
}

}  // namespace
}  // namespace legible
