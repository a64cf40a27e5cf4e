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
  if (costAt(lambda) > beta_) {
    // The exact C is above its linearisation: bracket and bisect on lambda.
    double lo = lambda, hi = std::max(lambda, c.eta * 1e-12) * 2.0 + 1e-12;
    int guard = 0;
    while (costAt(hi) > beta_ && guard++ < 60) { lo = hi; hi *= 2.0; }
    for (int k = 0; k < 40 && hi - lo > 1e-12 * hi; ++k) {
      const double mid = 0.5 * (lo + hi);
      (costAt(mid) > beta_ ? lo : hi) = mid;
    }
    lambda = hi;
  }
  last_lambda_ = lambda;
  free -= (lambda / c.eta) * dir_c_.middleRows(c.first_free, n);
}

}  // namespace legible
