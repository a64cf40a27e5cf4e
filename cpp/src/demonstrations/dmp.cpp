#include "legible/demonstrations/dmp.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <sstream>

#include "legible/demonstrations/hilbert_adaptation.hpp"

namespace legible {

namespace {

void requireSamples(int n_waypoints) {
  if (n_waypoints < 3)
    throw InvalidArgument("n_waypoints must be at least 3, got " + std::to_string(n_waypoints));
}

/// Coefficients of beta on an n-sample grid over normalised time [0, 1]: T = y + c1 (y_i -
/// y_{i-1}) + c2 (y_i - 2 y_{i-1} + y_{i-2}), i.e. (D/K) tau y' + (tau^2/K) y'' by backward
/// differences with h = tau / (n - 1).
struct TrackerCoefficients {
  double c1, c2;
};

TrackerCoefficients coefficients(const DmpOptions& o, int n) {
  const double k = o.alpha * o.beta, d = o.alpha, steps = n - 1.0;
  return {d / k * steps, steps * steps / k};
}

}  // namespace

Dmp Dmp::fit(const Trajectory& demo, const DmpOptions& options) {
  if (options.n_basis < 1)
    throw InvalidArgument("n_basis must be >= 1, got " + std::to_string(options.n_basis));
  if (!(options.alpha > 0) || !(options.beta > 0) || !(options.alpha_phase > 0) ||
      !(options.tau > 0) || !std::isfinite(options.alpha) || !std::isfinite(options.beta) ||
      !std::isfinite(options.alpha_phase) || !std::isfinite(options.tau))
    throw InvalidArgument("alpha, beta, alpha_phase and tau must be positive and finite");
  if (!(options.regularization >= 0) || !std::isfinite(options.regularization))
    throw InvalidArgument("regularization must be >= 0 and finite");
  if (demo.rows() < 3)
    throw InvalidArgument("demo must have at least 3 waypoints, got " +
                          std::to_string(demo.rows()));
  if (demo.cols() < 1) throw InvalidArgument("demo must have at least one joint column");
  requireFinite(demo, "demo");

  Dmp dmp;
  dmp.options_ = options;
  const int n = static_cast<int>(demo.rows());
  dmp.demo_waypoints_ = n;
  dmp.start_ = demo.row(0).transpose();
  dmp.goal_ = demo.row(n - 1).transpose();
  const int nb = options.n_basis;
  dmp.centers_.resize(nb);
  dmp.widths_.resize(nb);
  const double spacing = nb > 1 ? 1.0 / (nb - 1) : 1.0;
  for (int k = 0; k < nb; ++k) {
    dmp.centers_[k] = nb > 1 ? k * spacing : 0.5;
    dmp.widths_[k] = 1.0 / (2.0 * spacing * spacing);
  }
  // Eq. 5.13: the deviation of the demonstration's target from the straight line in z.
  const Vector z = dmp.phase(n);
  const Trajectory target = dmp.targetOf(demo);
  RowMatrix deviation = target;
  for (int i = 0; i < n; ++i)
    deviation.row(i) -= (dmp.start_ + z[i] * (dmp.goal_ - dmp.start_)).transpose();
  const RowMatrix f = dmp.features(z);
  Eigen::MatrixXd normal = f.transpose() * f;
  const double ridge = options.regularization * std::max(normal.trace() / nb, 1e-12);
  normal.diagonal().array() += ridge;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  dmp.weights_ = ldlt.solve(f.transpose() * deviation);
  return dmp;
}

Vector Dmp::phase(int n_waypoints) const {
  requireSamples(n_waypoints);
  Vector z(n_waypoints);
  const double end = 1.0 - std::exp(-options_.alpha_phase);
  for (int i = 0; i < n_waypoints; ++i) {
    const double t = static_cast<double>(i) / (n_waypoints - 1);
    z[i] = (1.0 - std::exp(-options_.alpha_phase * t)) / end;
  }
  z[n_waypoints - 1] = 1.0;
  return z;
}

Vector Dmp::times(int n_waypoints, double tau) const {
  requireSamples(n_waypoints);
  if (!(tau > 0) || !std::isfinite(tau)) throw InvalidArgument("tau must be positive and finite");
  return Vector::LinSpaced(n_waypoints, 0.0, tau);
}

RowMatrix Dmp::features(const Vector& z) const {
  const int nb = static_cast<int>(centers_.size());
  RowMatrix f(z.size(), nb);
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    // Gaussians relative to their maximum keep the normalisation finite far from all centres.
    Eigen::ArrayXd e = -(widths_.array() * (z[i] - centers_.array()).square());
    e = (e - e.maxCoeff()).exp();
    f.row(i) = (z[i] * e / e.sum()).matrix().transpose();
  }
  return f;
}

