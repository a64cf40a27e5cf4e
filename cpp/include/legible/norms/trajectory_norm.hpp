// TrajectoryNorm: the inner product on trajectory space that decides how a demonstration adapts
// to new endpoints (thesis §5.2.1, Eqs. 5.1 and 5.6-5.8). One concept covers
//   * time-only norms (an n x n matrix over waypoints, applied to every joint alike: velocity A,
//     acceleration, jerk, reweighted time, coupled time points), and
//   * general norms over the whole (n * dof) space (coupling between joints, custom SPD).
// Vector layout of a general norm is waypoint-major, i.e. the row-major flattening of an
// (n, dof) trajectory block: index = waypoint * dof + joint.
//
// Two domains (§5.2.1):
//   * whole trajectory: the matrix measures all N waypoints; Eq. 5.1 fixes the first and last.
//     The matrix must be positive semi-definite and positive definite on the interior block;
//     the finite-difference norms are only semi-definite (translations cost nothing), which is
//     the reason Eq. 5.1 and Eq. 5.6 agree for them.
//   * free translations (Eqs. 5.6-5.8, footnote 2): the matrix M~ measures waypoints 1..N-1 of
//     a trajectory translated to start at 0, so it has N-1 rows and must be SPD.
// The norm is immutable; construction factorises the free block once (Eigen sparse Cholesky)
// and caches the endpoint influence -M_ff^-1 M_fc, the only part of M^-1 that an adaptation
// uses, so each adaptation costs O(N * dof) whatever the bandwidth (Aside 1).
//
// One trajectory-norm layer with Metric (metric.hpp): this class is the inner product over
// whole trajectories; a Metric is its factorised block over the free rows that CHOMP, the KKT
// projection and the trust region solve with (their start, and goal unless it is a set, are
// fixed, so only that block of the Hessian acts). metric() hands it over, so a norm chosen or
// learned for adaptation is also a CHOMP metric. The finite-difference norms are built from
// the same operator K as Metric::differences (finite_difference.hpp) and keep it in metric().
#pragma once

#include <Eigen/Sparse>

#include <memory>
#include <string>

#include "legible/core/types.hpp"
#include "legible/norms/metric.hpp"

namespace legible {

class TrajectoryNorm {
 public:
  /// Column-major sparse matrix type of the norm (maps onto scipy.sparse.csc_matrix).
  using Sparse = Eigen::SparseMatrix<double>;

  /// Velocity norm of Eq. 4.7, M = (N-1) D1^T D1 so that x^T M x = ∫|x'|^2 dt exactly for the
  /// piecewise-linear trajectory through the waypoints (t_i = i/(N-1)).
  static TrajectoryNorm velocity(int n_waypoints, bool free_translations = false);
  /// Acceleration norm (N-1)^3 D2^T D2 ≈ ∫|x''|^2 dt; the endpoints are held still outside
  /// [0, 1] (one replicated waypoint per side) so that only translations are free.
  static TrajectoryNorm acceleration(int n_waypoints, bool free_translations = false);
  /// Jerk norm (N-1)^5 D3^T D3 ≈ ∫|x'''|^2 dt (Fig. 5.4), endpoints replicated twice per side;
  /// bandwidth 3.
  static TrajectoryNorm jerk(int n_waypoints, bool free_translations = false);
  /// Reweighted time (Fig. 5.5): (N-1) D1^T diag(w) D1 with one positive weight per segment
  /// (N-1 entries); small weights let the adaptation move fast there.
  static TrajectoryNorm reweighted(const Vector& segment_weights, bool free_translations = false);
  /// A user time matrix (n x n, symmetric positive definite) applied to every joint. n = N for
  /// the whole-trajectory domain, N-1 with free translations. Throws InvalidArgument otherwise.
  static TrajectoryNorm fromTimeMatrix(const Sparse& matrix, bool free_translations = false);
  /// A general SPD matrix over (n * dof) (joint coupling allowed), n as in fromTimeMatrix.
  static TrajectoryNorm general(const Sparse& matrix, int dof, bool free_translations = false);

  /// Adds weight * |x_i - x_j|^2 (Fig. 5.6, coupling time points far apart, e.g. a loop's ends)
  /// for waypoint indices i != j in [0, N). For general norms the term applies to every joint.
  TrajectoryNorm withCoupledWaypoints(int i, int j, double weight) const;
  /// Couples joints: the time matrix M becomes M ⊗ J for a dof x dof SPD matrix J. Only for
  /// time-only norms; the result is general with dof = J.rows().
  TrajectoryNorm withJointCoupling(const RowMatrix& joint_matrix) const;

