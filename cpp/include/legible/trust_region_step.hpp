// TrustRegionStep (thesis §6.2, Eqs. 6.12-6.20): CHOMP's natural-gradient step on U (for
// legibility U = -LEGIBILITY [+ alpha U_obs]) restricted to the trust region C[xi] <= beta of
// the observer's cost C, the one scalar inequality constraint of Eq. 6.12.
//
//   inactive (Eq. 6.18): delta0 = -(1/eta) A^-1 grad U, taken when C[xi + delta0] <= beta;
//   active   (Eqs. 6.19-6.20): delta(lambda) = delta0 - (lambda/eta) A^-1 grad C, with lambda
//            from the linearised constraint grad C^T delta + C[xi] = beta (Eq. 6.20: the
//            projection onto grad C^T delta = 0 plus the offset correction).
// The linearisation underestimates a convex C, so when C[xi + delta(lambda)] still exceeds
// beta the rule increases lambda (doubling, then regula falsi on the exact C) until C <= beta
// holds: the returned iterate never leaves the trust region once inside it. This is the
// scalar case of the general KKT projection; it needs only one gradient of C per step.
#pragma once

#include "legible/cost.hpp"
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
  CostPtr cost_;
  double beta_;
  int active_steps_ = 0;
  double last_lambda_ = 0.0;
  Trajectory grad_c_, dir_c_, trial_;
};

}  // namespace legible
