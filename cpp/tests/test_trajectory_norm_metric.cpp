// The trajectory-norm layer: TrajectoryNorm (whole trajectories) and Metric (its factorised
// block over CHOMP's free rows) are built from one finite-difference operator, so a norm's
// free block is the corresponding Metric; TrajectoryNorm::metric() hands that block over
// (keeping K for the finite-difference norms), and plan() takes a norm as the metric.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

#include "legible/chomp/plan.hpp"
#include "legible/norms/finite_difference.hpp"
#include "legible/norms/metric.hpp"
#include "legible/norms/trajectory_norm.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "test_util.hpp"

namespace legible {
namespace {

/// Rows/columns `first` .. `first` + n - 1 of the norm's matrix, by waypoint (the matrix row of
/// waypoint w is w - 1 with free translations).
Eigen::MatrixXd waypointBlock(const TrajectoryNorm& norm, int first, int n) {
  const Eigen::MatrixXd full(norm.matrix());
  const int row = first - (norm.freeTranslations() ? 1 : 0);
  return full.block(row, row, n, n);
}

double relativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

Vector segmentWeights(int n_waypoints) {
  Vector w(n_waypoints - 1);
  for (int i = 0; i < w.size(); ++i) w[i] = 0.2 + std::sin(0.7 * i) * std::sin(0.7 * i);
  return w;
}

void expectSameMetric(const Metric& a, const Metric& b, const std::string& what) {
  EXPECT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(a.bandwidth(), b.bandwidth()) << what;
  EXPECT_EQ(a.hasDifferencing(), b.hasDifferencing()) << what;
  EXPECT_EQ(a.differencingRows(), b.differencingRows()) << what;
  EXPECT_EQ(a.trajectoryLength(), b.trajectoryLength()) << what;
  EXPECT_EQ((a.bands() - b.bands()).cwiseAbs().maxCoeff(), 0.0) << what;
}

TEST(FiniteDifference, VelocityRowsAreEq47AndEveryRowAnnihilatesConstants) {
  const FiniteDifference d1 = FiniteDifference::restingEnds(1, 6);
  ASSERT_EQ(d1.rows(), 5);  // the N - 1 rows of Eq. 4.7
  for (int r = 0; r < d1.rows(); ++r) {
    EXPECT_EQ(d1.first[r], r);
    EXPECT_EQ(d1.coef(r, 0), -1.0);
    EXPECT_EQ(d1.coef(r, 1), 1.0);
  }
  for (int order : {2, 3, 4}) {
    const int n = 7;
    const FiniteDifference d = FiniteDifference::restingEnds(order, n, 2.5);
    EXPECT_EQ(d.rows(), n + order - 2) << "order " << order;
    Trajectory constant = Trajectory::Constant(n, 1, 0.3), line(n, 1);
    for (int i = 0; i < n; ++i) line(i, 0) = i;
    for (int r = 0; r < d.rows(); ++r) {
      double on_constant = 0.0, on_line = 0.0;
      for (int a = 0; a <= order && d.first[r] + a < n; ++a) {
        on_constant += d.coef(r, a) * constant(d.first[r] + a, 0);
        on_line += d.coef(r, a) * line(d.first[r] + a, 0);
      }
      EXPECT_NEAR(on_constant, 0.0, 1e-12) << "order " << order << " row " << r;
      // Interior rows (no ghost point) are k-th differences, which vanish on a line for k >= 2.
      if (r >= order - 1 && r + 1 < n) {
        EXPECT_NEAR(on_line, 0.0, 1e-12) << "order " << order;
      }
    }
  }
  EXPECT_THROW(FiniteDifference::restingEnds(0, 5), InvalidArgument);
  EXPECT_THROW(FiniteDifference::restingEnds(2, 1), InvalidArgument);
}

TEST(TrajectoryNormMetric, FreeBlocksOfTheNormsAreTheMetricsBands) {
  // The norm over all N waypoints and the Metric over the free rows are Gram matrices of the
  // same K, so the norm's block over waypoints 1..N-2 (1..N-1 for a free end) is the Metric.
  const int n = 12;
  const Vector w = segmentWeights(n);
  for (bool free_end : {false, true}) {
    const int n_free = n - (free_end ? 1 : 2);
    const struct {
      TrajectoryNorm norm;
      Metric metric;
      const char* name;
    } cases[] = {
        {TrajectoryNorm::velocity(n), Metric::velocity(n_free, free_end), "velocity"},
        {TrajectoryNorm::acceleration(n), Metric::acceleration(n_free, free_end), "acceleration"},
        {TrajectoryNorm::jerk(n), Metric::jerk(n_free, free_end), "jerk"},
        {TrajectoryNorm::reweighted(w), Metric::velocity(n_free, free_end).reweighted(w), "reweighted"},
    };
    for (const auto& c : cases)
      EXPECT_LT(relativeDifference(waypointBlock(c.norm, 1, n_free), c.metric.dense()), 1e-12)
          << c.name << " free_end " << free_end;
  }
}

TEST(TrajectoryNormMetric, FiniteDifferenceNormsGiveTheMetricConstructorsWithTheirK) {
  const int n = 15;
  const Vector w = segmentWeights(n);
  for (bool free_end : {false, true}) {
    const int n_free = n - (free_end ? 1 : 2);
    for (bool free_translations : {false, true}) {
      const std::string tag = std::string(free_end ? " free_end" : "") +
                              (free_translations ? " free_translations" : "");
      expectSameMetric(TrajectoryNorm::velocity(n, free_translations).metric(free_end),
                       Metric::velocity(n_free, free_end), "velocity" + tag);
      expectSameMetric(TrajectoryNorm::acceleration(n, free_translations).metric(free_end),
                       Metric::acceleration(n_free, free_end), "acceleration" + tag);
      expectSameMetric(TrajectoryNorm::jerk(n, free_translations).metric(free_end),
                       Metric::jerk(n_free, free_end), "jerk" + tag);
      expectSameMetric(TrajectoryNorm::reweighted(w, free_translations).metric(free_end),
                       Metric::velocity(n_free, free_end).reweighted(w), "reweighted" + tag);
    }
  }
  // K is kept: it measures whole trajectories as the norm does (x^T M x = |K x|^2) and can be
  // reweighted further.
  const TrajectoryNorm jerk = TrajectoryNorm::jerk(n);
  const Metric m = jerk.metric();
  ASSERT_TRUE(m.hasDifferencing());
  std::mt19937 rng(3);
  const Trajectory x = test::randomTrajectory(n, 2, rng);
  RowMatrix residuals(m.differencingRows(), 2);
  m.applyDifferencing(x, residuals);
  const double norm_sq = jerk.squaredDistance(x, Trajectory::Zero(n, 2));
  EXPECT_NEAR(residuals.squaredNorm(), norm_sq, 1e-10 * norm_sq);
  const Metric halved = m.reweighted(Vector::Constant(m.differencingRows(), 0.5));
  EXPECT_LT(relativeDifference(halved.dense(), 0.5 * m.dense()), 1e-12);
}

TEST(TrajectoryNormMetric, CoupledAndUserNormsGiveTheirBlockFromBands) {
  const int n = 10;
  const TrajectoryNorm coupled = TrajectoryNorm::velocity(n).withCoupledWaypoints(2, 7, 5.0);
  for (bool free_end : {false, true}) {
    const int n_free = n - (free_end ? 1 : 2);
    const Metric m = coupled.metric(free_end);
    EXPECT_FALSE(m.hasDifferencing());
    EXPECT_EQ(m.size(), n_free);
    EXPECT_EQ(m.bandwidth(), 5);  // waypoints 2 and 7 are free rows 1 and 6
    EXPECT_LT(relativeDifference(m.dense(), waypointBlock(coupled, 1, n_free)), 1e-15);
  }
  // A loop coupling of the two ends adds only to the diagonal of the free block.
  EXPECT_EQ(TrajectoryNorm::velocity(n).withCoupledWaypoints(0, n - 1, 3.0).metric().bandwidth(), 1);
  // A user time matrix, in the free-translation domain (rows are waypoints 1..N-1).
  Eigen::MatrixXd user = Eigen::MatrixXd(TrajectoryNorm::jerk(n, true).matrix());
  user += Eigen::MatrixXd::Identity(n - 1, n - 1);
  const TrajectoryNorm custom = TrajectoryNorm::fromTimeMatrix(user.sparseView(), true);
  for (bool free_end : {false, true}) {
    const int n_free = n - (free_end ? 1 : 2);
    EXPECT_LT(relativeDifference(custom.metric(free_end).dense(), user.topLeftCorner(n_free, n_free)),
              1e-15);
  }
}

TEST(TrajectoryNormMetric, JointCoupledNormsHaveNoMetric) {
  const RowMatrix joints = (RowMatrix(2, 2) << 2.0, 0.5, 0.5, 1.0).finished();
  const TrajectoryNorm general = TrajectoryNorm::velocity(8).withJointCoupling(joints);
  try {
    general.metric();
    FAIL() << "a joint-coupled norm gave a Metric";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("joint"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryNormMetric, PlanTakesANormAsItsMetric) {
  // The same problem with norm = jerk(N) and metric = Metric::jerk(N - 2) is the same solve.
  auto robot = robots::pointRobot(2);
  auto scene = std::make_shared<Scene>();
  scene->addSphere(0.15, test::at(0.5, 0.03, 0.0));
  const int n = 20;
  TrajectoryProblem p;
  p.robot = robot;
  p.scene = scene;
  p.start = Vector::Zero(2);
  p.goal = (Vector(2) << 1.0, 0.0).finished();
  p.n_waypoints = n;
  ChompOptions o;
  o.max_iterations = 30;
  TrajectoryProblem with_metric = p, with_norm = p;
  with_metric.metric = Metric::jerk(n - 2);
  with_norm.norm = TrajectoryNorm::jerk(n);
  const Result a = plan(with_metric, o), b = plan(with_norm, o);
  EXPECT_GT(a.iterations, 0);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ((a.trajectory - b.trajectory).cwiseAbs().maxCoeff(), 0.0);

  auto expectMetricError = [&](const TrajectoryProblem& bad, const char* why) {
    try {
      plan(bad, o);
      ADD_FAILURE() << why << ": plan accepted it";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("metric"), std::string::npos) << why << ": " << e.what();
    }
  };
  TrajectoryProblem wrong_n = p;
  wrong_n.norm = TrajectoryNorm::jerk(n + 1);
  expectMetricError(wrong_n, "a norm for N + 1 waypoints");
  TrajectoryProblem both = with_norm;
  both.metric = Metric::jerk(n - 2);
  expectMetricError(both, "metric and norm");
  TrajectoryProblem weighted = with_norm;
  weighted.joint_weights = Vector::Ones(2);
  expectMetricError(weighted, "norm and joint weights");
  TrajectoryProblem coupled = p;
  coupled.norm = TrajectoryNorm::velocity(n).withJointCoupling(RowMatrix::Identity(2, 2));
  expectMetricError(coupled, "a joint-coupled norm");
}

}  // namespace
}  // namespace legible
