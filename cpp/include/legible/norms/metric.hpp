// Metric: the SPD inner product on trajectory space that CHOMP's natural gradient, the KKT
// projection and the trust-region step solve with. A banded n x n matrix over the free
// waypoints (time), applied to every joint, optionally scaled per joint (W of Eq. 5.20).
// Factorised once at construction; solves apply A^-1 to a whole (n, dof) block in
// O(n * dof * bandwidth).
//
// One trajectory-norm layer with TrajectoryNorm (trajectory_norm.hpp): a TrajectoryNorm is the
// inner product over whole trajectories (all N waypoints, what demonstration adaptation needs);
// a Metric is its block over the free rows (waypoints 1..N-2, or 1..N-1 with a free end),
// factorised, which is all a solver with fixed endpoints needs. TrajectoryNorm::metric() gives
// that block; for the finite-difference norms it is exactly Metric::differences, keeping K.
//
// Discretisation (DESIGN.md): an N-point trajectory has time step dt = 1 / (N - 1). The
// order-k metric is the Hessian of C_k = 1/2 * integral |d^k xi / dt^k|^2 dt discretised as
// C_k = 1/2 * sum_r dt * |D_r xi / dt^k|^2, where D_r runs over the k-th finite differences of
// consecutive waypoints. So A = K^T K with K = dt^(1/2 - k) * (differencing matrix of Eq. 4.7
// for k = 1), restricted to the free columns; K is the shared operator of
// finite_difference.hpp. For k = 1 there are exactly the N - 1 rows of Eq. 4.7. For k >= 2 the
// trajectory is taken to rest at both ends (k - 1 ghost copies of the first and last
// waypoint), which keeps A positive definite with a free end as well.
#pragma once

#include <vector>

#include "legible/core/types.hpp"

namespace legible {

class Metric {
 public:
  /// A = K^T K of Eq. 4.7 for `n_free` free waypoints of an (n_free + 2)-point trajectory
  /// (both endpoints fixed), or of an (n_free + 1)-point one when `free_end` (goal sets:
  /// the extra column of K, thesis §4.2.3 footnote). Scaled by 1/dt (see above).
  static Metric velocity(int n_free, bool free_end = false);
  /// Second differences (bandwidth 2), scaled by dt^-3.
  static Metric acceleration(int n_free, bool free_end = false);
  /// Third differences (bandwidth 3), scaled by dt^-5.
  static Metric jerk(int n_free, bool free_end = false);
  /// Finite-difference metric of any `order` >= 1 (velocity is order 1).
  static Metric differences(int order, int n_free, bool free_end = false);
  /// Banded SPD matrix given by its lower bands: bands(k, i) = M(i + k, i), k = 0..bandwidth.
  /// Throws InvalidArgument if it is not SPD.
  static Metric fromBands(const RowMatrix& bands);

  /// Rows of the differencing matrix reweighted by `weights` (Fig. 5.5): K^T diag(w) K.
  /// `weights` has one non-negative entry per row of K (differencingRows()). Throws
  /// InvalidArgument for metrics built from bands (no K) or if the result is not SPD.
  Metric reweighted(const Vector& weights) const;
  /// Per-joint weights W (Eq. 5.20): the metric applied to joint j is w_j * A (w_j > 0).
  Metric withJointWeights(const Vector& joint_weights) const;
  /// Sum of two metrics of the same size (joint weights must match).
  Metric operator+(const Metric& other) const;
  /// Positive multiple of the metric (scale > 0).
  Metric operator*(double scale) const;

  /// Number of free waypoints n (A is n x n).
  int size() const;
  int bandwidth() const;
  /// Per-joint weights; empty means 1 for every joint (any dof).
  const Vector& jointWeights() const;

  /// X <- A^-1 X for an (n, dof) block (joint j additionally divided by its weight).
  void solveInPlace(Eigen::Ref<RowMatrix> block) const;
  /// out = A X.
  void multiply(const Eigen::Ref<const RowMatrix>& block, Eigen::Ref<RowMatrix> out) const;
  /// ||X||_A^2 = sum_j w_j X_j^T A X_j.
  double squaredNorm(const Eigen::Ref<const RowMatrix>& block) const;
  /// Dense copy of A (for tests and small problems only; joint weights not applied).
  RowMatrix dense() const;
  /// Lower bands of A: bands(k, i) = A(i + k, i).
  const RowMatrix& bands() const { return bands_; }

  /// True if the metric knows its differencing matrix K over a whole trajectory (all
  /// finite-difference metrics and their reweightings, sums and multiples).
  bool hasDifferencing() const { return !k_first_.empty(); }
  /// Number of rows of K (0 without a differencing matrix).
  int differencingRows() const { return static_cast<int>(k_first_.size()); }
  /// Number of waypoints N of the trajectories K acts on (0 without K).
  int trajectoryLength() const { return k_points_; }
  /// First free row of the trajectory (1); the free rows are firstFree() .. firstFree()+size()-1.
  int firstFree() const { return 1; }
  /// Residuals K xi for a whole (N, dof) trajectory, written into `residuals`
  /// (differencingRows(), dof). Requires hasDifferencing().
  void applyDifferencing(const Eigen::Ref<const RowMatrix>& trajectory,
                         Eigen::Ref<RowMatrix> residuals) const;
  /// gradient = K^T residuals over the whole trajectory (N, dof) (overwrites `gradient`).
  void applyDifferencingTranspose(const Eigen::Ref<const RowMatrix>& residuals,
                                  Eigen::Ref<RowMatrix> gradient) const;

 private:
  Metric() = default;
  /// Builds bands_ from the differencing rows restricted to the free columns and factorises.
  void bandsFromDifferencing();
  /// Banded Cholesky of bands_ into chol_; throws InvalidArgument naming `what` if not SPD.
  void factorise(const char* what);

  int n_ = 0;
  int p_ = 0;
  RowMatrix bands_;  ///< (p + 1, n) lower bands of A
  RowMatrix chol_;   ///< (p + 1, n): chol_(k, i) = L(i + k, i)
  Vector joint_weights_;
  // Differencing matrix over the whole trajectory: row r has coefficients k_coef_(r, 0..w-1)
  // on trajectory rows k_first_[r] .. k_first_[r] + w - 1.
  std::vector<int> k_first_;
  RowMatrix k_coef_;
  int k_points_ = 0;
};

}  // namespace legible
