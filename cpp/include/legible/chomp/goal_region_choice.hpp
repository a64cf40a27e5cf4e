// The goal configuration a goal region (a tip pose within tolerances, a TSR-like GoalRegion,
// §4.2.3) starts from, chosen in one place for every planner: plan()'s prepare (lg.chomp with
// a pose or region goal), and the observer planners' goal configurations (Python's
// legible.goals.region_configuration calls this).
//
// One damped-least-squares IK from the start often fails or lands in collision (a shelf pose
// of the Panda, a grasp behind clutter), so the choice is multi-start: IK from the start, then
// from `attempts` configurations drawn uniformly in the joint limits clipped to [-pi, pi]
// (the draws of numpy.random.default_rng(seed).uniform, bit for bit, as the Python policy this
// replaced made them; deterministic); the solutions in
// collision with the scene or the robot itself are dropped, and the one nearest the start
// (Euclidean in configuration space, the first on ties) is kept. Without a start, the first
// collision-free solution of the random starts.
#pragma once

#include <cstdint>
#include <optional>

#include "legible/constraints/goal_region.hpp"
#include "legible/world/scene.hpp"

namespace legible {

/// IK starts after the start itself.
inline constexpr int kGoalRegionIkAttempts = 16;

/// The configuration of the file comment, or std::nullopt when no IK start reaches the region
/// collision-free. `scene` may be null (self-collision only); `start` may be empty. Throws
/// InvalidArgument for a start of the wrong size or attempts < 0.
std::optional<Vector> chooseGoalRegionConfiguration(const GoalRegionConstraint& region, const ScenePtr& scene,
                                                    const Vector& start, std::uint64_t seed = 0,
                                                    int attempts = kGoalRegionIkAttempts);

}  // namespace legible
