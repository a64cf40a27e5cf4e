// CollisionModel / CollisionData: FCL collision checks split as Pinocchio splits Model and Data.
//
// Why the split: building the FCL geometry of a robot is the expensive part of a checker (the
// BVHs of a mesh robot: 18-41 ms for the mesh Panda), while a check only moves posed copies of
// it. The immutable CollisionModel holds what no check changes: the robot's FCL geometries with
// their local bounding boxes (one RobotCollisionGeometry per RobotModel, shared by every model of
// that robot: robotCollisionGeometry), the scene's FCL objects as of one scene version, the
// enabled self pairs and, built once on first use, the covering-sphere model of the path
// pre-pass. Any number of threads may share one model. A CollisionData holds what a check
// writes: the posed robot objects, the broadphase manager over the scene's objects, FCL's
// request and result buffers, scratch and the check counter. One per thread.
//
// Thread safety, read from FCL 0.7's source: fcl::collide and fcl::distance on primitives and
// on BVHModel<OBBRSS> (every mesh makeFclGeometry builds) only read the geometries: the OBBRSS
// traversal nodes take const models, and the generic-BV traversals that transform a model's
// vertices in place (beginReplaceModel) are never reached; the dispatch tables are
// function-local statics (initialised once, thread safe). What does write a shared geometry is
// fcl::CollisionObject's constructor: every overload calls cgeom->computeLocalAABB(), writing
// the geometry's aabb_local, aabb_center and aabb_radius, which CollisionObject::computeAABB()
// reads on every check. Constructing an object on a shared geometry while another thread checks
// is a data race. So the objects are constructed once, with the geometry and before it is shared
// (the prototypes of RobotCollisionGeometry), and a CollisionData copies them: the implicit copy
// constructor copies the shared pointer, the transform and the box, and writes no geometry.
//
// The scene is a snapshot: the model keeps shared pointers to the scene's posed FCL objects of
// the version it was built for (Scene replaces an object when it moves, never mutates it).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"

namespace legible {

class SphereCollisionModel;

/// Closest (or deepest penetrating) pair for a configuration.
struct DistanceReport {
  double distance = 0.0;  ///< signed minimum distance in metres; negative when penetrating
  std::string link;       ///< robot link of the pair
  std::string other;      ///< scene object name, or the other link for self-collision
  bool self = false;      ///< true if the pair is robot-robot
  Eigen::Vector3d point_on_link = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_on_other = Eigen::Vector3d::Zero();
};

/// Closest pair over the waypoints of a trajectory (pathDistance).
struct PathDistanceReport {
  DistanceReport closest;  ///< closest.distance: +inf when there is nothing to measure
  int waypoint = -1;       ///< row of the trajectory the closest pair belongs to
  std::int64_t pairs = 0;        ///< (waypoint, pair) combinations the minimum ranges over
  std::int64_t exact_pairs = 0;  ///< of those, measured (FCL distance or contact depth)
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
  /// Per pair whose boxes overlap, the covering spheres of the robot shape (for meshes also
  /// spheres over its triangles) before FCL's narrow phase: spheres apart prove the pair apart,
  /// so verdicts equal FCL's alone. false: FCL on every such pair (for comparisons).
  bool pair_spheres = true;
};

/// The FCL geometry of one robot: a posed-object prototype per collision shape (geometry built
/// and its local AABB computed once), the covering spheres of each shape in its own frame (and,
/// for meshes, spheres of at most 1.5 cm covering each triangle, in clusters), and the
/// robot-robot pairs of shapes on links whose pair is enabled. Immutable; shared.
struct RobotCollisionGeometry;
using RobotCollisionGeometryPtr = std::shared_ptr<const RobotCollisionGeometry>;

/// The robot's FCL geometry, built once per RobotModel and handed out again for the same model
/// as long as it lives (a process-wide cache keyed by the model's identity: a weak pointer to
/// it, so a new model at a reused address is never mistaken for a dead one). Thread safe; the
/// first call for a robot builds under the cache's lock. Throws InvalidArgument for null.
RobotCollisionGeometryPtr robotCollisionGeometry(const RobotModelPtr& robot);
/// Number of robots whose geometry the cache holds now (expired robots are dropped on lookup).
std::size_t robotCollisionGeometryCacheSize();

class CollisionModel {
 public:
  /// Throws InvalidArgument if robot or scene is null.
  CollisionModel(RobotModelPtr robot, ScenePtr scene, CollisionCheckerOptions options = {});
  ~CollisionModel();
  CollisionModel(const CollisionModel&) = delete;
  CollisionModel& operator=(const CollisionModel&) = delete;

