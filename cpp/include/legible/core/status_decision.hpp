// decideStatus: the one rule that turns how a planner's run ended into Result::status, success
// and message. CHOMP (ChompRun::finalise, which observer planning and every plan() solve go
// through) and the OMPL planner both call it, so the same facts give the same status whichever
// planner produced them.
//
//   status   the caller's observer stopped the run > the time limit > stalled (no progress was
//            possible) > the planner's own end (optimisation: stationary, Converged; sampling:
//            an exact solution, Solved) > its cap (IterationLimit; NoSolution for samplers);
//   success  the returned trajectory is verified collision-free and meets the constraints. A
//            constraint violation above kConstraintTolerance is never success, and its status
//            is ConstraintsInfeasible whatever stopped the run;
//   message  the planner's reason (with its own numbers), then what the result holds, then the
//            violation when the constraints are not met.
#pragma once

#include <string>

#include "legible/core/result.hpp"

namespace legible {

/// Constraints count as met at max |h| (max(h, 0) for inequalities) <= this.
inline constexpr double kConstraintTolerance = 1e-6;

enum class PlannerKind {
  Optimisation,  ///< CHOMP and the observer planners: they end stationary or at a cap
  Sampling,      ///< OMPL: it ends with an exact solution or without one
};

/// The facts of the decision, gathered by the planner at the end of a run.
struct RunOutcome {
  PlannerKind kind = PlannerKind::Optimisation;
  bool stopped = false;      ///< the per-iteration observer asked to stop
  bool out_of_time = false;  ///< the wall-time budget ran out
  bool stalled = false;      ///< no step could make progress
  bool finished = false;     ///< stationary (optimisation) or an exact solution (sampling)
  bool collision_free = false;        ///< the returned trajectory, verified
  double constraint_violation = 0.0;  ///< at the returned trajectory
  std::string reason;    ///< why the run ended, in the planner's words
  std::string returned;  ///< what the result holds (appended after "; "), may be empty
};

struct StatusDecision {
  PlanStatus status = PlanStatus::IterationLimit;
  bool success = false;
  std::string message;
};

StatusDecision decideStatus(const RunOutcome& outcome);

/// decideStatus written into `result` (status, success, message).
void applyStatus(const RunOutcome& outcome, Result& result);

}  // namespace legible
