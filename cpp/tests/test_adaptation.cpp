// Hilbert-norm adaptation (thesis §5.2.1): Eq. 5.1, Eqs. 5.6-5.8, Lemmas 1-3, Theorem 1,
// the norm variants of Figs. 5.4-5.7, and bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>

#include "legible/demonstrations/adaptation_prior_cost.hpp"
#include "legible/demonstrations/hilbert_adaptation.hpp"
#include "legible/norms/trajectory_norm.hpp"

namespace legible {
namespace {

using Sparse = TrajectoryNorm::Sparse;

Trajectory straightLine(const Vector& s, const Vector& g, int n) {
  Trajectory t(n, s.size());
  for (int i = 0; i < n; ++i) t.row(i) = (s + (g - s) * (double(i) / (n - 1))).transpose();
  return t;
}

Trajectory randomTrajectory(int n, int dof, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> nd(0.0, scale);
  Trajectory t(n, dof);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < dof; ++j) t(i, j) = nd(rng);
  return t;
}

Vector randomVector(int dof, std::mt19937& rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  Vector v(dof);
  for (int j = 0; j < dof; ++j) v[j] = nd(rng);
  return v;
}

Sparse randomSpd(int n, std::mt19937& rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::MatrixXd b(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) b(i, j) = nd(rng);
  Eigen::MatrixXd m = b * b.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  return m.sparseView();
}

/// A smooth deviation that is zero at both ends.
Trajectory bump(int n, int dof) {
  Trajectory d(n, dof);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < dof; ++j) {
      const double t = double(i) / (n - 1);
      d(i, j) = std::sin(M_PI * t) * (0.5 + 0.3 * j) + 0.2 * std::sin(3 * M_PI * t);
    }
  return d;
}

std::vector<TrajectoryNorm> variedNorms(int n, int dof, std::mt19937& rng) {
  Vector w = Vector::Ones(n - 1);
  for (int i = 0; i < n - 1; ++i) w[i] = 0.2 + std::pow(std::sin(M_PI * (i + 0.5) / (n - 1)), 2);
  Eigen::MatrixXd joints = Eigen::MatrixXd(randomSpd(dof, rng));
  return {TrajectoryNorm::velocity(n),
          TrajectoryNorm::velocity(n, true),
          TrajectoryNorm::acceleration(n),
          TrajectoryNorm::jerk(n, true),
          TrajectoryNorm::reweighted(w),
          TrajectoryNorm::velocity(n).withCoupledWaypoints(3, n - 4, 50.0),
          TrajectoryNorm::velocity(n, true).withJointCoupling(joints),
          TrajectoryNorm::fromTimeMatrix(randomSpd(n, rng)),
          TrajectoryNorm::fromTimeMatrix(randomSpd(n - 1, rng), true),
          TrajectoryNorm::general(randomSpd(n * dof, rng), dof),
          TrajectoryNorm::general(randomSpd((n - 1) * dof, rng), dof, true)};
}

TEST(Norm, VelocityNormIsTheDiscreteIntegralOfSquaredVelocity) {
  // x^T A x = ∫ |x'|^2 dt for the piecewise-linear trajectory (Eq. 4.7 with t_i = i/(N-1)).
  const int n = 11;
  const auto norm = TrajectoryNorm::velocity(n);
  std::mt19937 rng(1);
  const Trajectory x = randomTrajectory(n, 2, rng);
  double integral = 0.0;
  for (int i = 0; i + 1 < n; ++i) integral += (x.row(i + 1) - x.row(i)).squaredNorm() * (n - 1);
  EXPECT_NEAR(norm.squaredDistance(x, Trajectory::Zero(n, 2)), integral, 1e-10 * integral);
  EXPECT_EQ(norm.bandwidth(), 1);
  EXPECT_EQ(TrajectoryNorm::jerk(n).bandwidth(), 3);
}

