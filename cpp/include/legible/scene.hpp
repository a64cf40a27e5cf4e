// Scene: the static world as named FCL objects (box, sphere, cylinder, capsule, mesh), each
// with a pose. A version counter lets checkers and distance fields notice edits.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "legible/geometry.hpp"
#include "legible/types.hpp"

namespace fcl {
template <typename S> class CollisionObject;
}

namespace legible {

struct SceneObject {
  std::string name;
  Shape shape;
  Pose pose = Pose::Identity();
  std::shared_ptr<fcl::CollisionObject<double>> fcl_object;  ///< posed FCL object
};

class Scene {
 public:
  /// Adds an object and returns its name (generated as "<type>_<k>" when `name` is empty).
  /// Throws InvalidArgument for non-positive sizes, a duplicate name, or non-finite poses.
  std::string add(const Shape& shape, const Pose& pose, const std::string& name = "");
  std::string addBox(const Eigen::Vector3d& size, const Pose& pose, const std::string& name = "");
  std::string addSphere(double radius, const Pose& pose, const std::string& name = "");
  std::string addCylinder(double radius, double length, const Pose& pose, const std::string& name = "");
  std::string addCapsule(double radius, double length, const Pose& pose, const std::string& name = "");
  std::string addMesh(std::shared_ptr<const Mesh> mesh, const Pose& pose, const std::string& name = "");
  /// Throws InvalidArgument naming unknown objects.
  void remove(const std::string& name);
  void setPose(const std::string& name, const Pose& pose);
  const SceneObject& object(const std::string& name) const;
  const std::vector<SceneObject>& objects() const { return objects_; }
  bool empty() const { return objects_.empty(); }
  std::size_t size() const { return objects_.size(); }
  /// Incremented by every edit.
  std::uint64_t version() const { return version_; }
  /// Axis-aligned bounds of all objects (empty box when the scene is empty).
  Eigen::AlignedBox3d bounds() const;

 private:
  std::vector<SceneObject> objects_;
  std::uint64_t version_ = 0;
  int counter_ = 0;
};

using ScenePtr = std::shared_ptr<const Scene>;

}  // namespace legible
