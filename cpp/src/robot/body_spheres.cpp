#include "legible/robot/body_spheres.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "legible/core/errors.hpp"

namespace legible {
namespace {

constexpr int kMaxBoxCells = 6;

// Spheres covering the segment [-half, half] on the local z axis dilated by radius r. With n
// cells the centres sit at cell midpoints for a cylinder (flat ends covered to +-half) and on
// cell boundaries for a capsule (its caps are covered by the end spheres).
void coverSegment(double r, double half, bool capsule, double spacing, const Pose& frame,
                  std::vector<Sphere>& out) {
  const double length = 2.0 * half;
  if (capsule && half <= 0.0) {  // a zero-length capsule is a sphere
    out.push_back({frame.translation(), r});
    return;
  }
  const int n = std::max(1, static_cast<int>(std::ceil(length / (spacing * r) - 1e-12)));
  const double step = length / n;
  const double radius = std::sqrt(r * r + 0.25 * step * step);
  if (capsule) {
    for (int k = 0; k <= n; ++k)
      out.push_back({frame * Eigen::Vector3d(0, 0, -half + k * step), radius});
  } else {
    for (int k = 0; k < n; ++k)
      out.push_back({frame * Eigen::Vector3d(0, 0, -half + (k + 0.5) * step), radius});
  }
}

void coverBox(const Eigen::Vector3d& size, double spacing, const Pose& frame,
              std::vector<Sphere>& out) {
  const double cell_target = spacing * size.minCoeff();
  int n[3];
  Eigen::Vector3d cell;
  for (int i = 0; i < 3; ++i) {
    n[i] = std::clamp(static_cast<int>(std::ceil(size[i] / cell_target - 1e-12)), 1, kMaxBoxCells);
    cell[i] = size[i] / n[i];
  }
  const double radius = 0.5 * cell.norm();
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const Eigen::Vector3d c(-0.5 * size[0] + (i + 0.5) * cell[0],
                                -0.5 * size[1] + (j + 0.5) * cell[1],
                                -0.5 * size[2] + (k + 0.5) * cell[2]);
        out.push_back({frame * c, radius});
      }
}

// A capsule containing every vertex: axis along the longest side of the bounding box through
// its centre; the segment is the smallest one meeting each vertex's admissible interval.
void coverMesh(const Mesh& mesh, double spacing, const Pose& frame, std::vector<Sphere>& out) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();
  dir[axis] = 1.0;
  double r = 0.0;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d d = v - centre;
    r = std::max(r, (d - d.dot(dir) * dir).norm());
  }
  r = std::max(r, 1e-6);
  double a = std::numeric_limits<double>::infinity();
  double b = -a;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d d = v - centre;
    const double t = d.dot(dir);
    const double radial2 = (d - t * dir).squaredNorm();
    const double w = std::sqrt(std::max(0.0, r * r - radial2));
    a = std::min(a, t + w);
    b = std::max(b, t - w);
  }
  const double t0 = std::min(a, b), t1 = std::max(a, b);
  // Local capsule frame: z along the chosen axis, centred on the segment midpoint.
  Pose local = Pose::Identity();
  local.translation() = centre + 0.5 * (t0 + t1) * dir;
  local.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir).toRotationMatrix();
  coverSegment(r, 0.5 * (t1 - t0), true, spacing, frame * local, out);
}

}  // namespace

std::vector<Sphere> coveringSpheres(const Shape& shape, const Pose& origin, double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw InvalidArgument("sphere spacing must be positive and finite, got " + std::to_string(spacing));
  std::vector<Sphere> out;
  switch (shape.type) {
    case ShapeType::Sphere: out.push_back({origin.translation(), shape.radius}); break;
    case ShapeType::Cylinder: coverSegment(shape.radius, 0.5 * shape.length, false, spacing, origin, out); break;
    case ShapeType::Capsule: coverSegment(shape.radius, 0.5 * shape.length, true, spacing, origin, out); break;
    case ShapeType::Box: coverBox(shape.size, spacing, origin, out); break;
    case ShapeType::Mesh:
      if (!shape.mesh) throw InvalidArgument("mesh shape without a mesh");
      coverMesh(*shape.mesh, spacing, origin, out);
      break;
  }
  return out;
}

}  // namespace legible
