#include "legible/observer/region_goal.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

namespace legible {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kLogSqrt2Pi = 0.91893853320467274;  // log sqrt(2 pi)

double weightedNorm2(const Vector& x, const Vector& w) { return (x.array().square() * w.array()).sum(); }

// Rows spanning the Euclidean orthogonal complement of the columns of `basis` (dim x k, rank k).
RowMatrix complementRows(const RowMatrix& basis) {
  const Eigen::Index dim = basis.rows(), k = basis.cols();
  if (k >= dim) return RowMatrix(0, dim);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(basis.transpose()), Eigen::ComputeFullV);
  return svd.matrixV().rightCols(dim - k).transpose();
}

void checkDim(const ObserverRegion& r, const Vector& weights, const std::string& arg) {
  if (weights.size() != r.dim())
    throw InvalidArgument(arg + " is a " + std::to_string(r.dim()) + "-dimensional " + r.kind() +
                          " region but the observer watches " + std::to_string(weights.size()) + " dimensions");
}

}  // namespace

namespace detail {

double erfcx(double x) {
  if (x < 25.0) return std::exp(x * x) * std::erfc(x);
  // Asymptotic series 1/(x sqrt(pi)) sum_k (-1)^k (2k-1)!! / (2 x^2)^k; at x >= 25 the terms
  // fall below 1e-17 by k = 7.
  const double inv2x2 = 1.0 / (2.0 * x * x);
  double term = 1.0, sum = 1.0;
  for (int k = 1; k <= 8; ++k) {
    term *= -(2.0 * k - 1.0) * inv2x2;
    sum += term;
  }
  return sum / (x * std::sqrt(M_PI));
}

double logTruncatedGaussian(double lo, double hi, double beta, double kappa, double* mean) {
  if (hi == lo) {
    if (mean) *mean = lo;
    return beta * lo - 0.5 * kappa * lo * lo;
  }
  const double sk = std::sqrt(kappa);
  const double m = beta / kappa;
  const double ul = (lo - m) * sk, uh = (hi - m) * sk;
  if (uh <= 0.0) {  // the mode lies above the interval: mirror s -> -s into the case below
    double mirrored = 0.0;
    const double v = logTruncatedGaussian(-hi, -lo, -beta, kappa, mean ? &mirrored : nullptr);
    if (mean) *mean = -mirrored;
    return v;
  }
  const double log_width = std::log(hi - lo);
  if (ul >= 0.0) {
    // Both ends in the upper tail: Phi(uh) - Phi(ul) = exp(-ul^2/2) E / 2 with
    // E = erfcx(ul/sqrt2) - exp(-(uh^2 - ul^2)/2) erfcx(uh/sqrt2), and kappa m^2/2 - ul^2/2 is
    // the integrand's exponent at lo, so nothing large cancels.
    const double x1 = ul / kSqrt2, x2 = uh / kSqrt2;
    const double decay = std::exp(-(x2 - x1) * (x2 + x1));
    const double e = erfcx(x1) - decay * erfcx(x2);
    if (mean) *mean = m + 2.0 * (1.0 - decay) / (std::sqrt(2.0 * M_PI) * e * sk);
    return beta * lo - 0.5 * kappa * lo * lo + kLogSqrt2Pi - std::log(sk) + std::log(0.5 * e) - log_width;
  }
  const double z = 0.5 * (std::erf(uh / kSqrt2) - std::erf(ul / kSqrt2));
  if (mean) {
    const double phil = std::exp(-0.5 * ul * ul - kLogSqrt2Pi), phih = std::exp(-0.5 * uh * uh - kLogSqrt2Pi);
    *mean = m + (phil - phih) / (sk * z);
  }
  return 0.5 * beta * m + kLogSqrt2Pi - std::log(sk) + std::log(z) - log_width;
}

}  // namespace detail

void ObserverRegion::check(const Vector& weights, const std::string& arg) const { checkDim(*this, weights, arg); }

