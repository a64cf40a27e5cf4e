// TrustRegionStep (thesis §6.2, Eqs. 6.12-6.20): CHOMP's natural-gradient step on U (for
// legibility U = -LEGIBILITY [+ alpha U_obs]) restricted to the trust region C[xi] <= beta of
// the observer's cost C, the one scalar inequality constraint of Eq. 6.12.
//
//   inactive (Eq. 6.18): delta0 = -(1/eta) A^-1 grad U, taken when C[xi + delta0] <= beta;
//   active   (Eqs. 6.19-6.20): the trial xi + delta0 is moved back onto C = beta.
// The thesis's multiplier lambda = eta lands on C's minimiser only when C's Hessian is A (the
// unit-weight configuration observer, Eq. 3.7); for observer weights, end-effector or camera
// observers (C through FK) it overshoots and the iterates leave the region. So the return to
// C = beta does not assume C's shape:
//   1. slide: along p = A^-1 grad C(trial) (Eq. 6.19's direction, taken at the trial point:
//      at the predictable trajectory grad C vanishes on the free rows), phi(mu) = C(trial - mu p)
//      is driven to beta by safeguarded Newton steps from mu = 0 (monotone from the left for
//      convex phi); it fails if phi stops decreasing above beta;
//   2. else project toward the anchor (the predictable trajectory, C(anchor) <= beta): the
//      largest s in [0, 1] with C(anchor + s (trial - anchor)) <= beta, by bisection.
// Either way the returned step ends at C <= beta (or at the anchor). Whether it also lowers U
// is the solver's safeguard (chomp_solver.hpp): a rejected trial is retried with a shorter
// delta0, which keeps the slide near xi.
//
// Stationarity (the KKT residual of Eq. 6.12) at xi with g = grad U, q = A^-1 grad C(xi): when
// the constraint is active (C(xi) >= beta (1 - 1e-6)) and -A^-1 g points outward (g . q < 0),
// r^2 = g^T A^-1 g - (g . q)^2 / (grad C . q), the natural-gradient norm of g with its
// component along the constraint normal removed; otherwise r^2 = g^T A^-1 g.
#pragma once

#include "legible/core/cost.hpp"
#include "legible/chomp/natural_gradient_step.hpp"
#include "legible/chomp/step_rule.hpp"

namespace legible {

class TrustRegionStep : public StepRule {
 public:
  /// `cost` is C (e.g. PredictabilityCost or SmoothnessCost); beta >= 0; `anchor` a trajectory
  /// with C(anchor) <= beta to project toward (empty: the first trajectory stepped from).
  /// Throws InvalidArgument for a null cost or a negative or non-finite beta.
  TrustRegionStep(CostPtr cost, double beta, Trajectory anchor = {});
  std::string name() const override { return "trust_region"; }
  /// Holds the cost's workspace, the anchor of this solve, the counters and the buffers.
  std::unique_ptr<StepWorkspace> makeWorkspace() const override;
  using StepRule::step;
  using StepRule::violation;
  void step(const StepContext& context, Trajectory& delta, StepWorkspace& workspace) const override;
  /// Relative excess max(0, C[xi] - beta) / beta (absolute when beta = 0), so the solver's
  /// feasibility tolerance 1e-6 means C <= beta (1 + 1e-6).
  double violation(const Trajectory& trajectory, StepWorkspace& workspace) const override;
  /// The KKT residual of the file comment.
  double stationarity(const StepContext& context, StepWorkspace& workspace) const override;

  double beta() const { return beta_; }
  /// Steps taken with `workspace` in which the constraint was active.
  int activeSteps(const StepWorkspace& workspace) const;
  /// Active steps taken with `workspace` that fell back to the projection toward the anchor.
  int anchorProjections(const StepWorkspace& workspace) const;
  /// The slide length mu of the last step along A^-1 grad C (0 when inactive or projected).
  double lastLambda(const StepWorkspace& workspace) const;

 private:
  struct Workspace;
  /// Moves w.trial (free rows [first, first + n)) onto C <= beta; true by sliding.
  bool slide(Workspace& w, const StepContext& c, int n) const;
  void projectTowardAnchor(Workspace& w, int first, int n) const;

  NaturalGradientStep unconstrained_;  ///< Eq. 4.12's step, taken first
  CostPtr cost_;
  double beta_;
  Trajectory anchor_;  ///< empty: each solve anchors at its first trajectory
};

}  // namespace legible
