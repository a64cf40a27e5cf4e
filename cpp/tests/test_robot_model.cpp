// RobotModel: URDF loading (every joint type, two tips), forward kinematics against an
// independent standard-DH computation of the WAM and against KDL, Jacobians against finite
// differences, joint limits and the self-collision filter.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>

#include <cmath>
#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/robot/robot_model.hpp"
#include "test_util.hpp"

using namespace legible;

namespace {

using test::randomConfiguration;

const std::string kData = LEGIBLE_TEST_DATA_DIR;
const std::string kEveryJoint = kData + "/every_joint.urdf";

RobotModel everyJoint() {
  RobotModelOptions opt;
  opt.package_dirs = {kData};
  return RobotModel::fromUrdfFile(kEveryJoint, "base", {"l_hand", "r_tip"}, opt);
}

// Standard DH (wam7.md): T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); returns frames 0..7.
std::vector<Eigen::Matrix4d> wamDhFrames(const Vector& q) {
  const double alpha[7] = {-M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, 0};
  const double a[7] = {0, 0, 0.045, -0.045, 0, 0, 0};
  const double d[7] = {0, 0, 0.55, 0, 0.3, 0, 0.0609};
  std::vector<Eigen::Matrix4d> frames(1, Eigen::Matrix4d::Identity());
  for (int i = 0; i < 7; ++i) {
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    Eigen::Matrix4d T;
    T << ct, -st * ca, st * sa, a[i] * ct,
         st, ct * ca, -ct * sa, a[i] * st,
         0, sa, ca, d[i],
         0, 0, 0, 1;
    frames.push_back(frames.back() * T);
  }
  return frames;
}

}  // namespace

TEST(RobotModelWam, StructureAndLimits) {
  const auto wam = robots::wam7();
  EXPECT_EQ(wam->name(), "wam7");
  ASSERT_EQ(wam->dof(), 7);
  EXPECT_EQ(wam->links()[0].name, "wam_base");
  EXPECT_EQ(wam->links()[wam->tips()[0]].name, "wam_hand");
  const double lo[7] = {-2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0};
  const double hi[7] = {2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(wam->joints()[i].name, "wam_joint" + std::to_string(i + 1));
    EXPECT_DOUBLE_EQ(wam->lowerLimits()[i], lo[i]);
    EXPECT_DOUBLE_EQ(wam->upperLimits()[i], hi[i]);
  }
  EXPECT_GT(wam->collisionGeometry().size(), 8u);
  EXPECT_GT(wam->bodySpheres().size(), 8u);
}

// wam7.md's check: at q = 0 the flange is straight above the base at 0.55 + 0.3 + 0.0609 m.
TEST(RobotModelWam, FlangeHeightAtZero) {
  const auto wam = robots::wam7();
  KinematicsData data(*wam);
  forwardKinematics(*wam, data, Vector::Zero(7));
  const Pose flange = data.link_poses[wam->linkIndex("wam_link7")] * Eigen::Translation3d(0, 0, 0.0609);
  EXPECT_NEAR((flange.translation() - Eigen::Vector3d(0, 0, 0.9109)).norm(), 0.0, 1e-12);
  const Eigen::Vector3d hand = data.link_poses[wam->tips()[0]].translation();
  EXPECT_NEAR((hand - Eigen::Vector3d(0, 0, 0.9109 + 0.13)).norm(), 0.0, 1e-12);
}

