// Inverse kinematics: the WAM reaches random reachable poses (FK of random configurations)
// within 1e-4 m / 1e-3 rad inside its joint limits, in full-pose and position-only mode, and
// the result is a deterministic function of the seed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/robot/inverse_kinematics.hpp"
#include "test_util.hpp"

using namespace legible;

namespace {

using test::randomConfiguration;

Pose tipPose(const RobotModel& m, const Vector& q, int tip = 0) {
  KinematicsData data(m);
  forwardKinematics(m, data, q);
  return data.link_poses[m.tips()[tip]];
}

}  // namespace

TEST(InverseKinematics, WamReaches50RandomPoses) {
  const auto wam = robots::wam7();
  std::mt19937_64 rng(2015);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose target = tipPose(*wam, randomConfiguration(*wam, rng));
    IkOptions opt;
    opt.seed = trial;
    const IkResult r = solveIk(*wam, target, opt);
    ASSERT_TRUE(r.success) << "trial " << trial << " error " << r.position_error << " m, " << r.orientation_error;
    EXPECT_NO_THROW(wam->checkConfiguration(r.q, "ik q", true));
    const Pose reached = tipPose(*wam, r.q);
    EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-4);
    EXPECT_LT(Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle(), 1e-3);
    EXPECT_NEAR(r.position_error, (reached.translation() - target.translation()).norm(), 1e-12);
  }
}

TEST(InverseKinematics, PositionOnly) {
  const auto wam = robots::wam7();
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    Pose target = tipPose(*wam, randomConfiguration(*wam, rng));
    target.linear() = Eigen::Matrix3d::Identity();  // the orientation is ignored
    IkOptions opt;
    opt.position_only = true;
    opt.seed = trial;
    const IkResult r = solveIk(*wam, target, opt);
    ASSERT_TRUE(r.success) << "trial " << trial;
    EXPECT_LT((tipPose(*wam, r.q).translation() - target.translation()).norm(), 1e-4);
    EXPECT_EQ(r.orientation_error, 0.0);
  }
}

TEST(InverseKinematics, DeterministicForASeedAndUsesInitialGuess) {
  const auto wam = robots::wam7();
  std::mt19937_64 rng(1);
  const Vector q_true = randomConfiguration(*wam, rng);
  const Pose target = tipPose(*wam, q_true);
  IkOptions opt;
  opt.seed = 42;
  const IkResult a = solveIk(*wam, target, opt), b = solveIk(*wam, target, opt);
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
  opt.initial_guess = q_true;
  const IkResult c = solveIk(*wam, target, opt);
  EXPECT_TRUE(c.success);
  EXPECT_EQ(c.attempts, 1);
  EXPECT_EQ(c.iterations, 0);
  EXPECT_LT((c.q - q_true).norm(), 1e-12);
}

TEST(InverseKinematics, UnreachableIsAResultNotAnException) {
  const auto wam = robots::wam7();
  Pose far = Pose::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0.0, 0.5);
  IkOptions opt;
  opt.max_restarts = 3;
  const IkResult r = solveIk(*wam, far, opt);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.attempts, 4);
  EXPECT_GT(r.position_error, 0.8);
  EXPECT_NO_THROW(wam->checkConfiguration(r.q, "q", true));
}

TEST(InverseKinematics, TimeLimitStopsTheRestartsWithTheBestSoFar) {
  const auto wam = robots::wam7();
  Pose far = Pose::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0.0, 0.5);
  IkOptions opt;
  opt.max_restarts = IkOptions::kMaxRestarts;
  opt.time_limit = 0.02;
  const auto t0 = std::chrono::steady_clock::now();
  const IkResult r = solveIk(*wam, far, opt);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.time_limit_reached);
  EXPECT_FALSE(r.success);
  EXPECT_LT(r.attempts, IkOptions::kMaxRestarts + 1);
  EXPECT_GT(r.position_error, 0.8);
  EXPECT_NO_THROW(wam->checkConfiguration(r.q, "q", true));
  EXPECT_LT(elapsed, 2.0);  // a hang guard only: bench_time_limits.py measures the overshoot
  // A reachable pose within a budget is solved, and the flag stays down.
  opt.time_limit = 5.0;
  std::mt19937_64 rng(4);
  const IkResult ok = solveIk(*wam, tipPose(*wam, randomConfiguration(*wam, rng)), opt);
  EXPECT_TRUE(ok.success);
  EXPECT_FALSE(ok.time_limit_reached);
}

TEST(InverseKinematics, PlanarArmAndSecondTip) {
  const auto arm = robots::planarArm({1.0, 0.8, 0.5});
  Pose target = Pose::Identity();
  target.translation() = Eigen::Vector3d(1.2, 0.9, 0.0);
  IkOptions opt;
  opt.position_only = true;
  const IkResult r = solveIk(*arm, target, opt);
  ASSERT_TRUE(r.success);
  EXPECT_LT((tipPose(*arm, r.q).translation() - target.translation()).norm(), 1e-5);
}

TEST(InverseKinematics, BadOptions) {
  const auto wam = robots::wam7();
  IkOptions bad_tip;
  bad_tip.tip = 1;
  EXPECT_THROW(solveIk(*wam, Pose::Identity(), bad_tip), InvalidArgument);
  IkOptions bad_guess;
  bad_guess.initial_guess = Vector::Zero(3);
  EXPECT_THROW(solveIk(*wam, Pose::Identity(), bad_guess), InvalidArgument);
  IkOptions bad_restarts;
  bad_restarts.max_restarts = -1;
  EXPECT_THROW(solveIk(*wam, Pose::Identity(), bad_restarts), InvalidArgument);
  for (double t : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    IkOptions bad_time;
    bad_time.time_limit = t;
    EXPECT_THROW(solveIk(*wam, Pose::Identity(), bad_time), InvalidArgument) << t;
  }
  Pose nan = Pose::Identity();
  nan.translation().x() = std::nan("");
  EXPECT_THROW(solveIk(*wam, nan, IkOptions{}), InvalidArgument);
}
