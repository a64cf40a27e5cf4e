#include "legible/constraints/cost_bound_constraint.hpp"

#include <cmath>

namespace legible {

namespace {
struct CostBoundWorkspace : ConstraintWorkspace {
  std::unique_ptr<CostWorkspace> cost;
  Trajectory gradient;
};
}  // namespace

CostBoundConstraint::CostBoundConstraint(CostPtr cost, double bound, bool relative)
    : cost_(std::move(cost)), relative_(relative) {
  if (!cost_) throw InvalidArgument("cost must not be null");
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

std::unique_ptr<ConstraintWorkspace> CostBoundConstraint::makeWorkspace() const {
  auto w = std::make_unique<CostBoundWorkspace>();
  w->cost = cost_->makeWorkspace();
  return w;
}

void CostBoundConstraint::evaluate(const Trajectory& trajectory, const FreeRows& free,
                                   ConstraintBlock& out, ConstraintWorkspace& workspace) const {
  size(free);
  auto& w = workspaceAs<CostBoundWorkspace>(workspace, "CostBoundConstraint");
  w.gradient.setZero(trajectory.rows(), trajectory.cols());
  const double value = cost_->valueAndGradient(trajectory, w.gradient, *w.cost);
  out.value.resize(1);
  const double scale = relative_ ? 1.0 / bound_ : 1.0;
  out.value[0] = scale * (value - bound_);
  out.kind.assign(1, ConstraintKind::Inequality);
  out.clear();
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j)
      if (w.gradient(i, j) != 0.0) out.jacobian.emplace_back(0, free.column(i, j), scale * w.gradient(i, j));
}

}  // namespace legible
