#include "legible/norms/metric.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "legible/norms/finite_difference.hpp"

namespace legible {
namespace {

void requireBlock(Eigen::Index rows, int n, const char* arg) {
  if (rows != n)
    throw InvalidArgument(std::string(arg) + " must have " + std::to_string(n) +
                          " rows (one per free waypoint), got " + std::to_string(rows));
}

}  // namespace

Metric Metric::differences(int order, int n_free, bool free_end) {
  if (order < 1) throw InvalidArgument("order must be >= 1, got " + std::to_string(order));
  if (n_free < 1) throw InvalidArgument("n_free must be >= 1, got " + std::to_string(n_free));
  const int n_points = n_free + (free_end ? 1 : 2);
  const double scale = std::pow(static_cast<double>(n_points - 1), order - 0.5);
  FiniteDifference k = FiniteDifference::restingEnds(order, n_points, scale);
  Metric m;
  m.k_points_ = n_points;
  m.k_first_ = std::move(k.first);
  m.k_coef_ = std::move(k.coef);
  m.n_ = n_free;
  m.p_ = order;
  m.bandsFromDifferencing();
  return m;
}

Metric Metric::velocity(int n_free, bool free_end) { return differences(1, n_free, free_end); }
Metric Metric::acceleration(int n_free, bool free_end) { return differences(2, n_free, free_end); }
Metric Metric::jerk(int n_free, bool free_end) { return differences(3, n_free, free_end); }

Metric Metric::fromBands(const RowMatrix& bands) {
  if (bands.rows() < 1 || bands.cols() < 1)
    throw InvalidArgument("bands must have shape (bandwidth + 1, n) with n >= 1, got (" +
                          std::to_string(bands.rows()) + ", " + std::to_string(bands.cols()) + ")");
  requireFinite(bands, "bands");
  Metric m;
  m.n_ = static_cast<int>(bands.cols());
  m.p_ = std::min(static_cast<int>(bands.rows()) - 1, m.n_ - 1);
  m.bands_ = bands.topRows(m.p_ + 1);
  for (int k = 1; k <= m.p_; ++k)  // entries below the matrix are not part of it
    for (int i = m.n_ - k; i < m.n_; ++i) m.bands_(k, i) = 0.0;
  m.factorise("bands (the metric must be symmetric positive definite)");
  return m;
}

void Metric::bandsFromDifferencing() {
  const int w = static_cast<int>(k_coef_.cols());
  bands_ = RowMatrix::Zero(p_ + 1, n_);
  for (int r = 0; r < differencingRows(); ++r) {
    for (int a = 0; a < w; ++a) {
      const int fa = k_first_[r] + a - 1;  // free index of trajectory row k_first_ + a
      if (fa < 0 || fa >= n_ || k_coef_(r, a) == 0.0) continue;
      for (int b = 0; b <= a; ++b) {
        const int fb = k_first_[r] + b - 1;
        if (fb < 0 || fb >= n_) continue;
        bands_(fa - fb, fb) += k_coef_(r, a) * k_coef_(r, b);
      }
    }
  }
  factorise("differencing metric (it must be positive definite over the free waypoints)");
}

void Metric::factorise(const char* what) {
  chol_ = RowMatrix::Zero(p_ + 1, n_);
  const double max_diag = bands_.row(0).cwiseAbs().maxCoeff();
  for (int j = 0; j < n_; ++j) {
    double d = bands_(0, j);
    for (int k = std::max(0, j - p_); k < j; ++k) d -= chol_(j - k, k) * chol_(j - k, k);
    if (!(d > 1e-14 * max_diag) || !std::isfinite(d))
      throw InvalidArgument(std::string(what) + ": not positive definite (pivot " +
                            std::to_string(d) + " at row " + std::to_string(j) + ")");
    const double ljj = std::sqrt(d);
    chol_(0, j) = ljj;
    for (int i = j + 1; i <= std::min(n_ - 1, j + p_); ++i) {
      double s = bands_(i - j, j);
      for (int k = std::max(0, i - p_); k < j; ++k) s -= chol_(i - k, k) * chol_(j - k, k);
      chol_(i - j, j) = s / ljj;
    }
  }
}

Metric Metric::reweighted(const Vector& weights) const {
  if (!hasDifferencing())
    throw InvalidArgument("reweighted needs a finite-difference metric; this one was built from bands");
  requireVector(weights, differencingRows(), "weights (one per row of K)");
  if ((weights.array() < 0.0).any()) throw InvalidArgument("weights must be non-negative");
  Metric m = *this;
  for (int r = 0; r < differencingRows(); ++r) m.k_coef_.row(r) *= std::sqrt(weights[r]);
  m.bandsFromDifferencing();
  return m;
}

Metric Metric::withJointWeights(const Vector& joint_weights) const {
  if (joint_weights.size() < 1) throw InvalidArgument("joint_weights must not be empty");
  requireFinite(joint_weights, "joint_weights");
  if ((joint_weights.array() <= 0.0).any())
    throw InvalidArgument("joint_weights must be positive (W of Eq. 5.20 is SPD)");
  Metric m = *this;
  m.joint_weights_ = joint_weights;
  return m;
}

Metric Metric::operator+(const Metric& other) const {
  if (other.n_ != n_)
    throw InvalidArgument("metrics of different sizes cannot be added: " + std::to_string(n_) +
                          " and " + std::to_string(other.n_));
  if (joint_weights_.size() != other.joint_weights_.size() ||
      (joint_weights_.size() > 0 && joint_weights_ != other.joint_weights_))
    throw InvalidArgument("metrics with different joint weights cannot be added");
  Metric m;
  m.n_ = n_;
  m.p_ = std::max(p_, other.p_);
  m.joint_weights_ = joint_weights_;
  if (hasDifferencing() && other.hasDifferencing() && k_points_ == other.k_points_) {
    // Stack the differencing matrices: [K1; K2]^T [K1; K2] = A1 + A2.
    const int w = static_cast<int>(std::max(k_coef_.cols(), other.k_coef_.cols()));
    m.k_points_ = k_points_;
    m.k_first_ = k_first_;
    m.k_first_.insert(m.k_first_.end(), other.k_first_.begin(), other.k_first_.end());
    m.k_coef_ = RowMatrix::Zero(m.k_first_.size(), w);
    m.k_coef_.topLeftCorner(k_coef_.rows(), k_coef_.cols()) = k_coef_;
    m.k_coef_.bottomLeftCorner(other.k_coef_.rows(), other.k_coef_.cols()) = other.k_coef_;
  }
  m.bands_ = RowMatrix::Zero(m.p_ + 1, n_);
  m.bands_.topRows(p_ + 1) += bands_;
  m.bands_.topRows(other.p_ + 1) += other.bands_;
  m.factorise("sum of metrics");
  return m;
}

Metric Metric::operator*(double scale) const {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw InvalidArgument("metric scale must be positive and finite, got " + std::to_string(scale));
  Metric m = *this;
  m.bands_ *= scale;
  m.chol_ *= std::sqrt(scale);
  m.k_coef_ *= std::sqrt(scale);
  return m;
}

int Metric::size() const { return n_; }
int Metric::bandwidth() const { return p_; }
const Vector& Metric::jointWeights() const { return joint_weights_; }

void Metric::solveInPlace(Eigen::Ref<RowMatrix> x) const {
  requireBlock(x.rows(), n_, "block");
  if (joint_weights_.size() > 0 && x.cols() != joint_weights_.size())
    throw InvalidArgument("block must have " + std::to_string(joint_weights_.size()) +
                          " columns (one per joint weight), got " + std::to_string(x.cols()));
  for (int i = 0; i < n_; ++i) {  // L y = x
    for (int k = 1; k <= std::min(p_, i); ++k) x.row(i) -= chol_(k, i - k) * x.row(i - k);
    x.row(i) /= chol_(0, i);
  }
  for (int i = n_ - 1; i >= 0; --i) {  // L^T z = y
    for (int k = 1; k <= std::min(p_, n_ - 1 - i); ++k) x.row(i) -= chol_(k, i) * x.row(i + k);
    x.row(i) /= chol_(0, i);
  }
  if (joint_weights_.size() > 0) x.array().rowwise() /= joint_weights_.transpose().array();
}

void Metric::multiply(const Eigen::Ref<const RowMatrix>& x, Eigen::Ref<RowMatrix> out) const {
  requireBlock(x.rows(), n_, "block");
  if (out.rows() != x.rows() || out.cols() != x.cols())
    throw InvalidArgument("out must have the shape of block");
  if (joint_weights_.size() > 0 && x.cols() != joint_weights_.size())
    throw InvalidArgument("block must have " + std::to_string(joint_weights_.size()) +
                          " columns (one per joint weight), got " + std::to_string(x.cols()));
  for (int i = 0; i < n_; ++i) {
    out.row(i) = bands_(0, i) * x.row(i);
    for (int k = 1; k <= p_; ++k) {
      if (i - k >= 0) out.row(i) += bands_(k, i - k) * x.row(i - k);
      if (i + k < n_) out.row(i) += bands_(k, i) * x.row(i + k);
    }
  }
  if (joint_weights_.size() > 0) out.array().rowwise() *= joint_weights_.transpose().array();
}

double Metric::squaredNorm(const Eigen::Ref<const RowMatrix>& x) const {
  RowMatrix ax(x.rows(), x.cols());
  multiply(x, ax);
  return x.cwiseProduct(ax).sum();
}

RowMatrix Metric::dense() const {
  RowMatrix a = RowMatrix::Zero(n_, n_);
  for (int k = 0; k <= p_; ++k)
    for (int i = 0; i + k < n_; ++i) a(i + k, i) = a(i, i + k) = bands_(k, i);
  return a;
}

void Metric::applyDifferencing(const Eigen::Ref<const RowMatrix>& xi,
                               Eigen::Ref<RowMatrix> residuals) const {
  if (!hasDifferencing()) throw InvalidArgument("this metric has no differencing matrix K");
  if (xi.rows() != k_points_)
    throw InvalidArgument("trajectory must have " + std::to_string(k_points_) + " rows, got " +
                          std::to_string(xi.rows()));
  const int w = static_cast<int>(k_coef_.cols());
  for (int r = 0; r < differencingRows(); ++r) {
    residuals.row(r).setZero();
    for (int a = 0; a < w && k_first_[r] + a < k_points_; ++a)
      residuals.row(r) += k_coef_(r, a) * xi.row(k_first_[r] + a);
  }
}

void Metric::applyDifferencingTranspose(const Eigen::Ref<const RowMatrix>& residuals,
                                        Eigen::Ref<RowMatrix> gradient) const {
  if (!hasDifferencing()) throw InvalidArgument("this metric has no differencing matrix K");
  const int w = static_cast<int>(k_coef_.cols());
  gradient.setZero();
  for (int r = 0; r < differencingRows(); ++r)
    for (int a = 0; a < w && k_first_[r] + a < k_points_; ++a)
      gradient.row(k_first_[r] + a) += k_coef_(r, a) * residuals.row(r);
}

}  // namespace legible