TEST(Norm, GradientMatchesCentralDifferences) {
  const int n = 9, dof = 3;
  std::mt19937 rng(2);
  for (const auto& norm : variedNorms(n, dof, rng)) {
    const Trajectory x = randomTrajectory(n, dof, rng), ref = randomTrajectory(n, dof, rng);
    Trajectory grad;
    const double value = norm.halfSquaredDistanceGradient(x, ref, grad);
    EXPECT_NEAR(value, 0.5 * norm.squaredDistance(x, ref), 1e-9 * std::abs(value));
    Trajectory fd(n, dof);
    const double h = 1e-5;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < dof; ++j) {
        Trajectory p = x, m = x;
        p(i, j) += h;
        m(i, j) -= h;
        fd(i, j) = (0.5 * norm.squaredDistance(p, ref) - 0.5 * norm.squaredDistance(m, ref)) /
                   (2 * h);
      }
    EXPECT_LT((fd - grad).norm() / grad.norm(), 1e-5) << norm.describe();
  }
}

TEST(Lemma1, StraightLineMinimisesTheVelocityNorm) {
  const int n = 25;
  const auto norm = TrajectoryNorm::velocity(n);
  const Vector s = Vector::Constant(2, -1.0), g = (Vector(2) << 2.0, 0.5).finished();
  const Trajectory line = straightLine(s, g, n);
  const Trajectory zero = Trajectory::Zero(n, 2);
  const double best = norm.squaredDistance(line, zero);
  Trajectory grad;
  norm.halfSquaredDistanceGradient(line, zero, grad);
  EXPECT_LT(grad.middleRows(1, n - 2).norm(), 1e-9);  // stationary in the free waypoints
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    Trajectory other = line + randomTrajectory(n, 2, rng, 0.1);
    other.row(0) = line.row(0);
    other.row(n - 1) = line.row(n - 1);
    EXPECT_GT(norm.squaredDistance(other, zero), best);
  }
}

TEST(Lemma2, StraightLineIsTheLastColumnOfTheInverseNorm) {
  // sigma_s(straight line) = M~^-1 e_N (g - s) / (M~^-1)_NN with free translations.
  const int n = 15;
  const auto norm = TrajectoryNorm::velocity(n, true);
  const Eigen::MatrixXd inv = Eigen::MatrixXd(norm.matrix()).inverse();
  const Vector column = inv.col(n - 2) / inv(n - 2, n - 2);
  for (int i = 1; i < n; ++i) EXPECT_NEAR(column[i - 1], double(i) / (n - 1), 1e-12);
}

