#include "legible/core/geometry.hpp"

namespace legible {
namespace {
void requirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw InvalidArgument(std::string(what) + " must be positive and finite, got " + std::to_string(v));
}
}  // namespace

Shape Shape::box(const Eigen::Vector3d& size) {
  for (int i = 0; i < 3; ++i) requirePositive(size[i], "box size");
  Shape s;
  s.type = ShapeType::Box;
  s.size = size;
  return s;
}

Shape Shape::sphere(double radius) {
  requirePositive(radius, "sphere radius");
  Shape s;
  s.type = ShapeType::Sphere;
  s.radius = radius;
  return s;
}

Shape Shape::cylinder(double radius, double length) {
  requirePositive(radius, "cylinder radius");
  requirePositive(length, "cylinder length");
  Shape s;
  s.type = ShapeType::Cylinder;
  s.radius = radius;
  s.length = length;
  return s;
}

Shape Shape::capsule(double radius, double length) {
  requirePositive(radius, "capsule radius");
  if (!(length >= 0.0) || !std::isfinite(length))
    throw InvalidArgument("capsule length must be non-negative and finite, got " + std::to_string(length));
  Shape s;
  s.type = ShapeType::Capsule;
  s.radius = radius;
  s.length = length;
  return s;
}

Shape Shape::fromMesh(std::shared_ptr<const Mesh> mesh) {
  if (!mesh || mesh->vertices.empty() || mesh->triangles.empty())
    throw InvalidArgument("mesh must have at least one triangle");
  const int n = static_cast<int>(mesh->vertices.size());
  for (const auto& t : mesh->triangles)
    for (int v : t)
      if (v < 0 || v >= n) throw InvalidArgument("mesh triangle index out of range");
  Shape s;
  s.type = ShapeType::Mesh;
  s.mesh = std::move(mesh);
  return s;
}

std::string toString(ShapeType type) {
  switch (type) {
    case ShapeType::Box: return "box";
    case ShapeType::Sphere: return "sphere";
    case ShapeType::Cylinder: return "cylinder";
    case ShapeType::Capsule: return "capsule";
    case ShapeType::Mesh: return "mesh";
  }
  return "unknown";
}

}  // namespace legible
