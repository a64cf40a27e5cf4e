// logSumExp / logNormalize (log_normalize.hpp): the normalisation over goals of Eqs. 3.18 and
// 8.8 must survive huge scores and impossible (-inf) members.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "legible/core/log_normalize.hpp"

using namespace legible;

TEST(LogNormalize, MatchesTheDirectFormulaAndSurvivesLargeScores) {
  const Eigen::Vector3d s(0.3, -1.2, 2.0);
  const Vector p = logNormalize(s).array().exp();
  const Eigen::Vector3d direct = s.array().exp() / s.array().exp().sum();
  EXPECT_LT((p - direct).norm(), 1e-14);
  // Shifting every score changes nothing; 1e6 would overflow a naive exp.
  const Vector shifted = logNormalize(Eigen::Vector3d(s.array() + 1e6));
  EXPECT_LT((shifted.array().exp().matrix() - direct).norm(), 1e-9);  // 1e6 + s keeps ~1e-10
  EXPECT_NEAR(logSumExp(Eigen::Vector2d(-1e6, -1e6)), -1e6 + std::log(2.0), 1e-9);
}

TEST(LogNormalize, ImpossibleMembersGetZeroAndBadScoresThrow) {
  const double inf = std::numeric_limits<double>::infinity();
  const Vector lp = logNormalize(Eigen::Vector3d(0.0, -inf, 0.0));
  EXPECT_EQ(lp(1), -inf);
  EXPECT_NEAR(std::exp(lp(0)), 0.5, 1e-15);
  EXPECT_THROW(logNormalize(Eigen::Vector2d(-inf, -inf)), InvalidArgument);
  EXPECT_THROW(logNormalize(Eigen::Vector2d(0.0, std::nan(""))), InvalidArgument);
  EXPECT_THROW(logNormalize(Eigen::Vector2d(0.0, inf)), InvalidArgument);
  EXPECT_THROW(logSumExp(Vector()), InvalidArgument);
}
