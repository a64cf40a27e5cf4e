// Goal sets (thesis §4.2.3): the last waypoint becomes a free variable (ChompProblem::free_goal,
// Metric::velocity(n, true)) and constraints act on it only, H[xi] = H_1(xi(1)).
//
// GoalSetStep is the specialised update of Eq. 4.19: take the unconstrained step, project the
// end configuration onto the linearised goal constraint with the Euclidean metric of
// configuration space, and smooth that correction back along the trajectory with the last
// column of A^-1, which interpolates linearly from 0 at the start to 1 at the goal. It equals
// the general projection of Eq. 4.16 (KktProjectionStep) for endpoint constraints; a test shows
// it. Two notes: (1) the offset term enters with a minus sign (the thesis prints "+" in
// Eq. 4.19; Eq. 4.16 and the derivation give "-", which the test confirms); (2) with per-joint
// weights W (Eq. 5.20) the endpoint projection is Euclidean in the W^-1-weighted norm, which
// reduces to the thesis's form for W = I; (3) far from a nonlinear goal set the offset term is
// shortened until it reduces the violation, because the solver's step control shortens only
// the gradient part (cpp/src/constraints/correction_backtracking.hpp).
#pragma once

#include <functional>
#include <vector>

#include "legible/constraints/constraint.hpp"
#include "legible/chomp/step_rule.hpp"

namespace legible {

/// A configuration-space goal manifold {q : f(q) = 0} (or f(q) <= 0) given by a function and
/// its Jacobian, acting on the last waypoint.
class ConfigurationGoalConstraint : public Constraint {
 public:
  /// f(q, value, jacobian) must resize and fill value (k) and jacobian (k x dof).
  using Function = std::function<void(const Vector& q, Vector& value, RowMatrix& jacobian)>;
  /// Throws InvalidArgument for an empty function, k < 1 or dof < 1.
  ConfigurationGoalConstraint(Function f, int k, int dof,
                              ConstraintKind kind = ConstraintKind::Equality,
                              std::string name = "configuration_goal");
  /// The hyperplane set G q = c (k x dof).
  static std::shared_ptr<ConfigurationGoalConstraint> linear(const RowMatrix& G, const Vector& c);

  std::string name() const override { return name_; }
  int size(const FreeRows& free) const override;
  /// Holds q, f(q) and its Jacobian.
  std::unique_ptr<ConstraintWorkspace> makeWorkspace() const override;
  using Constraint::evaluate;
  void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                ConstraintWorkspace& workspace) const override;

 private:
  Function f_;
  int k_, dof_;
  ConstraintKind kind_;
  std::string name_;
};

/// Throws InvalidArgument unless `free` has a free goal (goal constraints need one).
void requireFreeGoal(const FreeRows& free, const std::string& constraint_name);

/// Eq. 4.19 as a StepRule, for equality and inequality constraints on the last waypoint only
/// (inequalities by a small active set on the k x k endpoint system). Constraints are
/// linearised with Constraint::evaluateTowards at the unconstrained trial step, so a
/// DiscreteGoalSet projects onto the member nearest the trial endpoint. Far from a nonlinear
/// goal set the offset correction is shortened until it reduces the violation (file comment of
/// cpp/src/constraints/correction_backtracking.hpp); near it the step is Eq. 4.19 exactly.
class GoalSetStep : public StepRule {
 public:
  explicit GoalSetStep(std::vector<ConstraintPtr> goal_constraints, double regularization = 1e-12);

  std::string name() const override { return "goal_set"; }
  /// Holds the constraints' workspaces, the smoothing column and the last residual.
  std::unique_ptr<StepWorkspace> makeWorkspace() const override;
  using StepRule::step;
  using StepRule::violation;
  /// Throws InvalidArgument if the last waypoint is not free or a constraint acts elsewhere.
  void step(const StepContext& context, Trajectory& delta, StepWorkspace& workspace) const override;
  double violation(const Trajectory& trajectory, StepWorkspace& workspace) const override;
  /// Largest |B~ dq + b| over the active rows after the last step taken with `workspace`
  /// (0 up to round-off when the whole offset correction was taken).
  double lastLinearisedResidual(const StepWorkspace& workspace) const;
  /// The fraction of the offset correction the last step took (1 but far from a nonlinear
  /// goal set; correction_backtracking.hpp in cpp/src/constraints).
  double lastCorrectionScale(const StepWorkspace& workspace) const;

 private:
  struct Workspace;
  std::vector<ConstraintPtr> constraints_;
  double regularization_;
};

}  // namespace legible
