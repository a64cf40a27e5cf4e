// Observer-aware planning (thesis §6.1-6.2, §8.2): predictable, legible and deceptive
// trajectories with CHOMP. Each starts from the predictable trajectory (CHOMP on the
// smoothness prior C with obstacles) and then follows the natural gradient of
//   U = -LEGIBILITY            (Eq. 6.10; with a scene U = -LEGIBILITY + alpha U_obs, Eq. 6.11)
//   U = deception functional   (Eqs. 8.1-8.3)
// optionally inside the trust region C[xi] <= beta of the observer's cost (Eqs. 6.12-6.20),
// with optional multi-start (legibility has local optima, Fig. 6.9). The CHOMP result comes
// back with `scores` filled and the observer's C recorded per iteration in cost_history.
#pragma once

#include <cstdint>
#include <optional>

#include <vector>

#include "legible/chomp/chomp_solver.hpp"
#include "legible/constraints/constraint.hpp"
#include "legible/observer/deception_cost.hpp"
#include "legible/observer/observer.hpp"
#include "legible/core/result.hpp"

namespace legible {

struct ObserverPlanOptions {
  int n_waypoints = 100;               ///< N >= 3, endpoints included
  /// Settings of the predictable solve (eta 1: a Newton step on a unit-weight C; the
  /// safeguarded step shortens it where C's Hessian is larger).
  ChompOptions predictable = defaultPredictableOptions();
  /// Settings of the observer-aware solve. Its time_limit_s bounds the whole call of
  /// planLegible / planDeceptive: the predictable solve (which also keeps its own, smaller-or-
  /// equal limit) and every start share it; starts the budget leaves no time for are not run
  /// (the message says how many).
  ChompOptions optimizer = defaultObserverOptimizer();
  std::optional<double> trust_region;  ///< beta: C[xi] <= beta (>= 0); none = unconstrained
  /// Trajectory-wide constraints (upright, plane, ...; thesis §4.2). When non-empty the step is
  /// the KKT projection (Eq. 4.16) of these, the joint limits and, with a trust region, the
  /// CostBoundConstraint C / beta - 1 <= 0 (Eq. 6.12), all in one system; the result is
  /// ConstraintsInfeasible when they end violated (constrained_chomp.hpp).
  std::vector<ConstraintPtr> constraints;
  /// Initial (predictable) trajectory; empty = solve for it with `predictable`.
  Trajectory initial;
  /// SDF of the scene shared by all solves of one call; built once per call when null.
  std::shared_ptr<const DistanceField> sdf;
  int multi_start = 0;         ///< extra starts from seeded smooth perturbations (>= 0)
  std::uint64_t seed = 0;      ///< seed of the multi-start perturbations
  double perturbation = 0.2;   ///< peak offset of a perturbation, as a fraction of |goal - start|
  double confidence = 0.8;     ///< threshold of the "time P(correct) first exceeds" score
  /// Settings tuned for U = -LEGIBILITY: a unit natural-gradient step, more iterations.
  static ChompOptions defaultObserverOptimizer();
  static ChompOptions defaultPredictableOptions();
};

/// The trajectory the observer expects (Eq. 3.10): CHOMP from `start` to `goal` (a
/// configuration) on the observer's own cost C in its observed space as the prior (for end-
/// effector and camera observers C(T(xi)) through FK, its gradient through the Jacobian), plus
/// the scene's obstacles, from the straight joint line. Without an observer the prior is the
/// joint-space smoothness cost (= C of the unit-weight configuration observer). Throws
/// InvalidArgument for size mismatches, NaN, N < 3, an observer of another dimension.
Result planPredictable(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                       const ObserverPlanOptions& options = {}, ObserverPtr observer = nullptr);

/// Legible motion toward goal `goal_index` of `observer`, ending at configuration `goal`.
/// Status TrustRegionInfeasible (with the predictable trajectory) when beta is below the
/// predictable trajectory's C. Throws InvalidArgument for a negative beta, an index out of
/// range, an observer whose configuration dimension differs from the robot's.
Result planLegible(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                   ObserverPtr observer, int goal_index, const ObserverPlanOptions& options = {});

/// Deceptive motion (§8.2) toward goal `goal_index` (ending at configuration `goal`), with
/// `decoy_index` the goal to convey or confuse with (-1: the nearest other goal).
Result planDeceptive(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                     ObserverPtr observer, int goal_index, DeceptionStrategy strategy,
                     int decoy_index = -1, const ObserverPlanOptions& options = {});

/// Fills result.scores with legibility, predictability, log_predictability, cost (the
/// observer's C), smoothness (configuration-space C) and confident_time (first t with
/// P(G_R) > threshold, -1 if never) for `trajectory`.
void scoreTrajectory(const Observer& observer, int goal_index, double threshold, Result& result);

}  // namespace legible
