// SmoothnessCost: the predictability prior C = 1/2 * integral |xi'|^2 dt (Eq. 3.7) in the
// discretisation of Eq. 4.7 (see metric.hpp: dt = 1 / (N - 1)), so that over the free rows
// C = 1/2 x^T A x + x^T b + c exactly. With per-joint weights it is C_W (Eq. 5.20); built from
// an acceleration or jerk metric it penalises those derivatives instead.
#pragma once

#include <string>

#include "legible/core/cost.hpp"
#include "legible/norms/metric.hpp"

namespace legible {

class SmoothnessCost : public Cost {
 public:
  /// `metric` must carry its differencing matrix (Metric::hasDifferencing()); the cost is
  /// 1/2 * sum_j w_j |K xi_j|^2 over whole trajectories of metric.trajectoryLength() rows.
  explicit SmoothnessCost(Metric metric, std::string name = "smoothness");

  std::string name() const override { return name_; }
  using Cost::value;
  using Cost::valueAndGradient;
  std::unique_ptr<CostWorkspace> makeWorkspace() const override;
  double value(const Trajectory& trajectory, CostWorkspace& workspace) const override;
  /// Gradient K^T W K xi. For the velocity metric its interior rows are -dt * xi'' with
  /// xi'' the central second difference / dt^2: the discrete form of the functional
  /// gradient -xi'' of §5.1 (the Euclidean gradient of a sum over waypoints carries dt).
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                          CostWorkspace& workspace) const override;

  const Metric& metric() const { return metric_; }

 private:
  void check(const Trajectory& trajectory) const;
  Metric metric_;
  std::string name_;
};

}  // namespace legible
