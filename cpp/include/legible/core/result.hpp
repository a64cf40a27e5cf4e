// Result: what every planner returns (CHOMP and its observer-aware variants, OMPL). Failure to
// find a plan is a status here, never an exception.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "legible/core/types.hpp"

namespace legible {

enum class PlanStatus {
  Converged,              ///< stationarity residual below tolerance (chomp_solver.hpp)
  IterationLimit,         ///< stopped at the iteration cap
  TimeLimit,              ///< stopped at the wall-time budget
  Solved,                 ///< sampling planner found an exact solution
  NoSolution,             ///< sampling planner found none within its budget
  StartInCollision,       ///< nothing was optimised: the start collides
  GoalInCollision,        ///< nothing was optimised: the goal collides
  GoalUnreachable,        ///< empty or unreachable goal region
  ConstraintsInfeasible,  ///< constraints could not be met (regularised projection used)
  TrustRegionInfeasible,  ///< trust region below the predictable cost; predictable returned
  /// No progress possible: every backtracking trial was rejected, or CHOMP became stationary
  /// at an infeasible iterate and returned an earlier feasible one
  Stalled,
  Stopped,  ///< the per-iteration observer (ChompOptions::on_iteration) returned false
};

std::string toString(PlanStatus status);

struct Result {
  Trajectory trajectory;  ///< (N, dof), both endpoints included
  PlanStatus status = PlanStatus::IterationLimit;
  bool collision_free = false;  ///< FCL-verified over the whole path at a fine resolution
  bool success = false;         ///< a collision-free trajectory meeting the constraints
  int iterations = 0;
  double time_s = 0.0;                  ///< wall time of the whole call
  double time_to_first_feasible_s = -1;  ///< -1 if never feasible
  double min_clearance = 0.0;           ///< minimum signed distance along the path (m)
  double path_length = 0.0;             ///< configuration-space length (rad)
  double constraint_violation = 0.0;    ///< max |h| at the returned trajectory
  /// Stationarity residual at the last iterate (CHOMP: ||A^-1 g||_A, projected; -1 if unknown).
  double stationarity = -1.0;
  double stationarity_tolerance = -1.0;  ///< the tolerance `stationarity` was compared with
  int rejected_steps = 0;                ///< backtracking trials rejected (safeguarded CHOMP)
  std::int64_t collision_checks = 0;
  double us_per_check = 0.0;
  std::map<std::string, std::vector<double>> cost_history;  ///< per term, per iteration
  std::map<std::string, double> scores;  ///< e.g. legibility, predictability
  std::string message;                   ///< human-readable reason for the status
};

/// Configuration-space path length: sum of Euclidean norms of consecutive differences.
double pathLength(const Trajectory& trajectory);

}  // namespace legible
