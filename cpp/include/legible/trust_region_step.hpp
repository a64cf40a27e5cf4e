// TrustRegionStep (thesis §6.2, Eqs. 6.12-6.20): CHOMP's natural-gradient step on U (for
// legibility U = -LEGIBILITY [+ alpha U_obs]) restricted to the trust region C[xi] <= beta of
// the observer's cost C, the one scalar inequality constraint of Eq. 6.12.
//
//   inactive (Eq. 6.18): delta0 = -(1/eta) A^-1 grad U, taken when C[xi + delta0] <= beta;
//   active   (Eqs. 6.19-6.20): delta = delta0 - (lambda/eta) A^-1 grad C with the multiplier
//            lambda >= 0 chosen so that C[xi + delta] = beta: first from the linearised
//            offset correction of Eq. 6.20, then refined by regula falsi on the exact C.
// grad C is taken at the trial point xi + delta0 rather than at xi_i: at the predictable
// trajectory, where planning starts, grad C vanishes on the free rows and the linearisation at
// xi_i gives no direction. For the quadratic C of Eq. 3.7 (Hessian A) lambda = eta reaches C's
// minimiser, so a feasible lambda exists whenever beta >= min C: the returned iterate never
// leaves the trust region. This is the scalar case of the general KKT projection.
#pragma once

#include "legible/cost.hpp"
#include "legible/natural_gradient_step.hpp"
#include "legible/step_rule.hpp"

namespace legible {

class TrustRegionStep : public StepRule {
 public:
  /// `cost` is C (e.g. PredictabilityCost or SmoothnessCost); beta >= 0. Throws
  /// InvalidArgument for a null cost or a negative or non-finite beta.
  TrustRegionStep(CostPtr cost, double beta);
  std::string name() const override { return "trust_region"; }
  void step(const StepContext& context, Trajectory& delta) override;
  /// max(0, C[xi] - beta).
  double violation(const Trajectory& trajectory) const override;

  double beta() const { return beta_; }
  /// Steps so far in which the constraint was active.
  int activeSteps() const { return active_steps_; }
  /// The multiplier lambda of the last step (0 when inactive).
  double lastLambda() const { return last_lambda_; }

 private:
  NaturalGradientStep unconstrained_;  ///< Eq. 4.12's step, taken first
  CostPtr cost_;
  double beta_;
  int active_steps_ = 0;
  double last_lambda_ = 0.0;
  Trajectory grad_c_, dir_c_, trial_;
};

}  // namespace legible
