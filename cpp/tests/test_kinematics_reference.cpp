// forwardKinematics and ObstacleCost's sphere placement against the plain composition they
// shortcut: every link pose T_i = T_parent * origin * J(q_i) as Isometry3d products (J a
// rotation by AngleAxis, or a translation along the axis), and every sphere centre as
// T_link * c. forwardKinematics turns z-axis joints by mixing two columns instead, which only
// reassociates products, so the two agree to rounding (1e-12) on random configurations of the
// WAM and of a URDF with fixed, prismatic, continuous and off-z revolute joints. A faster
// rewrite must keep passing this (and the bit-sensitive reference suite of
// tests/python/test_chomp_iteration_speed.py).
#include <gtest/gtest.h>

#include <random>

#include "legible/chomp/obstacle_cost.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/world/distance_field.hpp"
#include "test_util.hpp"

using namespace legible;

namespace {

constexpr double kTol = 1e-12;

std::vector<Pose> referencePoses(const RobotModel& model, const Vector& q) {
  std::vector<Pose> poses(model.numLinks(), Pose::Identity());
  for (int i = 1; i < model.numLinks(); ++i) {
    const LinkInfo& l = model.links()[i];
    Pose T = poses[l.parent] * l.origin;
    if (l.joint >= 0) {
      const double v = q[l.joint];
      if (l.joint_type == JointType::Prismatic)
        T = T * Eigen::Translation3d(l.axis * v);
      else
        T = T * Eigen::AngleAxisd(v, l.axis);
    }
    poses[i] = T;
  }
  return poses;
}

void expectSameKinematics(const RobotModel& model, int configurations) {
  std::mt19937_64 rng(20261215);
  KinematicsData data(model);
  for (int c = 0; c < configurations; ++c) {
    const Vector q = test::randomConfiguration(model, rng);
    forwardKinematics(model, data, q);
    const std::vector<Pose> expected = referencePoses(model, q);
    for (int i = 0; i < model.numLinks(); ++i) {
      EXPECT_LT((data.link_poses[i].matrix() - expected[i].matrix()).cwiseAbs().maxCoeff(), kTol)
          << model.links()[i].name << " at configuration " << c;
      EXPECT_EQ(data.link_poses[i].matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
    }
  }
}

RobotModel everyJoint() {
  RobotModelOptions opt;
  opt.package_dirs = {LEGIBLE_TEST_DATA_DIR};
  return RobotModel::fromUrdfFile(std::string(LEGIBLE_TEST_DATA_DIR) + "/every_joint.urdf", "base",
                                  {"l_hand", "r_tip"}, opt);
}

}  // namespace

TEST(ForwardKinematicsReference, WamMatchesIsometryComposition) { expectSameKinematics(*robots::wam7(), 300); }

TEST(ForwardKinematicsReference, EveryJointTypeMatchesIsometryComposition) {
  const RobotModel model = everyJoint();
  bool fixed = false, prismatic = false, off_z = false;
  for (const LinkInfo& l : model.links()) {
    fixed = fixed || (l.parent >= 0 && l.joint < 0);
    prismatic = prismatic || (l.joint >= 0 && l.joint_type == JointType::Prismatic);
    off_z = off_z || (l.joint >= 0 && l.joint_type != JointType::Prismatic && l.axis != Eigen::Vector3d::UnitZ());
  }
  ASSERT_TRUE(fixed && prismatic && off_z) << "the fixture must exercise every branch";
  expectSameKinematics(model, 300);
}

TEST(ForwardKinematicsReference, ObstacleCostPlacesEverySphereAtItsLinkPose) {
  const RobotModelPtr robot = robots::wam7();
  auto scene = std::make_shared<Scene>();
  Pose box = Pose::Identity();
  box.translation() << 0.6, 0.0, 0.2;
  scene->addBox(Eigen::Vector3d(0.2, 0.3, 0.4), box, "box");
  const auto sdf = std::make_shared<const DistanceField>(
      *scene, Eigen::AlignedBox3d(Eigen::Vector3d(-1.5, -1.5, -1.5), Eigen::Vector3d(1.5, 1.5, 1.5)), 0.05);
  const ObstacleCost cost(robot, sdf, 0.1);
  std::mt19937_64 rng(7);
  Trajectory xi(20, robot->dof());
  for (int i = 0; i < xi.rows(); ++i) xi.row(i) = test::randomConfiguration(*robot, rng).transpose();
  auto workspace = cost.makeWorkspace();
  cost.value(xi, *workspace);
  const auto& w = ObstacleCost::workspace(*workspace);
  const auto& spheres = robot->bodySpheres();
  const int s = static_cast<int>(spheres.size());
  for (int i = 0; i < xi.rows(); ++i) {
    const std::vector<Pose> poses = referencePoses(*robot, xi.row(i).transpose());
    for (int u = 0; u < s; ++u)
      EXPECT_LT((w.centers[static_cast<std::size_t>(i) * s + u] - poses[spheres[u].link] * spheres[u].center)
                    .cwiseAbs()
                    .maxCoeff(),
                kTol)
          << "waypoint " << i << ", sphere " << u;
  }
}
