// plan: the one pipeline every CHOMP-based planner runs (plain, constrained and goal-set
// CHOMP, predictable / legible / deceptive motion), so each decision is made once, here.
//
// Why one pipeline: when each entry point (a binding, a Python facade, the observer planners)
// chose its own step rule, initial goal and final status, the same problem got different
// answers by the road it came in, and statuses were decided in three layers. A problem is now
// data (TrajectoryProblem); what follows from it is decided in three stages:
//   prepare  validation (once); the initial trajectory: `initial`, else the straight line to
//            the goal, for a goal set to `goal`, else to the DiscreteGoalSet member nearest the
//            start, else to the collision-free IK solution into the first goal region nearest
//            the start, from the start and seeded restarts (goal_region_choice.hpp; an empty
//            region, or one IK cannot reach, is GoalUnreachable); constraints that cannot hold are reported
//            before any iteration (path constraints violated at a fixed endpoint or at a goal-
//            set member: ConstraintsInfeasible); more equality rows than free variables throw;
//   iterate  the step rule follows from the problem, never from a string: no constraints ->
//            the natural gradient (Eq. 4.12); a lone cost bound C <= beta -> the trust-region
//            step (Eqs. 6.12-6.20, trust_region_step.hpp); goal constraints only with
//            projection Eq. 4.19 -> GoalSetStep; anything else -> one KKT projection of all
//            constraints and the joint limits (Eq. 4.16). solveChomp runs it (its own set-up:
//            collision checker, the SDF from the shared cache inside the time budget, terms);
//   finalise one status decision, shared with the OMPL planner (status_decision.hpp): stopped,
//            time limit, stalled, converged (stationarity), iteration limit, and
//            ConstraintsInfeasible whenever the returned trajectory violates a constraint by
//            more than 1e-6 — never success.
#pragma once

#include "legible/chomp/chomp_solver.hpp"
#include "legible/chomp/trajectory_problem.hpp"
#include "legible/core/result.hpp"

namespace legible {

/// Solves `problem` as described above. Throws InvalidArgument (naming the argument) for bad
/// input; failures to plan are statuses.
Result plan(const TrajectoryProblem& problem, const ChompOptions& options = {});

/// The step rule plan() uses for `problem`'s constraints (null: the plain natural gradient).
/// `initial` is the anchor of a trust region unless the problem names one. Throws InvalidArgument for a null constraint,
/// one built for another robot, or projection Eq. 4.19 without a goal set.
StepRulePtr chooseStepRule(const TrajectoryProblem& problem, const Trajectory& initial);

}  // namespace legible