TEST(Lemma3, StraightLinesAdaptToStraightLines) {
  const int n = 30;
  const Vector s = (Vector(3) << 0, 1, 2).finished(), g = (Vector(3) << 1, -1, 0).finished();
  const Vector s2 = (Vector(3) << -2, 0.5, 1).finished(), g2 = (Vector(3) << 3, 3, -3).finished();
  for (bool free : {false, true}) {
    const Trajectory out = adapt(straightLine(s, g, n), s2, g2, TrajectoryNorm::velocity(n, free));
    EXPECT_LT((out - straightLine(s2, g2, n)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Theorem1, LinePlusDeviationAdaptsToNewLinePlusSameDeviation) {
  const int n = 40, dof = 2;
  const Vector s = (Vector(2) << 0, 0).finished(), g = (Vector(2) << 1, 2).finished();
  const Vector s2 = (Vector(2) << 1, -1).finished(), g2 = (Vector(2) << -2, 4).finished();
  const Trajectory dev = bump(n, dof);
  for (bool free : {false, true}) {
    const Trajectory out = adapt(straightLine(s, g, n) + dev, s2, g2,
                                 TrajectoryNorm::velocity(n, free));
    EXPECT_LT((out - straightLine(s2, g2, n) - dev).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(Adaptation, HitsEndpointsAndIsClosestAmongFeasibleAlternatives) {
  const int n = 12, dof = 3;
  std::mt19937 rng(4);
  for (const auto& norm : variedNorms(n, dof, rng)) {
    const Trajectory demo = randomTrajectory(n, dof, rng);
    const Vector s2 = randomVector(dof, rng), g2 = randomVector(dof, rng);
    const Trajectory out = adapt(demo, s2, g2, norm);
    EXPECT_EQ(out.row(0), s2.transpose());
    EXPECT_EQ(out.row(n - 1), g2.transpose());
    const double best = norm.squaredDistance(out, demo);
    for (int k = 0; k < 30; ++k) {
      Trajectory other = out + randomTrajectory(n, dof, rng, 0.05);
      other.row(0) = s2.transpose();
      other.row(n - 1) = g2.transpose();
      EXPECT_GT(norm.squaredDistance(other, demo), best) << norm.describe();
    }
    // First-order optimality: the gradient vanishes on the free waypoints.
    Trajectory grad;
    norm.halfSquaredDistanceGradient(out, demo, grad);
    EXPECT_LT(grad.middleRows(1, n - 2).norm(), 1e-8 * (1.0 + grad.norm())) << norm.describe();
  }
}

TEST(Adaptation, WholeDomainMatchesDenseKktSolutionOfEq5_1) {
  const int n = 10, dof = 2;
  std::mt19937 rng(5);
  const Sparse m = randomSpd(n * dof, rng);
  const auto norm = TrajectoryNorm::general(m, dof);
  const Trajectory demo = randomTrajectory(n, dof, rng);
  const Vector s2 = randomVector(dof, rng), g2 = randomVector(dof, rng);
  // min (x - d)^T M (x - d) s.t. E x = b, with x waypoint-major.
  const int size = n * dof, nc = 2 * dof;
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(size + nc, size + nc);
  kkt.topLeftCorner(size, size) = Eigen::MatrixXd(m);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size + nc);
  const Eigen::Map<const Vector> d(demo.data(), size);
  rhs.head(size) = Eigen::MatrixXd(m) * d;
  for (int j = 0; j < dof; ++j) {
    kkt(size + j, j) = kkt(j, size + j) = 1.0;
    kkt(size + dof + j, (n - 1) * dof + j) = kkt((n - 1) * dof + j, size + dof + j) = 1.0;
    rhs[size + j] = s2[j];
    rhs[size + dof + j] = g2[j];
  }
  const Vector x = kkt.fullPivLu().solve(rhs).head(size);
  const Trajectory out = adapt(demo, s2, g2, norm);
  EXPECT_LT((Eigen::Map<const Vector>(out.data(), size) - x).norm(), 1e-10 * x.norm());
}

TEST(Adaptation, FreeTranslationsFollowEq5_8) {
  const int n = 14, dof = 2;
  std::mt19937 rng(6);
  const Sparse m = randomSpd(n - 1, rng);
  const auto norm = TrajectoryNorm::fromTimeMatrix(m, true);
  const Trajectory demo = randomTrajectory(n, dof, rng);
  const Vector s2 = randomVector(dof, rng), g2 = randomVector(dof, rng);
  const Eigen::MatrixXd inv = Eigen::MatrixXd(m).inverse();
  const Vector column = inv.col(n - 2) / inv(n - 2, n - 2);  // (1/m) M~^-1 e_N
  const Eigen::RowVectorXd delta = (g2 - s2).transpose() - (demo.row(n - 1) - demo.row(0));
  Trajectory expected(n, dof);
  expected.row(0) = s2.transpose();
  for (int i = 1; i < n; ++i)
    expected.row(i) = demo.row(i) - demo.row(0) + s2.transpose() + column[i - 1] * delta;
  EXPECT_LT((adapt(demo, s2, g2, norm) - expected).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Adaptation, TranslationInvariantNormsAgreeInBothDomains) {
  const int n = 20, dof = 2;
  std::mt19937 rng(7);
  const Trajectory demo = randomTrajectory(n, dof, rng);
  const Vector s2 = randomVector(dof, rng), g2 = randomVector(dof, rng);
  for (auto make : {&TrajectoryNorm::velocity, &TrajectoryNorm::acceleration,
                    &TrajectoryNorm::jerk}) {
    const Trajectory a = adapt(demo, s2, g2, make(n, false));
    const Trajectory b = adapt(demo, s2, g2, make(n, true));
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Fig5_4, NormMinimisersAdaptToNormMinimisers) {
  // A demonstration that minimises the jerk norm between its endpoints adapts, under the jerk
  // norm, to the jerk minimiser between the new endpoints (and A would not give it).
  const int n = 30, dof = 1;
  const auto jerk = TrajectoryNorm::jerk(n);
  const Vector s = Vector::Zero(1), g = Vector::Ones(1), s2 = Vector::Constant(1, 0.5),
               g2 = Vector::Constant(1, -2.0);
  const Trajectory zero = Trajectory::Zero(n, dof);
  const Trajectory demo = adapt(zero, s, g, jerk);  // the jerk minimiser from s to g
  const Trajectory expected = adapt(zero, s2, g2, jerk);
  EXPECT_LT((adapt(demo, s2, g2, jerk) - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT((adapt(demo, s2, g2, TrajectoryNorm::velocity(n)) - expected).cwiseAbs().maxCoeff(),
            1e-2);
}

TEST(Fig5_5, ReweightedTimeKeepsTheVelocityProfile) {
  // A straight demonstration that is fast in the middle stays a straight line with the same
  // timing when the segment weights are the inverse of its segment lengths.
  const int n = 21;
  Trajectory demo(n, 2);
  Vector w(n - 1);
  auto profile = [](double t) { return t - std::sin(2 * M_PI * t) / (2 * M_PI); };
  for (int i = 0; i < n; ++i) demo.row(i) << profile(double(i) / (n - 1)), 0.0;
  for (int i = 0; i < n - 1; ++i) w[i] = 1.0 / ((demo(i + 1, 0) - demo(i, 0)) * (n - 1));
  const Vector s2 = (Vector(2) << 1, 1).finished(), g2 = (Vector(2) << 3, 2).finished();
  const Trajectory out = adapt(demo, s2, g2, TrajectoryNorm::reweighted(w));
  for (int i = 0; i < n; ++i) {
    const double fraction = demo(i, 0);  // the demonstration's progress along its line
    EXPECT_NEAR((out.row(i) - (s2 + fraction * (g2 - s2)).transpose()).norm(), 0.0, 1e-10);
  }
}

TEST(Fig5_6, CouplingTimePointsKeepsALoopClosed) {
  // A loop whose waypoints i and j coincide: with a strong coupling, the adaptation keeps them
  // close; the velocity norm separates them by the endpoint change.
  const int n = 41, i = 10, j = 30;
  Trajectory demo(n, 2);
  for (int k = 0; k < n; ++k) {
    const double t = double(k) / (n - 1);
    demo.row(k) << t, 0.0;
    if (k > i && k < j) {
      const double a = 2 * M_PI * (k - i) / (j - i);
      demo.row(k) << demo(i, 0) + 0.2 * std::sin(a), 0.2 * (1 - std::cos(a));
    } else if (k >= j) {
      demo.row(k) << demo(i, 0) + (t - double(j) / (n - 1)), 0.0;
    }
  }
  const Vector s2 = (Vector(2) << 0, 0).finished(), g2 = (Vector(2) << 0.5, 1.0).finished();
  const auto coupled = TrajectoryNorm::velocity(n).withCoupledWaypoints(i, j, 1e4);
  const Trajectory a = adapt(demo, s2, g2, TrajectoryNorm::velocity(n));
  const Trajectory c = adapt(demo, s2, g2, coupled);
  EXPECT_LT((c.row(i) - c.row(j)).norm(), 0.1 * (a.row(i) - a.row(j)).norm());
  EXPECT_GT(coupled.bandwidth(), 10);
}

TEST(AdaptationPrior, GradientAndStepMetricMatchTheNorm) {
  // §5.2.3's prior 1/2 ||xi - xi_D||_M^2: finite-difference gradient, and the CHOMP step
  // metric is the free block M_ff (so eta = 1 is a Newton step onto the adaptation).
  const int n = 10, dof = 2;
  std::mt19937 rng(8);
  for (const auto& norm : {TrajectoryNorm::jerk(n, true),
                           TrajectoryNorm::velocity(n).withCoupledWaypoints(2, 7, 5.0)}) {
    const Trajectory demo = randomTrajectory(n, dof, rng), x = randomTrajectory(n, dof, rng);
    AdaptationPriorCost cost(norm, demo);
    Trajectory grad;
    const double value = cost.valueAndGradient(x, grad);
    EXPECT_NEAR(value, cost.value(x), 1e-12 * value);
    Trajectory fd(n, dof);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < dof; ++j) {
        Trajectory p = x, m = x;
        p(i, j) += 1e-5;
        m(i, j) -= 1e-5;
        fd(i, j) = (cost.value(p) - cost.value(m)) / 2e-5;
      }
    EXPECT_LT((fd - grad).norm() / grad.norm(), 1e-5);
    // A Newton step from any trajectory with the new endpoints lands on the adaptation.
    const Vector s2 = randomVector(dof, rng), g2 = randomVector(dof, rng);
    Trajectory start = x;
    start.row(0) = s2.transpose();
    start.row(n - 1) = g2.transpose();
    cost.valueAndGradient(start, grad);
    RowMatrix step = grad.middleRows(1, n - 2);
    cost.stepMetric().solveInPlace(step);
    Trajectory newton = start;
    newton.middleRows(1, n - 2) -= step;
    EXPECT_LT((newton - adapt(demo, s2, g2, norm)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(BadInput, TypedErrorsNameTheArgument) {
  const int n = 10;
  const auto norm = TrajectoryNorm::velocity(n);
  const Trajectory demo = Trajectory::Zero(n, 2);
  const Vector v2 = Vector::Zero(2), v3 = Vector::Zero(3);
  EXPECT_THROW(TrajectoryNorm::velocity(2), InvalidArgument);
  EXPECT_THROW(adapt(Trajectory::Zero(2, 2), v2, v2, norm), InvalidArgument);
  EXPECT_THROW(adapt(Trajectory::Zero(n + 1, 2), v2, v2, norm), InvalidArgument);
  EXPECT_THROW(adapt(demo, v3, v2, norm), InvalidArgument);
  EXPECT_THROW(adapt(demo, v2, v3, norm), InvalidArgument);
  Trajectory nan = demo;
  nan(3, 1) = std::nan("");
  EXPECT_THROW(adapt(nan, v2, v2, norm), InvalidArgument);
  Vector bad_goal = v2;
  bad_goal[0] = INFINITY;
  EXPECT_THROW(adapt(demo, v2, bad_goal, norm), InvalidArgument);
  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(n, n);
  indefinite(4, 4) = -1.0;
  EXPECT_THROW(TrajectoryNorm::fromTimeMatrix(indefinite.sparseView()), InvalidArgument);
  Eigen::MatrixXd asym = Eigen::MatrixXd::Identity(n, n);
  asym(0, 1) = 0.5;
  EXPECT_THROW(TrajectoryNorm::fromTimeMatrix(asym.sparseView()), InvalidArgument);
  EXPECT_THROW(TrajectoryNorm::general(Eigen::MatrixXd::Identity(7, 7).sparseView(), 2),
               InvalidArgument);
  const auto general = TrajectoryNorm::general(Eigen::MatrixXd::Identity(2 * n, 2 * n).sparseView(), 2);
  EXPECT_THROW(adapt(Trajectory::Zero(n, 3), v3, v3, general), InvalidArgument);
  EXPECT_THROW(TrajectoryNorm::reweighted(-Vector::Ones(5)), InvalidArgument);
  EXPECT_THROW(norm.withCoupledWaypoints(2, 2, 1.0), InvalidArgument);
  EXPECT_THROW(norm.withCoupledWaypoints(0, n, 1.0), InvalidArgument);
  EXPECT_THROW(norm.withJointCoupling(-Eigen::MatrixXd::Identity(2, 2)), InvalidArgument);
  try {
    adapt(demo, v3, v2, norm);
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("start"), std::string::npos);
  }
}

}  // namespace
}  // namespace legible
