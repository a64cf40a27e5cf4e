#include "legible/constraints/cost_bound_constraint.hpp"

#include <cmath>

namespace legible {

CostBoundConstraint::CostBoundConstraint(CostPtr cost, double bound, bool relative)
    : cost_(std::move(cost)), relative_(relative) {
  if (!cost_) throw InvalidArgument("cost must not be null");
  workspace_ = cost_->makeWorkspace();
  setBound(bound);
}

void CostBoundConstraint::setBound(double bound) {
  if (!std::isfinite(bound)) throw InvalidArgument("bound must be finite");
  if (relative_ && !(bound > 0.0)) throw InvalidArgument("a relative cost bound must be > 0");
  bound_ = bound;
}

int CostBoundConstraint::size(const FreeRows& free) const {
  free.check();
  return 1;
}

void CostBoundConstraint::evaluate(const Trajectory& trajectory, const FreeRows& free,
                                   ConstraintBlock& out) {
  size(free);
  gradient_.setZero(trajectory.rows(), trajectory.cols());
  const double value = cost_->valueAndGradient(trajectory, gradient_, *workspace_);
  out.value.resize(1);
  const double scale = relative_ ? 1.0 / bound_ : 1.0;
  out.value[0] = scale * (value - bound_);
  out.kind.assign(1, ConstraintKind::Inequality);
  out.clear();
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j)
      if (gradient_(i, j) != 0.0) out.jacobian.emplace_back(0, free.column(i, j), scale * gradient_(i, j));
}

}  // namespace legible
