// Goal features of thesis §4.3.2: six numbers per candidate goal of a goal set that say how much
// free space there is around the goal and how hard it is to reach, the inputs of the learners
// that choose which goal to initialise Goal Set CHOMP at (thesis §4.3, Figs. 4.19-4.22).
//
// For a start q0 and a candidate goal g (ξ̄ the straight line q0 -> g sampled at N waypoints,
// c the workspace cost of Eq. 4.1 with band eps over the robot's body spheres, c(d) with
// d = D(x) - r the clearance of a sphere of radius r centred at x, D the scene's SDF):
//   0 start-goal distance   |g - q0| (configuration space, radians).
//   1 goal obstacle cost    sum over body spheres of c at g              (∫ c(x(ξ(1), b)) db).
//   2 line obstacle cost    trapezoid rule over t of the same sum on ξ̄  (∫∫ c(x(ξ̄(t), b)) db dt).
//   3 goal radius           along the region's free direction, the number of consecutive
//                           neighbouring goals (steps of `radius_step`) with a collision-free
//                           IK solution on the left and on the right of g; the minimum of the two
//                           counts, at most `radius_steps`. IK of each neighbour is seeded with
//                           the previous one, so a count follows one branch of the IK.
//   4 elbow room            D at the elbow link's origin, clamped at 0: the radius of the
//                           largest obstacle-free sphere centred at the elbow (metres).
//   5 target collision      fraction of the last m waypoints of ξ̄ that collide with the
//                           target object (FCL, the target alone, no self-collision).
// These are the raw features; the per-situation normalisation and standardisation of the
// domain-adaptation paragraph live with the learners (python/legible/learning).
#pragma once

#include <string>

#include "legible/constraints/goal_region.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"
#include "legible/core/types.hpp"

namespace legible::learning {

/// Column indices of goalFeatures().
enum GoalFeature : int {
  kStartGoalDistance = 0,
  kGoalObstacleCost = 1,
  kLineObstacleCost = 2,
  kGoalRadius = 3,
  kElbowRoom = 4,
  kTargetCollision = 5,
  kNumGoalFeatures = 6,
};

struct GoalFeatureOptions {
  int n_waypoints = 50;         ///< N, samples of the straight line (>= 2)
  int target_waypoints = 10;    ///< m of feature 5, 1 <= m <= N
  double epsilon = 0.05;        ///< band of Eq. 4.1 (m, > 0), as CHOMP's default
  double sdf_resolution = 0.02; ///< voxel size of the SDF (m, > 0), as CHOMP's default
  int radius_steps = 8;         ///< largest count per side of feature 3 (>= 0)
  /// Step between neighbouring goals along the free axis (radians or metres); 0 picks the
  /// axis's span / (2 radius_steps), so the counts can reach half way round a full circle.
  double radius_step = 0.0;
  /// Axis of the region (0..5: x y z roll pitch yaw) the goals are spread along; -1 picks the
  /// free rotation axis (yaw first), else the bounded axis with the largest span.
  int free_axis = -1;
  /// Link whose origin is the elbow; empty picks the child link of joint dof/2 (the middle
  /// joint of the chain: the elbow of a 7-DOF arm).
  std::string elbow_link;
  /// Tip link of the region (empty: the robot's first tip).
  std::string tip_link;
};

/// Raw features, one row per row of `goals` (k x 6, columns as GoalFeature). `target` names
/// the target object in `scene`. Throws InvalidArgument for a start or goals of the wrong
/// size or non-finite, no goals, an empty or invalid region, a region axis that does not
/// move (free_axis on a zero-span axis), invalid options or an unknown target object;
/// ModelError for an unknown elbow or tip link.
RowMatrix goalFeatures(const RobotModelPtr& robot, const ScenePtr& scene, const Vector& start,
                       const RowMatrix& goals, const GoalRegion& region, const std::string& target,
                       const GoalFeatureOptions& options = {});

/// The region axis goalFeatures() spreads the goals along for `free_axis` (see options).
int goalRegionFreeAxis(const GoalRegion& region, int free_axis = -1);

}  // namespace legible::learning
