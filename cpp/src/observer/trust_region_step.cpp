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
  unconstrained_.step(c, delta);
  const int n = c.last_free - c.first_free + 1;
  last_lambda_ = 0.0;

  auto costAt = [&](double lambda) {
    trial_ = c.trajectory + delta;
    if (lambda != 0.0) trial_.middleRows(c.first_free, n) -= (lambda / c.eta) * dir_c_.middleRows(c.first_free, n);
    return cost_->value(trial_);
  };
  trial_ = c.trajectory + delta;
  if (cost_->value(trial_) <= beta_) return;  // Eq. 6.18: the constraint is inactive

  ++active_steps_;
  // Direction of Eq. 6.19, A^-1 grad C, taken at the trial point xi + delta0: at the
  // predictable trajectory (where planning starts) grad C vanishes on the free rows, so the
  // linearisation at xi_i alone gives no direction. With mu = lambda / eta,
  // delta(mu) = delta0 - mu A^-1 grad C(xi + delta0); for the quadratic C of Eq. 3.7 (Hessian A)
  // mu = 1 reaches C's minimiser, so [0, 1] brackets C = beta whenever beta >= min C.
  const double c_trial = cost_->valueAndGradient(trial_, grad_c_);
  dir_c_.setZero(c.trajectory.rows(), c.trajectory.cols());
  dir_c_.middleRows(c.first_free, n) = grad_c_.middleRows(c.first_free, n);
  c.metric.solveInPlace(dir_c_.middleRows(c.first_free, n));
  const double gag = (grad_c_.middleRows(c.first_free, n).array() * dir_c_.middleRows(c.first_free, n).array()).sum();
  if (!(gag > 0.0)) return;  // C is flat along every free direction: nothing can lower it
  auto excess = [&](double mu) { return costAt(mu * c.eta) - beta_; };
  // Linearised offset correction (Eq. 6.20's last term, at the trial point) as the first guess.
  double mu = std::min(1.0, (c_trial - beta_) / gag);
  double f_mu = excess(mu);
  double lambda = mu * c.eta;
  if (f_mu > 0.0) {
    // Regula falsi (Illinois) on [mu, 1] for C(mu) = beta, stopping once C lies in
    // [beta (1 - 1e-6), beta]; the feasible end of the bracket is returned.
    double lo = mu, f_lo = f_mu, hi = 1.0, f_hi = excess(1.0);
    if (f_hi > 0.0) {
      lambda = c.eta;  // beta is below what this direction reaches: take its lowest-C point
    } else {
      int side = 0;
      for (int k = 0; k < 60 && f_hi < -1e-6 * std::max(beta_, 1e-12); ++k) {
        const double mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        const double f_mid = excess(mid);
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
      lambda = hi * c.eta;
    }
  }
  last_lambda_ = lambda;
  delta.middleRows(c.first_free, n) -= (lambda / c.eta) * dir_c_.middleRows(c.first_free, n);
}

}  // namespace legible
