// ClosedFormInference: the observer's goal inference for the quadratic C of Eq. 3.7 (thesis
// Eq. 3.18). The optimal discrete completion from y at waypoint i to G is the straight line in
// N - 1 - i equal steps, of cost V_G(y, t_i) = ||G - y||_W^2 / (2 (1 - t_i)); the quadratic C's
// Laplace approximation is exact, so
//     s_G(i) = log P(G) + V_G(S, 0) - V_G(y_i, t_i)
// vectorised over all waypoints at once. Gradient: ds_G/dy_i = W (G - y_i) / (1 - t_i) and
// da_G/dS = -W (G - S) (the start's own effect through V_G(S, 0)). It ignores the Observer's
// potential, so an Observer with obstacles refuses it (use "laplace" or "soft_value_iteration").
#pragma once

#include "legible/observer/goal_inference.hpp"

namespace legible {

class ClosedFormInference : public GoalInference {
 public:
  std::string name() const override { return "closed_form"; }
  bool hasGradient() const override { return true; }
  std::shared_ptr<const GoalInference> clone() const override;
  /// Throws InvalidArgument naming `inference` when the observer has a potential.
  void check(const Observer& observer) const override;
  void infer(const Observer& observer, ObserverWorkspace& ws, bool with_gradient) const override;
  void backpropagate(const Observer& observer, ObserverWorkspace& ws) const override;
};

}  // namespace legible
