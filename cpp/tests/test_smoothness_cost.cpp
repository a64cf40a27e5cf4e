// SmoothnessCost: the prior C = 1/2 * integral |xi^(k)|^2 dt (Eq. 3.7, Eq. 4.7 discretisation),
// its gradient -xi'' (§5.1), the weighted C_W (Eq. 5.20), acceleration/jerk variants.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "legible/chomp/smoothness_cost.hpp"
#include "legible/chomp/trajectory_init.hpp"

namespace legible {
namespace {

Trajectory randomTrajectory(int n, int dof, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Trajectory xi(n, dof);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < dof; ++j) xi(i, j) = uni(gen);
  return xi;
}

double fdRelativeError(Cost& cost, const Trajectory& xi) {
  Trajectory g;
  cost.valueAndGradient(xi, g);
  Trajectory fd(xi.rows(), xi.cols());
  const double h = 1e-5;
  for (int i = 0; i < xi.rows(); ++i)
    for (int j = 0; j < xi.cols(); ++j) {
      Trajectory p = xi, m = xi;
      p(i, j) += h;
      m(i, j) -= h;
      fd(i, j) = (cost.value(p) - cost.value(m)) / (2 * h);
    }
  return (g - fd).norm() / g.norm();
}

/// The minimum-jerk quintic 6t^5 - 15t^4 + 10t^3: at rest (zero velocity and acceleration) at
/// both ends, so the ghost rows of the higher-order metrics vanish in the limit.
double quintic(double t, int derivative) {
  switch (derivative) {
    case 0: return ((6 * t - 15) * t + 10) * t * t * t;
    case 1: return 30 * t * t * (t - 1) * (t - 1);
    case 2: return 60 * t * (2 * t - 1) * (t - 1);
    default: return 360 * t * t - 360 * t + 60;
  }
}

/// 1/2 integral_0^1 (quintic^(k))^2 dt by Simpson's rule.
double continuousCost(int k) {
  const int m = 2000;
  double s = 0.0;
  for (int i = 0; i <= m; ++i) {
    const double w = (i == 0 || i == m) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double d = quintic(static_cast<double>(i) / m, k);
    s += w * d * d;
  }
  return 0.5 * s / (3.0 * m);
}

TEST(SmoothnessCost, FiniteDifferenceGradientEveryOrder) {
  unsigned seed = 3;
  for (int order : {1, 2, 3})
    for (bool free_end : {false, true}) {
      const int n = 15;
      SmoothnessCost cost(Metric::differences(order, free_end ? n - 1 : n - 2, free_end));
      EXPECT_LT(fdRelativeError(cost, randomTrajectory(n, 3, seed++)), 1e-5)
          << "order " << order << " free_end " << free_end;
    }
  Vector w(3);
  w << 0.5, 2.0, 7.0;
  SmoothnessCost weighted(Metric::velocity(18).withJointWeights(w));
  EXPECT_LT(fdRelativeError(weighted, randomTrajectory(20, 3, 99)), 1e-5);
}

TEST(SmoothnessCost, GradientIsMinusDtTimesSecondDerivative) {
  const int n = 30, dof = 2;
  const Trajectory xi = randomTrajectory(n, dof, 5);
  SmoothnessCost cost(Metric::velocity(n - 2));
  Trajectory g;
  cost.valueAndGradient(xi, g);
  const double dt = 1.0 / (n - 1);
  for (int i = 1; i + 1 < n; ++i) {
    const Eigen::RowVectorXd second = (xi.row(i + 1) - 2 * xi.row(i) + xi.row(i - 1)) / (dt * dt);
    EXPECT_LT((g.row(i) + dt * second).norm(), 1e-9 * (1.0 + second.norm() * dt));
  }
}

TEST(SmoothnessCost, StraightLineValueIsExact) {
  Vector s(2), e(2);
  s << 0.3, -1.0;
  e << 1.5, 2.0;
  SmoothnessCost cost(Metric::velocity(48));
  // 1/2 integral |g - s|^2 dt over the unit interval, exactly, at any N.
  EXPECT_NEAR(cost.value(straightLine(s, e, 50)), 0.5 * (e - s).squaredNorm(), 1e-12);
}

TEST(SmoothnessCost, ConvergesToTheContinuousIntegral) {
  for (int order : {1, 2, 3}) {
    double previous_error = std::numeric_limits<double>::infinity();
    for (int n : {25, 50, 100, 200}) {
      Trajectory xi(n, 1);
      for (int i = 0; i < n; ++i) xi(i, 0) = quintic(static_cast<double>(i) / (n - 1), 0);
      SmoothnessCost cost(Metric::differences(order, n - 2));
      const double exact = continuousCost(order);
      const double error = std::abs(cost.value(xi) - exact) / exact;
      EXPECT_LT(error, previous_error) << "order " << order << " N " << n;
      previous_error = error;
    }
    EXPECT_LT(previous_error, 2e-2) << "order " << order;
  }
}

TEST(SmoothnessCost, JointWeightsGiveEq520) {
  const Trajectory xi = randomTrajectory(12, 3, 8);
  Vector w(3);
  w << 1.0, 3.0, 0.2;
  SmoothnessCost plain(Metric::velocity(10));
  SmoothnessCost weighted(Metric::velocity(10).withJointWeights(w));
  double expected = 0.0;
  for (int j = 0; j < 3; ++j) {
    Trajectory one = Trajectory::Zero(12, 3);
    one.col(j) = xi.col(j);
    expected += w[j] * plain.value(one);
  }
  EXPECT_NEAR(weighted.value(xi), expected, 1e-12 * expected);
}

TEST(SmoothnessCost, BadInput) {
  EXPECT_THROW(SmoothnessCost(Metric::fromBands(RowMatrix::Ones(1, 4))), InvalidArgument);
  SmoothnessCost cost(Metric::velocity(5));
  EXPECT_THROW(cost.value(Trajectory::Zero(6, 2)), InvalidArgument);
  SmoothnessCost weighted(Metric::velocity(5).withJointWeights(Vector::Ones(3)));
  EXPECT_THROW(weighted.value(Trajectory::Zero(7, 2)), InvalidArgument);
}

}  // namespace
}  // namespace legible
