// DMPs as target trackers (thesis §5.2.2, Eqs. 5.9-5.14): the bijection beta, Theorem 1,
// Theorem 2, Aside 1, time scaling and bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "legible/demonstrations/dmp.hpp"
#include "legible/demonstrations/hilbert_adaptation.hpp"

namespace legible {
namespace {

/// A smooth demonstration that starts and ends at rest (minimum-jerk progress plus a bump).
Trajectory demonstration(int n) {
  Trajectory d(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = double(i) / (n - 1), p = t * t * t * (10 - 15 * t + 6 * t * t);
    const double b = std::pow(std::sin(M_PI * t), 2);
    d.row(i) << p + 0.3 * b, 0.5 * p - 0.4 * b;
  }
  return d;
}

const Vector kStart = (Vector(2) << 0.4, -0.3).finished();
const Vector kGoal = (Vector(2) << -1.0, 1.5).finished();

TEST(Dmp, TrackingInvertsTheTargetMapExactly) {
  const Dmp dmp = Dmp::fit(demonstration(50));
  const Trajectory y = demonstration(50) * 1.7;
  EXPECT_LT((dmp.track(dmp.targetOf(y)) - y).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(dmp.targetOf(y).row(0), y.row(0));  // the system starts at rest on its target
}

TEST(Dmp, RolloutReproducesTheDemonstrationAndStartsAtTheStart) {
  const int n = 100;
  const Trajectory demo = demonstration(n);
  const Dmp dmp = Dmp::fit(demo, DmpOptions{50});
  const Trajectory rep = dmp.rollout(demo.row(0).transpose(), demo.row(n - 1).transpose(), n);
  EXPECT_LT((rep - demo).cwiseAbs().maxCoeff(), 2e-3);
  const Trajectory moved = dmp.rollout(kStart, kGoal, n);
  EXPECT_EQ(moved.row(0), kStart.transpose());
  // The spring-damper lags a moving target: the end is close to, not on, the new goal.
  EXPECT_LT((moved.row(n - 1) - kGoal.transpose()).norm(), 0.05 * (kGoal - kStart).norm());
}

TEST(Dmp, Theorem1TargetAdaptationIsHilbertAdaptationUnderA) {
  // Eq. 5.14 equals Eq. 5.8 applied to the demonstration's target with M = A, the velocity
  // norm in the phase variable z.
  const int n = 60;
  const Dmp dmp = Dmp::fit(demonstration(80), DmpOptions{20});
  const Trajectory demo_target = dmp.target(dmp.demoStart(), dmp.demoGoal(), n);
  const Vector shift_s = kStart - dmp.demoStart(), shift_g = kGoal - dmp.demoGoal();
  for (bool free : {true, false}) {
    const Trajectory hilbert =
        adapt(demo_target, demo_target.row(0).transpose() + shift_s,
              demo_target.row(n - 1).transpose() + shift_g, dmp.phaseVelocityNorm(n, free));
    EXPECT_LT((hilbert - dmp.target(kStart, kGoal, n)).cwiseAbs().maxCoeff(), 1e-10);
  }
  // Lemma 3 in z: with no deviation the target is the straight line in z.
  const Vector z = dmp.phase(n);
  const Trajectory t = dmp.target(kStart, kGoal, n) - dmp.forcing(z);
  for (int i = 0; i < n; ++i)
    EXPECT_LT((t.row(i) - (kStart + z[i] * (kGoal - kStart)).transpose()).norm(), 1e-12);
}

TEST(Dmp, Theorem2RolloutIsHilbertAdaptationUnderTheInducedNormP) {
  // P = beta^T A beta; the rollout is argmin ||xi - xi_D||_P subject to the target endpoints.
  const int n = 40;
  const Dmp dmp = Dmp::fit(demonstration(n), DmpOptions{15});
  Eigen::MatrixXd beta(n, n);
  for (int k = 0; k < n; ++k) {
    Trajectory e = Trajectory::Zero(n, 1);
    e(k, 0) = 1.0;
    beta.col(k) = dmp.targetOf(e).col(0);
  }
  const Eigen::MatrixXd a = Eigen::MatrixXd(dmp.phaseVelocityNorm(n, false).matrix());
  const Eigen::MatrixXd p = beta.transpose() * a * beta;
  const Trajectory xi_d = dmp.rollout(dmp.demoStart(), dmp.demoGoal(), n);
  const Trajectory target = dmp.target(kStart, kGoal, n);
  const Trajectory rollout = dmp.rollout(kStart, kGoal, n);
  for (int j = 0; j < 2; ++j) {
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + 2, n + 2);
    kkt.topLeftCorner(n, n) = p;
    kkt.block(n, 0, 1, n) = beta.row(0);
    kkt.block(n + 1, 0, 1, n) = beta.row(n - 1);
    kkt.block(0, n, n, 1) = beta.row(0).transpose();
    kkt.block(0, n + 1, n, 1) = beta.row(n - 1).transpose();
    Eigen::VectorXd rhs(n + 2);
    rhs.head(n) = p * xi_d.col(j);
    rhs[n] = target(0, j);
    rhs[n + 1] = target(n - 1, j);
    const Eigen::VectorXd x = kkt.fullPivLu().solve(rhs).head(n);
    EXPECT_LT((x - rollout.col(j)).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Dmp, Aside1TargetAdaptsUnderAnyNorm) {
  const int n = 50;
  const Dmp dmp = Dmp::fit(demonstration(n));
  const Trajectory with_a = dmp.target(kStart, kGoal, dmp.phaseVelocityNorm(n));
  EXPECT_LT((with_a - dmp.target(kStart, kGoal, n)).cwiseAbs().maxCoeff(), 1e-10);
  const Trajectory with_jerk = dmp.target(kStart, kGoal, TrajectoryNorm::jerk(n));
  const Trajectory demo_target = dmp.target(dmp.demoStart(), dmp.demoGoal(), n);
  EXPECT_LT((with_jerk.row(n - 1) - demo_target.row(n - 1) -
             (kGoal - dmp.demoGoal()).transpose()).norm(), 1e-12);
  EXPECT_EQ(with_jerk.row(0), kStart.transpose());
  EXPECT_GT((with_jerk - with_a).cwiseAbs().maxCoeff(), 1e-3);
  const Trajectory rolled = dmp.rollout(kStart, kGoal, TrajectoryNorm::jerk(n));
  EXPECT_LT((rolled - dmp.track(with_jerk)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Dmp, TimeScalingStretchesTheSamePath) {
  const int n = 101;
  const Dmp dmp = Dmp::fit(demonstration(n), DmpOptions{30});
  const Trajectory fast = dmp.rollout(kStart, kGoal, n);
  const Trajectory slow = dmp.rollout(kStart, kGoal, 2 * n - 1);  // tau = 2, same sample rate
  for (int i = 0; i < n; ++i)
    EXPECT_LT((slow.row(2 * i) - fast.row(i)).norm(), 0.02 * (kGoal - kStart).norm());
  EXPECT_DOUBLE_EQ(dmp.times(2 * n - 1, 2.0)[2 * n - 2], 2.0);
}

TEST(Dmp, BadInputThrowsTypedErrors) {
  EXPECT_THROW(Dmp::fit(Trajectory::Zero(2, 2)), InvalidArgument);
  Trajectory nan = demonstration(10);
  nan(4, 0) = std::nan("");
  EXPECT_THROW(Dmp::fit(nan), InvalidArgument);
  EXPECT_THROW(Dmp::fit(demonstration(10), DmpOptions{0}), InvalidArgument);
  DmpOptions bad;
  bad.alpha = -1.0;
  EXPECT_THROW(Dmp::fit(demonstration(10), bad), InvalidArgument);
  const Dmp dmp = Dmp::fit(demonstration(10));
  EXPECT_THROW(dmp.rollout(Vector::Zero(3), kGoal, 10), InvalidArgument);
  EXPECT_THROW(dmp.rollout(kStart, kGoal, 2), InvalidArgument);
  EXPECT_THROW(dmp.times(10, 0.0), InvalidArgument);
}

}  // namespace
}  // namespace legible
