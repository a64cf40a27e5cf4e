// Metric (Eq. 4.7): banded factorisation and solves against dense Eigen on random cases, and the
// discretisation of C = 1/2 * integral |xi'|^2 dt it encodes.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "legible/norms/metric.hpp"

namespace legible {
namespace {

RowMatrix randomBlock(int rows, int cols, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal;
  RowMatrix m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = normal(gen);
  return m;
}

/// Dense differencing matrix of Eq. 4.7 over the free columns, unscaled.
Eigen::MatrixXd eq47K(int n_free, bool free_end) {
  const int rows = free_end ? n_free : n_free + 1;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(rows, n_free);
  for (int r = 0; r < rows; ++r) {
    if (r < n_free) k(r, r) = 1.0;
    if (r >= 1) k(r, r - 1) = -1.0;
  }
  return k;
}

void expectSolveMatchesDense(const Metric& m, int dof, unsigned seed) {
  const Eigen::MatrixXd a = m.dense();
  const RowMatrix b = randomBlock(m.size(), dof, seed);
  RowMatrix x = b;
  m.solveInPlace(x);
  Eigen::MatrixXd expected = a.llt().solve(Eigen::MatrixXd(b));
  if (m.jointWeights().size() > 0)
    for (int j = 0; j < dof; ++j) expected.col(j) /= m.jointWeights()[j];
  EXPECT_LT((Eigen::MatrixXd(x) - expected).norm(), 1e-6 * expected.norm());  // jerk metrics are ill-conditioned
  RowMatrix ax(m.size(), dof);
  m.multiply(x, ax);
  EXPECT_LT((ax - b).norm(), 1e-8 * b.norm());
}

TEST(Metric, VelocityIsEq47TimesOneOverDt) {
  for (bool free_end : {false, true}) {
    const int n = 9;
    const Metric m = Metric::velocity(n, free_end);
    const int n_points = n + (free_end ? 1 : 2);
    const Eigen::MatrixXd k = eq47K(n, free_end);
    const Eigen::MatrixXd expected = (n_points - 1) * k.transpose() * k;
    EXPECT_LT((m.dense() - expected).norm(), 1e-12 * expected.norm()) << "free_end " << free_end;
    EXPECT_EQ(m.bandwidth(), 1);
    EXPECT_EQ(m.trajectoryLength(), n_points);
  }
}

TEST(Metric, SolveMatchesDenseForEveryKind) {
  unsigned seed = 1;
  for (bool free_end : {false, true}) {
    for (int n : {1, 2, 5, 40}) {
      expectSolveMatchesDense(Metric::velocity(n, free_end), 3, seed++);
      expectSolveMatchesDense(Metric::acceleration(n, free_end), 7, seed++);
      expectSolveMatchesDense(Metric::jerk(n, free_end), 2, seed++);
    }
  }
  const Metric sum = Metric::velocity(30) + Metric::acceleration(30) * 0.01;
  EXPECT_EQ(sum.bandwidth(), 2);
  EXPECT_LT((sum.dense() - (Metric::velocity(30).dense() + 0.01 * Metric::acceleration(30).dense())).norm(),
            1e-9 * sum.dense().norm());
  expectSolveMatchesDense(sum, 4, seed++);
  Vector w(4);
  w << 1.0, 2.0, 0.5, 3.0;
  expectSolveMatchesDense(Metric::jerk(25).withJointWeights(w), 4, seed++);
}

TEST(Metric, FromBandsRandomSpd) {
  const int n = 50, p = 4;
  RowMatrix bands = randomBlock(p + 1, n, 7);
  bands.row(0) = bands.row(0).cwiseAbs().array() + 2.0 * p + 1.0;  // diagonally dominant
  const Metric m = Metric::fromBands(bands);
  EXPECT_EQ(m.bandwidth(), p);
  const RowMatrix d = m.dense();
  EXPECT_DOUBLE_EQ(d(3, 1), bands(2, 1));
  EXPECT_DOUBLE_EQ(d(1, 3), bands(2, 1));
  expectSolveMatchesDense(m, 5, 8);
}

TEST(Metric, FromBandsRejectsNonSpd) {
  RowMatrix bands(2, 3);
  bands << 1.0, 1.0, 1.0, 2.0, 2.0, 0.0;  // off-diagonal larger than the diagonal
  EXPECT_THROW(Metric::fromBands(bands), InvalidArgument);
  RowMatrix nan_bands = RowMatrix::Ones(1, 3);
  nan_bands(0, 1) = std::nan("");
  EXPECT_THROW(Metric::fromBands(nan_bands), InvalidArgument);
  EXPECT_THROW(Metric::fromBands(-RowMatrix::Ones(1, 3)), InvalidArgument);
}

TEST(Metric, ReweightedIsKtDiagWK) {
  const int n = 12;
  const Metric m = Metric::velocity(n);
  Vector w = Vector::LinSpaced(m.differencingRows(), 0.5, 3.0);
  const Eigen::MatrixXd k = std::sqrt(n + 1.0) * eq47K(n, false);
  const Eigen::MatrixXd expected = k.transpose() * w.asDiagonal() * k;
  const Metric r = m.reweighted(w);
  EXPECT_LT((r.dense() - expected).norm(), 1e-12 * expected.norm());
  expectSolveMatchesDense(r, 3, 11);
  EXPECT_THROW(m.reweighted(Vector::Ones(3)), InvalidArgument);
  EXPECT_THROW(m.reweighted(Vector::Zero(m.differencingRows())), InvalidArgument);
  EXPECT_THROW(Metric::fromBands(RowMatrix::Ones(1, 3)).reweighted(Vector::Ones(2)), InvalidArgument);
}

TEST(Metric, SquaredNormWithJointWeights) {
  const Metric m = Metric::acceleration(20);
  Vector w(3);
  w << 1.0, 4.0, 0.25;
  const Metric mw = m.withJointWeights(w);
  const RowMatrix x = randomBlock(20, 3, 3);
  const Eigen::MatrixXd a = m.dense();
  double expected = 0.0;
  for (int j = 0; j < 3; ++j) expected += w[j] * x.col(j).dot(a * x.col(j));
  EXPECT_NEAR(mw.squaredNorm(x), expected, 1e-9 * std::abs(expected));
  RowMatrix two_columns = RowMatrix::Zero(20, 2);
  EXPECT_THROW(mw.solveInPlace(two_columns), InvalidArgument);
  EXPECT_THROW(m.withJointWeights(-Vector::Ones(3)), InvalidArgument);
}

TEST(Metric, DiscreteSmoothnessIsQuadraticExactly) {
  // C = 1/2 sum_i dt |(xi_{i+1} - xi_i)/dt|^2 equals 1/2 x^T A x + x^T b + c over the free rows.
  const int n_points = 17, dof = 2;
  const Metric m = Metric::velocity(n_points - 2);
  const RowMatrix xi = randomBlock(n_points, dof, 5);
  const double dt = 1.0 / (n_points - 1);
  double c_direct = 0.0;
  for (int i = 0; i + 1 < n_points; ++i)
    c_direct += 0.5 * dt * ((xi.row(i + 1) - xi.row(i)) / dt).squaredNorm();
  RowMatrix residuals(m.differencingRows(), dof);
  m.applyDifferencing(xi, residuals);
  EXPECT_NEAR(0.5 * residuals.squaredNorm(), c_direct, 1e-10 * c_direct);
  // Quadratic form: b from the fixed endpoints, c the endpoint-only value.
  RowMatrix ends = RowMatrix::Zero(n_points, dof);
  ends.row(0) = xi.row(0);
  ends.row(n_points - 1) = xi.row(n_points - 1);
  RowMatrix r_ends(m.differencingRows(), dof), g_ends(n_points, dof);
  m.applyDifferencing(ends, r_ends);
  m.applyDifferencingTranspose(r_ends, g_ends);
  const RowMatrix x = xi.middleRows(1, n_points - 2);
  const RowMatrix b = g_ends.middleRows(1, n_points - 2);
  const double quadratic = 0.5 * m.squaredNorm(x) + x.cwiseProduct(b).sum() + 0.5 * r_ends.squaredNorm();
  EXPECT_NEAR(quadratic, c_direct, 1e-10 * c_direct);
}

TEST(Metric, BadArguments) {
  EXPECT_THROW(Metric::velocity(0), InvalidArgument);
  EXPECT_THROW(Metric::differences(0, 5), InvalidArgument);
  EXPECT_THROW(Metric::velocity(5) + Metric::velocity(6), InvalidArgument);
  EXPECT_THROW(Metric::velocity(5) * 0.0, InvalidArgument);
  RowMatrix wrong(4, 2);
  EXPECT_THROW(Metric::velocity(5).solveInPlace(wrong), InvalidArgument);
}

}  // namespace
}  // namespace legible
