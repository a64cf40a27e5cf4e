// Legible motion for several observers at once (multi_observer_legibility.hpp): CHOMP on
// U = -combination of the observers' LEGIBILITY, from the predictable trajectory, with an
// optional trust region per observer, C_k[xi] <= trust_ratio * C_k[xi_pred] (Eq. 6.12 in each
// observer's own cost; one CostBoundConstraint each, projected with the joint limits in one
// sparse KKT system, Eq. 4.16). The predictable trajectory is the robot's own (CHOMP on the
// configuration-space smoothness prior with the scene's obstacles): with several observers no
// single observer's expectation is privileged.
#pragma once

#include <optional>
#include <vector>

#include "legible/chomp/chomp_solver.hpp"
#include "legible/observer/multi_observer_legibility.hpp"

namespace legible {

struct MultiObserverPlanOptions {
  int n_waypoints = 100;  ///< N >= 3
  ChompOptions predictable = defaultPredictable();
  ChompOptions optimizer = defaultOptimizer();
  std::optional<double> trust_ratio;  ///< >= 1; none = no trust region
  MultiObserverMode mode = MultiObserverMode::Expected;
  Vector weights;              ///< lambda_k (empty: all 1)
  double temperature = 0.02;   ///< T of the soft-min (mode Worst)
  double confidence = 0.8;     ///< threshold of the confident_time_k scores
  static ChompOptions defaultOptimizer();
  static ChompOptions defaultPredictable();
};

/// Scores: legibility_k, cost_k, confident_time_k per observer k, min_legibility, combined
/// (the objective's combination), predictable_legibility_k. Throws InvalidArgument for bad
/// input (see MultiObserverLegibilityCost; trust_ratio < 1; dof mismatch).
Result planLegibleMulti(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                        const std::vector<ObserverPtr>& observers, const std::vector<int>& goal_indices,
                        const MultiObserverPlanOptions& options = {});

}  // namespace legible
