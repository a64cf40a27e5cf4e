// KktProjectionStep: the constrained CHOMP update of thesis Eq. 4.16 as a StepRule.
//
// Eq. 4.16 = unconstrained step - zero-set projection - offset correction is the solution of
// the linearised problem of Eq. 4.13, whose optimality conditions (Eq. 4.15) are the KKT system
//     [ eta A   B^T ] [delta ]   [ -g ]
//     [   B      0  ] [lambda] = [ -b ]      (b = H[xi_i], B = dH/dxi at xi_i).
// We assemble that system sparsely (A expanded per joint: banded; B block-sparse in time) and
// factorise it with a sparse LDL^T, so the cost is linear in the number of waypoints; A^-1 and
// the dense B A^-1 B^T of the thesis's implementation (§4.2.5) are never formed.
//
// Robustness: the (2,2) block carries a tiny regularisation -eps I (a quasi-definite system,
// which LDL^T factorises for any ordering); iterative refinement against the unregularised
// system then recovers the exact step when B has full row rank. With redundant rows it still
// converges (the step is unique); with contradictory rows it yields the regularised
// least-squares step, never NaN, and `lastReport().feasible` is false (the caller maps that to
// PlanStatus::ConstraintsInfeasible).
//
// Constraints that pick a target from where the step is heading (Constraint::usesTrial, e.g. a
// DiscreteGoalSet) are linearised at xi about the target chosen from the unconstrained trial
// step, so the goal-set projection onto a finite set also works here, with path constraints
// and joint limits in the same KKT system.
//
// Far from nonlinear constraints (violation above 1e-3) the offset correction, the part of the
// step the KKT solve with g = 0 gives, is shortened until it reduces the violation: CHOMP's
// step control lengthens eta on a rejected trial, which shortens only the gradient part, so a
// Gauss-Newton correction that overshoots (an initial goal 0.7 rad off a grasp circle) would
// otherwise be rejected at every eta and the solve would stall before its first iteration
// (cpp/src/constraints/correction_backtracking.hpp). Near the constraints the step is Eq. 4.16
// exactly; `lastReport().correction_scale` says which fraction was taken.
//
// Inequalities (h <= 0) are handled by an active set (thesis §4.2.1 margin note), warm-started
// from the previous iteration and updated every iteration: violated linearised rows are added,
// the active row with the most negative multiplier is dropped, until the set is stable.
//
// The rule is stateless (step_rule.hpp): the factorisation, its pattern, the active set, the
// multipliers, the last report and the constraints' workspaces live in its StepWorkspace.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/SparseCholesky>

#include "legible/constraints/constraint.hpp"
#include "legible/chomp/step_rule.hpp"

namespace legible {

struct ProjectionOptions {
  /// Relative size of the (2,2)-block regularisation, scaled by |B|^2 / |eta A|.
  double regularization = 1e-7;
  /// Iterative-refinement passes against the unregularised KKT system.
  int refinement_steps = 10;
  /// Cap on active-set changes per iteration.
  int max_active_set_passes = 60;
  /// A linearised inequality row counts as violated above this value.
  double active_tolerance = 1e-10;
  /// The linearised constraints must hold to this (absolute) for the step to count as feasible.
  double feasibility_tolerance = 1e-8;
  /// Layout assumed by violation() before the first step: is the last waypoint free?
  bool free_goal = false;
};

/// Diagnostics of the last step.
struct ProjectionReport {
  bool feasible = true;           ///< linearised active constraints met to feasibility_tolerance
  double linearised_residual = 0; ///< max |B delta + b| over active rows (and violated inactive)
  int rows = 0;                   ///< constraint rows evaluated
  int active_rows = 0;            ///< rows in the final KKT system
  int active_inequalities = 0;
  int passes = 0;                 ///< active-set passes (KKT solves)
  double max_multiplier = 0.0;    ///< max |lambda|
  double correction_scale = 1.0;  ///< fraction of the offset correction taken (file comment)
};

class KktProjectionStep : public StepRule {
 public:
  /// Throws InvalidArgument for a null constraint.
  explicit KktProjectionStep(std::vector<ConstraintPtr> constraints,
                             ProjectionOptions options = {});

  std::string name() const override { return "kkt_projection"; }
  std::unique_ptr<StepWorkspace> makeWorkspace() const override;
  using StepRule::step;
  using StepRule::violation;
  /// Eq. 4.16 with the active set: writes delta (zero outside the free rows). Throws
  /// InvalidArgument if the metric does not match the free rows, or if the equality rows
  /// outnumber the free variables.
  void step(const StepContext& context, Trajectory& delta, StepWorkspace& workspace) const override;
  /// Largest violation over all constraints (max |h| for equalities, max(h, 0) otherwise).
  double violation(const Trajectory& trajectory, StepWorkspace& workspace) const override;

  /// The report of the last step taken with `workspace`.
  const ProjectionReport& lastReport(const StepWorkspace& workspace) const;
  const std::vector<ConstraintPtr>& constraints() const { return constraints_; }
  /// Multipliers lambda of the last step taken with `workspace`, one per evaluated row (0 for
  /// inactive rows).
  const Vector& multipliers(const StepWorkspace& workspace) const;

 private:
  struct Workspace;
  void extractBands(Workspace& w, const Metric& metric, int n, int dof) const;
  void evaluateAll(Workspace& w, const Trajectory& trajectory, const Trajectory& trial,
                   const FreeRows& free) const;
  void solveActive(Workspace& w, double eta, int n_vars) const;
  bool solveFactorised(Workspace& w, const Vector& rhs, Vector& solution) const;

  std::vector<ConstraintPtr> constraints_;
  ProjectionOptions options_;
};

}  // namespace legible
