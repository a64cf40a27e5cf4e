#include "legible/observer/soft_value_iteration.hpp"

#include <cmath>
#include <limits>

namespace legible {

SoftValueIteration::SoftValueIteration(const RowMatrix& goals, const Grid2D& grid, int n_waypoints,
                                       const Vector& weights, const RowMatrix& potential, const Vector& prior)
    : grid_(grid), n_(n_waypoints) {
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution))
    throw InvalidArgument("grid resolution must be > 0");
  if (!(grid.upper.array() > grid.lower.array()).all()) throw InvalidArgument("grid upper must exceed lower");
  if (n_waypoints < 3) throw InvalidArgument("n_waypoints must be >= 3");
  if (goals.rows() == 0 || goals.cols() != 2)
    throw InvalidArgument("goals must have shape (n_goals >= 1, 2) for value iteration");
  requireFinite(goals, "goals");
  nx_ = static_cast<int>(std::lround((grid.upper.x() - grid.lower.x()) / grid.resolution)) + 1;
  ny_ = static_cast<int>(std::lround((grid.upper.y() - grid.lower.y()) / grid.resolution)) + 1;
  const Vector w = weights.size() == 0 ? Vector::Ones(2) : weights;
  requireVector(w, 2, "weights");
  if ((w.array() <= 0).any()) throw InvalidArgument("weights entries must be > 0");
  if (potential.size() != 0 && (potential.rows() != nx_ || potential.cols() != ny_))
    throw InvalidArgument("potential must have shape (" + std::to_string(nx_) + ", " + std::to_string(ny_) + ")");
  const int k = static_cast<int>(goals.rows());
  log_prior_ = prior.size() == 0 ? Vector::Constant(k, -std::log(double(k))) : Vector(prior.array().log() - std::log(prior.sum()));
  requireVector(log_prior_, k, "prior");
  const double dt = 1.0 / (n_ - 1), h = grid.resolution;
  // Separable kernel of the quadratic step cost ||y' - y||_W^2 / (2 dt).
  auto kernel = [&](int m, double wj) {
    RowMatrix K(m, m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) K(a, b) = std::exp(-wj * h * h * (a - b) * (a - b) / (2 * dt));
    return K;
  };
  const RowMatrix kx = kernel(nx_, w(0)), ky = kernel(ny_, w(1));
  const RowMatrix site = potential.size() == 0 ? RowMatrix::Ones(nx_, ny_)
                                               : RowMatrix((-dt * potential.array()).exp());
  log_z_.assign(k, std::vector<RowMatrix>(n_));
  for (int g = 0; g < k; ++g) {
    const Eigen::Vector2d c = (goals.row(g).transpose() - grid.lower) / h;
    const int ix = static_cast<int>(std::floor(c.x())), iy = static_cast<int>(std::floor(c.y()));
    if (ix < 0 || iy < 0 || ix + 1 >= nx_ || iy + 1 >= ny_)
      throw InvalidArgument("goals must lie inside the grid");
    const double fx = c.x() - ix, fy = c.y() - iy;
    RowMatrix z = RowMatrix::Zero(nx_, ny_);
    z(ix, iy) = (1 - fx) * (1 - fy);
    z(ix + 1, iy) = fx * (1 - fy);
    z(ix, iy + 1) = (1 - fx) * fy;
    z(ix + 1, iy + 1) = fx * fy;
    double log_scale = 0.0;  // z_true = z * exp(log_scale); z is kept at max 1
    log_z_[g][n_ - 1] = z.array().log();
    for (int step = n_ - 2; step >= 0; --step) {
      z = (kx * z * ky.transpose()).cwiseProduct(site);
      const double peak = z.maxCoeff();
      z /= peak;
      log_scale += std::log(peak);
      log_z_[g][step] = (z.array().log() + log_scale).matrix();
    }
  }
}

double SoftValueIteration::logPartition(int goal, const Eigen::Vector2d& y, int k) const {
  const Eigen::Vector2d c = (y - grid_.lower) / grid_.resolution;
  const int ix = static_cast<int>(std::floor(c.x())), iy = static_cast<int>(std::floor(c.y()));
  if (!(ix >= 0 && iy >= 0 && ix + 1 < nx_ && iy + 1 < ny_))
    throw InvalidArgument("trajectory point outside the value-iteration grid");
  const double fx = c.x() - ix, fy = c.y() - iy;
  const RowMatrix& l = log_z_[goal][k];
  return (1 - fx) * (1 - fy) * l(ix, iy) + fx * (1 - fy) * l(ix + 1, iy) + (1 - fx) * fy * l(ix, iy + 1) +
         fx * fy * l(ix + 1, iy + 1);
}

RowMatrix SoftValueIteration::goalProbabilities(const Trajectory& xi) const {
  if (xi.rows() != n_ || xi.cols() != 2)
    throw InvalidArgument("trajectory must have shape (" + std::to_string(n_) + ", 2)");
  requireFinite(xi, "trajectory");
  const int k = static_cast<int>(log_prior_.size());
  RowMatrix p(n_, k);
  Vector s(k);
  for (int i = 0; i < n_ - 1; ++i) {  // the last waypoint sits on a goal node: the t = 1 limit
    for (int g = 0; g < k; ++g)
      s(g) = log_prior_(g) + logPartition(g, xi.row(i).transpose(), i) - logPartition(g, xi.row(0).transpose(), 0);
    const double smax = s.maxCoeff();
    const Vector e = (s.array() - smax).exp();
    p.row(i) = (e / e.sum()).transpose();
  }
  p.row(n_ - 1) = p.row(n_ - 2);
  return p;
}

}  // namespace legible