  /// Number of trajectory waypoints N the norm is built for.
  int waypoints() const { return n_waypoints_; }
  /// Joint count of a general norm; 0 for time-only norms (any dof).
  int dof() const { return dof_; }
  /// True for the free-translation domain of Eqs. 5.6-5.8.
  bool freeTranslations() const { return free_translations_; }
  /// True when the matrix is over (n * dof) rather than n.
  bool isGeneral() const { return dof_ > 0; }
  /// Half bandwidth of the matrix (max |row - col| of a nonzero entry).
  int bandwidth() const { return bandwidth_; }
  /// Rows of the matrix that are waypoints: N, or N-1 with free translations.
  int matrixWaypoints() const { return free_translations_ ? n_waypoints_ - 1 : n_waypoints_; }
  /// The matrix itself (time-only n x n, or general (n*dof) x (n*dof)).
  const Sparse& matrix() const { return matrix_; }
  /// Endpoint influence G = -M_ff^-1 M_fc: rows are the free matrix rows (scalar rows, i.e.
  /// waypoints for time-only norms, waypoint*dof+joint for general), columns the constrained
  /// ones (first and last waypoint for the whole domain, last waypoint with free translations).
  const RowMatrix& influence() const { return *influence_; }

  /// ||a - b||_M^2 for two (N, dof) trajectories. With free translations both are first
  /// translated to start at 0 (the distance of Eq. 5.6). Throws InvalidArgument on shape.
  double squaredDistance(const Trajectory& a, const Trajectory& b) const;
  /// Gradient of 1/2 ||x - ref||_M^2 with respect to every waypoint of x, written to `out`
  /// (resized to (N, dof)); returns the value.
  double halfSquaredDistanceGradient(const Trajectory& x, const Trajectory& ref,
                                     Trajectory& out) const;
  /// The same with caller-owned scratch (no allocation once the buffers have their sizes).
  double halfSquaredDistanceGradient(const Trajectory& x, const Trajectory& ref, Trajectory& out,
                                     RowMatrix& scratch_difference,
                                     RowMatrix& scratch_product) const;
  /// The norm's block over CHOMP's free rows as a Metric: waypoints 1..N-2, or 1..N-1 when
  /// `free_end` (a goal set leaves the last waypoint free). Because the start is fixed, a
  /// perturbation d with d_0 = 0 has ||d||_M^2 = d_f^T M_ff d_f whichever domain the norm is in
  /// (with free translations M~ measures d_i - d_0 = d_i), so the block is just rows/columns
  /// of the matrix. The finite-difference norms (velocity, acceleration, jerk, reweighted)
  /// give Metric::differences(k, n_free, free_end) (reweighted for segment weights), which
  /// keeps the differencing matrix K: K annihilates translations, so it is the same in both
  /// domains. Other time-only norms (coupled waypoints, user time matrices) give
  /// Metric::fromBands of the block. Throws InvalidArgument for general (joint-coupled) norms:
  /// a Metric applies one time matrix to every joint (times a per-joint weight), so it cannot
  /// couple joints.
  Metric metric(bool free_end = false) const;
  /// Throws InvalidArgument naming `arg` unless `trajectory` is (N, dof) with N = waypoints(),
  /// dof matching a general norm, and finite.
  void requireTrajectory(const Trajectory& trajectory, const std::string& arg) const;

  /// Short description for __repr__.
  std::string describe() const;

 private:
  TrajectoryNorm(Sparse matrix, int n_waypoints, int dof, bool free_translations,
                 std::string kind, bool require_full_spd);
  /// Difference-operator norm of order k (1 velocity, 2 acceleration, 3 jerk).
  static TrajectoryNorm finiteDifference(int order, int n_waypoints, bool free_translations,
                                         const Vector* segment_weights, const std::string& kind);
  /// d = a - b in the norm's domain (n rows) written to `d`.
  void domainDifference(const Trajectory& a, const Trajectory& b, RowMatrix& d) const;

  Sparse matrix_;
  int n_waypoints_ = 0;
  int dof_ = 0;
  bool free_translations_ = false;
  int bandwidth_ = 0;
  std::string kind_;
  std::shared_ptr<const RowMatrix> influence_;
  /// Order k of a pure finite-difference norm (its matrix is K^T K, K of finite_difference.hpp,
  /// times per-row weights); 0 for every other norm.
  int difference_order_ = 0;
  /// Row weights of K for the reweighted norm; empty for unit weights.
  Vector difference_weights_;
};

}  // namespace legible
