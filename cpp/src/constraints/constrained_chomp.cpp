#include "legible/constraints/constrained_chomp.hpp"

#include <sstream>

#include "legible/constraints/discrete_goal_set.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "legible/constraints/goal_set.hpp"
#include "legible/constraints/joint_limit_constraint.hpp"
#include "legible/constraints/kkt_projection_step.hpp"
#include "legible/constraints/path_constraints.hpp"
#include "legible/robot/robot_model.hpp"

namespace legible {

Projection projectionFromString(const std::string& name) {
  if (name == "kkt") return Projection::Kkt;
  if (name == "goal_set") return Projection::GoalSet;
  throw InvalidArgument("projection must be 'kkt' or 'goal_set', got '" + name + "'");
}

StepRulePtr makeProjectionRule(const RobotModel& robot, std::vector<ConstraintPtr> constraints,
                               bool free_goal, bool joint_limits, Projection projection) {
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    if (!constraints[c]) throw InvalidArgument("constraints[" + std::to_string(c) + "] is None");
    const RobotModel* owner = constraints[c]->robotModel();
    if (owner && owner != &robot)
      throw InvalidArgument("constraints[" + std::to_string(c) + "] ('" + constraints[c]->name() +
                            "') was built for robot '" + owner->name() +
                            "', not for the planned robot '" + robot.name() + "'");
  }
  if (projection == Projection::GoalSet) {
    if (!free_goal) throw InvalidArgument("projection='goal_set' (Eq. 4.19) needs a goal set");
    return std::make_shared<GoalSetStep>(std::move(constraints));
  }
  if (joint_limits)
    constraints.push_back(
        std::make_shared<JointLimitConstraint>(robot.lowerLimits(), robot.upperLimits()));
  ProjectionOptions options;
  options.free_goal = free_goal;
  return std::make_shared<KktProjectionStep>(std::move(constraints), options);
}

Result solveConstrainedChomp(ChompProblem problem, const std::vector<ConstraintPtr>& constraints,
                             bool joint_limits, Projection projection, const ChompOptions& options) {
  if (!problem.robot) throw InvalidArgument("robot must not be null");
  validate(options);
  const bool free_goal = problem.free_goal;
  if (problem.initial.cols() != problem.robot->dof())
    throw InvalidArgument("initial must have " + std::to_string(problem.robot->dof()) + " columns");
  if (problem.initial.rows() < 3) throw InvalidArgument("initial must have at least 3 waypoints");
  problem.step_rule = makeProjectionRule(*problem.robot, constraints, free_goal, joint_limits, projection);
  for (const ConstraintPtr& c : constraints)
    if (const auto* region = dynamic_cast<const GoalRegionConstraint*>(c.get()); region && region->region().empty()) {
      Result result;
      result.trajectory = problem.initial;
      result.status = PlanStatus::GoalUnreachable;
      result.message = "the goal region is empty";
      return result;
    }
  // Fail early (with the constraint's message) on layouts a constraint cannot act on.
  const FreeRows free = FreeRows::of(problem.initial, free_goal);
  int equalities = 0;
  for (const ConstraintPtr& c : constraints) {
    ConstraintBlock block;
    c->evaluate(problem.initial, free, block);
    for (ConstraintKind k : block.kind) equalities += k == ConstraintKind::Equality;
  }
  if (equalities > free.variables())
    throw InvalidArgument("constraints have " + std::to_string(equalities) +
                          " equality rows but the trajectory has only " +
                          std::to_string(free.variables()) + " free variables");
  // Path constraints act on the free rows, so the fixed endpoints must already meet them, and
  // so must every member of a finite goal set (the free endpoint ends on one).
  for (const ConstraintPtr& c : constraints) {
    auto* path = dynamic_cast<PathConstraint*>(c.get());
    if (!path) continue;
    Vector value(path->rowsPerWaypoint());
    for (const ConstraintPtr& g : constraints) {
      const auto* set = dynamic_cast<const DiscreteGoalSet*>(g.get());
      if (!set) continue;
      for (int m = 0; m < set->count(); ++m) {
        path->evaluateConfiguration(set->goals().row(m).transpose(), value, nullptr);
        if (value.lpNorm<Eigen::Infinity>() > 1e-6) {
          Result result;
          result.trajectory = problem.initial;
          result.status = PlanStatus::ConstraintsInfeasible;
          std::ostringstream os;
          os << "goal_set[" << m << "] violates constraint '" << c->name() << "' by "
             << value.lpNorm<Eigen::Infinity>();
          result.message = os.str();
          result.constraint_violation = value.lpNorm<Eigen::Infinity>();
          return result;
        }
      }
    }
    for (int row : {0, static_cast<int>(problem.initial.rows()) - 1}) {
      if (row > 0 && free_goal) continue;
      path->evaluateConfiguration(problem.initial.row(row).transpose(), value, nullptr);
      if (value.lpNorm<Eigen::Infinity>() > 1e-6) {
        Result result;
        result.trajectory = problem.initial;
        result.status = PlanStatus::ConstraintsInfeasible;
        std::ostringstream os;
        os << "the " << (row == 0 ? "start" : "goal") << " violates constraint '" << c->name()
           << "' by " << value.lpNorm<Eigen::Infinity>();
        result.message = os.str();
        result.constraint_violation = value.lpNorm<Eigen::Infinity>();
        return result;
      }
    }
  }
  Result result = solveChomp(problem, options);
  if (result.constraint_violation > 1e-6 && result.status != PlanStatus::StartInCollision) {
    result.status = PlanStatus::ConstraintsInfeasible;
    result.success = false;
    std::ostringstream os;
    os << "constraints not met: violation " << result.constraint_violation << " (" << result.message << ")";
    result.message = os.str();
  }
  return result;
}


