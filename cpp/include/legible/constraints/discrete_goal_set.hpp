// DiscreteGoalSet: a configuration-space goal set given as a finite list of goal
// configurations g_1..g_k (thesis §4.2.3: "a list or a manifold given by a function").
//
// The goal-set update of Eq. 4.19 projects the end configuration after the unconstrained step
// onto the goal set and smooths the correction back linearly. The Euclidean projection onto a
// finite set is its member nearest that trial endpoint, so inside a projection step the
// constraint is h(xi) = xi(1) - g_c with c = argmin_m |trial end - g_m| (evaluateTowards; the
// Jacobian is I on the last waypoint). Because h is linear, one step lands the endpoint exactly
// on g_c, and a later step may move it to another member when the gradient pulls it there.
// Choosing the member nearest the *current* endpoint instead would never let it leave its
// first goal. Outside a step (evaluate, violations) the target is the member nearest the
// current endpoint, so the violation is the distance to the set.
#pragma once

#include <string>

#include "legible/constraints/constraint.hpp"

namespace legible {

class DiscreteGoalSet : public Constraint {
 public:
  /// `goals` is (k, dof), one goal configuration per row. Throws InvalidArgument naming
  /// "goal_set" for k = 0, dof = 0 or non-finite entries.
  explicit DiscreteGoalSet(RowMatrix goals);

  std::string name() const override { return "discrete_goal_set"; }
  /// dof rows on the last waypoint; throws InvalidArgument for a dof mismatch or a fixed goal.
  int size(const FreeRows& free) const override;
  using Constraint::evaluate;
  using Constraint::evaluateTowards;
  /// h = xi(1) - (member nearest the current endpoint).
  void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                ConstraintWorkspace& workspace) const override;
  bool usesTrial() const override { return true; }
  /// h = xi(1) - (member nearest the trial endpoint).
  void evaluateTowards(const Trajectory& trajectory, const Trajectory& trial,
                       const FreeRows& free, ConstraintBlock& out,
                       ConstraintWorkspace& workspace) const override;

  const RowMatrix& goals() const { return goals_; }
  int count() const { return static_cast<int>(goals_.rows()); }
  int dof() const { return static_cast<int>(goals_.cols()); }
  /// Index of the member nearest q (Euclidean; the lowest index on ties). Throws
  /// InvalidArgument unless q has dof finite entries.
  int nearest(const Eigen::Ref<const Vector>& q) const;
  /// Euclidean distance from q to the set.
  double distance(const Eigen::Ref<const Vector>& q) const;
  /// The member evaluate() linearises about: the one nearest the endpoint of `trajectory`.
  int target(const Trajectory& trajectory, const FreeRows& free) const;

 private:
  void fill(const Trajectory& trajectory, const FreeRows& free, int target,
            ConstraintBlock& out) const;

  RowMatrix goals_;
};

}  // namespace legible
