#include "legible/observer/trust_region_step.hpp"

#include <algorithm>
#include <cmath>

namespace legible {

TrustRegionStep::TrustRegionStep(CostPtr cost, double beta, Trajectory anchor)
    : cost_(std::move(cost)), beta_(beta), anchor_(std::move(anchor)) {
  if (!cost_) throw InvalidArgument("trust region cost must not be null");
  workspace_ = cost_->makeWorkspace();
  if (!(beta >= 0.0) || !std::isfinite(beta))
    throw InvalidArgument("trust_region (beta) must be a finite number >= 0, got " + std::to_string(beta));
  if (anchor_.size() != 0) requireFinite(anchor_, "trust region anchor");
}

double TrustRegionStep::violation(const Trajectory& trajectory) const {
  const double excess = std::max(0.0, cost_->value(trajectory, *workspace_) - beta_);
  return beta_ > 0.0 ? excess / beta_ : excess;
}

double TrustRegionStep::stationarity(const StepContext& c) {
  const int n = c.last_free - c.first_free + 1;
  scratch_ = c.gradient.middleRows(c.first_free, n);
  c.metric.solveInPlace(scratch_);
  const double gag = std::max(0.0, (c.gradient.middleRows(c.first_free, n).array() * scratch_.array()).sum());
  const double c_now = cost_->valueAndGradient(c.trajectory, grad_c_, *workspace_);
  if (c_now < beta_ * (1.0 - 1e-6)) return std::sqrt(gag);
  dir_c_ = grad_c_.middleRows(c.first_free, n);
  c.metric.solveInPlace(dir_c_);
  const double gq = (c.gradient.middleRows(c.first_free, n).array() * dir_c_.array()).sum();
  const double cq = (grad_c_.middleRows(c.first_free, n).array() * dir_c_.array()).sum();
  if (!(gq < 0.0) || !(cq > 0.0)) return std::sqrt(gag);
  return std::sqrt(std::max(0.0, gag - gq * gq / cq));
}

bool TrustRegionStep::slide(const StepContext& c, int n) {
  const int first = c.first_free;
  double phi = cost_->valueAndGradient(trial_, grad_c_, *workspace_);
  dir_c_ = grad_c_.middleRows(first, n);
  c.metric.solveInPlace(dir_c_);
  // Newton on phi(mu) = beta - tiny from mu = 0; phi'(mu) = -grad C(trial - mu p) . p.
  const double target = beta_ - 1e-9 * std::max(beta_, 1e-12);
  double mu = 0.0;
  double slope = -(grad_c_.middleRows(first, n).array() * dir_c_.array()).sum();
  for (int k = 0; k < 50; ++k) {
    if (!(slope < 0.0)) return false;  // C no longer decreases along p above beta
    double next = mu + (target - phi) / slope;
    // Safeguard for non-convex phi: never more than double the slide so far plus the first step.
    if (k > 0) next = std::min(next, 2.0 * mu + 1.0);
    probe_ = trial_;
    probe_.middleRows(first, n) -= next * dir_c_;
    const double phi_next = cost_->valueAndGradient(probe_, scratch_, *workspace_);
    if (!std::isfinite(phi_next)) return false;
    if (phi_next > phi) return false;  // overshot past phi's minimum along p
    mu = next;
    phi = phi_next;
    if (phi <= beta_) {
      trial_.swap(probe_);
      last_lambda_ = mu * c.eta;
      return true;
    }
    slope = -(scratch_.middleRows(first, n).array() * dir_c_.array()).sum();
  }
  return false;
}

void TrustRegionStep::projectTowardAnchor(int first, int n) {
  ++anchor_projections_;
  // Largest s with C(anchor + s (trial - anchor)) <= beta; s = 0 (the anchor) is feasible.
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 60 && hi - lo > 1e-12; ++k) {
    const double mid = 0.5 * (lo + hi);
    probe_ = anchor_;
    probe_.middleRows(first, n) += mid * (trial_.middleRows(first, n) - anchor_.middleRows(first, n));
    (cost_->value(probe_, *workspace_) <= beta_ ? lo : hi) = mid;
  }
  probe_ = anchor_;
  probe_.middleRows(first, n) += lo * (trial_.middleRows(first, n) - anchor_.middleRows(first, n));
  trial_.swap(probe_);
}

void TrustRegionStep::step(const StepContext& c, Trajectory& delta) {
  if (anchor_.size() == 0) anchor_ = c.trajectory;
  if (anchor_.rows() != c.trajectory.rows() || anchor_.cols() != c.trajectory.cols())
    throw InvalidArgument("trust region anchor must have the trajectory's shape");
  unconstrained_.step(c, delta);
  const int n = c.last_free - c.first_free + 1;
  last_lambda_ = 0.0;
  trial_ = c.trajectory + delta;
  if (cost_->value(trial_, *workspace_) <= beta_) return;  // Eq. 6.18: the constraint is inactive
  ++active_steps_;
  if (!slide(c, n)) {
    trial_ = c.trajectory + delta;
    projectTowardAnchor(c.first_free, n);
  }
  delta = trial_ - c.trajectory;
}

}  // namespace legible