// URDF link i has DH origin i-1; the hand is DH frame 7 moved 0.13 m along its z axis.
TEST(RobotModelWam, MatchesIndependentDhOn200Configurations) {
  const auto wam = robots::wam7();
  KinematicsData data(*wam);
  std::mt19937_64 rng(7);
  Eigen::Matrix4d hand_offset = Eigen::Matrix4d::Identity();
  hand_offset(2, 3) = 0.13;
  for (int trial = 0; trial < 201; ++trial) {
    const Vector q = trial == 0 ? Vector::Zero(7) : randomConfiguration(*wam, rng);
    forwardKinematics(*wam, data, q);
    const auto dh = wamDhFrames(q);
    for (int i = 1; i <= 7; ++i) {
      const Eigen::Vector3d p = data.link_poses[wam->linkIndex("wam_link" + std::to_string(i))].translation();
      EXPECT_LT((p - dh[i - 1].block<3, 1>(0, 3)).norm(), 1e-9) << "link " << i << " trial " << trial;
    }
    const Eigen::Matrix4d hand = data.link_poses[wam->tips()[0]].matrix();
    EXPECT_LT((hand - dh[7] * hand_offset).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
}

TEST(RobotModelFixture, EveryJointTypeAndTwoTips) {
  const RobotModel m = everyJoint();
  EXPECT_EQ(m.name(), "every_joint");
  const std::vector<std::string> joints = {"j_torso", "l_shoulder", "l_elbow", "l_slide", "r_shoulder", "r_elbow"};
  EXPECT_EQ(m.jointNames(), joints);
  EXPECT_EQ(m.joints()[1].type, JointType::Revolute);
  EXPECT_EQ(m.joints()[2].type, JointType::Continuous);
  EXPECT_EQ(m.joints()[3].type, JointType::Prismatic);
  EXPECT_DOUBLE_EQ(m.joints()[1].lower, -2.0);
  EXPECT_DOUBLE_EQ(m.joints()[1].upper, 1.5);
  EXPECT_TRUE(std::isinf(m.joints()[2].lower) && m.joints()[2].lower < 0);
  EXPECT_TRUE(std::isinf(m.joints()[2].upper) && m.joints()[2].upper > 0);
  EXPECT_DOUBLE_EQ(m.joints()[3].lower, 0.0);
  EXPECT_DOUBLE_EQ(m.joints()[3].upper, 0.1);
  ASSERT_EQ(m.tips().size(), 2u);
  EXPECT_EQ(m.links()[m.tips()[0]].name, "l_hand");
  EXPECT_EQ(m.links()[m.tips()[1]].name, "r_tip");
  // The fixed head rides on the torso; the antenna (a joint off every chain) and the table
  // (not below the base) are left out.
  EXPECT_NO_THROW(m.linkIndex("head"));
  EXPECT_THROW(m.linkIndex("antenna"), ModelError);
  EXPECT_THROW(m.linkIndex("table"), ModelError);
  for (int i = 1; i < m.numLinks(); ++i) EXPECT_LT(m.links()[i].parent, i);
  // The prismatic axis "0 0 2" is normalised.
  EXPECT_NEAR(m.links()[m.linkIndex("l_wrist")].axis.norm(), 1.0, 1e-15);
  // Joints of the left arm do not move the right tip.
  const auto& support = m.supportLinks(m.tips()[1]);
  for (int a : support) EXPECT_TRUE(m.links()[a].joint == 0 || m.links()[a].joint >= 4);
}

// Our FK over LinkInfo against KDL's recursive solver on the hand-built KDL tree.
TEST(RobotModelFixture, ForwardKinematicsMatchesKdl) {
  const RobotModel m = everyJoint();
  KinematicsData data(m);
  std::mt19937_64 rng(3);
  const char* tips[2] = {"l_hand", "r_tip"};
  for (const char* tip : tips) {
    KDL::Chain chain;
    ASSERT_TRUE(m.kdlTree().getChain("base", tip, chain));
    KDL::ChainFkSolverPos_recursive fk(chain);
    for (int trial = 0; trial < 20; ++trial) {
      const Vector q = randomConfiguration(m, rng);
      forwardKinematics(m, data, q);
      KDL::JntArray qk(chain.getNrOfJoints());
      int k = 0;
      for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
        const auto& joint = chain.getSegment(s).getJoint();
        if (joint.getType() == KDL::Joint::Fixed) continue;
        const auto names = m.jointNames();
        qk(k++) = q[std::find(names.begin(), names.end(), joint.getName()) - names.begin()];
      }
      KDL::Frame F;
      ASSERT_GE(fk.JntToCart(qk, F), 0);
      const Pose& T = data.link_poses[m.linkIndex(tip)];
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(T.translation()[r], F.p(r), 1e-12);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(T.linear()(r, c), F.M(r, c), 1e-12);
      }
    }
  }
}

