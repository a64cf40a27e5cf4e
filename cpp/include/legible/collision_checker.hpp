// CollisionChecker: FCL checks of robot configurations against a scene and the robot itself.
// Holds posed FCL copies of the robot's links, so one checker must not be used by two threads
// at once; create one per thread (construction is cheap).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "legible/robot_model.hpp"
#include "legible/scene.hpp"

namespace legible {

/// Closest (or deepest penetrating) pair for a configuration.
struct DistanceReport {
  double distance = 0.0;  ///< signed minimum distance in metres; negative when penetrating
  std::string link;       ///< robot link of the pair
  std::string other;      ///< scene object name, or the other link for self-collision
  bool self = false;      ///< true if the pair is robot-robot
  Eigen::Vector3d point_on_link = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_on_other = Eigen::Vector3d::Zero();
};

/// Result of checking a path or a segment at a resolution.
struct PathCheckReport {
  bool collision_free = true;
  int first_colliding_segment = -1;  ///< segment index (waypoint i -> i+1), -1 if free
  double first_colliding_fraction = -1.0;  ///< in [0, 1] along that segment
  std::int64_t checks = 0;                 ///< configurations checked
};

class CollisionChecker {
 public:
  CollisionChecker(RobotModelPtr robot, ScenePtr scene);

  /// True if q collides with the scene or the robot itself (q is checked for size/finite).
  bool inCollision(const Eigen::Ref<const Vector>& q);
  /// Minimum signed distance over scene and self pairs.
  DistanceReport distance(const Eigen::Ref<const Vector>& q);
  /// One flag per row of `configurations` (rows are configurations).
  std::vector<bool> inCollisionBatch(const Eigen::Ref<const RowMatrix>& configurations);
  /// Checks the straight joint-space segment q0 -> q1 at `resolution` radians (max-norm step).
  PathCheckReport checkSegment(const Eigen::Ref<const Vector>& q0,
                               const Eigen::Ref<const Vector>& q1, double resolution);
  /// Checks every waypoint and every segment of a trajectory at `resolution`.
  PathCheckReport checkPath(const Eigen::Ref<const RowMatrix>& trajectory, double resolution);

  std::int64_t numChecks() const { return checks_; }
  void resetCounters() { checks_ = 0; }
  const RobotModel& robot() const { return *robot_; }
  const Scene& scene() const { return *scene_; }

 private:
  struct Impl;
  RobotModelPtr robot_;
  ScenePtr scene_;
  std::shared_ptr<Impl> impl_;
  std::int64_t checks_ = 0;
};

}  // namespace legible
