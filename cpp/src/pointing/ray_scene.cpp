#include "legible/pointing/ray_scene.hpp"

#include <algorithm>
#include <cmath>

namespace legible {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-12;  // hits closer than this count as "at the origin", not ahead

// Smallest root > kEps of a t^2 + 2 b t + c = 0, or +inf.
double nearestRoot(double a, double b, double c) {
  if (a <= 0.0) return kInf;
  const double disc = b * b - a * c;
  if (disc < 0.0) return kInf;
  const double s = std::sqrt(disc);
  const double t0 = (-b - s) / a;
  if (t0 > kEps) return t0;
  const double t1 = (-b + s) / a;
  return t1 > kEps ? t1 : kInf;
}

// Slab test of an axis-aligned box [lo, hi]: entry distance if > kEps, else exit distance.
double boxHit(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o,
              const Eigen::Vector3d& d) {
  double t_near = -kInf, t_far = kInf;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d(k)) < 1e-300) {
      if (o(k) < lo(k) || o(k) > hi(k)) return kInf;
      continue;
    }
    double t1 = (lo(k) - o(k)) / d(k), t2 = (hi(k) - o(k)) / d(k);
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
    if (t_near > t_far) return kInf;
  }
  if (t_near > kEps) return t_near;
  return t_far > kEps ? t_far : kInf;
}

double sphereHit(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d oc = o - c;
  return nearestRoot(d.squaredNorm(), oc.dot(d), oc.squaredNorm() - r * r);
}

// Lateral surface of the infinite cylinder x^2 + y^2 = r^2 restricted to |z| <= h.
double lateralHit(double r, double h, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double a = d.x() * d.x() + d.y() * d.y();
  const double b = o.x() * d.x() + o.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a <= 0.0) return kInf;
  const double disc = b * b - a * c;
  if (disc < 0.0) return kInf;
  const double s = std::sqrt(disc);
  for (const double t : {(-b - s) / a, (-b + s) / a})
    if (t > kEps && std::abs(o.z() + t * d.z()) <= h) return t;
  return kInf;
}

// The discs z = +-h, x^2 + y^2 <= r^2.
double capHit(double r, double h, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  if (std::abs(d.z()) < 1e-300) return kInf;
  double best = kInf;
  for (const double z : {-h, h}) {
    const double t = (z - o.z()) / d.z();
    if (t <= kEps || t >= best) continue;
    const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
    if (x * x + y * y <= r * r) best = t;
  }
  return best;
}

// Moller-Trumbore; both faces count.
double triangleHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return kInf;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return kInf;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return kInf;
  const double t = e2.dot(q) * inv;
  return t > kEps ? t : kInf;
}

}  // namespace

RayScene::RayScene(const Scene& scene) {
  items_.reserve(scene.size());
  for (const SceneObject& obj : scene.objects()) {
    Item it{obj.name, obj.shape, obj.pose, obj.pose.inverse(), Eigen::AlignedBox3d()};
    if (obj.shape.type == ShapeType::Mesh)
      for (const auto& v : obj.shape.mesh->vertices) it.local_box.extend(v);
    items_.push_back(std::move(it));
  }
  for (int i = 0; i < size(); ++i) {
    radius_.push_back(boundingRadius(i));
    center_.push_back(center(i));
  }
}

double RayScene::intersect(int index, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
  const Item& it = items_[index];
  return intersectLocal(it, it.local_from_world * origin, it.local_from_world.linear() * dir);
}

double RayScene::intersectLocal(const Item& it, const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  const Shape& s = it.shape;
  switch (s.type) {
    case ShapeType::Box:
      return boxHit(-0.5 * s.size, 0.5 * s.size, o, d);
    case ShapeType::Sphere:
      return sphereHit(Eigen::Vector3d::Zero(), s.radius, o, d);
    case ShapeType::Cylinder: {
      const double h = 0.5 * s.length;
      return std::min(lateralHit(s.radius, h, o, d), capHit(s.radius, h, o, d));
    }
    case ShapeType::Capsule: {
      const double h = 0.5 * s.length;
      const Eigen::Vector3d top(0, 0, h);
      return std::min({lateralHit(s.radius, h, o, d), sphereHit(top, s.radius, o, d),
                       sphereHit(-top, s.radius, o, d)});
    }
    case ShapeType::Mesh: {
      if (boxHit(it.local_box.min(), it.local_box.max(), o, d) == kInf) return kInf;
      const auto& m = *s.mesh;
      double best = kInf;
      for (const auto& tri : m.triangles)
        best = std::min(best, triangleHit(m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]], o, d));
      return best;
    }
  }
  return kInf;
}

RayHit RayScene::firstHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
  RayHit hit;
  for (int i = 0; i < size(); ++i) {
    const double t = intersect(i, origin, dir);
    if (t < hit.distance) hit = {i, t};
  }
  return hit;
}

void RayScene::firstHits(const Eigen::Vector3d& origin, const Eigen::Matrix3Xd& dirs, const Eigen::Vector3d& axis,
                         double cos_half_angle, std::vector<RayHit>& hits) const {
  hits.assign(dirs.cols(), RayHit{});
  const double half = std::acos(std::max(-1.0, std::min(1.0, cos_half_angle)));
  for (int k = 0; k < size(); ++k) {
    const Eigen::Vector3d v = center_[k] - origin;
    const double dist = v.norm();
    const double r = radius_[k] * (1.0 + 1e-9) + 1e-12;
    const bool inside = dist <= r;
    // Cone culling: the bounding sphere is outside the cone when the angle from the axis to
    // its centre exceeds the half-angle plus the sphere's angular radius.
    if (!inside && std::acos(std::max(-1.0, std::min(1.0, axis.dot(v) / dist))) - std::asin(r / dist) > half + 1e-9)
      continue;
    const Item& it = items_[k];
    const Eigen::Vector3d o = it.local_from_world * origin;
    const Eigen::Matrix3d R = it.local_from_world.linear();
    const double r2 = r * r, v2 = dist * dist;
    for (Eigen::Index i = 0; i < dirs.cols(); ++i) {
      if (!inside) {
        const double tc = dirs.col(i).dot(v);
        if (tc <= 0.0 || v2 - tc * tc > r2) continue;
        if (tc - std::sqrt(std::max(0.0, r2 - (v2 - tc * tc))) >= hits[i].distance) continue;
      }
      const double t = intersectLocal(it, o, R * dirs.col(i));
      if (t < hits[i].distance) hits[i] = {k, t};
    }
  }
}

int RayScene::index(const std::string& name, const std::string& arg) const {
  for (int i = 0; i < size(); ++i)
    if (items_[i].name == name) return i;
  std::string known;
  for (const Item& it : items_) known += (known.empty() ? "" : ", ") + it.name;
  throw InvalidArgument(arg + " names no scene object: '" + name + "' (known: " +
                        (known.empty() ? "none" : known) + ")");
}

Eigen::Vector3d RayScene::center(int index) const {
  const Item& it = items_[index];
  if (it.shape.type == ShapeType::Mesh) return it.world_from_local * it.local_box.center();
  return it.world_from_local.translation();
}

double RayScene::boundingRadius(int index) const {
  const Shape& s = items_[index].shape;
  switch (s.type) {
    case ShapeType::Box: return 0.5 * s.size.norm();
    case ShapeType::Sphere: return s.radius;
    case ShapeType::Cylinder: return std::hypot(s.radius, 0.5 * s.length);
    case ShapeType::Capsule: return s.radius + 0.5 * s.length;
    case ShapeType::Mesh: return 0.5 * items_[index].local_box.diagonal().norm();
  }
  return 0.0;
}

}  // namespace legible
