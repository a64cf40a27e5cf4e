#include "legible/constraints/constraint.hpp"

#include <algorithm>
#include <cmath>

namespace legible {

FreeRows FreeRows::of(const Trajectory& trajectory, bool free_goal) {
  FreeRows free;
  free.rows = static_cast<int>(trajectory.rows());
  free.dof = static_cast<int>(trajectory.cols());
  free.first = 1;
  free.last = free_goal ? free.rows - 1 : free.rows - 2;
  return free;
}

void FreeRows::check() const {
  if (rows < 2 || dof < 1)
    throw InvalidArgument("trajectory must have at least 2 waypoints and 1 dof, got (" +
                          std::to_string(rows) + ", " + std::to_string(dof) + ")");
  if (first < 0 || last >= rows || first > last)
    throw InvalidArgument("free rows [" + std::to_string(first) + ", " + std::to_string(last) +
                          "] must be a non-empty range inside [0, " + std::to_string(rows - 1) +
                          "]");
}

ConstraintScratch::ConstraintScratch(const std::vector<ConstraintPtr>& constraints)
    : blocks(constraints.size()) {
  workspaces.reserve(constraints.size());
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    if (!constraints[c]) throw InvalidArgument("constraints[" + std::to_string(c) + "] is null");
    workspaces.push_back(constraints[c]->makeWorkspace());
  }
}

SparseMatrix constraintJacobian(const Constraint& constraint, const Trajectory& trajectory,
                                const FreeRows& free) {
  ConstraintBlock block;
  constraint.evaluate(trajectory, free, block);
  SparseMatrix jacobian(block.value.size(), free.variables());
  jacobian.setFromTriplets(block.jacobian.begin(), block.jacobian.end());
  return jacobian;
}

double constraintViolation(const ConstraintBlock& block) {
  double worst = 0.0;
  for (Eigen::Index r = 0; r < block.value.size(); ++r) {
    const double h = block.value[r];
    const double v = block.kind[r] == ConstraintKind::Equality ? std::abs(h) : std::max(h, 0.0);
    if (!(v <= worst)) worst = v;  // also propagates NaN as a violation
  }
  return worst;
}

double worstViolation(const std::vector<ConstraintPtr>& constraints,
                      const Trajectory& trajectory, const FreeRows& free,
                      ConstraintScratch& scratch) {
  free.check();
  checkTrajectoryLayout(trajectory, free, "trajectory");
  if (scratch.blocks.size() != constraints.size() || scratch.workspaces.size() != constraints.size())
    throw InvalidArgument("constraint scratch was made for " + std::to_string(scratch.workspaces.size()) +
                          " constraints, not " + std::to_string(constraints.size()));
  double worst = 0.0;
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    constraints[c]->evaluate(trajectory, free, scratch.blocks[c], *scratch.workspaces[c]);
    worst = std::max(worst, constraintViolation(scratch.blocks[c]));
  }
  return worst;
}

void checkTrajectoryLayout(const Trajectory& trajectory, const FreeRows& free,
                           const std::string& arg) {
  if (trajectory.rows() != free.rows || trajectory.cols() != free.dof)
    throw InvalidArgument(arg + " must have shape (" + std::to_string(free.rows) + ", " +
                          std::to_string(free.dof) + "), got (" +
                          std::to_string(trajectory.rows()) + ", " +
                          std::to_string(trajectory.cols()) + ")");
  requireFinite(trajectory, arg);
}

}  // namespace legible