// ---------------------------------------------------------------------------------------------
BoxRegion::BoxRegion(const Vector& origin, const RowMatrix& directions, const Vector& lower, const Vector& upper,
                     std::string kind)
    : origin_(origin), directions_(directions), lower_(lower), upper_(upper), kind_(std::move(kind)) {
  if (origin.size() < 1) throw InvalidArgument("region origin must have at least one entry");
  requireFinite(origin, "region origin");
  if (directions.rows() != origin.size() || directions.cols() < 1)
    throw InvalidArgument("region directions must have shape (" + std::to_string(origin.size()) + ", k >= 1), got (" +
                          std::to_string(directions.rows()) + ", " + std::to_string(directions.cols()) + ")");
  requireFinite(directions, "region directions");
  requireVector(lower, directions.cols(), "region lower bounds");
  requireVector(upper, directions.cols(), "region upper bounds");
  for (Eigen::Index j = 0; j < directions.cols(); ++j) {
    if (directions.col(j).norm() == 0.0) throw InvalidArgument("region directions must be non-zero columns");
    if (lower(j) > upper(j)) throw InvalidArgument("region lower bounds must be <= upper bounds");
  }
  complement_ = complementRows(directions_);
}

std::shared_ptr<BoxRegion> BoxRegion::box(const Vector& lower, const Vector& upper) {
  requireFinite(lower, "box lower corner");
  requireVector(upper, lower.size(), "box upper corner");
  if ((lower.array() > upper.array()).any()) throw InvalidArgument("box lower corner must be <= upper corner");
  const Eigen::Index d = lower.size();
  return std::make_shared<BoxRegion>(lower, RowMatrix::Identity(d, d), Vector::Zero(d), upper - lower, "box");
}

std::shared_ptr<BoxRegion> BoxRegion::segment(const Vector& a, const Vector& b) {
  requireFinite(a, "segment start");
  requireVector(b, a.size(), "segment end");
  RowMatrix d(a.size(), 1);
  const double len = (b - a).norm();
  if (len == 0.0) {
    d.col(0) = Vector::Unit(a.size(), 0);
    return std::make_shared<BoxRegion>(a, d, Vector::Zero(1), Vector::Zero(1), "segment");
  }
  d.col(0) = b - a;
  return std::make_shared<BoxRegion>(a, d, Vector::Zero(1), Vector::Ones(1), "segment");
}

void BoxRegion::check(const Vector& weights, const std::string& arg) const {
  checkDim(*this, weights, arg);
  const Eigen::Index k = directions_.cols();
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = i + 1; j < k; ++j) {
      const double qij = (directions_.col(i).array() * weights.array() * directions_.col(j).array()).sum();
      const double qi = weightedNorm2(directions_.col(i), weights), qj = weightedNorm2(directions_.col(j), weights);
      if (std::abs(qij) > 1e-9 * std::sqrt(qi * qj))
        throw InvalidArgument(arg + ": the directions of a closed-form region must be orthogonal in the observer's "
                                    "metric W (they are not); use a SampledRegion (quadrature) instead");
    }
}

double ObserverRegion::checkedLogMarginal(const Vector& y, const Vector& start, double tau, const Vector& weights,
                                          Vector* mean) const {
  requireVector(y, dim(), "y");
  requireVector(start, dim(), "start");
  requireVector(weights, dim(), "weights");
  if (!(tau > 0.0 && tau < 1.0))
    throw InvalidArgument("tau must be in (0, 1) (tau = 1 - t of the observed time), got " + std::to_string(tau));
  check(weights, "weights");
  return logMarginal(y, start, tau, weights, mean);
}

double BoxRegion::logMarginal(const Vector& y, const Vector& start, double tau, const Vector& w, Vector* mean) const {
  const Vector to_start = origin_ - start, to_y = y - origin_;
  double value = 0.5 * weightedNorm2(to_start, w) - 0.5 * weightedNorm2(to_y, w) / tau;
  if (mean) *mean = origin_;
  for (Eigen::Index j = 0; j < directions_.cols(); ++j) {
    const Vector wd = directions_.col(j).cwiseProduct(w);
    const double q = wd.dot(directions_.col(j));
    const double kappa = q * (1.0 / tau - 1.0);
    const double beta = wd.dot(to_start) + wd.dot(to_y) / tau;
    double s = 0.0;
    value += detail::logTruncatedGaussian(lower_(j), upper_(j), beta, kappa, mean ? &s : nullptr);
    if (mean) *mean += s * directions_.col(j);
  }
  return value;
}

