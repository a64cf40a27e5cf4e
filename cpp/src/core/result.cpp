#include "legible/core/result.hpp"

namespace legible {

std::string toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Converged: return "converged";
    case PlanStatus::IterationLimit: return "iteration_limit";
    case PlanStatus::TimeLimit: return "time_limit";
    case PlanStatus::Solved: return "solved";
    case PlanStatus::NoSolution: return "no_solution";
    case PlanStatus::StartInCollision: return "start_in_collision";
    case PlanStatus::GoalInCollision: return "goal_in_collision";
    case PlanStatus::GoalUnreachable: return "goal_unreachable";
    case PlanStatus::ConstraintsInfeasible: return "constraints_infeasible";
    case PlanStatus::TrustRegionInfeasible: return "trust_region_infeasible";
    case PlanStatus::Stalled: return "stalled";
    case PlanStatus::Stopped: return "stopped";
  }
  return "unknown";
}

double pathLength(const Trajectory& trajectory) {
  double length = 0.0;
  for (Eigen::Index i = 1; i < trajectory.rows(); ++i)
    length += (trajectory.row(i) - trajectory.row(i - 1)).norm();
  return length;
}

}  // namespace legible
