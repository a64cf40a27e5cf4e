#include "legible/trust_region_step.hpp"

#include <cmath>

namespace legible {

TrustRegionStep::TrustRegionStep(CostPtr cost, double beta) : cost_(std::move(cost)), beta_(beta) {
  if (!cost_) throw InvalidArgument("trust region cost must not be null");
  if (!(beta >= 0.0) || !std::isfinite(beta))
    throw InvalidArgument("trust_region (beta) must be a finite number >= 0, got " + std::to_string(beta));
}

double TrustRegionStep::violation(const Trajectory& trajectory) const {
  return std::max(0.0, cost_->value(trajectory) - beta_);
}

void TrustRegionStep::step(const StepContext& c, Trajectory& delta) {
  const int n = c.last_free - c.first_free + 1;
  if (n != c.metric.size())
    throw InvalidArgument("metric size " + std::to_string(c.metric.size()) +
                          " does not match the free rows " + std::to_string(n));
  delta.setZero(c.trajectory.rows(), c.trajectory.cols());
  auto free = delta.middleRows(c.first_free, n);
  free = (-1.0 / c.eta) * c.gradient.middleRows(c.first_free, n);
  c.metric.solveInPlace(free);
  last_lambda_ = 0.0;

  auto costAt = [&](double lambda) {
    trial_ = c.trajectory + delta;
    if (lambda != 0.0) trial_.middleRows(c.first_free, n) -= (lambda / c.eta) * dir_c_.middleRows(c.first_free, n);
    return cost_->value(trial_);
  };
  trial_ = c.trajectory + delta;
  if (cost_->value(trial_) <= beta_) return;  // Eq. 6.18: the constraint is inactive

  ++active_steps_;
  const double c0 = cost_->valueAndGradient(c.trajectory, grad_c_);
  dir_c_.setZero(c.trajectory.rows(), c.trajectory.cols());
  dir_c_.middleRows(c.first_free, n) = grad_c_.middleRows(c.first_free, n);
  c.metric.solveInPlace(dir_c_.middleRows(c.first_free, n));  // A^-1 grad C
  const double gag = (grad_c_.middleRows(c.first_free, n).array() * dir_c_.middleRows(c.first_free, n).array()).sum();
  if (!(gag > 0.0)) return;  // grad C vanishes on the free rows: nothing can lower C
  const double g_delta0 = (grad_c_.middleRows(c.first_free, n).array() * free.array()).sum();
  // Eq. 6.20: lambda making grad C^T delta(lambda) + C[xi] = beta.
  double lambda = std::max(0.0, c.eta * (g_delta0 + c0 - beta_) / gag);
  double c_lambda = costAt(lambda);
  if (c_lambda > beta_) {
    // The exact C is above its linearisation: bracket lambda, then regula falsi (Illinois) on
    // C(lambda) - beta, stopping once C lies in [beta (1 - 1e-6), beta] (a few evaluations).
    double lo = lambda, f_lo = c_lambda - beta_;
    double hi = std::max(2.0 * lambda, c.eta * 1e-8), f_hi = costAt(hi) - beta_;
    for (int guard = 0; f_hi > 0.0 && guard < 60; ++guard) {
      lo = hi;
      f_lo = f_hi;
      hi *= 2.0;
      f_hi = costAt(hi) - beta_;
    }
    int side = 0;
    for (int k = 0; k < 60 && f_hi < -1e-6 * std::max(beta_, 1e-12); ++k) {
      const double mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
      const double f_mid = costAt(mid) - beta_;
      if (f_mid > 0.0) {
        lo = mid;
        f_lo = f_mid;
        if (side == -1) f_hi *= 0.5;
        side = -1;
      } else {
        hi = mid;
        f_hi = f_mid;
        if (side == 1) f_lo *= 0.5;
        side = 1;
      }
    }
    lambda = hi;  // the feasible end of the bracket
  }
  last_lambda_ = lambda;
  free -= (lambda / c.eta) * dir_c_.middleRows(c.first_free, n);
}

}  // namespace legible
