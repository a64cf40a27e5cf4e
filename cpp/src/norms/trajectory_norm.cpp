#include "legible/norms/trajectory_norm.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "legible/norms/finite_difference.hpp"

namespace legible {

namespace {

using Sparse = TrajectoryNorm::Sparse;
using Triplet = Eigen::Triplet<double>;

constexpr int kMinWaypoints = 3;

void requireWaypointCount(int n_waypoints, const std::string& arg) {
  if (n_waypoints < kMinWaypoints)
    throw InvalidArgument(arg + " must be at least " + std::to_string(kMinWaypoints) +
                          " (start, one free waypoint, goal), got " + std::to_string(n_waypoints));
}

int computeBandwidth(const Sparse& m) {
  int band = 0;
  for (int k = 0; k < m.outerSize(); ++k)
    for (Sparse::InnerIterator it(m, k); it; ++it)
      band = std::max(band, static_cast<int>(std::abs(it.row() - it.col())));
  return band;
}

void requireSymmetricFinite(const Sparse& m, const std::string& arg) {
  if (m.rows() != m.cols())
    throw InvalidArgument(arg + " must be square, got " + std::to_string(m.rows()) + " x " +
                          std::to_string(m.cols()));
  double scale = 0.0;
  for (int k = 0; k < m.outerSize(); ++k)
    for (Sparse::InnerIterator it(m, k); it; ++it) {
      if (!std::isfinite(it.value())) throw InvalidArgument(arg + " contains NaN or inf");
      scale = std::max(scale, std::abs(it.value()));
    }
  const Sparse asym = m - Sparse(m.transpose());
  for (int k = 0; k < asym.outerSize(); ++k)
    for (Sparse::InnerIterator it(asym, k); it; ++it)
      if (std::abs(it.value()) > 1e-10 * std::max(scale, 1.0))
        throw InvalidArgument(arg + " must be symmetric (entry (" + std::to_string(it.row()) +
                              ", " + std::to_string(it.col()) + ") differs from its transpose)");
}

/// The k-th order difference operator of finite_difference.hpp (unscaled, integer entries) as
/// a sparse (N + k - 2) x N matrix.
Sparse differenceMatrix(int order, int n) {
  const FiniteDifference k = FiniteDifference::restingEnds(order, n);
  std::vector<Triplet> triplets;
  for (int r = 0; r < k.rows(); ++r)
    for (int a = 0; a <= order && k.first[r] + a < n; ++a)
      if (k.coef(r, a) != 0.0) triplets.emplace_back(r, k.first[r] + a, k.coef(r, a));
  Sparse d(k.rows(), n);
  d.setFromTriplets(triplets.begin(), triplets.end());
  return d;
}

/// Rows/columns 1.. of a square matrix (drop the start waypoint: footnote 2 of §5.2.1).
Sparse dropFirst(const Sparse& m, int block) {
  const int n = static_cast<int>(m.rows()) - block;
  std::vector<Triplet> triplets;
  for (int k = 0; k < m.outerSize(); ++k)
    for (Sparse::InnerIterator it(m, k); it; ++it)
      if (it.row() >= block && it.col() >= block)
        triplets.emplace_back(it.row() - block, it.col() - block, it.value());
  Sparse out(n, n);
  out.setFromTriplets(triplets.begin(), triplets.end());
  return out;
}

}  // namespace

TrajectoryNorm::TrajectoryNorm(Sparse matrix, int n_waypoints, int dof, bool free_translations,
                               std::string kind, bool require_full_spd)
    : matrix_(std::move(matrix)),
      n_waypoints_(n_waypoints),
      dof_(dof),
      free_translations_(free_translations),
      kind_(std::move(kind)) {
  matrix_.makeCompressed();
  bandwidth_ = computeBandwidth(matrix_);
  const int block = std::max(dof_, 1);
  const int n = static_cast<int>(matrix_.rows());
  if (require_full_spd) {
    Eigen::SimplicialLLT<Sparse> full(matrix_);
    if (full.info() != Eigen::Success)
      throw InvalidArgument("norm matrix must be symmetric positive definite (Cholesky failed)");
  }
  // Constrained scalar rows: the last waypoint, and the first for the whole-trajectory domain.
  std::vector<int> constrained, free;
  for (int r = 0; r < n; ++r) {
    const int waypoint = r / block;
    const bool is_end = waypoint == n / block - 1 || (!free_translations_ && waypoint == 0);
    (is_end ? constrained : free).push_back(r);
  }
  std::vector<int> position(n);
  for (size_t i = 0; i < free.size(); ++i) position[free[i]] = static_cast<int>(i);
  for (size_t i = 0; i < constrained.size(); ++i) position[constrained[i]] = static_cast<int>(i);
  std::vector<Triplet> ff, fc;
  for (int k = 0; k < matrix_.outerSize(); ++k)
    for (Sparse::InnerIterator it(matrix_, k); it; ++it) {
      const int r = static_cast<int>(it.row()), c = static_cast<int>(it.col());
      const bool r_end = std::find(constrained.begin(), constrained.end(), r) != constrained.end();
      const bool c_end = std::find(constrained.begin(), constrained.end(), c) != constrained.end();
      if (!r_end && !c_end) ff.emplace_back(position[r], position[c], it.value());
      if (!r_end && c_end) fc.emplace_back(position[r], position[c], it.value());
    }
  Sparse m_ff(static_cast<int>(free.size()), static_cast<int>(free.size()));
  m_ff.setFromTriplets(ff.begin(), ff.end());
  Sparse m_fc(static_cast<int>(free.size()), static_cast<int>(constrained.size()));
  m_fc.setFromTriplets(fc.begin(), fc.end());
  Eigen::SimplicialLLT<Sparse> chol(m_ff);
  if (chol.info() != Eigen::Success)
    throw InvalidArgument(
        "norm matrix must be positive definite on the free waypoints (Cholesky of the interior "
        "block failed): not a norm that determines an adaptation");
  const Eigen::MatrixXd rhs = Eigen::MatrixXd(m_fc);
  Eigen::MatrixXd g = -chol.solve(rhs);
  influence_ = std::make_shared<const RowMatrix>(g);
}

TrajectoryNorm TrajectoryNorm::finiteDifference(int order, int n_waypoints, bool free_translations,
                                                const Vector* segment_weights,
                                                const std::string& kind) {
  requireWaypointCount(n_waypoints, "n_waypoints");
  const Sparse d = differenceMatrix(order, n_waypoints);
  const double scale = std::pow(static_cast<double>(n_waypoints - 1), 2 * order - 1);
  Sparse full;
  if (segment_weights) {
    full = Sparse(d.transpose() * segment_weights->asDiagonal() * d) * scale;
  } else {
    full = Sparse(d.transpose() * d) * scale;
  }
  if (free_translations) full = dropFirst(full, 1);
  TrajectoryNorm norm(full, n_waypoints, 0, free_translations, kind, false);
  norm.difference_order_ = order;
  if (segment_weights) norm.difference_weights_ = *segment_weights;
  return norm;
}

TrajectoryNorm TrajectoryNorm::velocity(int n_waypoints, bool free_translations) {
  return finiteDifference(1, n_waypoints, free_translations, nullptr, "velocity");
}

TrajectoryNorm TrajectoryNorm::acceleration(int n_waypoints, bool free_translations) {
  return finiteDifference(2, n_waypoints, free_translations, nullptr, "acceleration");
}

TrajectoryNorm TrajectoryNorm::jerk(int n_waypoints, bool free_translations) {
  return finiteDifference(3, n_waypoints, free_translations, nullptr, "jerk");
}

TrajectoryNorm TrajectoryNorm::reweighted(const Vector& segment_weights, bool free_translations) {
  requireFinite(segment_weights, "segment_weights");
  if (segment_weights.size() < kMinWaypoints - 1)
    throw InvalidArgument("segment_weights must have N-1 >= 2 entries (one per segment), got " +
                          std::to_string(segment_weights.size()));
  if ((segment_weights.array() <= 0.0).any())
    throw InvalidArgument("segment_weights must all be positive");
  return finiteDifference(1, static_cast<int>(segment_weights.size()) + 1, free_translations,
                          &segment_weights, "reweighted");
}

TrajectoryNorm TrajectoryNorm::fromTimeMatrix(const Sparse& matrix, bool free_translations) {
  requireSymmetricFinite(matrix, "norm matrix");
  const int n = static_cast<int>(matrix.rows()) + (free_translations ? 1 : 0);
  requireWaypointCount(n, free_translations ? "norm matrix size + 1 (free translations)"
                                            : "norm matrix size");
  return TrajectoryNorm(matrix, n, 0, free_translations, "custom", true);
}

TrajectoryNorm TrajectoryNorm::general(const Sparse& matrix, int dof, bool free_translations) {
  if (dof < 1) throw InvalidArgument("dof must be >= 1, got " + std::to_string(dof));
  requireSymmetricFinite(matrix, "norm matrix");
  if (matrix.rows() % dof != 0)
    throw InvalidArgument("norm matrix size (" + std::to_string(matrix.rows()) +
                          ") must be a multiple of dof = " + std::to_string(dof));
  const int n = static_cast<int>(matrix.rows()) / dof + (free_translations ? 1 : 0);
  requireWaypointCount(n, "waypoints of the norm matrix");
  return TrajectoryNorm(matrix, n, dof, free_translations, "general", true);
}

TrajectoryNorm TrajectoryNorm::withCoupledWaypoints(int i, int j, double weight) const {
  if (i < 0 || j < 0 || i >= n_waypoints_ || j >= n_waypoints_ || i == j)
    throw InvalidArgument("coupled waypoints must be two different indices in [0, " +
                          std::to_string(n_waypoints_) + "), got (" + std::to_string(i) + ", " +
                          std::to_string(j) + ")");
  if (!std::isfinite(weight) || weight <= 0.0)
    throw InvalidArgument("coupling weight must be positive and finite");
  const int shift = free_translations_ ? 1 : 0;
  const int block = std::max(dof_, 1);
  std::vector<Triplet> triplets;
  // In the free-translation domain the start is 0, so a coupling with it is a plain diagonal term.
  const int a = i - shift, b = j - shift;
  for (int q = 0; q < block; ++q) {
    if (a >= 0) triplets.emplace_back(a * block + q, a * block + q, weight);
    if (b >= 0) triplets.emplace_back(b * block + q, b * block + q, weight);
    if (a >= 0 && b >= 0) {
      triplets.emplace_back(a * block + q, b * block + q, -weight);
      triplets.emplace_back(b * block + q, a * block + q, -weight);
    }
  }
  Sparse extra(matrix_.rows(), matrix_.cols());
  extra.setFromTriplets(triplets.begin(), triplets.end());
  return TrajectoryNorm(Sparse(matrix_ + extra), n_waypoints_, dof_, free_translations_,
                        kind_ + "+coupled", false);
}

TrajectoryNorm TrajectoryNorm::withJointCoupling(const RowMatrix& joint_matrix) const {
  if (isGeneral()) throw InvalidArgument("withJointCoupling needs a time-only norm (dof() == 0)");
  const int dof = static_cast<int>(joint_matrix.rows());
  if (dof < 1 || joint_matrix.cols() != dof)
    throw InvalidArgument("joint_matrix must be square dof x dof, got " +
                          std::to_string(joint_matrix.rows()) + " x " +
                          std::to_string(joint_matrix.cols()));
  requireFinite(joint_matrix, "joint_matrix");
  if ((joint_matrix - joint_matrix.transpose()).cwiseAbs().maxCoeff() >
      1e-10 * std::max(1.0, joint_matrix.cwiseAbs().maxCoeff()))
    throw InvalidArgument("joint_matrix must be symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(joint_matrix);
  if (llt.info() != Eigen::Success)
    throw InvalidArgument("joint_matrix must be symmetric positive definite");
  std::vector<Triplet> triplets;
  for (int k = 0; k < matrix_.outerSize(); ++k)
    for (Sparse::InnerIterator it(matrix_, k); it; ++it)
      for (int a = 0; a < dof; ++a)
        for (int b = 0; b < dof; ++b)
          if (joint_matrix(a, b) != 0.0)
            triplets.emplace_back(it.row() * dof + a, it.col() * dof + b,
                                  it.value() * joint_matrix(a, b));
  Sparse kron(matrix_.rows() * dof, matrix_.cols() * dof);
  kron.setFromTriplets(triplets.begin(), triplets.end());
  return TrajectoryNorm(kron, n_waypoints_, dof, free_translations_, kind_ + "⊗joints", false);
}

void TrajectoryNorm::requireTrajectory(const Trajectory& trajectory, const std::string& arg) const {
  if (trajectory.rows() != n_waypoints_)
    throw InvalidArgument(arg + " must have " + std::to_string(n_waypoints_) +
                          " waypoints (the norm's size), got " + std::to_string(trajectory.rows()));
  if (trajectory.cols() < 1) throw InvalidArgument(arg + " must have at least one joint column");
  if (isGeneral() && trajectory.cols() != dof_)
    throw InvalidArgument(arg + " must have " + std::to_string(dof_) +
                          " columns (the norm couples that many joints), got " +
                          std::to_string(trajectory.cols()));
  requireFinite(trajectory, arg);
}

void TrajectoryNorm::domainDifference(const Trajectory& a, const Trajectory& b,
                                      RowMatrix& d) const {
  requireTrajectory(a, "trajectory");
  requireTrajectory(b, "reference");
  if (a.cols() != b.cols())
    throw InvalidArgument("trajectory and reference must have the same number of columns");
  if (free_translations_) {
    d.resize(n_waypoints_ - 1, a.cols());
    for (int i = 1; i < n_waypoints_; ++i)
      d.row(i - 1) = (a.row(i) - b.row(i)) - (a.row(0) - b.row(0));
  } else {
    d.resize(a.rows(), a.cols());
    d = a - b;
  }
}

double TrajectoryNorm::squaredDistance(const Trajectory& a, const Trajectory& b) const {
  Trajectory unused;
  return 2.0 * halfSquaredDistanceGradient(a, b, unused);
}

double TrajectoryNorm::halfSquaredDistanceGradient(const Trajectory& x, const Trajectory& ref,
                                                   Trajectory& out) const {
  RowMatrix d, md;
  return halfSquaredDistanceGradient(x, ref, out, d, md);
}

double TrajectoryNorm::halfSquaredDistanceGradient(const Trajectory& x, const Trajectory& ref,
                                                   Trajectory& out, RowMatrix& d,
                                                   RowMatrix& md) const {
  domainDifference(x, ref, d);
  md.resize(d.rows(), d.cols());
  if (isGeneral()) {
    const Eigen::Map<const Vector> flat(d.data(), d.size());
    Eigen::Map<Vector>(md.data(), md.size()).noalias() = matrix_ * flat;
  } else {
    md.noalias() = matrix_ * d;
  }
  const double value = 0.5 * (d.array() * md.array()).sum();
  out.resize(x.rows(), x.cols());
  if (free_translations_) {
    out.bottomRows(n_waypoints_ - 1) = md;
    out.row(0) = -md.colwise().sum();
  } else {
    out = md;
  }
  return value;
}

Metric TrajectoryNorm::metric(bool free_end) const {
  if (isGeneral())
    throw InvalidArgument(
        "a joint-coupled (general) TrajectoryNorm has no Metric: a Metric applies one banded "
        "time matrix to every joint (times a per-joint weight) and cannot couple joints");
  const int n_free = n_waypoints_ - (free_end ? 1 : 2);
  if (difference_order_ > 0) {
    const Metric m = Metric::differences(difference_order_, n_free, free_end);
    return difference_weights_.size() > 0 ? m.reweighted(difference_weights_) : m;
  }
  // Matrix row of waypoint w is w - shift; the free waypoints are 1 .. n_free.
  const int shift = free_translations_ ? 1 : 0;
  std::vector<Triplet> lower;
  int band = 0;
  for (int k = 0; k < matrix_.outerSize(); ++k)
    for (Sparse::InnerIterator it(matrix_, k); it; ++it) {
      const int r = static_cast<int>(it.row()) + shift - 1;
      const int c = static_cast<int>(it.col()) + shift - 1;
      if (r < 0 || c < 0 || r >= n_free || c >= n_free || r < c || it.value() == 0.0) continue;
      band = std::max(band, r - c);
      lower.emplace_back(r, c, it.value());
    }
  RowMatrix bands = RowMatrix::Zero(band + 1, n_free);
  for (const Triplet& t : lower) bands(t.row() - t.col(), t.col()) = t.value();
  return Metric::fromBands(bands);
}

std::string TrajectoryNorm::describe() const {
  std::ostringstream s;
  s << "TrajectoryNorm(kind='" << kind_ << "', n_waypoints=" << n_waypoints_;
  if (isGeneral()) s << ", dof=" << dof_;
  s << ", free_translations=" << (free_translations_ ? "True" : "False")
    << ", bandwidth=" << bandwidth_ << ")";
  return s.str();
}

}  // namespace legible
