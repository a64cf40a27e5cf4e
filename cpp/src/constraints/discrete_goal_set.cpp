#include "legible/constraints/discrete_goal_set.hpp"

#include <limits>

#include "legible/constraints/goal_set.hpp"

namespace legible {

DiscreteGoalSet::DiscreteGoalSet(RowMatrix goals) : goals_(std::move(goals)) {
  if (goals_.rows() < 1 || goals_.cols() < 1)
    throw InvalidArgument("goal_set must be a (k, dof) array with k >= 1 goals and dof >= 1, got (" +
                          std::to_string(goals_.rows()) + ", " + std::to_string(goals_.cols()) + ")");
  requireFinite(goals_, "goal_set");
}

int DiscreteGoalSet::size(const FreeRows& free) const {
  if (free.dof != dof())
    throw InvalidArgument("goal_set has " + std::to_string(dof()) +
                          " columns but the trajectory has " + std::to_string(free.dof) + " joints");
  requireFreeGoal(free, name());
  return dof();
}

int DiscreteGoalSet::nearest(const Eigen::Ref<const Vector>& q) const {
  if (q.size() != dof())
    throw InvalidArgument("q must have " + std::to_string(dof()) + " entries, got " +
                          std::to_string(q.size()));
  if (!q.allFinite()) throw InvalidArgument("q must be finite");
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int m = 0; m < count(); ++m) {
    const double d = (goals_.row(m).transpose() - q).squaredNorm();
    if (d < best_d) best_d = d, best = m;
  }
  return best;
}

double DiscreteGoalSet::distance(const Eigen::Ref<const Vector>& q) const {
  return (goals_.row(nearest(q)).transpose() - q).norm();
}

int DiscreteGoalSet::target(const Trajectory& trajectory, const FreeRows& free) const {
  size(free);
  checkTrajectoryLayout(trajectory, free, "trajectory");
  return nearest(trajectory.row(free.last).transpose());
}

void DiscreteGoalSet::fill(const Trajectory& trajectory, const FreeRows& free, int target,
                           ConstraintBlock& out) const {
  const int dof = free.dof;
  out.value = trajectory.row(free.last).transpose() - goals_.row(target).transpose();
  out.kind.assign(dof, ConstraintKind::Equality);
  out.clear();
  for (int j = 0; j < dof; ++j) out.jacobian.emplace_back(j, free.column(free.last, j), 1.0);
}

void DiscreteGoalSet::evaluate(const Trajectory& trajectory, const FreeRows& free,
                               ConstraintBlock& out, ConstraintWorkspace&) const {
  size(free);
  fill(trajectory, free, nearest(trajectory.row(free.last).transpose()), out);
}

void DiscreteGoalSet::evaluateTowards(const Trajectory& trajectory, const Trajectory& trial,
                                      const FreeRows& free, ConstraintBlock& out,
                                      ConstraintWorkspace&) const {
  size(free);
  if (trial.rows() != free.rows || trial.cols() != free.dof)
    throw InvalidArgument("trial trajectory must have the trajectory's shape");
  fill(trajectory, free, nearest(trial.row(free.last).transpose()), out);
}

}  // namespace legible
