// Goal sampling for the functional planner: a workspace GoalRegion (goal_region.hpp) becomes a
// finite goal set of configurations by IK on random poses of the region, so that OMPL's
// goal-set planners (GoalStates) can reach any of them (thesis §4.2.3: goal sets).
#pragma once

#include <cstdint>

#include "legible/world/collision_checker.hpp"
#include "legible/constraints/goal_region.hpp"

namespace legible {

/// How many goal configurations to draw from a region, and how hard to try.
struct GoalSamplingOptions {
  int samples = 8;          ///< goal configurations wanted (>= 1)
  int attempts = 64;        ///< region poses tried at most (>= samples)
  std::uint64_t seed = 0;   ///< seeds the region poses and the IK restarts
  int tip = 0;              ///< index into RobotModel::tips()
  double time_limit = 0.0;  ///< wall-time budget (s) of the sampling; 0: none (attempts bound it)
  static constexpr int kMaxSamples = 10000;     ///< cap of `samples`
  static constexpr int kMaxAttempts = 1000000;  ///< cap of `attempts`
};

/// Draws region poses (uniform fractions of each bounded axis), solves IK for each (first
/// attempt from `near`, e.g. the start, then seeded restarts) and keeps the solutions that lie
/// in the joint limits, in the region and out of collision, until `samples` are found or
/// `attempts` poses were tried. Returns (k, dof) with 0 <= k <= samples rows; deterministic
/// for a seed. Throws InvalidArgument for an invalid region or options.
RowMatrix sampleGoalConfigurations(CollisionChecker& checker, const GoalRegion& region,
                                   const Vector& near, const GoalSamplingOptions& options = {});

}  // namespace legible