namespace {
// Central differences of FK: position of a link-fixed point, and the rotation vector of
// R(q + h e_j) R(q - h e_j)^T / (2h) for the angular part.
void checkJacobians(const RobotModel& m, std::uint64_t seed) {
  KinematicsData data(m), probe(m);
  std::mt19937_64 rng(seed);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Vector q = randomConfiguration(m, rng);
    forwardKinematics(m, data, q);
    for (int link = 1; link < m.numLinks(); ++link) {
      const Eigen::Vector3d local = Eigen::Vector3d::Random() * 0.1;
      const Eigen::Vector3d point = data.link_poses[link] * local;
      Eigen::Matrix<double, 3, Eigen::Dynamic> Jp(3, m.dof());
      Eigen::Matrix<double, 6, Eigen::Dynamic> Jf(6, m.dof());
      pointJacobian(m, data, link, point, Jp);
      frameJacobian(m, data, link, Jf);
      Eigen::Matrix<double, 3, Eigen::Dynamic> Np(3, m.dof());
      Eigen::Matrix<double, 6, Eigen::Dynamic> Nf(6, m.dof());
      for (int j = 0; j < m.dof(); ++j) {
        Vector qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        forwardKinematics(m, probe, qp);
        const Pose Tp = probe.link_poses[link];
        forwardKinematics(m, probe, qm);
        const Pose Tm = probe.link_poses[link];
        Np.col(j) = (Tp * local - Tm * local) / (2 * h);
        Nf.col(j).head<3>() = (Tp.translation() - Tm.translation()) / (2 * h);
        const Eigen::AngleAxisd w(Tp.linear() * Tm.linear().transpose());
        Nf.col(j).tail<3>() = w.axis() * w.angle() / (2 * h);
      }
      const double scale_p = std::max(1.0, Jp.norm());
      const double scale_f = std::max(1.0, Jf.norm());
      EXPECT_LT((Jp - Np).norm() / scale_p, 1e-5) << m.links()[link].name;
      EXPECT_LT((Jf - Nf).norm() / scale_f, 1e-5) << m.links()[link].name;
    }
  }
}
}  // namespace

TEST(RobotModelJacobian, WamMatchesFiniteDifferences) { checkJacobians(*robots::wam7(), 11); }
TEST(RobotModelJacobian, FixtureMatchesFiniteDifferences) { checkJacobians(everyJoint(), 12); }
TEST(RobotModelJacobian, PointAndPlanarRobots) {
  checkJacobians(*robots::pointRobot(3), 13);
  checkJacobians(*robots::planarArm({0.5, 0.4, 0.3}), 14);
}

TEST(RobotModelJacobian, WrongColumnCountThrows) {
  const auto wam = robots::wam7();
  KinematicsData data(*wam);
  forwardKinematics(*wam, data, Vector::Zero(7));
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, 6);
  EXPECT_THROW(pointJacobian(*wam, data, 1, Eigen::Vector3d::Zero(), J), InvalidArgument);
  Eigen::Matrix<double, 6, Eigen::Dynamic> F(6, 7);
  EXPECT_THROW(frameJacobian(*wam, data, wam->numLinks(), F), InvalidArgument);
}

