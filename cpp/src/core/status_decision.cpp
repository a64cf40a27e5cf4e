#include "legible/core/status_decision.hpp"

#include <cmath>
#include <sstream>

namespace legible {

StatusDecision decideStatus(const RunOutcome& o) {
  const bool sampling = o.kind == PlannerKind::Sampling;
  StatusDecision d;
  d.status = o.stopped       ? PlanStatus::Stopped
             : o.out_of_time ? PlanStatus::TimeLimit
             : o.stalled     ? PlanStatus::Stalled
             : o.finished    ? (sampling ? PlanStatus::Solved : PlanStatus::Converged)
                             : (sampling ? PlanStatus::NoSolution : PlanStatus::IterationLimit);
  d.message = o.returned.empty() ? o.reason : o.reason + "; " + o.returned;
  // NaN counts as violated.
  const bool constraints_met = o.constraint_violation <= kConstraintTolerance;
  d.success = o.collision_free && constraints_met;
  if (!constraints_met) {
    d.status = PlanStatus::ConstraintsInfeasible;
    std::ostringstream os;
    os << "constraints not met: violation " << o.constraint_violation << " (" << d.message << ")";
    d.message = os.str();
  }
  return d;
}

void applyStatus(const RunOutcome& outcome, Result& result) {
  StatusDecision d = decideStatus(outcome);
  result.status = d.status;
  result.success = d.success;
  result.message = std::move(d.message);
}

}  // namespace legible
