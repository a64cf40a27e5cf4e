// Metric: the SPD inner product on trajectory space used by CHOMP's natural gradient and by
// demonstration adaptation. A banded n x n matrix over the free waypoints (time), applied to
// every joint, optionally scaled per joint (W of Eq. 5.20). Factorised once at construction;
// solves apply A^-1 to a whole (n, dof) block in O(n * dof * bandwidth).
#pragma once

#include <vector>

#include "legible/types.hpp"

namespace legible {

class Metric {
 public:
  /// A = K^T K of Eq. 4.7 for `n_free` free waypoints of an (n_free + 2)-point trajectory
  /// (both endpoints fixed), or of an (n_free + 1)-point one when `free_end` (goal sets).
  static Metric velocity(int n_free, bool free_end = false);
  static Metric acceleration(int n_free, bool free_end = false);
  static Metric jerk(int n_free, bool free_end = false);
  /// Banded SPD matrix given by its lower bands: bands(k, i) = M(i + k, i), k = 0..bandwidth.
  /// Throws InvalidArgument if it is not SPD.
  static Metric fromBands(const RowMatrix& bands);

  /// Rows of the differencing matrix reweighted by `weights` (Fig. 5.5): K^T diag(w) K.
  Metric reweighted(const Vector& weights) const;
  /// Per-joint weights W (Eq. 5.20): the metric applied to joint j is w_j * A.
  Metric withJointWeights(const Vector& joint_weights) const;
  /// Sum of two metrics of the same size (joint weights must match).
  Metric operator+(const Metric& other) const;
  Metric operator*(double scale) const;

  int size() const;
  int bandwidth() const;
  const Vector& jointWeights() const;

  /// X <- A^-1 X for an (n, dof) block (joint j additionally divided by its weight).
  void solveInPlace(Eigen::Ref<RowMatrix> block) const;
  /// out = A X.
  void multiply(const Eigen::Ref<const RowMatrix>& block, Eigen::Ref<RowMatrix> out) const;
  /// ||X||_A^2 = sum_j w_j X_j^T A X_j.
  double squaredNorm(const Eigen::Ref<const RowMatrix>& block) const;
  /// Dense copy of A (for tests and small problems only).
  RowMatrix dense() const;
};

}  // namespace legible