TEST(RobotModelSelfCollision, AdjacentAndRigidPairsDisabled) {
  const auto wam = robots::wam7();
  auto idx = [&](const std::string& n) { return wam->linkIndex(n); };
  EXPECT_TRUE(wam->selfCollisionDisabled(idx("wam_link1"), idx("wam_link2")));
  EXPECT_TRUE(wam->selfCollisionDisabled(idx("wam_link7"), idx("wam_hand")));
  EXPECT_TRUE(wam->selfCollisionDisabled(idx("wam_link6"), idx("wam_hand")));  // hand rides on link 7
  EXPECT_TRUE(wam->selfCollisionDisabled(idx("wam_link1"), idx("wam_link3")));  // built-in choice
  EXPECT_FALSE(wam->selfCollisionDisabled(idx("wam_link2"), idx("wam_link4")));
  EXPECT_FALSE(wam->selfCollisionDisabled(idx("wam_link5"), idx("wam_hand")));
  EXPECT_FALSE(wam->selfCollisionDisabled(idx("wam_base"), idx("wam_link5")));

  RobotModelOptions opt;
  const RobotModel plain = RobotModel::fromUrdfString(robots::wam7Urdf(), "wam_base", {"wam_hand"}, opt);
  EXPECT_FALSE(plain.selfCollisionDisabled(idx("wam_link1"), idx("wam_link3")));
  opt.disabled_collision_pairs = {{"wam_link1", "wam_link3"}};
  const RobotModel custom = RobotModel::fromUrdfString(robots::wam7Urdf(), "wam_base", {"wam_hand"}, opt);
  EXPECT_TRUE(custom.selfCollisionDisabled(idx("wam_link3"), idx("wam_link1")));
  opt.disabled_collision_pairs = {{"wam_link1", "no_such_link"}};
  EXPECT_THROW(RobotModel::fromUrdfString(robots::wam7Urdf(), "wam_base", {"wam_hand"}, opt), ModelError);

  const RobotModel m = everyJoint();
  EXPECT_TRUE(m.selfCollisionDisabled(m.linkIndex("torso"), m.linkIndex("head")));
  EXPECT_TRUE(m.selfCollisionDisabled(m.linkIndex("l_wrist"), m.linkIndex("l_hand")));
  EXPECT_FALSE(m.selfCollisionDisabled(m.linkIndex("l_hand"), m.linkIndex("r_tip")));
}

TEST(RobotModelBuiltin, PointRobotConfigurationIsPosition) {
  for (int dim : {2, 3}) {
    const auto p = robots::pointRobot(dim, 0.1, 5.0);
    ASSERT_EQ(p->dof(), dim);
    ASSERT_EQ(p->bodySpheres().size(), 1u);
    EXPECT_DOUBLE_EQ(p->bodySpheres()[0].radius, 0.1);
    EXPECT_DOUBLE_EQ(p->lowerLimits()[0], -5.0);
    KinematicsData data(*p);
    Vector q = Vector::LinSpaced(dim, 0.3, -1.2);
    forwardKinematics(*p, data, q);
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    expected.head(dim) = q;
    EXPECT_LT((data.link_poses[p->tips()[0]].translation() - expected).norm(), 1e-15);
  }
}

TEST(RobotModelBuiltin, PlanarArmTip) {
  const auto arm = robots::planarArm({1.0, 0.5});
  ASSERT_EQ(arm->dof(), 2);
  EXPECT_NEAR(arm->upperLimits()[0], M_PI, 1e-15);
  KinematicsData data(*arm);
  const Eigen::Vector2d q(0.4, -1.1);
  forwardKinematics(*arm, data, q);
  const Eigen::Vector3d tip = data.link_poses[arm->tips()[0]].translation();
  EXPECT_NEAR(tip.x(), std::cos(0.4) + 0.5 * std::cos(0.4 - 1.1), 1e-14);
  EXPECT_NEAR(tip.y(), std::sin(0.4) + 0.5 * std::sin(0.4 - 1.1), 1e-14);
  EXPECT_NEAR(tip.z(), 0.0, 1e-15);
}
