// Deception as a Cost (thesis §8.2): functionals of the observer's belief along the
// trajectory, integrated with uniform weight in time (Eqs. 8.1-8.3 integrate dt):
//   decoy       (Eq. 8.1)  value = -mean_i P(G_decoy | xi_{0..i})
//   switching   (Eq. 8.2)  value = -mean_i P(sigma(t_i) | xi_{0..i}); default sigma: the other
//                          goal on [0, .25) and [.5, .75), the actual goal on [.25, .5), [.75, 1]
//   ambiguity   (Eq. 8.3)  value = mean_i |P(G_actual | .) - P(G_other | .)|, with the absolute
//                          value smoothed as sqrt(x^2 + eps^2) - eps (eps = 1e-3) so it has a
//                          gradient at the 50-50 point it seeks
//   max_entropy (§8.2)     value = -mean_i H(P(. | xi_{0..i})) (entropy over all goals)
// Gradients go through Observer::backpropagate, exactly as for legibility.
#pragma once

#include <string>
#include <vector>

#include "legible/core/cost.hpp"
#include "legible/observer/observer.hpp"

namespace legible {

enum class DeceptionStrategy { Decoy, Switching, Ambiguity, MaxEntropy };

/// "decoy", "switching", "ambiguity", "max_entropy"; throws InvalidArgument naming `strategy`.
DeceptionStrategy deceptionStrategyFromName(const std::string& name);
std::string toString(DeceptionStrategy strategy);

class DeceptionCost : public Cost {
 public:
  /// `actual` is the robot's real goal; `other` the goal to convey or confuse with (decoy
  /// goal, switching partner, ambiguity partner); -1 picks the goal nearest the actual one in
  /// the observer's metric. `schedule` (switching only) gives sigma(t_i) for each of N
  /// waypoints; empty uses the thesis's alternation. Throws InvalidArgument for indices out of
  /// range, other == actual, a single-goal observer (except max_entropy) or a bad schedule.
  DeceptionCost(ObserverPtr observer, DeceptionStrategy strategy, int actual, int other = -1,
                std::vector<int> schedule = {});
  std::string name() const override { return "deception"; }
  using Cost::value;
  using Cost::valueAndGradient;
  std::unique_ptr<CostWorkspace> makeWorkspace() const override;
  double value(const Trajectory& trajectory, CostWorkspace& workspace) const override;
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                          CostWorkspace& workspace) const override;
  DeceptionStrategy strategy() const { return strategy_; }
  int actual() const { return actual_; }
  int other() const { return other_; }
  /// sigma(t_i) for an N-waypoint trajectory (switching; the actual goal otherwise).
  std::vector<int> schedule(int n_waypoints) const;

 private:
  double evaluate(const Trajectory& trajectory, bool with_gradient, ObserverWorkspace& ws_, RowMatrix& dlogp_) const;
  ObserverPtr observer_;
  DeceptionStrategy strategy_;
  int actual_;
  int other_;
  std::vector<int> schedule_;
};

}  // namespace legible
