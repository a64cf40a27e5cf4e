// StepRule: how the CHOMP solver turns a gradient into an update. The default is the plain
// natural-gradient step of Eq. 4.12; constraint projection (Eq. 4.16, goal sets Eq. 4.19) and
// the trust region (Eqs. 6.12-6.20) are other rules. The solver stays free of branches for them.
#pragma once

#include <memory>
#include <string>

#include "legible/norms/metric.hpp"
#include "legible/core/types.hpp"

namespace legible {

/// What a rule sees at one iteration. Rows [first_free, last_free] of the trajectory are the
/// free variables (the interior, plus the last row for goal sets); `metric` is over them.
struct StepContext {
  const Trajectory& trajectory;  ///< current xi, (N, dof)
  const Trajectory& gradient;    ///< dU/dxi, (N, dof); only free rows are meaningful
  const Metric& metric;          ///< A over the free rows
  double eta = 1.0;              ///< step regulariser: the step is 1/eta times A^-1 g
  int first_free = 1;
  int last_free = 0;
};

class StepRule {
 public:
  virtual ~StepRule() = default;
  virtual std::string name() const = 0;
  /// Writes the update into `delta` (N, dof; zero outside the free rows): xi <- xi + delta.
  virtual void step(const StepContext& context, Trajectory& delta) = 0;
  /// Stationarity residual at context.trajectory when the rule knows a better one than the
  /// solver's default (the A-norm of its step scaled by eta, chomp_solver.hpp); -1 otherwise.
  virtual double stationarity(const StepContext& context) { (void)context; return -1.0; }
  /// Largest constraint violation at `trajectory` (0 for unconstrained rules).
  virtual double violation(const Trajectory& trajectory) const { (void)trajectory; return 0.0; }
};

using StepRulePtr = std::shared_ptr<StepRule>;

}  // namespace legible
