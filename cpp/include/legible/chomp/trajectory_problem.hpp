// TrajectoryProblem: everything that defines one trajectory-optimisation problem, independent
// of how it is solved (plan.hpp). The goal is one of
//   a configuration      `goal` (the last waypoint is fixed there);
//   a goal set           `goal_set`: goal constraints on a free last waypoint (a DiscreteGoalSet
//                        of configurations, a GoalRegionConstraint / TSR, a ConfigurationGoal-
//                        Constraint manifold), with `goal`, if given, as the initial goal;
// and the rest of the problem is the metric, the weighted costs and the constraint list, in
// which a trust region C <= beta is one more CostBoundConstraint (Eq. 6.12).
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "legible/constraints/constraint.hpp"
#include "legible/core/cost.hpp"
#include "legible/norms/metric.hpp"
#include "legible/norms/trajectory_norm.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/world/distance_field.hpp"
#include "legible/world/scene.hpp"

namespace legible {

/// How goal-set and path constraints are projected: "kkt" (general, Eq. 4.16) or "goal_set"
/// (Eq. 4.19, goal constraints only).
enum class Projection { Kkt, GoalSet };
/// "kkt" or "goal_set"; throws InvalidArgument naming `projection` otherwise.
Projection projectionFromString(const std::string& name);
std::string toString(Projection projection);

struct TrajectoryProblem {
  RobotModelPtr robot;
  ScenePtr scene;  ///< may be null: no obstacles (self-collision still checked)
  /// Optional SDF of `scene`; taken from the shared cache (distance_field_cache.hpp) when null.
  std::shared_ptr<const DistanceField> sdf;
  Vector start;               ///< (dof); may be empty when `initial` is given (its first row)
  std::optional<Vector> goal;  ///< the goal configuration; with a goal set, the initial goal
  /// Goal constraints on the free last waypoint; non-empty makes the problem a goal set.
  std::vector<ConstraintPtr> goal_set;
  int n_waypoints = 100;  ///< N >= 3 rows of the straight-line initial trajectory
  /// Initial trajectory (N >= 3, dof) instead of the straight line; empty = none. It ends at
  /// `goal` unless the goal is a set.
  Trajectory initial;
  /// The step metric and smoothness prior, at most one of the next three (velocity over the
  /// free rows when none): a Metric A over the free rows, or ...
  std::optional<Metric> metric;
  /// ... a trajectory norm over all N waypoints (the problem's N), whose block over the free
  /// rows plan() takes as the metric (TrajectoryNorm::metric, free end for a goal set), or ...
  std::optional<TrajectoryNorm> norm;
  /// ... per-joint weights C_W of Eq. 5.20 on the velocity metric (empty = none): the prior
  /// becomes 1/2 integral |xi'|_W^2 dt, the step -(1/eta) (A W)^-1 g.
  Vector joint_weights;
  /// Prior term U_prior (weight 1); default: the smoothness cost over the metric.
  CostPtr prior;
  /// Weighted terms U += weight * cost (legibility, deception, Python terms, ...).
  std::vector<std::pair<CostPtr, double>> costs;
  /// Path constraints on every free waypoint (upright, plane, ...) and cost bounds (the trust
  /// region C <= beta as a CostBoundConstraint).
  std::vector<ConstraintPtr> constraints;
  /// A trajectory meeting the cost bounds, which the trust-region step falls back toward
  /// (trust_region_step.hpp); empty = the initial trajectory.
  Trajectory trust_region_anchor;
  Projection projection = Projection::Kkt;  ///< projection of goal sets without path constraints
  bool joint_limits = true;  ///< KKT projection: the joint limits as one more inequality constraint
  /// When the caller's budget began, if before plan() (several solves sharing one budget, e.g.
  /// the predictable solve and the multi-start of legible planning): ChompOptions::time_limit_s
  /// and Result::time_s count from here. Empty = from the call to plan().
  std::optional<std::chrono::steady_clock::time_point> start_time;
};

}  // namespace legible
