// Scene: the static world as named FCL objects (box, sphere, cylinder, capsule, mesh), each
// with a pose. A version counter lets checkers and distance fields notice edits.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "legible/core/geometry.hpp"
#include "legible/core/types.hpp"

namespace fcl {
template <typename S> class CollisionObject;
template <typename S> class CollisionGeometry;
}

namespace legible {

/// One named, posed object of a scene. The FCL geometry is shared between copies of a scene
/// (it is immutable); the posed FCL object is replaced, never mutated, when the pose changes.
struct SceneObject {
  std::string name;
  Shape shape;
  Pose pose = Pose::Identity();
  std::shared_ptr<fcl::CollisionObject<double>> fcl_object;  ///< posed FCL object
};

/// Builds a pose from a position and a quaternion given as (x, y, z, w). A quaternion whose
/// norm is within 1e-6 of 1 is normalised; any other norm, or a non-finite entry, throws
/// InvalidArgument naming `arg`.
Pose poseFromPositionQuaternion(const Eigen::Vector3d& position, const Eigen::Vector4d& xyzw,
                                const std::string& arg = "orientation");

/// Builds a pose from a 4x4 homogeneous matrix. Throws InvalidArgument naming `arg` unless it
/// is finite, its last row is (0, 0, 0, 1) and its rotation block is orthonormal with
/// determinant +1 (tolerance 1e-6; the rotation is re-orthonormalised).
Pose poseFromMatrix(const Eigen::Matrix4d& matrix, const std::string& arg = "pose");

/// Throws InvalidArgument naming `arg` unless `pose` is finite and its linear part is a
/// rotation (orthonormal, determinant +1, tolerance 1e-6).
void checkPose(const Pose& pose, const std::string& arg = "pose");

/// Largest size (m) of a shape and largest |coordinate| of a pose or mesh vertex. Robots work
/// within metres; beyond this FCL's narrow phase loses all precision (a 1e300 box crashes it).
constexpr double kMaxSceneExtent = 1e3;
/// Most objects one scene holds (every check loops over them).
constexpr std::size_t kMaxSceneObjects = 100000;

/// Throws InvalidArgument unless the shape's sizes are positive, finite and at most
/// kMaxSceneExtent (capsule length may be zero) and a mesh has triangles with valid indices,
/// vertices within +-kMaxSceneExtent, and at least one triangle of non-zero area (zero-area
/// ones are left out of the FCL model).
void checkShape(const Shape& shape);

/// A new FCL geometry for `shape` (a BVHModel<OBBRSS> for meshes).
std::shared_ptr<fcl::CollisionGeometry<double>> makeFclGeometry(const Shape& shape);

class Scene {
 public:
  /// Adds an object and returns its name (generated as "<type>_<k>" when `name` is empty).
  /// Throws InvalidArgument naming the object for a shape checkShape rejects, a position
  /// beyond kMaxSceneExtent, a non-finite pose, a duplicate name, or a full scene.
  std::string add(const Shape& shape, const Pose& pose, const std::string& name = "");
  std::string addBox(const Eigen::Vector3d& size, const Pose& pose, const std::string& name = "");
  std::string addSphere(double radius, const Pose& pose, const std::string& name = "");
  std::string addCylinder(double radius, double length, const Pose& pose, const std::string& name = "");
  std::string addCapsule(double radius, double length, const Pose& pose, const std::string& name = "");
  std::string addMesh(std::shared_ptr<const Mesh> mesh, const Pose& pose, const std::string& name = "");
  /// Throws InvalidArgument naming unknown objects.
  void remove(const std::string& name);
  /// Moves an object; throws InvalidArgument for unknown names or invalid poses.
  void setPose(const std::string& name, const Pose& pose);
  /// Throws InvalidArgument naming unknown objects (and listing the known ones).
  const SceneObject& object(const std::string& name) const;
  bool contains(const std::string& name) const { return find(name) >= 0; }
  /// Object names in insertion order.
  std::vector<std::string> names() const;
  const std::vector<SceneObject>& objects() const { return objects_; }
  bool empty() const { return objects_.empty(); }
  std::size_t size() const { return objects_.size(); }
  /// Incremented by every edit.
  std::uint64_t version() const { return version_; }
  /// Names the scene's contents: a value no other content state of any scene has had, kept by
  /// copies (so caches of derived data, e.g. distance fields, can be keyed by it).
  std::uint64_t contentId() const { return content_id_; }
  /// Axis-aligned bounds of all objects (empty box when the scene is empty).
  Eigen::AlignedBox3d bounds() const;

 private:
  int find(const std::string& name) const;
  int requireIndex(const std::string& name) const;

  std::vector<SceneObject> objects_;
  std::uint64_t version_ = 0;
  std::uint64_t content_id_ = 0;
  int counter_ = 0;
};

using ScenePtr = std::shared_ptr<const Scene>;

}  // namespace legible
