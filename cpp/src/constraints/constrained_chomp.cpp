#include "legible/constraints/constrained_chomp.hpp"

#include "legible/chomp/plan.hpp"
#include "legible/constraints/goal_set.hpp"
#include "legible/constraints/joint_limit_constraint.hpp"
#include "legible/constraints/kkt_projection_step.hpp"
#include "legible/constraints/path_constraints.hpp"
#include "legible/robot/robot_model.hpp"

namespace legible {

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

namespace {

TrajectoryProblem fromChomp(const ChompProblem& c, const std::vector<ConstraintPtr>& constraints, bool free_goal,
                            bool joint_limits, Projection projection) {
  TrajectoryProblem p;
  p.robot = c.robot;
  p.scene = c.scene;
  p.sdf = c.sdf;
  p.metric = c.metric;
  p.prior = c.prior;
  p.costs = c.extra_costs;
  (free_goal ? p.goal_set : p.constraints) = constraints;
  p.joint_limits = joint_limits;
  p.projection = projection;
  return p;
}

}  // namespace

Result solveConstrainedChomp(ChompProblem problem, const std::vector<ConstraintPtr>& constraints,
                             bool joint_limits, Projection projection, const ChompOptions& options) {
  if (!problem.robot) throw InvalidArgument("robot must not be null");
  if (problem.free_goal && constraints.empty())
    throw InvalidArgument("a free goal needs goal constraints (goal_set)");
  TrajectoryProblem p = fromChomp(problem, constraints, problem.free_goal, joint_limits, projection);
  p.initial = problem.initial;
  return plan(p, options);
}

Result solveGoalSetChomp(ChompProblem problem, const Vector& start, const std::optional<Vector>& goal,
                         int n_waypoints, const std::vector<ConstraintPtr>& constraints, bool joint_limits,
                         Projection projection, const ChompOptions& options) {
  if (!problem.robot) throw InvalidArgument("robot must not be null");
  if (constraints.empty()) throw InvalidArgument("goal_set must not be empty");
  TrajectoryProblem p = fromChomp(problem, constraints, true, joint_limits, projection);
  p.start = start;
  p.goal = goal;
  p.n_waypoints = n_waypoints;
  return plan(p, options);
}

}  // namespace legible
