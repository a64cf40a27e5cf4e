#include "sphere_pair_distance.hpp"

#include <algorithm>
#include <cmath>

namespace legible::detail {
namespace {

/// Local-frame point to an axis-aligned box of half extents h centred at the origin.
double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& h, Eigen::Vector3d& s,
                   Eigen::Vector3d& n) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  if ((q.array() > 0.0).any()) {
    s = p.cwiseMax(-h).cwiseMin(h);
    const Eigen::Vector3d d = p - s;
    const double len = d.norm();
    n = d / len;
    return len;
  }
  // Inside: the nearest face is the one with the largest (least negative) q.
  int axis = 0;
  q.maxCoeff(&axis);
  const double sign = p[axis] >= 0.0 ? 1.0 : -1.0;
  s = p;
  s[axis] = sign * h[axis];
  n = Eigen::Vector3d::Zero();
  n[axis] = sign;
  return q[axis];
}

/// Local-frame point to a z-axis cylinder of radius R and half length hz centred at the origin.
double cylinderDistance(const Eigen::Vector3d& p, double R, double hz, Eigen::Vector3d& s,
                        Eigen::Vector3d& n) {
  const double rho = std::hypot(p.x(), p.y());
  // Radial unit direction; any one on the axis itself.
  const Eigen::Vector3d radial = rho > 0.0 ? Eigen::Vector3d(p.x() / rho, p.y() / rho, 0.0)
                                           : Eigen::Vector3d::UnitX();
  const double dr = rho - R, dz = std::abs(p.z()) - hz;
  const double zsign = p.z() >= 0.0 ? 1.0 : -1.0;
  if (dr > 0.0 || dz > 0.0) {
    s = std::min(rho, R) * radial;
    s.z() = std::clamp(p.z(), -hz, hz);
    const Eigen::Vector3d d = p - s;
    const double len = d.norm();
    n = d / len;
    return len;
  }
  if (dr >= dz) {
    s = R * radial;
    s.z() = p.z();
    n = radial;
    return dr;
  }
  s = p;
  s.z() = zsign * hz;
  n = Eigen::Vector3d(0.0, 0.0, zsign);
  return dz;
}

/// Local-frame point to a z-axis capsule (segment of half length hz, radius R).
double capsuleDistance(const Eigen::Vector3d& p, double R, double hz, Eigen::Vector3d& s,
                       Eigen::Vector3d& n) {
  const Eigen::Vector3d axis_point(0.0, 0.0, std::clamp(p.z(), -hz, hz));
  const Eigen::Vector3d d = p - axis_point;
  const double len = d.norm();
  n = len > 0.0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitX();
  s = axis_point + R * n;
  return len - R;
}

}  // namespace

bool pointPrimitiveDistance(const Eigen::Vector3d& p, const Shape& shape, const Pose& pose,
                            double& distance, Eigen::Vector3d& surface, Eigen::Vector3d& normal) {
  const Eigen::Vector3d local = pose.inverse() * p;
  Eigen::Vector3d s = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::UnitX();
  double d = 0.0;
  switch (shape.type) {
    case ShapeType::Sphere: {
      const double len = local.norm();
      n = len > 0.0 ? Eigen::Vector3d(local / len) : Eigen::Vector3d::UnitX();
      s = shape.radius * n;
      d = len - shape.radius;
      break;
    }
    case ShapeType::Box: d = boxDistance(local, 0.5 * shape.size, s, n); break;
    case ShapeType::Cylinder: d = cylinderDistance(local, shape.radius, 0.5 * shape.length, s, n); break;
    case ShapeType::Capsule: d = capsuleDistance(local, shape.radius, 0.5 * shape.length, s, n); break;
    case ShapeType::Mesh: return false;
  }
  distance = d;
  surface = pose * s;
  normal = pose.linear() * n;
  return true;
}

bool spherePrimitiveDistance(const Eigen::Vector3d& c, double r, const Shape& other,
                             const Pose& pose, double& distance, Eigen::Vector3d& on_sphere,
                             Eigen::Vector3d& on_other) {
  double d = 0.0;
  Eigen::Vector3d surface, normal;
  if (!pointPrimitiveDistance(c, other, pose, d, surface, normal)) return false;
  distance = d - r;
  on_other = surface;
  // The sphere's point nearest the other body (deepest inside it when they overlap).
  on_sphere = c - r * normal;
  return true;
}

}  // namespace legible::detail
