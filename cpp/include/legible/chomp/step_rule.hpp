// StepRule: how the CHOMP solver turns a gradient into an update. The default is the plain
// natural-gradient step of Eq. 4.12; constraint projection (Eq. 4.16, goal sets Eq. 4.19) and
// the trust region (Eqs. 6.12-6.20) are other rules. The solver stays free of branches for them.
//
// Rules are stateless, as costs and constraints are: a rule holds only what defines it (its
// constraints, options, a bound), and everything a solve carries from one step to the next (a
// KKT factorisation and its pattern, an active set warm start, the multipliers, a trust
// region's anchor and counters, the constraints' workspaces) lives in a StepWorkspace the rule
// creates with makeWorkspace(). The run that iterates owns the workspace (ChompRun, one per
// solve), so one rule, and the problem holding it, can be solved by several threads at once.
// The forms without a workspace create a temporary one (no warm start; not for loops).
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

/// What one solve of a StepRule carries between steps (subclassed by each rule that needs it).
class StepWorkspace {
 public:
  virtual ~StepWorkspace() = default;
};

class StepRule {
 public:
  virtual ~StepRule() = default;
  virtual std::string name() const = 0;
  /// A fresh workspace for one solve with this rule (default: an empty one).
  virtual std::unique_ptr<StepWorkspace> makeWorkspace() const { return std::make_unique<StepWorkspace>(); }
  /// Writes the update into `delta` (N, dof; zero outside the free rows): xi <- xi + delta.
  /// `workspace` must come from this rule's makeWorkspace().
  virtual void step(const StepContext& context, Trajectory& delta, StepWorkspace& workspace) const = 0;
  /// Stationarity residual at context.trajectory when the rule knows a better one than the
  /// solver's default (the A-norm of its step scaled by eta, chomp_solver.hpp); -1 otherwise.
  virtual double stationarity(const StepContext& context, StepWorkspace& workspace) const {
    (void)context, (void)workspace;
    return -1.0;
  }
  /// Largest constraint violation at `trajectory` (0 for unconstrained rules).
  virtual double violation(const Trajectory& trajectory, StepWorkspace& workspace) const {
    (void)trajectory, (void)workspace;
    return 0.0;
  }

  /// The same with a temporary workspace.
  void step(const StepContext& context, Trajectory& delta) const { step(context, delta, *makeWorkspace()); }
  double violation(const Trajectory& trajectory) const { return violation(trajectory, *makeWorkspace()); }
};

using StepRulePtr = std::shared_ptr<const StepRule>;

/// `workspace` as the workspace type `W` of a step rule; throws InvalidArgument when it came
/// from another rule's makeWorkspace().
template <typename W>
W& workspaceAs(StepWorkspace& workspace, const char* rule) {
  auto* w = dynamic_cast<W*>(&workspace);
  if (!w) throw InvalidArgument(std::string("the workspace passed to ") + rule + " was not made by it");
  return *w;
}
template <typename W>
const W& workspaceAs(const StepWorkspace& workspace, const char* rule) {
  return workspaceAs<W>(const_cast<StepWorkspace&>(workspace), rule);
}

}  // namespace legible
