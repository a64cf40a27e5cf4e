// Constrained CHOMP (thesis §4.2): one call that owns every decision about a problem with
// trajectory-wide constraints, goal sets and the trust region, so that bindings only convert.
//   prepare: the constraints act on the planned robot (or on none); equality rows do not
//            outnumber the free variables; path constraints hold at the fixed endpoints and at
//            every member of a finite goal set (else status ConstraintsInfeasible, nothing run);
//            an empty goal region is GoalUnreachable;
//   iterate: solveChomp with the projection rule (KktProjectionStep with the joint limits as
//            one more constraint, or GoalSetStep for Eq. 4.19);
//   finalise: a result whose constraints are violated by more than 1e-6 is
//            ConstraintsInfeasible, never success.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "legible/chomp/chomp_solver.hpp"
#include "legible/constraints/constraint.hpp"

namespace legible {

/// How constraints are projected: "kkt" (general, Eq. 4.16) or "goal_set" (Eq. 4.19, goal
/// constraints only).
enum class Projection { Kkt, GoalSet };
/// "kkt" or "goal_set"; throws InvalidArgument naming `projection` otherwise.
Projection projectionFromString(const std::string& name);

/// The step rule for `constraints` (+ the joint limits when `joint_limits`, KKT only). Throws
/// InvalidArgument for a null constraint, one built for another robot, or goal_set without a
/// free goal.
StepRulePtr makeProjectionRule(const RobotModel& robot, std::vector<ConstraintPtr> constraints,
                               bool free_goal, bool joint_limits, Projection projection);

/// Runs CHOMP on `problem` (its step_rule is replaced) under `constraints`, as described above.
Result solveConstrainedChomp(ChompProblem problem, const std::vector<ConstraintPtr>& constraints,
                             bool joint_limits, Projection projection, const ChompOptions& options);

/// Goal sets (thesis §4.2.3) from a start alone: the initial trajectory is the straight line of
/// `n_waypoints` from `start` to `goal` when given; otherwise to the member of the first
/// DiscreteGoalSet in `constraints` nearest `start`; otherwise to an IK solution (seeded at
/// `start`) into the first GoalRegionConstraint. An empty region, or one IK cannot reach, is
/// PlanStatus::GoalUnreachable (the trajectory rests at the start); no goal-set member at all
/// is InvalidArgument. Then solveConstrainedChomp with a free last waypoint.
Result solveGoalSetChomp(ChompProblem problem, const Vector& start, const std::optional<Vector>& goal,
                         int n_waypoints, const std::vector<ConstraintPtr>& constraints, bool joint_limits,
                         Projection projection, const ChompOptions& options);

}  // namespace legible
