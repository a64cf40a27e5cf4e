#include "legible/constraints/linear_constraint.hpp"

namespace legible {

namespace {
struct LinearWorkspace : ConstraintWorkspace {
  Vector x;
};
}  // namespace

LinearConstraint::LinearConstraint(SparseMatrix G, Vector c, ConstraintKind kind, std::string name)
    : G_(std::move(G)), c_(std::move(c)), kind_(kind), name_(std::move(name)) {
  if (G_.rows() != c_.size())
    throw InvalidArgument(name_ + ": G has " + std::to_string(G_.rows()) + " rows but c has " +
                          std::to_string(c_.size()) + " entries");
  requireFinite(c_, name_ + ": c");
}

int LinearConstraint::size(const FreeRows& free) const {
  if (free.variables() != G_.cols())
    throw InvalidArgument(name_ + ": G has " + std::to_string(G_.cols()) +
                          " columns but the trajectory has " + std::to_string(free.variables()) +
                          " free variables");
  return static_cast<int>(G_.rows());
}

std::unique_ptr<ConstraintWorkspace> LinearConstraint::makeWorkspace() const {
  return std::make_unique<LinearWorkspace>();
}

void LinearConstraint::evaluate(const Trajectory& trajectory, const FreeRows& free,
                                ConstraintBlock& out, ConstraintWorkspace& workspace) const {
  const int k = size(free);
  Vector& x = workspaceAs<LinearWorkspace>(workspace, name_.c_str()).x;
  x.resize(free.variables());
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j) x[free.column(i, j)] = trajectory(i, j);
  out.value = G_ * x - c_;
  out.kind.assign(k, kind_);
  out.clear();
  for (int r = 0; r < G_.outerSize(); ++r)
    for (SparseMatrix::InnerIterator it(G_, r); it; ++it)
      out.jacobian.emplace_back(r, static_cast<int>(it.col()), it.value());
}

}  // namespace legible
