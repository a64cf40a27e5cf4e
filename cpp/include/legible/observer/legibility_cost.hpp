// Legibility as a Cost (thesis §6.1): value = -LEGIBILITY[xi] (Eq. 3.19 as a Riemann sum over
// the waypoints, see TimeWeighting), so that the minimising CHOMP solver climbs LEGIBILITY
// (Eq. 6.10; with obstacles U = -LEGIBILITY + alpha U_obs, Eq. 6.11). The gradient is Eq. 6.8,
//   dP/dy_i = P(G_R | xi_{0..i}) sum_G P(G | xi_{0..i}) (V'_G(y_i) - V'_{G_R}(y_i)) f(t_i),
// taken through the observation Jacobian (FK, camera projection) for workspace observers, and
// including the start's contribution through V_G(S) so it is the exact discrete gradient.
#pragma once

#include "legible/core/cost.hpp"
#include "legible/observer/observer.hpp"

namespace legible {

class LegibilityCost : public Cost {
 public:
  /// `goal_index` is G_R; throws InvalidArgument for a null observer or an index out of range.
  /// The weighting defaults to the observer's.
  LegibilityCost(ObserverPtr observer, int goal_index);
  LegibilityCost(ObserverPtr observer, int goal_index, TimeWeighting weighting);
  std::string name() const override { return "legibility"; }
  using Cost::value;
  using Cost::valueAndGradient;
  std::unique_ptr<CostWorkspace> makeWorkspace() const override;
  double value(const Trajectory& trajectory, CostWorkspace& workspace) const override;
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                          CostWorkspace& workspace) const override;
  int goalIndex() const { return goal_; }
  const Observer& observer() const { return *observer_; }

 private:
  ObserverPtr observer_;
  int goal_;
  TimeWeighting weighting_;
};

}  // namespace legible
