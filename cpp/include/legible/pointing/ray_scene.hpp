// RayScene: exact ray casting against the objects of a Scene, for the ray model of pointing
// (thesis Eq. 8.4). FCL 0.7 has no ray query, so each shape has its own closed-form test in
// the object's frame: slabs for boxes, a quadratic for spheres, the lateral quadratic plus the
// two cap discs for cylinders, lateral surface plus two end spheres for capsules, and
// Moller-Trumbore over every triangle (after a slab test on the mesh's bounding box) for
// meshes. A RayScene is a snapshot: build a new one after editing the scene.
#pragma once

#include <limits>
#include <vector>

#include "legible/world/scene.hpp"

namespace legible {

/// The nearest hit of a ray: object index into Scene::objects(), -1 for none, and the distance.
struct RayHit {
  int object = -1;
  double distance = std::numeric_limits<double>::infinity();
};

class RayScene {
 public:
  explicit RayScene(const Scene& scene);

  /// Distance along the unit direction `dir` from `origin` to the first surface point of
  /// object `index` at distance > 0, or +inf. A ray starting inside a solid hits its exit
  /// surface (the object does not block from within, it is hit).
  double intersect(int index, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;
  /// The first object along the ray (nearest hit over all objects).
  RayHit firstHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;
  /// First hits of a bundle of unit directions from one origin, all within the cone of
  /// half-angle acos(cos_half_angle) about the unit `axis` (same answers as firstHit per ray).
  /// Objects whose bounding sphere lies outside the cone are skipped for the whole bundle, and
  /// a ray is tested exactly only against objects whose bounding sphere it meets; the origin
  /// is moved into each object's frame once per bundle. `hits` is resized to dirs.cols().
  void firstHits(const Eigen::Vector3d& origin, const Eigen::Matrix3Xd& dirs, const Eigen::Vector3d& axis,
                 double cos_half_angle, std::vector<RayHit>& hits) const;

  int size() const { return static_cast<int>(items_.size()); }
  /// Index of an object by name; throws InvalidArgument naming `arg` and listing the names.
  int index(const std::string& name, const std::string& arg = "object") const;
  const std::string& name(int index) const { return items_[index].name; }
  /// World centre of an object (the origin of its pose; for meshes the centre of its box).
  Eigen::Vector3d center(int index) const;
  /// Radius of a sphere about center(index) that encloses the object.
  double boundingRadius(int index) const;

 private:
  struct Item {
    std::string name;
    Shape shape;
    Pose world_from_local;
    Pose local_from_world;
    Eigen::AlignedBox3d local_box;  ///< meshes: bounding box of the vertices
  };
  double intersectLocal(const Item& it, const Eigen::Vector3d& o, const Eigen::Vector3d& d) const;
  std::vector<Item> items_;
  std::vector<double> radius_;              ///< bounding radius per object
  std::vector<Eigen::Vector3d> center_;     ///< world centre per object
};

}  // namespace legible
