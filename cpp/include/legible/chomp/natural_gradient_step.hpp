// NaturalGradientStep: CHOMP's default update (Eq. 4.12), delta = -(1/eta) A^-1 grad U over the
// free rows, computed with the metric's banded factorisation (no allocation).
#pragma once

#include "legible/chomp/step_rule.hpp"

namespace legible {

class NaturalGradientStep : public StepRule {
 public:
  std::string name() const override { return "natural_gradient"; }
  using StepRule::step;
  void step(const StepContext& context, Trajectory& delta, StepWorkspace& workspace) const override;
};

}  // namespace legible
