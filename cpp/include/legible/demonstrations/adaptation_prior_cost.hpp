// AdaptationPriorCost: the prior of adaptation among obstacles (thesis §5.2.3): CHOMP
// minimises the adaptation norm U_prior = 1/2 ||xi - xi_D||_M^2 instead of the trajectory norm,
// plus U_obs. Subject to the endpoints its minimiser is the Hilbert-norm adaptation (Eq. 5.1),
// so without obstacles CHOMP returns the adaptation itself.
#pragma once

#include <string>

#include "legible/core/cost.hpp"
#include "legible/norms/metric.hpp"
#include "legible/norms/trajectory_norm.hpp"

namespace legible {

class AdaptationPriorCost : public Cost {
 public:
  /// `demonstration` (N, dof) must match `norm` (N waypoints, dof for general norms).
  AdaptationPriorCost(TrajectoryNorm norm, Trajectory demonstration,
                      std::string name = "adaptation_prior");

  std::string name() const override { return name_; }
  using Cost::value;
  using Cost::valueAndGradient;
  std::unique_ptr<CostWorkspace> makeWorkspace() const override;
  double value(const Trajectory& trajectory, CostWorkspace& workspace) const override;
  /// Gradient M (xi - xi_D) (with free translations, rows 1.. of M~ sigma(xi - xi_D) and the
  /// start row their negative sum).
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                          CostWorkspace& workspace) const override;

  /// The CHOMP step metric matching this prior: the free block M_ff of a time-only norm,
  /// TrajectoryNorm::metric() (then eta = 1 is a Newton step on the prior); the velocity metric for general norms,
  /// which a banded Metric cannot represent.
  Metric stepMetric() const;

  const TrajectoryNorm& norm() const { return norm_; }
  const Trajectory& demonstration() const { return demonstration_; }

 private:
  TrajectoryNorm norm_;
  Trajectory demonstration_;
  std::string name_;
};

}  // namespace legible
