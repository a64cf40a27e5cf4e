// Soft-max value iteration (exact Eq. 3.13 on a grid) against the analytic quadratic-C
// inference (Eq. 3.18, for which the Laplace approximation of Eq. 3.17 is exact).
#include <gtest/gtest.h>

#include <iostream>

#include "legible/observer/observer.hpp"
#include "legible/observer/soft_value_iteration.hpp"
#include "observer_test_util.hpp"

using namespace legible;

TEST(SoftValueIteration, MatchesAnalyticInferenceForQuadraticC) {
  RowMatrix goals(2, 2);
  goals << 0.4, 1.0, -0.4, 1.0;
  // The grid must hold the paths' spread (a Brownian bridge of std up to 0.5 here): on
  // [-1, 1] x [-0.6, 1.6] the bounded workspace itself changes Eq. 3.13 by up to 0.013.
  Grid2D grid;
  grid.lower << -2.0, -1.6;
  grid.upper << 2.0, 2.6;
  grid.resolution = 0.02;
  const int n = 30;
  SoftValueIteration vi(goals, grid, n);
  Observer analytic(goals, std::make_shared<ConfigurationObservation>(2));
  const Trajectory xi = legible::testing::bumpyLine(Vector::Zero(2), goals.row(0).transpose(), n, 0.15, 3);
  const RowMatrix p_vi = vi.goalProbabilities(xi);
  const RowMatrix p_an = analytic.goalProbabilities(xi);
  // The quadratic C's Laplace approximation is exact, so the two agree up to the grid's
  // discretisation (h = 0.02 against a kernel width sqrt(dt) = 0.19): measured 8e-5.
  for (int i = 0; i < n; ++i) EXPECT_NEAR(p_vi(i, 0), p_an(i, 0), 1e-3) << i;
}

// With a potential (a soft wall, C' = C + U_obs as in Fig. 6.8) the exact inference departs
// from the quadratic one (which ignores the wall), and stays finite.
TEST(SoftValueIteration, PotentialChangesTheInference) {
  RowMatrix goals(2, 2);
  goals << 0.4, 1.0, -0.4, 1.0;
  Grid2D grid;
  grid.lower << -1.0, -0.6;
  grid.upper << 1.0, 1.6;
  grid.resolution = 0.02;
  const int n = 30;
  SoftValueIteration plain(goals, grid, n);
  RowMatrix u = RowMatrix::Zero(plain.nx(), plain.ny());
  for (int a = 0; a < plain.nx(); ++a)
    for (int b = 0; b < plain.ny(); ++b) {
      const double x = grid.lower.x() + a * grid.resolution, y = grid.lower.y() + b * grid.resolution;
      if (x > 0.1 && x < 0.3 && y > 0.3 && y < 0.7) u(a, b) = 50.0;  // a block between S and G0
    }
  SoftValueIteration walled(goals, grid, n, Vector(), u);
  Trajectory xi(n, 2);
  for (int i = 0; i < n; ++i) xi.row(i) << -0.3 * i / (n - 1.0), 1.0 * i / (n - 1.0);
  const RowMatrix a = plain.goalProbabilities(xi), b = walled.goalProbabilities(xi);
  EXPECT_TRUE(b.allFinite());
  EXPECT_GT((a - b).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_THROW(SoftValueIteration(goals, grid, n, Vector(), RowMatrix::Ones(3, 3)), InvalidArgument);
}

#include "legible/observer/laplace_inference.hpp"
#include "legible/observer/obstacle_potential.hpp"
#include "legible/observer/soft_value_iteration_inference.hpp"

// Eq. 3.17 against the exact Eq. 3.13, both through the Observer: a general C' = C + U with a
// smooth bump potential.
TEST(LaplaceInference, AgreesWithValueIterationForASmoothPotential) {
  RowMatrix goals(2, 2);
  goals << 0.4, 1.0, -0.4, 1.0;
  // Laplace's method needs u to vary slowly over the spread of the paths (a Brownian bridge of
  // std up to 0.5 here) and every suffix Hessian to stay positive definite (the bump's negative
  // curvature height / width^2 below the path prior's smallest stiffness, about pi^2). A broad
  // bump meets both; with a narrow one (width 0.3, height 0.5) Laplace erred by 0.11 while the
  // potential itself moved P by only 0.007.
  RowMatrix centre(1, 2);
  centre << 0.25, 0.5;
  auto bump = std::make_shared<ObstaclePotential>(centre, Vector::Constant(1, 1.0), 3.0);
  Grid2D grid;
  grid.lower << -2.0, -1.6;
  grid.upper << 2.0, 2.6;
  grid.resolution = 0.02;
  const int n = 30;
  auto space = std::make_shared<ConfigurationObservation>(2);
  ObserverOptions with_u;
  with_u.potential = bump;
  with_u.inference = std::make_shared<SoftValueIterationInference>(grid);
  Observer exact(goals, space, with_u);
  with_u.inference = std::make_shared<LaplaceInference>();
  Observer laplace(goals, space, with_u);
  ObserverOptions plain;
  plain.inference = std::make_shared<LaplaceInference>();
  Observer quadratic(goals, space, plain);
  Observer analytic(goals, space);
  const Trajectory xi = legible::testing::bumpyLine(Vector::Zero(2), goals.row(0).transpose(), n, 0.15, 3);
  const RowMatrix pe = exact.goalProbabilities(xi), pl = laplace.goalProbabilities(xi);
  const RowMatrix pq = quadratic.goalProbabilities(xi);
  const RowMatrix pa = analytic.goalProbabilities(xi);
  double err_laplace = 0.0, err_quadratic = 0.0;
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(pq(i, 0), pa(i, 0), 1e-12);  // u = 0: Laplace is Eq. 3.18 exactly
    err_laplace = std::max(err_laplace, std::abs(pl(i, 0) - pe(i, 0)));
    err_quadratic = std::max(err_quadratic, std::abs(pa(i, 0) - pe(i, 0)));
  }
  // The potential matters (ignoring it errs by 0.038) and Laplace recovers most of it (0.014).
  EXPECT_GT(err_quadratic, 0.02);
  EXPECT_LT(err_laplace, 0.5 * err_quadratic);
  std::cout << "max |P_laplace - P_exact| = " << err_laplace << ", quadratic C: " << err_quadratic << "\n";
}
