// CollisionChecker: FCL checks of robot configurations against a scene and the robot itself.
// Holds posed FCL copies of the robot's links, so one checker must not be used by two threads
// at once; create one per thread (construction is cheap).
//
// One check computes forward kinematics once, moves the robot's FCL objects, and tests
// robot-scene pairs (through FCL's dynamic AABB tree over the scene, or a plain loop with AABB
// pre-tests) and the enabled self-collision pairs (RobotModel::selfCollisionDisabled, AABB
// pre-test) with FCL's narrow phase; no allocation per check. distance() measures every pair
// whose AABB gap could beat the best so far, with FCL's signed distance (libccd). The scene is read
// through its pointer: after any edit (Scene::version() changes) the checker re-reads it on
// its next call, so do not edit a scene while another thread checks against it (the Python
// bindings hand the checker an immutable snapshot, see setScene, and edit only the original).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"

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

/// How robot-scene pairs are found.
/// bench_world measures both on a 20-object clutter scene; the manager was faster there.
enum class Broadphase {
  AabbLoop,  ///< every robot object against every scene object, AABB test first
  Manager,   ///< FCL's DynamicAABBTreeCollisionManager over the scene objects (default)
};

struct CollisionCheckerOptions {
  Broadphase broadphase = Broadphase::Manager;
  bool self_collision = true;  ///< also check the enabled robot-robot pairs
  /// Covering spheres as a pre-pass of checkSegment and checkPath, for robots whose collision
  /// shapes are not all spheres (meshes, boxes, cylinders) in scenes without meshes: the
  /// robot's shapes lie inside the spheres (SphereModelKind::Covering), so a configuration the
  /// spheres find free is free; FCL decides every other one, so reports equal FCL's alone.
  /// (Robots of spheres keep FCL alone: it stays the independent reference of the sphere checker.)
  bool sphere_prepass = true;
};

class CollisionChecker {
 public:
  /// Throws InvalidArgument if robot or scene is null.
  CollisionChecker(RobotModelPtr robot, ScenePtr scene, CollisionCheckerOptions options = {});
  /// A copy checks the same robot and scene with a workspace of its own (so copies may be used
  /// by different threads); its check counter starts at zero.
  CollisionChecker(const CollisionChecker& other);
  CollisionChecker& operator=(const CollisionChecker& other);
  CollisionChecker(CollisionChecker&&) = default;
  CollisionChecker& operator=(CollisionChecker&&) = default;

  /// True if q collides with the scene or the robot itself (q is checked for size/finite;
  /// joint limits are not checked).
  bool inCollision(const Eigen::Ref<const Vector>& q);
  /// Minimum signed distance over scene and self pairs; +inf (empty names) when there is no
  /// pair to measure (empty scene and no enabled self pairs). Primitive pairs are exact (FCL
  /// with libccd); a penetrating mesh pair reports a negative value whose magnitude is only a
  /// lower bound of the depth (FCL has no signed distance for meshes).
  DistanceReport distance(const Eigen::Ref<const Vector>& q);
  /// One flag per row of `configurations` (rows are configurations).
  std::vector<bool> inCollisionBatch(const Eigen::Ref<const RowMatrix>& configurations);
  /// Most configurations one checkSegment / checkPath call visits. A resolution needing more
  /// throws InvalidArgument before any check (never a silently coarser check).
  static constexpr std::int64_t kMaxPathChecks = 10'000'000;

  /// Checks the straight joint-space segment q0 -> q1 at `resolution` radians (max-norm step),
  /// endpoints included, in order from q0; stops at the first collision.
  PathCheckReport checkSegment(const Eigen::Ref<const Vector>& q0,
                               const Eigen::Ref<const Vector>& q1, double resolution);
  /// Checks every waypoint and every segment of a trajectory at `resolution`.
  PathCheckReport checkPath(const Eigen::Ref<const RowMatrix>& trajectory, double resolution);

  /// Configurations checked so far (every inCollision, distance, batch row, segment sample).
  std::int64_t numChecks() const { return checks_; }
  void resetCounters() { checks_ = 0; }
  /// Number of robot-robot geometry pairs checked for self-collision.
  int numSelfPairs() const;
  const RobotModel& robot() const { return *robot_; }
  const Scene& scene() const { return *scene_; }
  /// Checks against `scene` from the next call on (e.g. a fresh snapshot of an edited scene).
  /// Throws InvalidArgument if it is null.
  void setScene(ScenePtr scene);
  const CollisionCheckerOptions& options() const { return options_; }

 private:
  struct Impl;
  void checkQ(const Eigen::Ref<const Vector>& q, const char* arg) const;
  bool collides(const Eigen::Ref<const Vector>& q);
  /// collides(q) after the covering-sphere pre-pass (when enabled and applicable).
  bool collidesWithPrepass(const Eigen::Ref<const Vector>& q);
  /// Builds the pre-pass model for the current scene on first use; false if not applicable.
  bool prepass();
  RobotModelPtr robot_;
  ScenePtr scene_;
  CollisionCheckerOptions options_;
  std::shared_ptr<Impl> impl_;
  std::int64_t checks_ = 0;
};

}  // namespace legible
