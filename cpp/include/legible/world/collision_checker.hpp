// CollisionChecker: FCL checks of robot configurations against a scene and the robot itself,
// as a bundle of a shared CollisionModel (collision_model.hpp: the robot's FCL geometry, built
// once per RobotModel, and a snapshot of the scene's objects) and a CollisionData of its own.
// One checker must not be used by two threads at once; copies share the model and get their
// own data, so give each thread a copy (cheap: no geometry is rebuilt).
//
// One check computes forward kinematics once, moves the robot's FCL objects, and tests
// robot-scene pairs (through FCL's dynamic AABB tree over the scene, or a plain loop with AABB
// pre-tests) and the enabled self-collision pairs (RobotModel::selfCollisionDisabled, AABB
// pre-test) with FCL's narrow phase; no allocation per check. distance() measures every pair
// whose AABB gap could beat the best so far, with FCL's signed distance (libccd). The scene is read
// through its pointer: after any edit (Scene::version() changes) the checker re-reads it on
// its next call (a new model on the same robot geometry), so do not edit a scene while another
// thread checks against it (the Python bindings hand the checker an immutable snapshot, see
// setScene, and edit only the original).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "legible/robot/robot_model.hpp"
#include "legible/world/collision_model.hpp"
#include "legible/world/scene.hpp"

namespace legible {

class CollisionChecker {
 public:
  /// Throws InvalidArgument if robot or scene is null.
  CollisionChecker(RobotModelPtr robot, ScenePtr scene, CollisionCheckerOptions options = {});
  /// A copy shares the model (robot geometry and scene snapshot) and gets a CollisionData of
  /// its own (so copies may be used by different threads); its check counter starts at zero.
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
  /// Checks every waypoint and every segment of a trajectory at `resolution`. Called after a
  /// pathDistance of the same trajectory with a positive clearance, it skips the pairs that
  /// clearance's bounds prove apart (fclCheckPath): the same report, faster.
  PathCheckReport checkPath(const Eigen::Ref<const RowMatrix>& trajectory, double resolution);
  /// Minimum of distance() over the rows of a trajectory, the same value bit for bit, by branch
  /// and bound over lower bounds (fclPathDistance). Throws InvalidArgument for a trajectory without
  /// rows, of the wrong width or with non-finite entries.
  PathDistanceReport pathDistance(const Eigen::Ref<const RowMatrix>& trajectory);

  /// Configurations checked so far (every inCollision, distance, batch row, segment sample,
  /// pathDistance row).
  std::int64_t numChecks() const { return data_->checks; }
  void resetCounters() { data_->checks = 0; }
  /// Number of robot-robot geometry pairs checked for self-collision.
  int numSelfPairs() const;
  const RobotModel& robot() const { return *robot_; }
  const Scene& scene() const { return *scene_; }
  /// Checks against `scene` from the next call on (e.g. a fresh snapshot of an edited scene).
  /// Throws InvalidArgument if it is null.
  void setScene(ScenePtr scene);
  const CollisionCheckerOptions& options() const { return options_; }

 /// The current model (shared with copies); re-read from the scene before every call.
  const CollisionModel& model() const { return *model_; }
  const CollisionModelPtr& modelPtr() const { return model_; }

 private:
  void checkQ(const Eigen::Ref<const Vector>& q, const char* arg) const;
  /// A new model (and data, keeping the counter) when the scene's version has changed.
  void refresh();
  RobotModelPtr robot_;
  ScenePtr scene_;
  CollisionCheckerOptions options_;
  CollisionModelPtr model_;
  std::unique_ptr<CollisionData> data_;
};

}  // namespace legible
