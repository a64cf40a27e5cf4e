// Bad input to robot models: each case raises the typed error from errors.hpp with a message
// that names the offending argument or link.
#include <gtest/gtest.h>

#include "legible/robot/builtin_robots.hpp"
#include "legible/robot/mesh_io.hpp"
#include "legible/robot/robot_model.hpp"

using namespace legible;

namespace {

const std::string kData = LEGIBLE_TEST_DATA_DIR;

template <typename E, typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no exception";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

const char* kMimic = R"(<robot name="mimic">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="2"/></joint>
</robot>)";

}  // namespace

TEST(RobotErrors, MalformedUrdf) {
  EXPECT_THROW(RobotModel::fromUrdfString("<robot name='x'><link name='a'>", "a", {"a"}), ModelError);
  EXPECT_THROW(RobotModel::fromUrdfString("not xml at all", "a", {"a"}), ModelError);
  EXPECT_THROW(RobotModel::fromUrdfFile(kData + "/no_such_file.urdf", "a", {"b"}), FileError);
}

TEST(RobotErrors, UnknownLinksListKnownOnes) {
  const std::string xml = robots::wam7Urdf();
  const auto base = messageOf<ModelError>([&] { RobotModel::fromUrdfString(xml, "nope", {"wam_hand"}); });
  EXPECT_TRUE(contains(base, "base link 'nope'") && contains(base, "wam_link1")) << base;
  const auto tip = messageOf<ModelError>([&] { RobotModel::fromUrdfString(xml, "wam_base", {"hand"}); });
  EXPECT_TRUE(contains(tip, "tip link 'hand'") && contains(tip, "known links")) << tip;
  EXPECT_THROW(RobotModel::fromUrdfString(xml, "wam_base", {}), ModelError);
  EXPECT_THROW(robots::wam7()->linkIndex("elbow"), ModelError);
}

TEST(RobotErrors, TipNotBelowBase) {
  const std::string xml = robots::wam7Urdf();
  const auto msg = messageOf<ModelError>([&] { RobotModel::fromUrdfString(xml, "wam_link4", {"wam_link2"}); });
  EXPECT_TRUE(contains(msg, "not below base")) << msg;
  RobotModelOptions opt;
  opt.package_dirs = {kData};
  EXPECT_THROW(RobotModel::fromUrdfFile(kData + "/every_joint.urdf", "base", {"table"}, opt), ModelError);
  EXPECT_THROW(RobotModel::fromUrdfFile(kData + "/every_joint.urdf", "l_upper", {"r_tip"}, opt), ModelError);
}

TEST(RobotErrors, MimicJointRejected) {
  const auto msg = messageOf<ModelError>([] { RobotModel::fromUrdfString(kMimic, "a", {"c"}); });
  EXPECT_TRUE(contains(msg, "j2") && contains(msg, "mimic")) << msg;
  EXPECT_NO_THROW(RobotModel::fromUrdfString(kMimic, "a", {"b"}));  // the mimic joint is off the chain
}

TEST(RobotErrors, BadConfigurations) {
  const auto wam = robots::wam7();
  KinematicsData data(*wam);
  EXPECT_THROW(forwardKinematics(*wam, data, Vector::Zero(6)), InvalidArgument);
  Vector q = Vector::Zero(7);
  q[2] = std::nan("");
  EXPECT_THROW(forwardKinematics(*wam, data, q), InvalidArgument);
  q[2] = INFINITY;
  const auto inf = messageOf<InvalidArgument>([&] { wam->checkConfiguration(q, "start", false); });
  EXPECT_TRUE(contains(inf, "start")) << inf;
  q[2] = 0.0;
  q[3] = 3.2;  // joint 4 allows [-0.9, 3.1]
  EXPECT_NO_THROW(wam->checkConfiguration(q, "start", false));
  const auto lim = messageOf<InvalidArgument>([&] { wam->checkConfiguration(q, "start", true); });
  EXPECT_TRUE(contains(lim, "start[3]") && contains(lim, "wam_joint4")) << lim;
  EXPECT_THROW(wam->checkConfiguration(Vector::Zero(8), "goal", false), InvalidArgument);
}

TEST(RobotErrors, BadBodySpheres) {
  RobotModelOptions opt;
  opt.body_spheres = {{"wam_link3", BodySphere{-1, Eigen::Vector3d(0, 0, 0.2), 0.0}}};
  const auto zero = messageOf<InvalidArgument>(
      [&] { RobotModel::fromUrdfString(robots::wam7Urdf(), "wam_base", {"wam_hand"}, opt); });
  EXPECT_TRUE(contains(zero, "body_spheres[0] radius")) << zero;
  opt.body_spheres[0].second.radius = -0.1;
  EXPECT_THROW(RobotModel::fromUrdfString(robots::wam7Urdf(), "wam_base", {"wam_hand"}, opt), InvalidArgument);
  opt.body_spheres[0] = {"nowhere", BodySphere{-1, Eigen::Vector3d::Zero(), 0.1}};
  EXPECT_THROW(RobotModel::fromUrdfString(robots::wam7Urdf(), "wam_base", {"wam_hand"}, opt), ModelError);
}

TEST(RobotErrors, BadCollisionSizes) {
  const char* xml = R"(<robot name="bad"><link name="a"/><link name="b">
    <collision><geometry><box size="0.1 -0.2 0.1"/></geometry></collision></link>
    <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>)";
  const auto msg = messageOf<ModelError>([&] { RobotModel::fromUrdfString(xml, "a", {"b"}); });
  EXPECT_TRUE(contains(msg, "link 'b'") && contains(msg, "box size")) << msg;
}

TEST(RobotErrors, UnreadableMeshes) {
  const std::string missing = kData + "/fixture_pkg/meshes/missing.stl";
  const auto msg = messageOf<FileError>([&] { loadMesh(missing); });
  EXPECT_TRUE(contains(msg, missing)) << msg;
  EXPECT_THROW(loadMesh(kData + "/fixture_pkg/meshes/broken.stl"), FileError);
  EXPECT_THROW(loadMesh(kData + "/every_joint.urdf"), FileError);  // not a mesh format
  // The fixture's package:// mesh cannot resolve without package_dirs.
  const auto pkg = messageOf<FileError>(
      [&] { RobotModel::fromUrdfFile(kData + "/every_joint.urdf", "base", {"l_hand"}); });
  EXPECT_TRUE(contains(pkg, "package://fixture_pkg")) << pkg;
}

TEST(RobotErrors, BuiltinArguments) {
  EXPECT_THROW(robots::pointRobot(1), InvalidArgument);
  EXPECT_THROW(robots::pointRobot(4), InvalidArgument);
  EXPECT_THROW(robots::pointRobot(2, 0.0), InvalidArgument);
  EXPECT_THROW(robots::pointRobot(2, 0.1, -1.0), InvalidArgument);
  EXPECT_THROW(robots::planarArm({}), InvalidArgument);
  const auto msg = messageOf<InvalidArgument>([] { robots::planarArm({1.0, 0.0}); });
  EXPECT_TRUE(contains(msg, "link_lengths[1]")) << msg;
  EXPECT_THROW(robots::planarArm({1.0, -0.5}), InvalidArgument);
  EXPECT_THROW(robots::planarArm({1.0}, 0.0), InvalidArgument);
}
