// Initial trajectories for trajectory optimisers.
#pragma once

#include "legible/core/types.hpp"

namespace legible {

/// The straight line from `start` to `goal` at constant speed, `n_waypoints` rows (>= 2)
/// including both endpoints: the optimum of the smoothness prior without obstacles (Lemma 1).
/// Throws InvalidArgument for size mismatches, non-finite entries or n_waypoints < 2.
Trajectory straightLine(const Vector& start, const Vector& goal, int n_waypoints);

}  // namespace legible
