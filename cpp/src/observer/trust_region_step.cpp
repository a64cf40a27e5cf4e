#include "legible/observer/trust_region_step.hpp"

#include <algorithm>
#include <cmath>

namespace legible {

struct TrustRegionStep::Workspace : StepWorkspace {
  std::unique_ptr<CostWorkspace> cost;
  std::unique_ptr<StepWorkspace> unconstrained;
  Trajectory anchor;
  int active_steps = 0;
  int anchor_projections = 0;
  double last_lambda = 0.0;
  Trajectory grad_c, dir_c, trial, probe, scratch;
};

TrustRegionStep::TrustRegionStep(CostPtr cost, double beta, Trajectory anchor)
    : cost_(std::move(cost)), beta_(beta), anchor_(std::move(anchor)) {
  if (!cost_) throw InvalidArgument("trust region cost must not be null");
  if (!(beta >= 0.0) || !std::isfinite(beta))
    throw InvalidArgument("trust_region (beta) must be a finite number >= 0, got " + std::to_string(beta));
  if (anchor_.size() != 0) requireFinite(anchor_, "trust region anchor");
}

std::unique_ptr<StepWorkspace> TrustRegionStep::makeWorkspace() const {
  auto w = std::make_unique<Workspace>();
  w->cost = cost_->makeWorkspace();
  w->unconstrained = unconstrained_.makeWorkspace();
  w->anchor = anchor_;
  return w;
}

int TrustRegionStep::activeSteps(const StepWorkspace& workspace) const {
  return workspaceAs<Workspace>(workspace, "TrustRegionStep").active_steps;
}

int TrustRegionStep::anchorProjections(const StepWorkspace& workspace) const {
  return workspaceAs<Workspace>(workspace, "TrustRegionStep").anchor_projections;
}

double TrustRegionStep::lastLambda(const StepWorkspace& workspace) const {
  return workspaceAs<Workspace>(workspace, "TrustRegionStep").last_lambda;
}

double TrustRegionStep::violation(const Trajectory& trajectory, StepWorkspace& workspace) const {
  Workspace& w = workspaceAs<Workspace>(workspace, "TrustRegionStep");
  const double excess = std::max(0.0, cost_->value(trajectory, *w.cost) - beta_);
  return beta_ > 0.0 ? excess / beta_ : excess;
}

double TrustRegionStep::stationarity(const StepContext& c, StepWorkspace& workspace) const {
  Workspace& w = workspaceAs<Workspace>(workspace, "TrustRegionStep");
  const int n = c.last_free - c.first_free + 1;
  w.scratch = c.gradient.middleRows(c.first_free, n);
  c.metric.solveInPlace(w.scratch);
  const double gag = std::max(0.0, (c.gradient.middleRows(c.first_free, n).array() * w.scratch.array()).sum());
  const double c_now = cost_->valueAndGradient(c.trajectory, w.grad_c, *w.cost);
  if (c_now < beta_ * (1.0 - 1e-6)) return std::sqrt(gag);
  w.dir_c = w.grad_c.middleRows(c.first_free, n);
  c.metric.solveInPlace(w.dir_c);
  const double gq = (c.gradient.middleRows(c.first_free, n).array() * w.dir_c.array()).sum();
  const double cq = (w.grad_c.middleRows(c.first_free, n).array() * w.dir_c.array()).sum();
  if (!(gq < 0.0) || !(cq > 0.0)) return std::sqrt(gag);
  return std::sqrt(std::max(0.0, gag - gq * gq / cq));
}

bool TrustRegionStep::slide(Workspace& w, const StepContext& c, int n) const {
  const int first = c.first_free;
  double phi = cost_->valueAndGradient(w.trial, w.grad_c, *w.cost);
  w.dir_c = w.grad_c.middleRows(first, n);
  c.metric.solveInPlace(w.dir_c);
  // Newton on phi(mu) = beta - tiny from mu = 0; phi'(mu) = -grad C(trial - mu p) . p.
  const double target = beta_ - 1e-9 * std::max(beta_, 1e-12);
  double mu = 0.0;
  double slope = -(w.grad_c.middleRows(first, n).array() * w.dir_c.array()).sum();
  for (int k = 0; k < 50; ++k) {
    if (!(slope < 0.0)) return false;  // C no longer decreases along p above beta
    double next = mu + (target - phi) / slope;
    // Safeguard for non-convex phi: never more than double the slide so far plus the first step.
    if (k > 0) next = std::min(next, 2.0 * mu + 1.0);
    w.probe = w.trial;
    w.probe.middleRows(first, n) -= next * w.dir_c;
    const double phi_next = cost_->valueAndGradient(w.probe, w.scratch, *w.cost);
    if (!std::isfinite(phi_next)) return false;
    if (phi_next > phi) return false;  // overshot past phi's minimum along p
    mu = next;
    phi = phi_next;
    if (phi <= beta_) {
      w.trial.swap(w.probe);
      w.last_lambda = mu * c.eta;
      return true;
    }
    slope = -(w.scratch.middleRows(first, n).array() * w.dir_c.array()).sum();
  }
  return false;
}

void TrustRegionStep::projectTowardAnchor(Workspace& w, int first, int n) const {
  ++w.anchor_projections;
  // Largest s with C(anchor + s (trial - anchor)) <= beta; s = 0 (the anchor) is feasible.
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 60 && hi - lo > 1e-12; ++k) {
    const double mid = 0.5 * (lo + hi);
    w.probe = w.anchor;
    w.probe.middleRows(first, n) += mid * (w.trial.middleRows(first, n) - w.anchor.middleRows(first, n));
    (cost_->value(w.probe, *w.cost) <= beta_ ? lo : hi) = mid;
  }
  w.probe = w.anchor;
  w.probe.middleRows(first, n) += lo * (w.trial.middleRows(first, n) - w.anchor.middleRows(first, n));
  w.trial.swap(w.probe);
}

void TrustRegionStep::step(const StepContext& c, Trajectory& delta, StepWorkspace& workspace) const {
  Workspace& w = workspaceAs<Workspace>(workspace, "TrustRegionStep");
  if (w.anchor.size() == 0) w.anchor = c.trajectory;
  if (w.anchor.rows() != c.trajectory.rows() || w.anchor.cols() != c.trajectory.cols())
    throw InvalidArgument("trust region anchor must have the trajectory's shape");
  unconstrained_.step(c, delta, *w.unconstrained);
  const int n = c.last_free - c.first_free + 1;
  w.last_lambda = 0.0;
  w.trial = c.trajectory + delta;
  if (cost_->value(w.trial, *w.cost) <= beta_) return;  // Eq. 6.18: the constraint is inactive
  ++w.active_steps;
  if (!slide(w, c, n)) {
    w.trial = c.trajectory + delta;
    projectTowardAnchor(w, c.first_free, n);
  }
  delta = w.trial - c.trajectory;
}

}  // namespace legible