Result solveGoalSetChomp(ChompProblem problem, const Vector& start, const std::optional<Vector>& goal,
                         int n_waypoints, const std::vector<ConstraintPtr>& constraints, bool joint_limits,
                         Projection projection, const ChompOptions& options) {
  if (!problem.robot) throw InvalidArgument("robot must not be null");
  requireVector(start, problem.robot->dof(), "start");
  if (n_waypoints < 3) throw InvalidArgument("n_waypoints must be >= 3, got " + std::to_string(n_waypoints));
  auto unreachable = [&](const std::string& why) {
    Result r;
    r.trajectory = Trajectory(n_waypoints, start.size());
    r.trajectory.rowwise() = start.transpose();
    r.status = PlanStatus::GoalUnreachable;
    r.message = why;
    return r;
  };
  std::optional<Vector> target = goal;
  for (const ConstraintPtr& c : constraints)
    if (const auto* region = dynamic_cast<const GoalRegionConstraint*>(c.get()); region && region->region().empty())
      return unreachable("the goal region is empty");
  if (!target) {
    for (const ConstraintPtr& c : constraints)
      if (const auto* set = dynamic_cast<const DiscreteGoalSet*>(c.get())) {
        target = Vector(set->goals().row(set->nearest(start)).transpose());
        break;
      }
  }
  if (!target) {
    for (const ConstraintPtr& c : constraints)
      if (auto* region = dynamic_cast<GoalRegionConstraint*>(c.get())) {
        target = solveGoalRegionIk(*region, start);
        if (!target) return unreachable("no configuration reaches the goal region (IK failed)");
        break;
      }
  }
  if (!target)
    throw InvalidArgument("goal is required unless goal_set contains a GoalRegion (its IK gives the initial goal) or goal configurations");
  requireVector(*target, problem.robot->dof(), "goal");
  problem.initial = straightLine(start, *target, n_waypoints);
  problem.free_goal = true;
  return solveConstrainedChomp(std::move(problem), constraints, joint_limits, projection, options);
}

}  // namespace legible
