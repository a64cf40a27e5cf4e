// Predictability (thesis §3.2, §5.1): PREDICTABILITY[xi] = exp(-C[xi]) (Eq. 3.9) for the cost
// C the observer assumes (Eq. 3.7 in its observed space, see observer.hpp). As a Cost the
// term is C itself, whose gradient is the predictability gradient of §5.1 (for the
// configuration observer, the finite-difference Laplacian -W xi'' of the Euler-Lagrange form).
#pragma once

#include "legible/core/cost.hpp"
#include "legible/observer/observer.hpp"

namespace legible {

/// The observer's cost C[xi] (= -log PREDICTABILITY); minimising it gives the predictable
/// trajectory, and the trust region of Eqs. 6.12-6.20 bounds it.
class PredictabilityCost : public Cost {
 public:
  /// Throws InvalidArgument for a null observer.
  explicit PredictabilityCost(ObserverPtr observer);
  std::string name() const override { return "predictability_cost"; }
  using Cost::value;
  using Cost::valueAndGradient;
  std::unique_ptr<CostWorkspace> makeWorkspace() const override;
  double value(const Trajectory& trajectory, CostWorkspace& workspace) const override;
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                          CostWorkspace& workspace) const override;
  const Observer& observer() const { return *observer_; }

 private:
  ObserverPtr observer_;
};

/// log PREDICTABILITY[xi] = -C[xi] (Eq. 3.9 in log space: exp(-C) underflows for large C).
double logPredictability(const Observer& observer, const Trajectory& trajectory);
/// PREDICTABILITY[xi] = exp(-C[xi]) (Eq. 3.9).
double predictability(const Observer& observer, const Trajectory& trajectory);

}  // namespace legible
