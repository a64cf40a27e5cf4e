// FiniteDifference: the order-k differencing operator with resting ends, the one matrix behind
// every finite-difference norm of the trajectory-norm layer (Metric::differences and the
// velocity / acceleration / jerk / reweighted TrajectoryNorms).
//
// Why one operator: the order-k smoothness cost C_k = 1/2 * integral |d^k xi / dt^k|^2 dt is
// discretised as 1/2 * |K xi|^2 with K = dt^(1/2 - k) * D_k (dt = 1 / (N - 1)), so both the
// step metric A = K^T K over the free rows and the norm matrix M = K^T K over all N waypoints
// are Gram matrices of the same K. Building D_k twice (once per class) was a standing risk of
// the two disagreeing; here it is built once.
//
// Resting ends: for k = 1, D_1 has exactly the N - 1 rows of Eq. 4.7. For k >= 2 the trajectory
// is extended by k - 1 ghost copies of its first and last waypoint (it rests before t = 0 and
// after t = 1), and D_k has one row per window of k + 1 consecutive points of the extended
// sequence, N + k - 2 rows in all. The ghost rows make K^T K definite on the interior block,
// and on the block with a free last waypoint too (goal sets), while K still annihilates
// constant trajectories (translations cost nothing; §5.2.1).
//
// Storage: row r touches at most k + 1 consecutive waypoints, first[r] .. first[r] + k, with
// coefficients coef(r, 0..k) (entries past the last waypoint are zero), so applying K or K^T
// to an (N, dof) trajectory costs O(N * k * dof).
#pragma once

#include <vector>

#include "legible/core/types.hpp"

namespace legible {

struct FiniteDifference {
  int order = 0;     ///< k >= 1
  int n_points = 0;  ///< waypoints N of the trajectories the operator acts on
  /// First waypoint of each row's window.
  std::vector<int> first;
  /// (rows, k + 1): coef(r, a) multiplies waypoint first[r] + a.
  RowMatrix coef;

  /// Number of rows (N - 1 for k = 1, N + k - 2 in general).
  int rows() const { return static_cast<int>(first.size()); }

  /// `scale` * D_k for an `n_points`-point trajectory resting at both ends (see above): the
  /// k-th forward difference sum_j (-1)^(k-j) binom(k, j) x_{r+j-(k-1)} with waypoint indices
  /// clamped to [0, N-1]. Scaled entries are accumulated (scale * c1 + scale * c2 for a
  /// waypoint met twice), so scale = 1 gives exact integer coefficients. Throws
  /// InvalidArgument for order < 1 or n_points < 2.
  static FiniteDifference restingEnds(int order, int n_points, double scale = 1.0);
};

}  // namespace legible
