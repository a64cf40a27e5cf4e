// Predictable and legible pointing configurations (thesis Section 8.3):
//   predictable  P* = argmin_P C_G(P)                                  (Eq. 8.5)
//   legible      P* = argmax_P P(G | P)                                (Eq. 8.8)
// over collision-free configurations within the joint limits whose pointer keeps the model's
// standoff from every candidate (PointingOptions::standoff).
//
// Why derivative-free: with a fixed ray set R_G is piecewise constant in P (it changes only
// when a ray crosses an object's silhouette), so its gradient is zero almost everywhere; a
// smoothed delta would change the model being optimised. The thesis notes the same ("the
// legibility gradient for pointing is not analytic, but requires numerical evaluation"). So
// the search is a compass (coordinate pattern) search: poll +-h_j along each joint, move to the
// first better point (opportunistic, the last successful direction polled first), halve h when
// no poll improves, stop when h falls below `min_step` of the joint range or the evaluation
// budget is spent. It only compares points, so it copes with plateaus and infeasible points
// (+inf), and comparisons are lexicographic: objective first, then, among exact ties, the
// angle between the pointer axis and the direction to the goal's centre. The tie-break moves
// the search across plateaus (e.g. R = 0 everywhere near a start that points at nothing)
// without changing which objective values are reachable.
//
// Starts: S, `samples` seeded uniform configurations in the joint box, and `approach_samples`
// configurations whose first tip is at a seeded random point around the goal (between touching
// distance and the pointer's distance at S; position-only IK of inverse_kinematics.hpp). Each
// is first aimed
// at the goal by the same compass search on the aim angle alone (forward kinematics only, no
// rays, no collision checks); aimed samples that collide are dropped, the others are scored
// once. R_G is non-zero only near silhouettes of the goal seen from close enough, so a purely
// local search from S alone often stays on the R_G = 0 plateau: the aimed S, the best
// `restarts` other samples by the objective and the best `restarts` by R_G are then refined
// (the proximity term ranks samples near S first, while the deeper minima of C_G are near the
// goal), and the best feasible point is returned.
// Collision checks are lazy: a polled point is checked only when it would be accepted.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "legible/pointing/pointing_model.hpp"

namespace legible {

enum class PointingObjective {
  Predictable,  ///< minimise C_G (Eq. 8.5)
  Legible,      ///< maximise P(G | P) (Eq. 8.8)
};

/// "predictable" or "legible"; throws InvalidArgument naming `arg`.
PointingObjective pointingObjectiveFromName(const std::string& name, const std::string& arg = "objective");

enum class PointingStatus {
  Converged,                ///< every restart's step fell below min_step
  EvaluationLimit,          ///< the evaluation budget ran out first (best point so far returned)
  NoFeasibleStart,          ///< no aimed start was feasible (collision-free, standoff kept)
  GoalNotHit,               ///< the best feasible configuration has R_G = 0: it does not point at G
};

std::string toString(PointingStatus status);

struct PointingSearchOptions {
  int samples = 16;              ///< seeded uniform configurations screened besides S
  int approach_samples = 32;     ///< seeded configurations with the tip near the goal (IK)
  int restarts = 4;              ///< samples refined per ranking (objective, R_G) besides S
  int max_evaluations = 1500;    ///< ray-model evaluations over all restarts
  int max_aim_evaluations = 400; ///< forward-kinematics evaluations per start while aiming
  double initial_step = 0.125;   ///< first poll step, as a fraction of each joint's range
  double min_step = 1e-3;        ///< stop when the step falls below this fraction
  std::uint64_t seed = 0;
  /// Extra starts, screened like the samples and always refined (e.g. the predictable pointing
  /// configuration as a start of the legible search, so that the legible result is at least
  /// as legible). Each must have dof entries.
  std::vector<Vector> initial;
};

struct PointingResult {
  Vector q;                    ///< best configuration (the start S when nothing was feasible)
  PointingStatus status = PointingStatus::NoFeasibleStart;
  bool success = false;        ///< collision-free, within limits, standoff kept, and R_G > 0
  PointingEvaluation evaluation;  ///< the model at q
  double objective = 0.0;      ///< C_G (predictable) or P(G | P) (legible) at q
  int evaluations = 0;         ///< ray-model evaluations (screening + refinement)
  int collision_checks = 0;
  int starts = 0;              ///< configurations screened (S + samples + approach samples)
  int feasible_starts = 0;     ///< screened configurations that were collision-free once aimed
  double time_s = 0.0;
  std::string message;
};

/// Throws InvalidArgument for a goal out of range or bad options (negative counts, steps
/// outside (0, 1]). `max_evaluations` bounds the refinement; screening adds one evaluation per
/// feasible sample.
PointingResult optimizePointing(const PointingModel& model, int goal, PointingObjective objective,
                                const PointingSearchOptions& options = {});

}  // namespace legible