RowMatrix Dmp::forcing(const Vector& z) const {
  requireFinite(z, "z");
  return features(z) * weights_;
}

void Dmp::requireEndpoints(const Vector& start, const Vector& goal) const {
  requireVector(start, dof(), "start");
  requireVector(goal, dof(), "goal");
}

Trajectory Dmp::target(const Vector& start, const Vector& goal, int n_waypoints) const {
  requireEndpoints(start, goal);
  const Vector z = phase(n_waypoints);
  Trajectory t = forcing(z);
  for (int i = 0; i < n_waypoints; ++i) t.row(i) += (start + z[i] * (goal - start)).transpose();
  return t;
}

Trajectory Dmp::target(const Vector& start, const Vector& goal, const TrajectoryNorm& norm) const {
  requireEndpoints(start, goal);
  const int n = norm.waypoints();
  const Trajectory demo_target = target(start_, goal_, n);
  const Vector new_start = demo_target.row(0).transpose() + (start - start_);
  const Vector new_goal = demo_target.row(n - 1).transpose() + (goal - goal_);
  return adapt(demo_target, new_start, new_goal, norm);
}

Trajectory Dmp::rollout(const Vector& start, const Vector& goal, int n_waypoints) const {
  return track(target(start, goal, n_waypoints));
}

Trajectory Dmp::rollout(const Vector& start, const Vector& goal, const TrajectoryNorm& norm) const {
  return track(target(start, goal, norm));
}

Trajectory Dmp::targetOf(const Trajectory& y) const {
  requireSamples(static_cast<int>(y.rows()));
  requireFinite(y, "trajectory");
  const auto c = coefficients(options_, static_cast<int>(y.rows()));
  Trajectory t(y.rows(), y.cols());
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    // At rest before t = 0: y_{-1} = y_{-2} = y_0.
    const auto y1 = y.row(i > 0 ? i - 1 : 0);
    const auto y2 = y.row(i > 1 ? i - 2 : 0);
    t.row(i) = y.row(i) + c.c1 * (y.row(i) - y1) + c.c2 * (y.row(i) - 2.0 * y1 + y2);
  }
  return t;
}

Trajectory Dmp::track(const Trajectory& target) const {
  requireSamples(static_cast<int>(target.rows()));
  requireFinite(target, "target");
  const auto c = coefficients(options_, static_cast<int>(target.rows()));
  const double diag = 1.0 + c.c1 + c.c2;
  Trajectory y(target.rows(), target.cols());
  for (Eigen::Index i = 0; i < target.rows(); ++i) {
    if (i == 0) {
      y.row(0) = target.row(0);
      continue;
    }
    const Eigen::RowVectorXd y1 = y.row(i - 1);
    const Eigen::RowVectorXd y2 = y.row(i > 1 ? i - 2 : 0);
    y.row(i) = (target.row(i) + c.c1 * y1 + c.c2 * (2.0 * y1 - y2)) / diag;
  }
  return y;
}

TrajectoryNorm Dmp::phaseVelocityNorm(int n_waypoints, bool free_translations) const {
  const Vector z = phase(n_waypoints);
  const Vector dz = z.tail(n_waypoints - 1) - z.head(n_waypoints - 1);
  const Vector w = (1.0 / ((n_waypoints - 1) * dz.array())).matrix();
  return TrajectoryNorm::reweighted(w, free_translations);
}

std::string Dmp::describe() const {
  std::ostringstream s;
  s << "DMP(n_basis=" << options_.n_basis << ", alpha=" << options_.alpha
    << ", beta=" << options_.beta << ", alpha_phase=" << options_.alpha_phase
    << ", tau=" << options_.tau << ", dof=" << dof() << ", demo_waypoints=" << demo_waypoints_
    << ")";
  return s.str();
}

}  // namespace legible
