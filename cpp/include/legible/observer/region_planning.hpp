// Legible planning toward a goal region (thesis Ch. 9 open problem, with the goal sets of
// §4.2.3): the last waypoint is free and constrained to the region R_G (RegionConstraint, the
// region's membership rows h(T(q_{N-1})) through the observation Jacobian), so the planner also
// chooses where in the region to end.
//   predictable: argmin C[xi] over trajectories ending in R_G (Eq. 3.10 with a goal set: for the
//                configuration observer the straight line to the W-nearest point of R_G);
//   legible:     argmax LEGIBILITY over regions (region_observer.hpp) over trajectories ending
//                in R_G, from the predictable one, inside the trust region C[xi] <= beta
//                (Eq. 6.12 as a CostBoundConstraint), all rows projected in one sparse KKT
//                system per step (Eq. 4.16, joint limits included).
// The end moves through the trajectory's coupling (the free-goal metric and the trust region):
// the t = 1 belief is piecewise constant, so LEGIBILITY has no gradient in the end itself.
#pragma once

#include <optional>

#include "legible/chomp/chomp_solver.hpp"
#include "legible/constraints/constraint.hpp"
#include "legible/observer/region_observer.hpp"

namespace legible {

/// h(T(q_{N-1})) of one region on the free last waypoint.
class RegionConstraint : public Constraint {
 public:
  /// Throws InvalidArgument for a null observer or a region index out of range.
  RegionConstraint(RegionObserverPtr observer, int region_index);
  std::string name() const override { return "goal_region(observer)"; }
  int size(const FreeRows& free) const override;
  /// Holds the observation model's scratch and the rows at the last waypoint.
  std::unique_ptr<ConstraintWorkspace> makeWorkspace() const override;
  using Constraint::evaluate;
  void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                ConstraintWorkspace& workspace) const override;

 private:
  RegionObserverPtr observer_;
  int region_;
};

struct RegionPlanOptions {
  int n_waypoints = 100;  ///< N >= 3
  ChompOptions predictable = defaultPredictable();
  ChompOptions optimizer = defaultOptimizer();
  std::optional<double> trust_region;  ///< beta of C[xi] <= beta (>= 0); none = unconstrained
  double confidence = 0.8;             ///< threshold of the confident_time score
  /// The observer planner's settings (eta 1, 300 iterations, relative tolerance 1e-3).
  static ChompOptions defaultOptimizer();
  /// eta 1, 200 iterations.
  static ChompOptions defaultPredictable();
};

/// The predictable trajectory into region `region_index` from the straight line start ->
/// `goal` (a configuration near or in the region, e.g. IK of its closest point). Status
/// ConstraintsInfeasible when it cannot end in the region.
Result planPredictableRegion(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                             RegionObserverPtr observer, int region_index, const RegionPlanOptions& options = {});

/// Legible motion into region `region_index` (file comment). A beta below the predictable
/// trajectory's C returns it with status TrustRegionInfeasible. Scores: region_legibility,
/// cost, predictable_cost, predictable_legibility, confident_time.
Result planLegibleRegion(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                         RegionObserverPtr observer, int region_index, const RegionPlanOptions& options = {});

}  // namespace legible
