// Constrained CHOMP (thesis §4.2): the entry points other rooms and the C++ tests use for
// problems with trajectory-wide constraints and goal sets. Both are thin wrappers over plan()
// (chomp/plan.hpp), which owns every decision: validation, the initial goal, the step rule,
// the statuses (GoalUnreachable, ConstraintsInfeasible, ...).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "legible/chomp/chomp_solver.hpp"
#include "legible/chomp/trajectory_problem.hpp"
#include "legible/constraints/constraint.hpp"

namespace legible {

/// The step rule for `constraints` (+ the joint limits when `joint_limits`, KKT only). Throws
/// InvalidArgument for a null constraint, one built for another robot, or goal_set without a
/// free goal.
StepRulePtr makeProjectionRule(const RobotModel& robot, std::vector<ConstraintPtr> constraints,
                               bool free_goal, bool joint_limits, Projection projection);

/// plan() on `problem` (its step_rule is replaced) under `constraints`: the goal constraints of
/// a goal set when problem.free_goal (then `constraints` must not be empty), else path
/// constraints.
Result solveConstrainedChomp(ChompProblem problem, const std::vector<ConstraintPtr>& constraints,
                             bool joint_limits, Projection projection, const ChompOptions& options);

/// Goal sets (thesis §4.2.3) from a start alone: the initial trajectory is the straight line of
/// `n_waypoints` from `start` to `goal` when given; otherwise to the member of the first
/// DiscreteGoalSet in `constraints` nearest `start`; otherwise to an IK solution (seeded at
/// `start`) into the first GoalRegionConstraint. An empty region, or one IK cannot reach, is
/// PlanStatus::GoalUnreachable (the trajectory rests at the start); no goal-set member at all
/// is InvalidArgument. `constraints` are the goal set's and the path constraints together.
Result solveGoalSetChomp(ChompProblem problem, const Vector& start, const std::optional<Vector>& goal,
                         int n_waypoints, const std::vector<ConstraintPtr>& constraints, bool joint_limits,
                         Projection projection, const ChompOptions& options);

}  // namespace legible
