// Several observers (thesis Ch. 9 open problem "handling multiple observers"). Observers
// k = 1..K, each with its own observed space (viewpoint), occluders, weights W_k, goal set and
// index of the robot's goal in it, and a weight lambda_k > 0, give K legibility scores
// L_k = LEGIBILITY_k[xi] (Eq. 3.19). Their combination:
//   expected: E[L] = sum_k lambda_k L_k / sum_k lambda_k   (lambda = the probability that
//             observer k is the one watching, or the share of the audience)
//   weighted: sum_k lambda_k L_k, lambda as given (for the Pareto front of two observers,
//             lambda = (w, 1 - w) swept over [0, 1])
//   worst:    the weighted soft-min  -T log sum_k pi_k exp(-L_k / T),  pi = lambda / sum lambda.
//             It lies in [min_k L_k, min_k L_k - T log pi_min], tends to min_k L_k as T -> 0
//             (the max-min plan), and to E[L] as T -> inf; its gradient is the pi-weighted
//             softmax of -L_k / T over the observers' gradients. Legibility is in [0, 1], so
//             T = 0.02 (the default) is within 0.014 of the minimum for two equal observers.
// As a Cost the value is minus the combination.
#pragma once

#include <vector>

#include "legible/core/cost.hpp"
#include "legible/observer/legibility_cost.hpp"

namespace legible {

enum class MultiObserverMode { Expected, Weighted, Worst };
/// "expected", "weighted", "worst"; throws InvalidArgument naming `mode` otherwise.
MultiObserverMode multiObserverModeFromString(const std::string& name);
std::string toString(MultiObserverMode mode);

class MultiObserverLegibilityCost : public Cost {
 public:
  /// One goal index per observer; `weights` empty = all 1 (else one >= 0 entry per observer,
  /// not all zero); temperature > 0 (used by Worst). Throws InvalidArgument otherwise.
  MultiObserverLegibilityCost(std::vector<ObserverPtr> observers, std::vector<int> goal_indices,
                              MultiObserverMode mode, Vector weights = {}, double temperature = 0.02);
  std::string name() const override { return "multi_observer_legibility"; }
  using Cost::value;
  using Cost::valueAndGradient;
  std::unique_ptr<CostWorkspace> makeWorkspace() const override;
  double value(const Trajectory& trajectory, CostWorkspace& workspace) const override;
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                          CostWorkspace& workspace) const override;
  /// L_k of every observer at `trajectory`.
  Vector legibilities(const Trajectory& trajectory) const;
  /// The combination of `legibilities` (file comment), and its derivative in each L_k.
  double combine(const Vector& legibilities, Vector* derivative) const;
  int numObservers() const { return static_cast<int>(terms_.size()); }
  const std::vector<ObserverPtr>& observers() const { return observers_; }

 private:
  std::vector<ObserverPtr> observers_;
  std::vector<std::shared_ptr<LegibilityCost>> terms_;
  MultiObserverMode mode_;
  Vector weights_;
  double temperature_;
};

}  // namespace legible
