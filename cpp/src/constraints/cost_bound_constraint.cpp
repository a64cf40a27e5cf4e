#include "legible/cost_bound_constraint.hpp"

#include <cmath>

namespace legible {

CostBoundConstraint::CostBoundConstraint(CostPtr cost, double bound) : cost_(std::move(cost)) {
  if (!cost_) throw InvalidArgument("cost must not be null");
  setBound(bound);
}

void CostBoundConstraint::setBound(double bound) {
  if (!std::isfinite(bound)) throw InvalidArgument("bound must be finite");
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
  const double value = cost_->valueAndGradient(trajectory, gradient_);
  out.value.resize(1);
  out.value[0] = value - bound_;
  out.kind.assign(1, ConstraintKind::Inequality);
  out.clear();
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j)
      if (gradient_(i, j) != 0.0) out.jacobian.emplace_back(0, free.column(i, j), gradient_(i, j));
}

}  // namespace legible
