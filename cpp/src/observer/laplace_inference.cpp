#include "legible/observer/laplace_inference.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace legible {

LaplaceInference::LaplaceInference(const RowMatrix& goals, Potential potential, const Vector& weights,
                                   const Vector& prior)
    : goals_(goals), u_(std::move(potential)) {
  if (goals.rows() == 0) throw InvalidArgument("goals must contain at least one goal, got none");
  requireFinite(goals, "goals");
  if (!u_) throw InvalidArgument("potential must be callable");
  const int d = static_cast<int>(goals.cols()), k = static_cast<int>(goals.rows());
  w_ = weights.size() == 0 ? Vector::Ones(d) : weights;
  requireVector(w_, d, "weights");
  if ((w_.array() <= 0).any()) throw InvalidArgument("weights entries must be > 0");
  const Vector p = prior.size() == 0 ? Vector::Ones(k) : prior;
  requireVector(p, k, "prior");
  if ((p.array() <= 0).any()) throw InvalidArgument("prior entries must be > 0");
  log_prior_ = (p / p.sum()).array().log();
}

std::pair<double, double> LaplaceInference::value(const Vector& y, int goal, int i, int n) const {
  const int d = static_cast<int>(goals_.cols());
  const int m = n - 1 - i;  // remaining steps; free points z_1 .. z_{m-1}
  const double dt = 1.0 / (n - 1);
  const Vector g = goals_.row(goal).transpose();
  const int nf = (m - 1) * d;
  if (m <= 1) return {0.5 * ((g - y).array().square() * w_.array()).sum() / (m * dt), 0.0};
  Vector z(nf);  // straight line start
  for (int j = 1; j < m; ++j) z.segment(d * (j - 1), d) = y + (g - y) * (double(j) / m);
  auto point = [&](const Vector& x, int j) -> Vector {
    if (j == 0) return y;
    if (j == m) return g;
    return x.segment(d * (j - 1), d);
  };
  auto cost = [&](const Vector& x) {
    double c = 0.0;
    for (int j = 0; j < m; ++j) c += 0.5 * ((point(x, j + 1) - point(x, j)).array().square() * w_.array()).sum() / dt;
    for (int j = 1; j < m; ++j) c += u_(point(x, j), nullptr, nullptr) * dt;
    return c;
  };
  Eigen::MatrixXd h(nf, nf);
  Vector grad(nf), gu(d);
  Eigen::MatrixXd hu(d, d);
  Eigen::LLT<Eigen::MatrixXd> llt;
  double c = cost(z);
  for (int it = 0; it < 50; ++it) {
    h.setZero();
    grad.setZero();
    for (int j = 1; j < m; ++j) {
      const int r = d * (j - 1);
      grad.segment(r, d) += (w_.array() * (2 * point(z, j) - point(z, j - 1) - point(z, j + 1)).array()).matrix() / dt;
      u_(point(z, j), &gu, &hu);
      grad.segment(r, d) += gu * dt;
      h.block(r, r, d, d) += Eigen::MatrixXd(w_.asDiagonal()) * (2.0 / dt) + hu * dt;
      if (j + 1 < m) {
        h.block(r, r + d, d, d) -= Eigen::MatrixXd(w_.asDiagonal()) / dt;
        h.block(r + d, r, d, d) -= Eigen::MatrixXd(w_.asDiagonal()) / dt;
      }
    }
    llt.compute(h);
    if (llt.info() != Eigen::Success)
      throw PlanningError("Laplace approximation: the suffix Hessian is not positive definite (the potential "
                          "is too sharp for the approximation of Eq. 3.16)");
    if (grad.norm() < 1e-10 * std::max(1.0, z.norm())) break;
    const Vector step = llt.solve(grad);
    double s = 1.0, cn = cost(z - step);
    while (cn > c && s > 1e-8) { s *= 0.5; cn = cost(z - s * step); }
    z -= s * step;
    if (std::abs(c - cn) <= 1e-14 * std::max(1.0, std::abs(c))) { c = cn; break; }
    c = cn;
  }
  const Eigen::MatrixXd l = llt.matrixL();
  return {c, l.diagonal().array().log().sum()};  // 1/2 log|H| = sum log diag(L)
}

RowMatrix LaplaceInference::goalProbabilities(const Trajectory& xi) const {
  if (xi.rows() < 3 || xi.cols() != goals_.cols())
    throw InvalidArgument("trajectory must have shape (N >= 3, " + std::to_string(goals_.cols()) + ")");
  requireFinite(xi, "trajectory");
  const int n = static_cast<int>(xi.rows()), k = static_cast<int>(goals_.rows());
  Vector a(k);
  for (int g = 0; g < k; ++g) {
    const auto [v, ld] = value(xi.row(0).transpose(), g, 0, n);
    a(g) = log_prior_(g) + v + ld;
  }
  RowMatrix p(n, k);
  Vector s(k);
  for (int i = 0; i < n - 1; ++i) {
    for (int g = 0; g < k; ++g) {
      const auto [v, ld] = value(xi.row(i).transpose(), g, i, n);
      s(g) = a(g) - v - ld;
    }
    const Vector e = (s.array() - s.maxCoeff()).exp();
    p.row(i) = (e / e.sum()).transpose();
  }
  p.row(n - 1) = p.row(n - 2);
  return p;
}

}  // namespace legible
