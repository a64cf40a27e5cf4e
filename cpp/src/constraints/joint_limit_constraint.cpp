#include "legible/constraints/joint_limit_constraint.hpp"

#include <cmath>

namespace legible {

JointLimitConstraint::JointLimitConstraint(Vector lower, Vector upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.size() != upper_.size() || lower_.size() == 0)
    throw InvalidArgument("joint limits: lower and upper must be non-empty and of equal size, got " +
                          std::to_string(lower_.size()) + " and " + std::to_string(upper_.size()));
  for (Eigen::Index j = 0; j < lower_.size(); ++j) {
    if (std::isnan(lower_[j]) || std::isnan(upper_[j]) || lower_[j] > upper_[j])
      throw InvalidArgument("joint limits: need lower <= upper for joint " + std::to_string(j));
    if (std::isfinite(lower_[j])) bounded_lower_.push_back(static_cast<int>(j));
    if (std::isfinite(upper_[j])) bounded_upper_.push_back(static_cast<int>(j));
  }
}

void JointLimitConstraint::checkDof(const FreeRows& free) const {
  if (free.dof != lower_.size())
    throw InvalidArgument("joint_limits constraint is for " + std::to_string(lower_.size()) +
                          " joints; trajectory has " + std::to_string(free.dof) + " columns");
}

int JointLimitConstraint::size(const FreeRows& free) const {
  checkDof(free);
  return free.count() * static_cast<int>(bounded_lower_.size() + bounded_upper_.size());
}

void JointLimitConstraint::evaluate(const Trajectory& trajectory, const FreeRows& free,
                                    ConstraintBlock& out, ConstraintWorkspace&) const {
  const int k = size(free);
  out.value.resize(k);
  out.kind.assign(k, ConstraintKind::Inequality);
  out.clear();
  int row = 0;
  for (int i = free.first; i <= free.last; ++i) {
    for (int j : bounded_upper_) {
      out.value[row] = trajectory(i, j) - upper_[j];
      out.jacobian.emplace_back(row++, free.column(i, j), 1.0);
    }
    for (int j : bounded_lower_) {
      out.value[row] = lower_[j] - trajectory(i, j);
      out.jacobian.emplace_back(row++, free.column(i, j), -1.0);
    }
  }
}

}  // namespace legible
