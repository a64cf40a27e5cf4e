// AdaptationPriorCost: the prior of adaptation among obstacles (thesis §5.2.3): CHOMP
// minimises the adaptation norm U_prior = 1/2 ||xi - xi_D||_M^2 instead of the trajectory norm,
// plus U_obs. Subject to the endpoints its minimiser is the Hilbert-norm adaptation (Eq. 5.1),
// so without obstacles CHOMP returns the adaptation itself. It is a NormCost whose reference is
// the demonstration, plus the step metric that matches it.
#pragma once

#include <string>

#include "legible/norms/metric.hpp"
#include "legible/norms/norm_cost.hpp"

namespace legible {

class AdaptationPriorCost : public NormCost {
 public:
  /// `demonstration` (N, dof) must match `norm` (N waypoints, dof for general norms).
  AdaptationPriorCost(TrajectoryNorm norm, Trajectory demonstration,
                      std::string name = "adaptation_prior");

  /// The CHOMP step metric matching this prior: the free block M_ff of a time-only norm,
  /// TrajectoryNorm::metric() (then eta = 1 is a Newton step on the prior); the velocity metric for general norms,
  /// which a banded Metric cannot represent.
  Metric stepMetric() const;

  const Trajectory& demonstration() const { return reference(); }
};

}  // namespace legible
