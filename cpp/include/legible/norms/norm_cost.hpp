// NormCost: half the squared trajectory-norm distance to a reference, U = 1/2 ||xi - xi_ref||_M^2
// (M a TrajectoryNorm over all N waypoints). It is the prior a trajectory norm implies: with a
// zero reference it is the norm's own smoothness 1/2 ||xi||_M^2 (CHOMP's prior when its metric
// comes from a norm without a differencing matrix: coupled waypoints, user or learned time
// matrices), with a demonstration as reference the adaptation prior of §5.2.3
// (AdaptationPriorCost). With free translations both trajectories are first translated to start
// at 0 (Eq. 5.6), so adding a constant to xi changes nothing.
#pragma once

#include <string>

#include "legible/core/cost.hpp"
#include "legible/norms/trajectory_norm.hpp"

namespace legible {

class NormCost : public Cost {
 public:
  /// `reference` (N, dof) must match `norm` (N waypoints, dof for general norms).
  NormCost(TrajectoryNorm norm, Trajectory reference, std::string name);

  std::string name() const override { return name_; }
  using Cost::value;
  using Cost::valueAndGradient;
  std::unique_ptr<CostWorkspace> makeWorkspace() const override;
  double value(const Trajectory& trajectory, CostWorkspace& workspace) const override;
  /// Gradient M (xi - xi_ref) (with free translations, rows 1.. of M~ sigma(xi - xi_ref) and
  /// the start row their negative sum).
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                          CostWorkspace& workspace) const override;

  const TrajectoryNorm& norm() const { return norm_; }
  const Trajectory& reference() const { return reference_; }

 private:
  TrajectoryNorm norm_;
  Trajectory reference_;
  std::string name_;
};

}  // namespace legible