Vector BoxRegion::closestPoint(const Vector& y, const Vector& w) const {
  Vector p = origin_;
  for (Eigen::Index j = 0; j < directions_.cols(); ++j) {
    const Vector wd = directions_.col(j).cwiseProduct(w);
    const double s = std::clamp(wd.dot(y - origin_) / wd.dot(directions_.col(j)), lower_(j), upper_(j));
    p += s * directions_.col(j);
  }
  return p;
}

Vector BoxRegion::centre() const { return origin_ + directions_ * (0.5 * (lower_ + upper_)); }

void BoxRegion::membership(const Vector& y, const Vector& w, Vector& value, std::vector<ConstraintKind>& kind,
                           RowMatrix& jacobian) const {
  const Eigen::Index d = origin_.size(), c = complement_.rows(), k = directions_.cols();
  Eigen::Index rows = c;
  for (Eigen::Index j = 0; j < k; ++j) rows += lower_(j) == upper_(j) ? 1 : 2;
  value.resize(rows);
  jacobian.setZero(rows, d);
  kind.assign(rows, ConstraintKind::Equality);
  value.head(c) = complement_ * (y - origin_);
  jacobian.topRows(c) = complement_;
  Eigen::Index r = c;
  for (Eigen::Index j = 0; j < k; ++j) {
    const Vector wd = directions_.col(j).cwiseProduct(w);
    const Vector ds = wd / wd.dot(directions_.col(j));  // ds/dy of s_j(y), the W-projection
    const double s = ds.dot(y - origin_);
    if (lower_(j) == upper_(j)) {
      value(r) = s - lower_(j);
      jacobian.row(r++) = ds.transpose();
    } else {
      value(r) = s - upper_(j);
      jacobian.row(r) = ds.transpose();
      kind[r++] = ConstraintKind::Inequality;
      value(r) = lower_(j) - s;
      jacobian.row(r) = -ds.transpose();
      kind[r++] = ConstraintKind::Inequality;
    }
  }
}

// ---------------------------------------------------------------------------------------------
SampledRegion::SampledRegion(const RowMatrix& points, const Vector& weights, std::string kind)
    : points_(points), kind_(std::move(kind)) {
  if (points.rows() < 1 || points.cols() < 1)
    throw InvalidArgument("region points must be a non-empty (n_points, dim) array");
  requireFinite(points, "region points");
  if (weights.size() == 0) {
    weights_ = Vector::Constant(points.rows(), 1.0 / static_cast<double>(points.rows()));
  } else {
    requireVector(weights, points.rows(), "region quadrature weights");
    if ((weights.array() <= 0.0).any()) throw InvalidArgument("region quadrature weights must be > 0");
    weights_ = weights / weights.sum();
  }
  log_weights_ = weights_.array().log().matrix();
}

double SampledRegion::logMarginal(const Vector& y, const Vector& start, double tau, const Vector& w,
                                  Vector* mean) const {
  const Eigen::Index n = points_.rows();
  Vector f(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Vector g = points_.row(k).transpose();
    f(k) = log_weights_(k) + 0.5 * weightedNorm2(g - start, w) - 0.5 * weightedNorm2(g - y, w) / tau;
  }
  const double fmax = f.maxCoeff();
  const Vector e = (f.array() - fmax).exp().matrix();
  const double sum = e.sum();
  if (mean) *mean = points_.transpose() * (e / sum);
  return fmax + std::log(sum);
}

Vector SampledRegion::closestPoint(const Vector& y, const Vector& w) const {
  Eigen::Index best = 0;
  double dbest = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < points_.rows(); ++k) {
    const double d = weightedNorm2(points_.row(k).transpose() - y, w);
    if (d < dbest) { dbest = d; best = k; }
  }
  return points_.row(best).transpose();
}

Vector SampledRegion::centre() const { return points_.transpose() * weights_; }

void SampledRegion::membership(const Vector& y, const Vector& w, Vector& value, std::vector<ConstraintKind>& kind,
                               RowMatrix& jacobian) const {
  value = y - closestPoint(y, w);
  kind.assign(value.size(), ConstraintKind::Equality);
  jacobian = RowMatrix::Identity(value.size(), value.size());
}

