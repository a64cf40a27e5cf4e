#include "legible/robot/inverse_kinematics.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Cholesky>

#include "legible/core/errors.hpp"

namespace legible {
namespace {

constexpr int kStallWindow = 25;  ///< iterations over which the residual must at least halve

// Workspace of one solve, allocated once and reused by every iteration and restart.
struct IkWorkspace {
  IkWorkspace(const RobotModel& model, int rows)
      : data(model), jacobian(6, model.dof()), J(rows, model.dof()), JJt(rows, rows), ldlt(rows),
        e(rows), y(rows), step(model.dof()), trial(model.dof()) {}
  KinematicsData data;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;
  Eigen::MatrixXd J, JJt;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  Vector e, y, step, trial;
};

struct Residual {
  double position = 0.0, orientation = 0.0, norm = 0.0;
};

Residual residual(const RobotModel& model, IkWorkspace& ws, int link, const Pose& target,
                  bool position_only, const Vector& q) {
  forwardKinematics(model, ws.data, q);
  const Pose& T = ws.data.link_poses[link];
  Residual r;
  const Eigen::Vector3d dp = target.translation() - T.translation();
  ws.e.head<3>() = dp;
  r.position = dp.norm();
  if (!position_only) {
    const Eigen::AngleAxisd w(target.linear() * T.linear().transpose());
    ws.e.tail<3>() = w.axis() * w.angle();
    r.orientation = std::abs(w.angle());
  }
  r.norm = ws.e.norm();
  return r;
}

void clampToLimits(const RobotModel& model, Vector& q) {
  for (int i = 0; i < model.dof(); ++i)
    q[i] = std::clamp(q[i], model.joints()[i].lower, model.joints()[i].upper);
}

}  // namespace

IkResult solveIk(const RobotModel& model, const Pose& target, const IkOptions& options) {
  requireFinite(target.matrix(), "target");
  const int n_tips = static_cast<int>(model.tips().size());
  if (options.tip < 0 || options.tip >= n_tips)
    throw InvalidArgument("tip must lie in [0, " + std::to_string(n_tips) + "), got " +
                          std::to_string(options.tip));
  if (!(options.position_tolerance > 0.0) || !(options.orientation_tolerance > 0.0))
    throw InvalidArgument("position_tolerance and orientation_tolerance must be positive");
  if (options.max_iterations < 1 || options.max_iterations > IkOptions::kMaxIterations)
    throw InvalidArgument("max_iterations must lie in [1, " + std::to_string(IkOptions::kMaxIterations) +
                          "], got " + std::to_string(options.max_iterations));
  if (options.max_restarts < 0 || options.max_restarts > IkOptions::kMaxRestarts)
    throw InvalidArgument("max_restarts must lie in [0, " + std::to_string(IkOptions::kMaxRestarts) +
                          "], got " + std::to_string(options.max_restarts));
  if (!(options.time_limit >= 0.0) || !std::isfinite(options.time_limit))
    throw InvalidArgument("time_limit must be finite and >= 0 (0: none), got " + std::to_string(options.time_limit));
  if (options.initial_guess) requireVector(*options.initial_guess, model.dof(), "initial_guess");
  const auto t0 = std::chrono::steady_clock::now();
  auto out_of_time = [&] {
    return options.time_limit > 0.0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= options.time_limit;
  };

  const int link = model.tips()[options.tip];
  const int rows = options.position_only ? 3 : 6;
  const int dof = model.dof();
  IkWorkspace ws(model, rows);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  IkResult best;
  best.q = Vector::Zero(dof);
  double best_norm = std::numeric_limits<double>::infinity();
  Vector q(dof);
  for (int attempt = 0; attempt <= options.max_restarts && !best.time_limit_reached; ++attempt) {
    for (int i = 0; i < dof; ++i) {
      const double lo = std::isfinite(model.joints()[i].lower) ? model.joints()[i].lower : -M_PI;
      const double hi = std::isfinite(model.joints()[i].upper) ? model.joints()[i].upper : M_PI;
      q[i] = attempt == 0 ? 0.5 * (lo + hi) : lo + (hi - lo) * unit(rng);
    }
    if (attempt == 0 && options.initial_guess) q = *options.initial_guess;
    clampToLimits(model, q);
    ++best.attempts;

    double lambda = 1e-2;  // damping, adapted as in Levenberg-Marquardt
    Residual r = residual(model, ws, link, target, options.position_only, q);
    double checkpoint = r.norm;
    for (int it = 0; it < options.max_iterations; ++it) {
      if (r.position < options.position_tolerance &&
          (options.position_only || r.orientation < options.orientation_tolerance))
        break;
      // Crawling along a joint limit converges slowly; a fresh start is cheaper.
      if (it > 0 && it % kStallWindow == 0) {
        if (r.norm > 0.5 * checkpoint) break;
        checkpoint = r.norm;
      }
      if (out_of_time()) {
        best.time_limit_reached = true;
        break;
      }
      ++best.iterations;
      frameJacobian(model, ws.data, link, ws.jacobian);
      ws.J = ws.jacobian.topRows(rows);
      ws.JJt.noalias() = ws.J * ws.J.transpose();
      ws.JJt.diagonal().array() += lambda * lambda;
      ws.ldlt.compute(ws.JJt);
      ws.y = ws.ldlt.solve(ws.e);
      ws.step.noalias() = ws.J.transpose() * ws.y;
      ws.trial = q + ws.step;
      clampToLimits(model, ws.trial);
      const Residual r_trial = residual(model, ws, link, target, options.position_only, ws.trial);
      if (r_trial.norm < r.norm) {
        q = ws.trial;
        r = r_trial;
        lambda = std::max(lambda * 0.3, 1e-6);
      } else {
        r = residual(model, ws, link, target, options.position_only, q);  // FK back at q
        lambda *= 4.0;
        if (lambda > 1e3) break;  // stuck (limit or singularity): restart elsewhere
      }
    }
    const bool ok = r.position < options.position_tolerance &&
                    (options.position_only || r.orientation < options.orientation_tolerance);
    if (ok || r.norm < best_norm) {
      best_norm = r.norm;
      best.q = q;
      best.position_error = r.position;
      best.orientation_error = r.orientation;
      best.success = ok;
    }
    if (ok) {
      best.time_limit_reached = false;
      break;
    }
  }
  return best;
}

}  // namespace legible
