// CostBoundConstraint: the scalar inequality C[xi] <= beta on a cost functional, one row with a
// dense Jacobian (the cost's gradient over the free variables). Projected by KktProjectionStep
// it is the trust region of thesis Eqs. 6.12-6.20: inactive, the step is the plain natural
// gradient step (Eq. 6.18); active, it is the projection of Eq. 6.20 (an instance of Eq. 4.16).
#pragma once

#include "legible/constraints/constraint.hpp"
#include "legible/core/cost.hpp"

namespace legible {

class CostBoundConstraint : public Constraint {
 public:
  /// h = C - bound, or (C - bound) / bound when `relative` (bound > 0), so that a violation
  /// tolerance tol means C <= bound (1 + tol). Throws InvalidArgument for a null cost, a
  /// non-finite bound, or a relative bound <= 0.
  CostBoundConstraint(CostPtr cost, double bound, bool relative = false);
  std::string name() const override { return "cost_bound(" + cost_->name() + ")"; }
  int size(const FreeRows& free) const override;
  /// Holds the cost's workspace and its gradient.
  std::unique_ptr<ConstraintWorkspace> makeWorkspace() const override;
  using Constraint::evaluate;
  void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                ConstraintWorkspace& workspace) const override;
  double bound() const { return bound_; }
  bool relative() const { return relative_; }
  const CostPtr& cost() const { return cost_; }
  void setBound(double bound);

 private:
  CostPtr cost_;
  double bound_;
  bool relative_;
};

}  // namespace legible