  const RobotModel& robot() const { return *robot_; }
  const RobotModelPtr& robotPtr() const { return robot_; }
  const Scene& scene() const { return *scene_; }
  const ScenePtr& scenePtr() const { return scene_; }
  /// The scene version the model's snapshot of the scene's objects was taken at.
  std::uint64_t sceneVersion() const { return scene_version_; }
  const CollisionCheckerOptions& options() const { return options_; }
  const RobotCollisionGeometryPtr& robotGeometry() const { return geometry_; }
  int numRobotObjects() const;
  int numSceneObjects() const;
  /// Robot-robot shape pairs checked (0 with options().self_collision off).
  int numSelfPairs() const;
  /// The covering-sphere model of the pre-pass, built on the first call (thread safe); null
  /// when the pre-pass is off or does not apply (no collision geometry, a robot of spheres, a
  /// scene with meshes).
  const SphereCollisionModel* covering() const;

 private:
  friend struct CollisionData;
  friend struct CollisionKernels;
  struct Scene_;
  RobotModelPtr robot_;
  ScenePtr scene_;
  CollisionCheckerOptions options_;
  std::uint64_t scene_version_ = 0;
  RobotCollisionGeometryPtr geometry_;
  std::unique_ptr<Scene_> scene_objects_;
  struct Covering;
  std::unique_ptr<Covering> covering_;
};

using CollisionModelPtr = std::shared_ptr<const CollisionModel>;

/// Per-thread state of the checks on one CollisionModel. Allocate once; not shareable.
struct CollisionData {
  explicit CollisionData(const CollisionModel& model);
  ~CollisionData();
  CollisionData(const CollisionData&) = delete;
  CollisionData& operator=(const CollisionData&) = delete;
  /// Configurations checked with this data (every check, distance, segment or path sample).
  std::int64_t checks = 0;
  struct Impl;
  std::unique_ptr<Impl> impl;
};

/// True if q collides with the scene or the robot itself. q must have dof finite entries (not
/// checked here; CollisionChecker checks). Counts one check.
bool fclInCollision(const CollisionModel& model, CollisionData& data, const Eigen::Ref<const Vector>& q);

/// Minimum signed distance over scene and self pairs; +inf (empty names) when there is no pair
/// to measure. Primitive pairs are exact (FCL with libccd, closed forms for spheres); a
/// penetrating mesh pair reports a negative value whose magnitude is only a lower bound of the
/// depth (FCL has no signed distance for meshes). Sizes not checked. Counts one check.
DistanceReport fclDistance(const CollisionModel& model, CollisionData& data, const Eigen::Ref<const Vector>& q);

/// The minimum over the rows q_i of `trajectory` of fclDistance(q_i).distance, the same value
/// bit for bit, by branch and bound instead of one full query per row. Every (row, pair) gets a
/// lower bound of its distance: the gap of the two FCL boxes, refined (each time it is the
/// lowest bound left) by the covering spheres of the robot shape, then, for meshes, by spheres
/// of at most 1.5 cm covering each triangle (FCL's mesh is its surface). Spheres containing the
/// shape (its triangles) bound its distance from below when their own distance is positive; a
/// touching or penetrating sphere bounds nothing, and a scene mesh has no sphere bound. Pairs
/// are measured with FCL in increasing order of their bounds until the lowest bound left cannot
/// beat the best measured value (sphere bounds less 1e-6 m, FCL's GJK tolerance, so FCL's
/// rounding never lets a pruned pair hold the minimum; box gaps exactly as fclDistance prunes).
/// Once the best value is a penetration (below -1e-6 m), a pair without a bound is measured
/// only if FCL's boolean query finds it colliding (or it lies inside a scene mesh): an apart
/// pair's distance is not negative. A measured pair starts FCL's distance query from the best
/// value so far (its BVH traversal prunes what cannot beat it; the pair holding the minimum
/// gets the same computations as without), and two meshes clearly apart under that query
/// (> 1e-6 m) skip the contact query, which would find nothing. Counts one check per row.
PathDistanceReport fclPathDistance(const CollisionModel& model, CollisionData& data,
                                   const Eigen::Ref<const RowMatrix>& trajectory);

/// As CollisionChecker::checkSegment / checkPath (sizes and resolution not checked here).
/// fclCheckPath on the trajectory (bit for bit) of this data's last fclPathDistance, when that
/// clearance was positive, reuses its bounds: every (row, pair) has a lower bound of its distance
/// there (measured, or the bound that pruned it), and a pair moves between a row and a sample of
/// an adjacent segment by at most the displacement bound of its objects' containing balls; a pair
/// whose bound less that motion stays above 1e-5 m is apart at the sample, every other pair gets
/// the checks it gets without reuse (box, spheres, FCL). Same samples, same verdicts.
PathCheckReport fclCheckSegment(const CollisionModel& model, CollisionData& data, const Eigen::Ref<const Vector>& q0,
                                const Eigen::Ref<const Vector>& q1, double resolution);
PathCheckReport fclCheckPath(const CollisionModel& model, CollisionData& data,
                             const Eigen::Ref<const RowMatrix>& trajectory, double resolution);

}  // namespace legible