// ---------------------------------------------------------------------------------------------
namespace {
RowMatrix circlePoints(const Vector& c, const Vector& u, const Vector& v, double r, int nodes) {
  if (c.size() < 2) throw InvalidArgument("a circle region needs at least 2 dimensions");
  requireFinite(c, "circle centre");
  requireVector(u, c.size(), "circle axis u");
  requireVector(v, c.size(), "circle axis v");
  if (!(r > 0.0) || !std::isfinite(r)) throw InvalidArgument("circle radius must be > 0");
  if (nodes < 3) throw InvalidArgument("circle nodes must be >= 3, got " + std::to_string(nodes));
  if (std::abs(u.norm() - 1.0) > 1e-9 || std::abs(v.norm() - 1.0) > 1e-9 || std::abs(u.dot(v)) > 1e-9)
    throw InvalidArgument("circle axes u and v must be orthonormal");
  RowMatrix p(nodes, c.size());
  for (int k = 0; k < nodes; ++k) {
    const double a = 2.0 * M_PI * k / nodes;
    p.row(k) = (c + r * (std::cos(a) * u + std::sin(a) * v)).transpose();
  }
  return p;
}
}  // namespace

CircleRegion::CircleRegion(const Vector& centre, const Vector& u, const Vector& v, double radius, int nodes)
    : SampledRegion(circlePoints(centre, u, v, radius, nodes), {}, "circle"), centre_(centre), u_(u), v_(v),
      radius_(radius) {
  RowMatrix basis(centre.size(), 2);
  basis.col(0) = u;
  basis.col(1) = v;
  complement_ = complementRows(basis);
}

void CircleRegion::membership(const Vector& y, const Vector&, Vector& value, std::vector<ConstraintKind>& kind,
                              RowMatrix& jacobian) const {
  const Eigen::Index d = centre_.size(), c = complement_.rows();
  const Vector e = y - centre_;
  const double a = u_.dot(e), b = v_.dot(e);
  const double rho = std::hypot(a, b);
  value.resize(c + 1);
  jacobian.setZero(c + 1, d);
  kind.assign(c + 1, ConstraintKind::Equality);
  value(0) = rho - radius_;
  // At the centre every in-plane direction is a descent direction of |rho - r|; take u.
  const Vector radial = rho > 0.0 ? Vector((a * u_ + b * v_) / rho) : u_;
  jacobian.row(0) = radial.transpose();
  value.tail(c) = complement_ * e;
  jacobian.bottomRows(c) = complement_;
}

// ---------------------------------------------------------------------------------------------
void gaussLegendre(int n, Vector& nodes, Vector& weights) {
  if (n < 1) throw InvalidArgument("Gauss-Legendre order must be >= 1, got " + std::to_string(n));
  nodes.resize(n);
  weights.resize(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-15) break;
    }
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    dp = n * (x * p1 - p0) / (x * x - 1.0);
    nodes(i) = x;
    weights(i) = 2.0 / ((1.0 - x * x) * dp * dp);
  }
}

std::shared_ptr<SampledRegion> gaussLegendreBox(const Vector& lower, const Vector& upper, int order) {
  requireFinite(lower, "box lower corner");
  requireVector(upper, lower.size(), "box upper corner");
  if ((lower.array() > upper.array()).any()) throw InvalidArgument("box lower corner must be <= upper corner");
  Vector x, w;
  gaussLegendre(order, x, w);
  const Eigen::Index d = lower.size();
  std::vector<int> count(d);
  double total = 1.0;
  for (Eigen::Index j = 0; j < d; ++j) {
    count[j] = lower(j) == upper(j) ? 1 : order;
    total *= count[j];
  }
  if (total > 200000.0) throw InvalidArgument("gaussLegendreBox: order^dim exceeds 200000 nodes; lower the order");
  const int n = static_cast<int>(total);
  RowMatrix points(n, d);
  Vector weights(n);
  for (int k = 0; k < n; ++k) {
    int rest = k;
    double wk = 1.0;
    for (Eigen::Index j = 0; j < d; ++j) {
      const int idx = rest % count[j];
      rest /= count[j];
      if (count[j] == 1) {
        points(k, j) = lower(j);
      } else {
        points(k, j) = lower(j) + 0.5 * (x(idx) + 1.0) * (upper(j) - lower(j));
        wk *= 0.5 * w(idx);
      }
    }
    weights(k) = wk;
  }
  return std::make_shared<SampledRegion>(points, weights, "gauss_legendre_box");
}

}  // namespace legible
