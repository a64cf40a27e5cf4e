// Collision shapes shared by robot links and scene objects. A Shape is geometry in its own
// frame; where it sits is a Pose kept beside it (link origin or scene object pose).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "legible/core/types.hpp"

namespace legible {

/// A triangle mesh in metres, in the frame of the shape.
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

enum class ShapeType { Box, Sphere, Cylinder, Capsule, Mesh };

/// Primitive or mesh geometry. Conventions (as in URDF and FCL): boxes are centred with full
/// side lengths `size`; cylinders and capsules are centred on the origin along the local z
/// axis with `radius` and `length` (the capsule's length excludes its hemispherical caps).
struct Shape {
  ShapeType type = ShapeType::Sphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full extents
  double radius = 0.0;                             ///< sphere, cylinder, capsule
  double length = 0.0;                             ///< cylinder, capsule
  std::shared_ptr<const Mesh> mesh;                ///< mesh only

  static Shape box(const Eigen::Vector3d& size);
  static Shape sphere(double radius);
  static Shape cylinder(double radius, double length);
  static Shape capsule(double radius, double length);
  static Shape fromMesh(std::shared_ptr<const Mesh> mesh);
};

std::string toString(ShapeType type);

}  // namespace legible
