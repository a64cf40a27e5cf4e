// Sphere checker: model construction (spheres grouped by link, scene primitives as columns),
// the FK-interleaved collision pass with its vectorised kernels, and the signed distance.
#include "legible/world/sphere_collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "legible/robot/body_spheres.hpp"
#include "path_sampling.hpp"

namespace legible {
namespace {

Eigen::ArrayXd column(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::ArrayXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

/// The FK step of one link, as forwardKinematics does it (parent pose times the joint origin,
/// then the joint's motion), on separate rotation and translation (fixed-size products, no
/// 4x4 temporaries), so the sphere checker's link poses equal RobotModel's.
void placeLink(const Eigen::Matrix3d& Rp, const Eigen::Vector3d& tp, const Eigen::Matrix3d& Ro,
               const Eigen::Vector3d& to, int joint, JointType type, bool axis_is_z,
               const Eigen::Vector3d& axis, const Eigen::Ref<const Vector>& q, Eigen::Matrix3d& R,
               Eigen::Vector3d& t) {
  R.noalias() = Rp * Ro;
  t.noalias() = Rp * to;
  t += tp;
  if (joint < 0) return;
  const double v = q[joint];
  if (type == JointType::Prismatic) {
    t.noalias() += R * (axis * v);
  } else if (axis_is_z) {
    const double c = std::cos(v), s = std::sin(v);
    const Eigen::Vector3d x = R.col(0), y = R.col(1);
    R.col(0) = c * x + s * y;
    R.col(1) = c * y - s * x;
  } else {
    R = R * Eigen::AngleAxisd(v, axis).toRotationMatrix();
  }
}

/// Signed distance of point p to a primitive, and the outward unit direction n (its gradient),
/// so that p - d * n is the closest surface point.
double boxDistance(const Eigen::Vector3d& p_local, const Eigen::Vector3d& half, Eigen::Vector3d& n_local) {
  const Eigen::Vector3d a = p_local.cwiseAbs() - half;
  const Eigen::Vector3d out = a.cwiseMax(0.0);
  const double outside = out.norm();
  if (outside > 0.0) {
    n_local = out.cwiseProduct(p_local.cwiseSign()) / outside;
    return outside;
  }
  int axis = 0;
  const double inside = a.maxCoeff(&axis);  // <= 0: the nearest face
  n_local = Eigen::Vector3d::Zero();
  n_local[axis] = p_local[axis] >= 0.0 ? 1.0 : -1.0;
  return inside;
}

/// Any unit vector orthogonal to `axis` (for points on the axis of a cylinder or capsule).
Eigen::Vector3d orthogonal(const Eigen::Vector3d& axis) {
  return axis.unitOrthogonal();
}

double axialDistance(const Eigen::Vector3d& d, const Eigen::Vector3d& axis, double half,
                     double radius, bool capsule, Eigen::Vector3d& n) {
  const double t = d.dot(axis);
  if (capsule) {
    const Eigen::Vector3d r = d - std::clamp(t, -half, half) * axis;
    const double len = r.norm();
    n = len > 0.0 ? Eigen::Vector3d(r / len) : orthogonal(axis);
    return len - radius;
  }
  const Eigen::Vector3d radial = d - t * axis;
  const double rho = radial.norm();
  const Eigen::Vector3d u = rho > 0.0 ? Eigen::Vector3d(radial / rho) : orthogonal(axis);
  const double qr = rho - radius, qa = std::abs(t) - half;
  const double sa = t >= 0.0 ? 1.0 : -1.0;
  if (qr > 0.0 && qa > 0.0) {
    const double len = std::hypot(qr, qa);
    n = (qr * u + qa * sa * axis) / len;
    return len;
  }
  if (qr >= qa) {
    n = u;
    return qr;
  }
  n = sa * axis;
  return qa;
}

}  // namespace

std::string toString(SphereModelKind kind) {
  switch (kind) {
    case SphereModelKind::Exact: return "exact";
    case SphereModelKind::Covering: return "covering";
    case SphereModelKind::BodySpheres: return "body_spheres";
  }
  return "unknown";
}

bool SphereCollisionModel::supports(const Scene& scene) {
  for (const auto& o : scene.objects())
    if (o.shape.type == ShapeType::Mesh) return false;
  return true;
}

bool SphereCollisionModel::robotIsSpheres(const RobotModel& robot) {
  const auto& geometry = robot.collisionGeometry();
  if (geometry.empty()) return false;
  for (const auto& g : geometry)
    if (g.shape.type != ShapeType::Sphere) return false;
  return true;
}

SphereCollisionModel::SphereCollisionModel(RobotModelPtr robot, const Scene& scene,
                                           SphereCheckerOptions options)
    : robot_(std::move(robot)), options_(options) {
  if (!robot_) throw InvalidArgument("robot must not be null");
  if (!(options_.spacing > 0.0) || !std::isfinite(options_.spacing))
    throw InvalidArgument("spacing must be positive and finite, got " + std::to_string(options_.spacing));
  const RobotModel& r = *robot_;

  // Spheres of the chosen source, tagged with their link.
  struct Tagged {
    int link;
    Eigen::Vector3d center;
    double radius;
  };
  std::vector<Tagged> spheres;
  if (options_.source == SphereSource::BodySpheres) {
    kind_ = SphereModelKind::BodySpheres;
    for (const auto& s : r.bodySpheres()) spheres.push_back({s.link, s.center, s.radius});
  } else {
    kind_ = robotIsSpheres(r) ? SphereModelKind::Exact : SphereModelKind::Covering;
    for (const auto& g : r.collisionGeometry())
      for (const auto& s : coveringSpheres(g.shape, g.origin, options_.spacing))
        spheres.push_back({g.link, s.center, s.radius});
  }
  if (spheres.empty())
    throw InvalidArgument("robot '" + r.name() + "' has no " +
                          (options_.source == SphereSource::BodySpheres ? "body spheres" : "collision geometry") +
                          " for the sphere checker");
  std::stable_sort(spheres.begin(), spheres.end(),
                   [](const Tagged& a, const Tagged& b) { return a.link < b.link; });

  const int n = static_cast<int>(spheres.size());
  local_.resize(n, 3);
  radius_.resize(n);
  sphere_link_.resize(n);
  for (int i = 0; i < n; ++i) {
    local_.row(i) = spheres[i].center.transpose();
    radius_[i] = spheres[i].radius;
    sphere_link_[i] = spheres[i].link;
  }

  // Links in FK order with their sphere blocks and bounding spheres.
  links_.resize(r.numLinks());
  for (int i = 0; i < r.numLinks(); ++i) {
    const LinkInfo& info = r.links()[i];
    Link& l = links_[i];
    l.parent = info.parent;
    l.joint = info.joint;
    l.joint_type = info.joint_type;
    l.axis = info.axis;
    l.axis_is_z = info.axis == Eigen::Vector3d::UnitZ();
    l.origin_rotation = info.origin.linear();
    l.origin_translation = info.origin.translation();
    const auto first = std::lower_bound(sphere_link_.begin(), sphere_link_.end(), i);
    const auto last = std::upper_bound(sphere_link_.begin(), sphere_link_.end(), i);
    l.begin = static_cast<int>(first - sphere_link_.begin());
    l.count = static_cast<int>(last - first);
    if (l.count == 0) continue;
    const auto block = local_.middleRows(l.begin, l.count);
    const auto radii = radius_.segment(l.begin, l.count);
    const Eigen::Vector3d lo = (block.array().colwise() - radii).colwise().minCoeff().transpose();
    const Eigen::Vector3d hi = (block.array().colwise() + radii).colwise().maxCoeff().transpose();
    l.bound_center = 0.5 * (lo + hi);
    l.bound_radius = ((block.rowwise() - l.bound_center.transpose()).rowwise().norm().array() + radii).maxCoeff();
    fk_links_ = i + 1;
  }
  for (const Link& l : links_) bound_radii_.push_back(l.bound_radius);
  offset_ = Eigen::ArrayXd::Zero(n);
  for (const Link& l : links_) {
    double largest = 0.0;
    for (int i = l.begin; i < l.begin + l.count; ++i) {
      offset_[i] = (local_.row(i).transpose() - l.bound_center).norm();
      largest = std::max(largest, offset_[i]);
    }
    max_offset_.push_back(largest);
  }

  // For the sweep margins: the links with a joint from each link up to the root, leaf first.
  for (int i = 0; i < r.numLinks(); ++i)
    for (int k = i; k >= 0; k = r.links()[k].parent)
      if (r.links()[k].joint >= 0) links_[i].chain.push_back(k);

  // Enabled self pairs grouped by their later link, so each is tested once both are placed.
  if (options_.self_collision) {
    for (int b = 0; b < r.numLinks(); ++b) {
      links_[b].pairs_begin = static_cast<int>(self_pairs_.size());
      if (links_[b].count > 0)
        for (int a = 0; a < b; ++a)
          if (links_[a].count > 0 && !r.selfCollisionDisabled(a, b)) self_pairs_.emplace_back(a, b);
      links_[b].pairs_end = static_cast<int>(self_pairs_.size());
    }
  }
  // The chains are leaf first, so the joints two links share are a common tail.
  for (const auto& [a, b] : self_pairs_) {
    const auto& ca = links_[a].chain;
    const auto& cb = links_[b].chain;
    std::size_t shared = 0;
    while (shared < ca.size() && shared < cb.size() && ca[ca.size() - 1 - shared] == cb[cb.size() - 1 - shared])
      ++shared;
    self_depths_.emplace_back(static_cast<int>(ca.size() - shared), static_cast<int>(cb.size() - shared));
  }
  for (const Link& l : links_) max_chain_ = std::max(max_chain_, static_cast<int>(l.chain.size()));

  // Scene primitives as columns.
  std::vector<double> b[15], s[4], c[8], k[8], bb[15], rounding;
  for (const auto& o : scene.objects()) {
    const int id = static_cast<int>(obstacle_names_.size());
    const Eigen::Vector3d p = o.pose.translation();
    const Eigen::Matrix3d R = o.pose.linear();
    const double r = o.shape.radius, half = 0.5 * o.shape.length;
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    double round = 0.0;
    int kind = 0, index = 0;
    switch (o.shape.type) {
      case ShapeType::Box: h = 0.5 * o.shape.size; index = static_cast<int>(boxes_.object.size()); break;
      case ShapeType::Sphere: round = r; kind = 1; index = static_cast<int>(spheres_.object.size()); break;
      case ShapeType::Cylinder: h = {r, r, half}; kind = 2; index = static_cast<int>(cylinders_.object.size()); break;
      case ShapeType::Capsule: h = {0, 0, half}; round = r; kind = 3; index = static_cast<int>(capsules_.object.size()); break;
      case ShapeType::Mesh: break;
    }
    const double bv[15] = {p.x(), p.y(), p.z(), h.x(), h.y(), h.z(), R(0, 0), R(0, 1), R(0, 2),
                           R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
    for (int j = 0; j < 15; ++j) bb[j].push_back(bv[j]);
    rounding.push_back(round);
    bounds_.kind.push_back(kind);
    bounds_.index.push_back(index);
    switch (o.shape.type) {
      case ShapeType::Box: {
        const double v[15] = {p.x(), p.y(), p.z(), 0.5 * o.shape.size.x(), 0.5 * o.shape.size.y(),
                              0.5 * o.shape.size.z(), R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                              R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
        for (int j = 0; j < 15; ++j) b[j].push_back(v[j]);
        boxes_.object.push_back(id);
        break;
      }
      case ShapeType::Sphere: {
        const double v[4] = {p.x(), p.y(), p.z(), o.shape.radius};
        for (int j = 0; j < 4; ++j) s[j].push_back(v[j]);
        spheres_.object.push_back(id);
        break;
      }
      case ShapeType::Cylinder:
      case ShapeType::Capsule: {
        const Eigen::Vector3d a = R.col(2);
        const double v[8] = {p.x(), p.y(), p.z(), a.x(), a.y(), a.z(), 0.5 * o.shape.length, o.shape.radius};
        const bool capsule = o.shape.type == ShapeType::Capsule;
        for (int j = 0; j < 8; ++j) (capsule ? k : c)[j].push_back(v[j]);
        (capsule ? capsules_ : cylinders_).object.push_back(id);
        break;
      }
      case ShapeType::Mesh:
        throw InvalidArgument("scene object '" + o.name +
                              "' is a mesh; the sphere checker tests primitives only (use the FCL "
                              "CollisionChecker, collision_checker=\"fcl\")");
    }
    obstacle_names_.push_back(o.name);
  }
  Boxes& bx = bounds_.box;
  bx.cx = column(bb[0]); bx.cy = column(bb[1]); bx.cz = column(bb[2]);
  bx.hx = column(bb[3]); bx.hy = column(bb[4]); bx.hz = column(bb[5]);
  for (int j = 0; j < 9; ++j) bx.r[j] = column(bb[6 + j]);
  bounds_.rounding = column(rounding);
  boxes_.cx = column(b[0]); boxes_.cy = column(b[1]); boxes_.cz = column(b[2]);
  boxes_.hx = column(b[3]); boxes_.hy = column(b[4]); boxes_.hz = column(b[5]);
  for (int j = 0; j < 9; ++j) boxes_.r[j] = column(b[6 + j]);
  spheres_.cx = column(s[0]); spheres_.cy = column(s[1]); spheres_.cz = column(s[2]);
  spheres_.radius = column(s[3]);
  for (auto [dst, src] : {std::pair<Axial*, std::vector<double>*>{&cylinders_, c}, {&capsules_, k}}) {
    dst->cx = column(src[0]); dst->cy = column(src[1]); dst->cz = column(src[2]);
    dst->ax = column(src[3]); dst->ay = column(src[4]); dst->az = column(src[5]);
    dst->half = column(src[6]); dst->radius = column(src[7]);
  }
  scene_version_ = scene.version();
}

SphereCollisionData::SphereCollisionData(const SphereCollisionModel& model)
    : rotations(model.links_.size(), Eigen::Matrix3d::Identity()),
      translations(model.links_.size(), Eigen::Vector3d::Zero()),
      centers(model.numSpheres(), 3),
      scratch(std::max(model.numSpheres(), model.numObstacles()) + 1),
      bound_centers(model.links_.size(), Eigen::Vector3d::Zero()),
      broad(model.numObstacles() + 1),
      sweep_margin(Eigen::ArrayXd::Zero(model.numSpheres())),
      swept_radius(model.radius_),
      link_margin(model.links_.size(), 0.0),
      swept_bound(model.bound_radii_),
      partial_a(Eigen::ArrayXXd::Zero(model.links_.size(), model.max_chain_ + 1)),
      partial_b(Eigen::ArrayXXd::Zero(model.links_.size(), model.max_chain_ + 1)),
      sweep_q(model.robot().dof()),
      sweep_h(model.robot().dof()) {}

/// The vectorised tests. Each "measure" is positive exactly when the spheres overlap the
/// primitive: (r + R)^2 - |c - p|^2 for spheres and capsules (p the closest point of the
/// centre or segment), r^2 - d^2 for boxes and cylinders (d the distance of the centre to the
/// solid, 0 inside). No square root except the cylinder's radial distance.
struct SphereKernels {
  using M = SphereCollisionModel;

  /// Many spheres (a block of data.centers, radii r) against primitive k of each kind; the
  /// measures go to data.scratch.head(n); returns their maximum.
  template <typename C, typename R>
  static double boxMany(const M::Boxes& o, int k, const C& X, const C& Y, const C& Z, const R& r,
                        Eigen::ArrayXd& out) {
    const auto n = r.size();
    const auto px = X - o.cx[k];
    const auto py = Y - o.cy[k];
    const auto pz = Z - o.cz[k];
    // Local coordinates R^T (c - p): the box axes are R's columns.
    const auto dx = ((px * o.r[0][k] + py * o.r[3][k] + pz * o.r[6][k]).abs() - o.hx[k]).max(0.0);
    const auto dy = ((px * o.r[1][k] + py * o.r[4][k] + pz * o.r[7][k]).abs() - o.hy[k]).max(0.0);
    const auto dz = ((px * o.r[2][k] + py * o.r[5][k] + pz * o.r[8][k]).abs() - o.hz[k]).max(0.0);
    out.head(n) = r.square() - dx.square() - dy.square() - dz.square();
    return out.head(n).maxCoeff();
  }
  template <typename C, typename R>
  static double sphereMany(const M::Spheres& o, int k, const C& X, const C& Y, const C& Z,
                           const R& r, Eigen::ArrayXd& out) {
    const auto n = r.size();
    out.head(n) = (r + o.radius[k]).square() - (X - o.cx[k]).square() - (Y - o.cy[k]).square() -
                  (Z - o.cz[k]).square();
    return out.head(n).maxCoeff();
  }
  template <typename C, typename R>
  static double axialMany(const M::Axial& o, bool capsule, int k, const C& X, const C& Y,
                          const C& Z, const R& r, Eigen::ArrayXd& out) {
    const auto n = r.size();
    const auto px = X - o.cx[k];
    const auto py = Y - o.cy[k];
    const auto pz = Z - o.cz[k];
    const auto t = px * o.ax[k] + py * o.ay[k] + pz * o.az[k];
    if (capsule) {
      const auto tc = t.max(-o.half[k]).min(o.half[k]);
      out.head(n) = (r + o.radius[k]).square() - (px - tc * o.ax[k]).square() -
                    (py - tc * o.ay[k]).square() - (pz - tc * o.az[k]).square();
    } else {
      const auto radial2 = (px.square() + py.square() + pz.square() - t.square()).max(0.0);
      const auto dr = (radial2.sqrt() - o.radius[k]).max(0.0);
      const auto da = (t.abs() - o.half[k]).max(0.0);
      out.head(n) = r.square() - dr.square() - da.square();
    }
    return out.head(n).maxCoeff();
  }

  /// One sphere (centre q, radius rq) against every primitive's rounded box: measures to `out`.
  static void boundsOne(const M::Bounds& o, const Eigen::Vector3d& q, double rq, Eigen::ArrayXd& out) {
    const M::Boxes& b = o.box;
    const auto n = b.cx.size();
    const auto px = q.x() - b.cx;
    const auto py = q.y() - b.cy;
    const auto pz = q.z() - b.cz;
    const auto dx = ((px * b.r[0] + py * b.r[3] + pz * b.r[6]).abs() - b.hx).max(0.0);
    const auto dy = ((px * b.r[1] + py * b.r[4] + pz * b.r[7]).abs() - b.hy).max(0.0);
    const auto dz = ((px * b.r[2] + py * b.r[5] + pz * b.r[8]).abs() - b.hz).max(0.0);
    out.head(n) = (o.rounding + rq).square() - dx.square() - dy.square() - dz.square();
  }

  /// Link li's spheres (placed in data) against the scene: broadphase with the link's bounding
  /// sphere against every primitive's rounded box in one pass, then the exact test of the
  /// link's spheres against each primitive the bound touches. For a one-sphere link the bound
  /// is the sphere, and the rounded box is exact except for cylinders.
  static bool linkHitsScene(const M& m, SphereCollisionData& d, int li, const Eigen::ArrayXd& radius,
                            const std::vector<double>& bound) {
    const M::Link& l = m.links_[li];
    const auto n = m.bounds_.box.cx.size();
    if (n == 0) return false;
    boundsOne(m.bounds_, d.bound_centers[li], bound[li], d.broad);
    for (Eigen::Index k = 0; k < n; ++k)
      if (d.broad[k] > 0.0 && narrow(m, d, l, static_cast<int>(k), radius)) return true;
    return false;
  }

  /// The exact test of link l's spheres against primitive k of bounds_ (its broadphase hit).
  static bool narrow(const M& m, SphereCollisionData& d, const M::Link& l, int k, const Eigen::ArrayXd& radius) {
    const int kind = m.bounds_.kind[k], i = m.bounds_.index[k];
    if (l.count == 1 && kind != 2) return true;
    const auto block = d.centers.middleRows(l.begin, l.count);
    const auto X = block.col(0).array(), Y = block.col(1).array(), Z = block.col(2).array();
    const auto r = radius.segment(l.begin, l.count);
    switch (kind) {
      case 0: return boxMany(m.boxes_, i, X, Y, Z, r, d.scratch) > 0.0;
      case 1: return sphereMany(m.spheres_, i, X, Y, Z, r, d.scratch) > 0.0;
      case 2: return axialMany(m.cylinders_, false, i, X, Y, Z, r, d.scratch) > 0.0;
      default: return axialMany(m.capsules_, true, i, X, Y, Z, r, d.scratch) > 0.0;
    }
  }

  /// Spheres of links a and b (both placed) overlap: bounding spheres first, then one
  /// vectorised test of each sphere of a against all of b's.
  static bool linksOverlap(const M& m, SphereCollisionData& d, int a, int b, const Eigen::ArrayXd& radius,
                           const std::vector<double>& bound) {
    const M::Link& la = m.links_[a];
    const M::Link& lb = m.links_[b];
    const double rr = bound[a] + bound[b];
    if ((d.bound_centers[a] - d.bound_centers[b]).squaredNorm() >= rr * rr) return false;
    const auto block = d.centers.middleRows(lb.begin, lb.count);
    const auto X = block.col(0).array(), Y = block.col(1).array(), Z = block.col(2).array();
    const auto rb = radius.segment(lb.begin, lb.count);
    const Eigen::Vector3d& cb = d.bound_centers[b];
    for (int i = la.begin; i < la.begin + la.count; ++i) {
      const double ri = radius[i];
      const double cx = d.centers(i, 0), cy = d.centers(i, 1), cz = d.centers(i, 2);
      // Sphere i against b's bounding sphere first.
      const double reach = ri + bound[b];
      if ((cx - cb.x()) * (cx - cb.x()) + (cy - cb.y()) * (cy - cb.y()) + (cz - cb.z()) * (cz - cb.z()) >= reach * reach)
        continue;
      d.scratch.head(lb.count) = (rb + ri).square() - (X - cx).square() - (Y - cy).square() - (Z - cz).square();
      if (d.scratch.head(lb.count).maxCoeff() > 0.0) return true;
    }
    return false;
  }

  static void place(const M& m, SphereCollisionData& d, int i, const Eigen::Ref<const Vector>& q) {
    const M::Link& l = m.links_[i];
    Eigen::Matrix3d& R = d.rotations[i];
    Eigen::Vector3d& t = d.translations[i];
    if (i == 0) {
      R.setIdentity();
      t.setZero();
    } else {
      placeLink(d.rotations[l.parent], d.translations[l.parent], l.origin_rotation,
                l.origin_translation, l.joint, l.joint_type, l.axis_is_z, l.axis, q, R, t);
    }
    if (l.count == 0) return;
    // World centres column by column: x = R00 lx + R01 ly + R02 lz + tx, ... (vectorised over
    // the link's spheres; a general matrix product costs more at these sizes).
    const auto L = m.local_.middleRows(l.begin, l.count).array();
    auto C = d.centers.middleRows(l.begin, l.count).array();
    for (int row = 0; row < 3; ++row)
      C.col(row) = L.col(0) * R(row, 0) + L.col(1) * R(row, 1) + L.col(2) * R(row, 2) + t[row];
    d.bound_centers[i].noalias() = R * l.bound_center;
    d.bound_centers[i] += t;
  }

  /// The robot at q with sphere radii `radius` and link bounds `bound` (the model's own, or
  /// grown ones for a swept check) overlaps the scene or itself.
  static bool collides(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q,
                       const Eigen::ArrayXd& radius, const std::vector<double>& bound) {
    d.placed_links = 0;
    for (int i = 0; i < m.fk_links_; ++i) {
      place(m, d, i, q);
      d.placed_links = i + 1;
      const M::Link& l = m.links_[i];
      if (l.count == 0) continue;
      if (linkHitsScene(m, d, i, radius, bound)) return true;
      for (int p = l.pairs_begin; p < l.pairs_end; ++p)
        if (linksOverlap(m, d, m.self_pairs_[p].first, i, radius, bound)) return true;
    }
    return false;
  }
  static bool collides(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q) {
    return collides(m, d, q, m.radius_, m.bound_radii_);
  }

  static void placeAll(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q) {
    for (int i = 0; i < m.fk_links_; ++i) place(m, d, i, q);
    d.placed_links = m.fk_links_;
  }

  /// Sweep margins of the robot placed at c for the box of configurations |q_j - c_j| <= h_j:
  /// margin_i bounds how far sphere i's centre is from its place at c anywhere in the box.
  /// Walking a sphere's chain from the leaf, with acc = sum over the joints below of R_k h_k,
  /// joint j moves the centre at a speed of at most R_j |dq_j|, where R_j = (distance of the
  /// centre from j's axis at c) + acc bounds its distance from the axis in the whole box (the
  /// axis is fixed in j's link frame, in which only the joints below move the centre); a
  /// prismatic joint moves it at |dq_j|. So margin = acc after the root, with
  /// acc <- acc (1 + h_j) + distance_j h_j (revolute) or acc + h_j (prismatic).
  static void sweepMargins(const M& m, SphereCollisionData& d, const Vector& h) {
    for (int li = 0; li < m.fk_links_; ++li) linkMargins(m, d, li, h);
  }
  /// sweepMargins of link li's spheres (its chain placed), and their maximum in link_margin.
  static void linkMargins(const M& m, SphereCollisionData& d, int li, const Vector& h) {
    {
      const M::Link& l = m.links_[li];
      d.link_margin[li] = 0.0;
      if (l.count == 0) return;
      auto acc = d.sweep_margin.segment(l.begin, l.count);
      acc.setZero();
      const auto C = d.centers.middleRows(l.begin, l.count).array();
      for (int k : l.chain) {
        const M::Link& joint_link = m.links_[k];
        const double hj = h[joint_link.joint];
        if (hj == 0.0) continue;
        if (joint_link.joint_type == JointType::Prismatic) {
          acc += hj;
          continue;
        }
        const Eigen::Vector3d a = d.rotations[k] * joint_link.axis;
        const Eigen::Vector3d& o = d.translations[k];
        const auto vx = C.col(0) - o.x(), vy = C.col(1) - o.y(), vz = C.col(2) - o.z();
        const auto along = vx * a.x() + vy * a.y() + vz * a.z();
        const auto dist = (vx.square() + vy.square() + vz.square() - along.square()).max(0.0).sqrt();
        acc = acc * (1.0 + hj) + dist * hj;
      }
      d.link_margin[li] = acc.maxCoeff();
    }
  }

  /// The robot at q with every sphere grown by its sweep margin for the half-widths h, link by
  /// link (place, margins, scene, self pairs with earlier links): the first link whose grown
  /// spheres overlap something, or -1 if the grown robot is free. `largest` is the largest
  /// margin of the links tested. The links before the one returned are free exactly too (grown
  /// spheres contain the exact ones), so an exact test may start there (collidesFrom).
  static int firstGrownHit(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q,
                           const Vector& h, double& largest) {
    largest = 0.0;
    d.placed_links = 0;
    for (int i = 0; i < m.fk_links_; ++i) {
      place(m, d, i, q);
      d.placed_links = i + 1;
      const M::Link& l = m.links_[i];
      if (l.count == 0) continue;
      linkMargins(m, d, i, h);
      d.swept_radius.segment(l.begin, l.count) = m.radius_.segment(l.begin, l.count) + d.sweep_margin.segment(l.begin, l.count);
      d.swept_bound[i] = m.bound_radii_[i] + d.link_margin[i];
      largest = std::max(largest, d.link_margin[i]);
      if (linkHitsScene(m, d, i, d.swept_radius, d.swept_bound)) return i;
      for (int p = l.pairs_begin; p < l.pairs_end; ++p)
        if (linksOverlap(m, d, m.self_pairs_[p].first, i, d.swept_radius, d.swept_bound)) return i;
    }
    return -1;
  }
  /// Exact test of the links from `from` on, the earlier ones known free; continues the
  /// placement of firstGrownHit at the same q.
  static bool collidesFrom(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q, int from) {
    for (int i = from; i < m.fk_links_; ++i) {
      if (i >= d.placed_links) {
        place(m, d, i, q);
        d.placed_links = i + 1;
      }
      const M::Link& l = m.links_[i];
      if (l.count == 0) continue;
      if (linkHitsScene(m, d, i, m.radius_, m.bound_radii_)) return true;
      for (int p = l.pairs_begin; p < l.pairs_end; ++p)
        if (linksOverlap(m, d, m.self_pairs_[p].first, i, m.radius_, m.bound_radii_)) return true;
    }
    return false;
  }

  static double motion(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q0,
                       const Eigen::Ref<const Vector>& q1, double step, double tolerance, bool in_order,
                       std::int64_t& checks);

  /// Distances (m) of many centres (a block of data.centers) to primitive k: to the solid, so
  /// 0 or less inside; to out.head(n). The sphere of radius r is clear of it by out - r.
  template <typename C>
  static void boxDistances(const M::Boxes& o, int k, const C& X, const C& Y, const C& Z, Eigen::Index n,
                           Eigen::ArrayXd& out) {
    const auto px = X - o.cx[k];
    const auto py = Y - o.cy[k];
    const auto pz = Z - o.cz[k];
    const auto dx = ((px * o.r[0][k] + py * o.r[3][k] + pz * o.r[6][k]).abs() - o.hx[k]).max(0.0);
    const auto dy = ((px * o.r[1][k] + py * o.r[4][k] + pz * o.r[7][k]).abs() - o.hy[k]).max(0.0);
    const auto dz = ((px * o.r[2][k] + py * o.r[5][k] + pz * o.r[8][k]).abs() - o.hz[k]).max(0.0);
    out.head(n) = (dx.square() + dy.square() + dz.square()).sqrt();
  }
  template <typename C>
  static void sphereDistances(const M::Spheres& o, int k, const C& X, const C& Y, const C& Z, Eigen::Index n,
                              Eigen::ArrayXd& out) {
    out.head(n) = ((X - o.cx[k]).square() + (Y - o.cy[k]).square() + (Z - o.cz[k]).square()).sqrt() - o.radius[k];
  }
  template <typename C>
  static void axialDistances(const M::Axial& o, bool capsule, int k, const C& X, const C& Y, const C& Z,
                             Eigen::Index n, Eigen::ArrayXd& out) {
    const auto px = X - o.cx[k];
    const auto py = Y - o.cy[k];
    const auto pz = Z - o.cz[k];
    const auto t = px * o.ax[k] + py * o.ay[k] + pz * o.az[k];
    if (capsule) {
      const auto tc = t.max(-o.half[k]).min(o.half[k]);
      out.head(n) = ((px - tc * o.ax[k]).square() + (py - tc * o.ay[k]).square() +
                     (pz - tc * o.az[k]).square()).sqrt() - o.radius[k];
    } else {
      const auto radial2 = (px.square() + py.square() + pz.square() - t.square()).max(0.0);
      const auto dr = (radial2.sqrt() - o.radius[k]).max(0.0);
      const auto da = (t.abs() - o.half[k]).max(0.0);
      out.head(n) = (dr.square() + da.square()).sqrt();
    }
  }

  /// The sweep margins of link li's spheres (its chain placed) for the advancement, from one
  /// distance per joint: the distance of a centre from an axis is 1-Lipschitz in the centre, so
  /// it is at most D (the link's bound centre's distance from the axis) + offset_i, and the
  /// recursion of sweepMargins, linear in that distance, gives margin_i = A + B offset_i with
  ///   A <- A (1 + h_j) + D h_j,  B <- B (1 + h_j) + h_j   (revolute),   A <- A + h_j (prismatic).
  /// A and B after each joint go to partial_a / partial_b (column = joints counted), the
  /// margins to sweep_margin and their maximum to link_margin.
  static void linkMarginsBound(const M& m, SphereCollisionData& d, int li, const Vector& h) {
    const M::Link& l = m.links_[li];
    double A = 0.0, B = 0.0;
    const Eigen::Vector3d& b = d.bound_centers[li];
    int e = 0;
    for (int k : l.chain) {
      d.partial_a(li, e) = A;
      d.partial_b(li, e) = B;
      ++e;
      const M::Link& joint_link = m.links_[k];
      const double hj = h[joint_link.joint];
      if (hj == 0.0) continue;
      if (joint_link.joint_type == JointType::Prismatic) {
        A += hj;
        continue;
      }
      const Eigen::Vector3d a = joint_link.axis_is_z ? Eigen::Vector3d(d.rotations[k].col(2))
                                                     : Eigen::Vector3d(d.rotations[k] * joint_link.axis);
      const Eigen::Vector3d v = b - d.translations[k];
      const double along = v.dot(a);
      const double D = std::sqrt(std::max(0.0, v.squaredNorm() - along * along));
      A = A * (1.0 + hj) + D * hj;
      B = B * (1.0 + hj) + hj;
    }
    d.partial_a(li, e) = A;
    d.partial_b(li, e) = B;
    d.sweep_margin.segment(l.begin, l.count) = A + B * m.offset_.segment(l.begin, l.count);
    d.link_margin[li] = A + B * m.max_offset_[li];
  }

  /// One step of conservative advancement (Schwarzer, Saha & Latombe, "Adaptive dynamic
  /// collision checking for single and multiple articulated robots in complex environments",
  /// IEEE T-RO 2005): the robot at c, its sweep margins m_i for the box of half-widths H
  /// around c (sweepMargins), and the clearance s_i of every sphere that its grown sphere
  /// (radius r_i + m_i, linkMarginsBound) reaches: to a primitive (distance of the centre minus r_i) or, for an
  /// enabled self pair, the gap |c_i - c_j| - r_i - r_j. The margins are polynomials in the
  /// half-widths with no constant term and non-negative coefficients (the recursion of
  /// sweepMargins), so m_i(t H) <= t m_i(H) for t in [0, 1]: with
  ///   t = min(1, min_i s_i / m_i(H), min_pairs gap_ij / (m'_i(H) + m'_j(H)))
  /// (m' the margins over the joints the pair's links do not share: the shared ones move both
  /// rigidly, which leaves |c_i - c_j| unchanged; partial_a, partial_b)
  /// no sphere of the box |q - c| <= t H reaches a primitive or its partner (the argument of
  /// sphereMotionCheck with margins below the clearances). Spheres whose grown sphere touches
  /// nothing (the broadphase on grown bounds) have s_i >= m_i(H) and do not limit t.
  /// Returns -1 if the robot at c collides (exact test; stops there), else t. `nearest` is the
  /// smallest clearance of the spheres (or pairs) that limit t below 1 (+inf if none does).
  /// One pass, FK interleaved as in collides().
  static double certify(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& c,
                        const Vector& H, double& nearest) {
    nearest = std::numeric_limits<double>::infinity();
    double t = 1.0;
    constexpr double tiny = std::numeric_limits<double>::min();
    d.placed_links = 0;
    const auto nb = m.bounds_.box.cx.size();
    for (int i = 0; i < m.fk_links_; ++i) {
      place(m, d, i, c);
      d.placed_links = i + 1;
      const M::Link& l = m.links_[i];
      if (l.count == 0) continue;
      linkMarginsBound(m, d, i, H);
      d.swept_bound[i] = m.bound_radii_[i] + d.link_margin[i];
      const auto margin = d.sweep_margin.segment(l.begin, l.count);
      const auto radius = m.radius_.segment(l.begin, l.count);
      const auto block = d.centers.middleRows(l.begin, l.count);
      const auto X = block.col(0).array(), Y = block.col(1).array(), Z = block.col(2).array();
      if (nb > 0) {
        boundsOne(m.bounds_, d.bound_centers[i], d.swept_bound[i], d.broad);
        for (Eigen::Index k = 0; k < nb; ++k) {
          if (!(d.broad[k] > 0.0)) continue;
          const int kind = m.bounds_.kind[k], index = m.bounds_.index[k];
          switch (kind) {
            case 0: boxDistances(m.boxes_, index, X, Y, Z, l.count, d.scratch); break;
            case 1: sphereDistances(m.spheres_, index, X, Y, Z, l.count, d.scratch); break;
            case 2: axialDistances(m.cylinders_, false, index, X, Y, Z, l.count, d.scratch); break;
            default: axialDistances(m.capsules_, true, index, X, Y, Z, l.count, d.scratch); break;
          }
          auto s = d.scratch.head(l.count);
          s -= radius;
          if (s.minCoeff() < 0.0) return -1.0;
          // s / m; a sphere with a zero margin (it does not move) limits nothing, even touching.
          t = std::min(t, (margin > 0.0).select(s / margin.max(tiny), 1.0).minCoeff());
          nearest = std::min(nearest, (s < margin).select(s, nearest).minCoeff());
        }
      }
      // Self pairs: only the joints the two links do not share change their distance, so the
      // margins relative to each other count those (partial_margin at the pair's depths).
      for (int p = l.pairs_begin; p < l.pairs_end; ++p) {
        const int a = m.self_pairs_[p].first;
        const auto [depth_a, depth_i] = m.self_depths_[p];
        const M::Link& la = m.links_[a];
        const double ai = d.partial_a(i, depth_i), bi_ = d.partial_b(i, depth_i);
        const double aa = d.partial_a(a, depth_a), ba = d.partial_b(a, depth_a);
        const double grown_i = m.bound_radii_[i] + ai + bi_ * m.max_offset_[i];
        const double reach = m.bound_radii_[a] + aa + ba * m.max_offset_[a] + grown_i;
        const Eigen::Vector3d& bi = d.bound_centers[i];
        if ((d.bound_centers[a] - bi).squaredNorm() >= reach * reach) continue;
        const auto relative = ai + bi_ * m.offset_.segment(l.begin, l.count);
        for (int j = la.begin; j < la.begin + la.count; ++j) {
          const double cx = d.centers(j, 0), cy = d.centers(j, 1), cz = d.centers(j, 2);
          const double mj = aa + ba * m.offset_[j];
          // Sphere j (grown) against link i's grown bound first.
          const double near = m.radius_[j] + mj + grown_i;
          if ((cx - bi.x()) * (cx - bi.x()) + (cy - bi.y()) * (cy - bi.y()) + (cz - bi.z()) * (cz - bi.z()) >=
              near * near)
            continue;
          auto gap = d.scratch.head(l.count);
          gap = ((X - cx).square() + (Y - cy).square() + (Z - cz).square()).sqrt() - radius - m.radius_[j];
          if (gap.minCoeff() < 0.0) return -1.0;
          const auto both = relative + mj;
          t = std::min(t, (both > 0.0).select(gap / both.max(tiny), 1.0).minCoeff());
          nearest = std::min(nearest, (gap < both).select(gap, nearest).minCoeff());
        }
      }
    }
    return std::max(0.0, t);
  }

  static double advance(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q0,
                        const Eigen::Ref<const Vector>& q1, double max_step, double tolerance, bool in_order,
                        std::int64_t& checks);

  /// Signed distance of sphere i (placed) to primitive `object` of a kind; n is the direction
  /// from the primitive to the sphere at the closest points.
  static double sphereToObstacle(const M& m, const SphereCollisionData& d, int i, int kind, int k,
                                 Eigen::Vector3d& n) {
    const Eigen::Vector3d c = d.centers.row(i).transpose();
    const double r = m.radius_[i];
    switch (kind) {
      case 0: {
        const M::Boxes& o = m.boxes_;
        Eigen::Matrix3d R;
        R << o.r[0][k], o.r[1][k], o.r[2][k], o.r[3][k], o.r[4][k], o.r[5][k], o.r[6][k], o.r[7][k], o.r[8][k];
        const Eigen::Vector3d local = R.transpose() * (c - Eigen::Vector3d(o.cx[k], o.cy[k], o.cz[k]));
        Eigen::Vector3d n_local;
        const double s = boxDistance(local, Eigen::Vector3d(o.hx[k], o.hy[k], o.hz[k]), n_local);
        n = R * n_local;
        return s - r;
      }
      case 1: {
        const M::Spheres& o = m.spheres_;
        const Eigen::Vector3d v = c - Eigen::Vector3d(o.cx[k], o.cy[k], o.cz[k]);
        const double len = v.norm();
        n = len > 0.0 ? Eigen::Vector3d(v / len) : Eigen::Vector3d::UnitZ();
        return len - o.radius[k] - r;
      }
      default: {
        const bool capsule = kind == 3;
        const M::Axial& o = capsule ? m.capsules_ : m.cylinders_;
        const Eigen::Vector3d v = c - Eigen::Vector3d(o.cx[k], o.cy[k], o.cz[k]);
        return axialDistance(v, Eigen::Vector3d(o.ax[k], o.ay[k], o.az[k]), o.half[k], o.radius[k],
                             capsule, n) - r;
      }
    }
  }

  static int kindSize(const M& m, int kind) {
    switch (kind) {
      case 0: return static_cast<int>(m.boxes_.cx.size());
      case 1: return static_cast<int>(m.spheres_.cx.size());
      case 2: return static_cast<int>(m.cylinders_.cx.size());
      default: return static_cast<int>(m.capsules_.cx.size());
    }
  }
  static int objectId(const M& m, int kind, int k) {
    switch (kind) {
      case 0: return m.boxes_.object[k];
      case 1: return m.spheres_.object[k];
      case 2: return m.cylinders_.object[k];
      default: return m.capsules_.object[k];
    }
  }

  static DistanceReport distance(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q) {
    for (int i = 0; i < m.fk_links_; ++i) place(m, d, i, q);
    d.placed_links = m.fk_links_;
    DistanceReport best;
    best.distance = std::numeric_limits<double>::infinity();
    int best_sphere = -1, best_other = -1;
    bool best_self = false;
    Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d n;
    const auto& links = m.links_;
    // The bounding sphere's signed distance bounds every sphere inside it from below
    // (distances are 1-Lipschitz in the centre), so a link whose bound is no closer than
    // the best pair so far is skipped.
    for (int li = 0; li < m.fk_links_; ++li) {
      const M::Link& l = links[li];
      if (l.count == 0) continue;
      for (int kind = 0; kind < 4; ++kind) {
        for (int k = 0; k < kindSize(m, kind); ++k) {
          const double bound = boundDistance(m, d, li, kind, k);
          if (bound >= best.distance) continue;
          for (int i = l.begin; i < l.begin + l.count; ++i) {
            const double s = sphereToObstacle(m, d, i, kind, k, n);
            if (s < best.distance) {
              best.distance = s;
              best_sphere = i;
              best_other = objectId(m, kind, k);
              best_self = false;
              best_n = n;
            }
          }
        }
      }
    }
    Eigen::Vector3d other_point = Eigen::Vector3d::Zero();
    for (const auto& [a, b] : m.self_pairs_) {
      const double gap = (d.bound_centers[a] - d.bound_centers[b]).norm() - links[a].bound_radius -
                         links[b].bound_radius;
      if (gap >= best.distance) continue;
      for (int i = links[a].begin; i < links[a].begin + links[a].count; ++i)
        for (int j = links[b].begin; j < links[b].begin + links[b].count; ++j) {
          const Eigen::Vector3d v = d.centers.row(i) - d.centers.row(j);
          const double len = v.norm();
          const double s = len - m.radius_[i] - m.radius_[j];
          if (s < best.distance) {
            best.distance = s;
            best_sphere = i;
            best_other = j;
            best_self = true;
            best_n = len > 0.0 ? Eigen::Vector3d(v / len) : Eigen::Vector3d::UnitZ();
          }
        }
    }
    if (best_sphere < 0) return best;
    const auto& names = m.robot_->links();
    const Eigen::Vector3d c = d.centers.row(best_sphere).transpose();
    best.link = names[m.sphere_link_[best_sphere]].name;
    best.self = best_self;
    best.point_on_link = c - m.radius_[best_sphere] * best_n;
    if (best_self) {
      best.other = names[m.sphere_link_[best_other]].name;
      other_point = d.centers.row(best_other).transpose() + m.radius_[best_other] * best_n;
    } else {
      best.other = m.obstacle_names_[best_other];
      other_point = c - (best.distance + m.radius_[best_sphere]) * best_n;
    }
    best.point_on_other = other_point;
    return best;
  }

  /// Signed distance of link li's bounding sphere to primitive k of a kind.
  static double boundDistance(const M& m, const SphereCollisionData& d, int li, int kind, int k) {
    const Eigen::Vector3d& q = d.bound_centers[li];
    const double rb = m.links_[li].bound_radius;
    Eigen::Vector3d n;
    switch (kind) {
      case 0: {
        const M::Boxes& o = m.boxes_;
        Eigen::Matrix3d R;
        R << o.r[0][k], o.r[1][k], o.r[2][k], o.r[3][k], o.r[4][k], o.r[5][k], o.r[6][k], o.r[7][k], o.r[8][k];
        Eigen::Vector3d n_local;
        return boxDistance(R.transpose() * (q - Eigen::Vector3d(o.cx[k], o.cy[k], o.cz[k])),
                           Eigen::Vector3d(o.hx[k], o.hy[k], o.hz[k]), n_local) - rb;
      }
      case 1: {
        const M::Spheres& o = m.spheres_;
        return (q - Eigen::Vector3d(o.cx[k], o.cy[k], o.cz[k])).norm() - o.radius[k] - rb;
      }
      default: {
        const bool capsule = kind == 3;
        const M::Axial& o = capsule ? m.capsules_ : m.cylinders_;
        return axialDistance(q - Eigen::Vector3d(o.cx[k], o.cy[k], o.cz[k]),
                             Eigen::Vector3d(o.ax[k], o.ay[k], o.az[k]), o.half[k], o.radius[k],
                             capsule, n) - rb;
      }
    }
  }
};

bool sphereInCollision(const SphereCollisionModel& model, SphereCollisionData& data,
                       const Eigen::Ref<const Vector>& q) {
  return SphereKernels::collides(model, data, q);
}

DistanceReport sphereDistance(const SphereCollisionModel& model, SphereCollisionData& data,
                              const Eigen::Ref<const Vector>& q) {
  return SphereKernels::distance(model, data, q);
}

double SphereKernels::motion(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q0,
                             const Eigen::Ref<const Vector>& q1, double step, double tolerance,
                             bool in_order, std::int64_t& checks) {
  const Vector delta = q1 - q0;
  if (!delta.allFinite() || !q0.allFinite()) return 0.0;  // not provable
  const double span = delta.lpNorm<Eigen::Infinity>();
  const double pieces = std::max(1.0, std::ceil(span / step - 1e-12));
  if (!(pieces <= static_cast<double>(CollisionChecker::kMaxPathChecks))) return 0.0;
  const int n = static_cast<int>(pieces);
  const Vector half = delta.cwiseAbs() * (0.5 / n);  // half-widths of a whole piece
  // Piece k of n proven free? Depth first over its halves: (middle fraction, scale of the
  // half-widths); a half of a piece has half its width.
  struct Part {
    double middle, scale;
  };
  Part stack[64];
  auto pieceFree = [&](int k) {
    int size = 0;
    stack[size++] = {(k + 0.5) / n, 1.0};
    while (size > 0) {
      const Part p = stack[--size];
      d.sweep_q = q0 + p.middle * delta;
      d.sweep_h = p.scale * half;
      double largest = 0.0;
      ++checks;
      const int hit = firstGrownHit(m, d, d.sweep_q, d.sweep_h, largest);
      if (hit < 0) continue;
      ++checks;
      if (collidesFrom(m, d, d.sweep_q, hit)) return false;
      if (largest < tolerance || size + 2 > 64) return false;  // not provable: colliding
      const double quarter = 0.25 * p.scale / n;
      stack[size++] = {p.middle + quarter, 0.5 * p.scale};
      stack[size++] = {p.middle - quarter, 0.5 * p.scale};
    }
    return true;
  };
  if (in_order) {
    for (int k = 0; k < n; ++k)
      if (!pieceFree(k)) return static_cast<double>(k) / n;
    return 1.0;
  }
  // Breadth first over all parts, the pieces in bisection order (a FIFO of index ranges)
  // ahead of their halves, so that coarse checks all along the motion come before fine ones
  // and a collision anywhere is met early.
  std::vector<std::pair<double, double>>& queue = d.sweep_queue;  // (middle fraction, scale)
  queue.clear();
  queue.emplace_back(0.0, static_cast<double>(n - 1));  // index ranges first, as doubles
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int lo = static_cast<int>(queue[head].first), hi = static_cast<int>(queue[head].second);
    const int mid = (lo + hi) / 2;
    queue[head] = {(mid + 0.5) / n, 1.0};
    if (lo < mid) queue.emplace_back(lo, mid - 1);
    if (mid < hi) queue.emplace_back(mid + 1, hi);
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto [middle, scale] = queue[head];
    d.sweep_q = q0 + middle * delta;
    d.sweep_h = scale * half;
    double largest = 0.0;
    ++checks;
    const int hit = firstGrownHit(m, d, d.sweep_q, d.sweep_h, largest);
    if (hit < 0) continue;
    ++checks;
    if (collidesFrom(m, d, d.sweep_q, hit)) return 0.0;
    // Not provable within the tolerance or the check budget: colliding.
    if (largest < tolerance || queue.size() + 2 > static_cast<std::size_t>(CollisionChecker::kMaxPathChecks))
      return 0.0;
    const double quarter = 0.25 * scale / n;
    queue.emplace_back(middle - quarter, 0.5 * scale);
    queue.emplace_back(middle + quarter, 0.5 * scale);
  }
  return 1.0;
}

double SphereKernels::advance(const M& m, SphereCollisionData& d, const Eigen::Ref<const Vector>& q0,
                              const Eigen::Ref<const Vector>& q1, double max_step, double tolerance,
                              bool in_order, std::int64_t& checks) {
  const Vector delta = q1 - q0;
  const Vector extent = delta.cwiseAbs();
  const double span = extent.maxCoeff();
  // Non-finite input, or more boxes than a path check may take even in free space: not provable.
  // (allFinite on both: a maximum over entries with a NaN may skip it.)
  if (!delta.allFinite() || !q0.allFinite() ||
      !(span / max_step <= static_cast<double>(CollisionChecker::kMaxPathChecks)))
    return 0.0;
  // Largest half-width of a box, as a fraction of the motion (1 for a zero-length motion:
  // its one box has no width).
  const double cap = span > 0.0 ? std::min(1.0, 0.5 * max_step / span) : 1.0;
  // Parts of [0, 1] not yet proven free, as closed intervals (lo, hi). In bisection order a
  // FIFO (coarse boxes all along the motion first, so a collision anywhere is met early); in
  // order a stack whose top is the leftmost part, so everything left of it is proven free.
  std::vector<std::pair<double, double>>& parts = d.sweep_queue;
  parts.clear();
  parts.emplace_back(0.0, 1.0);
  std::size_t head = 0;
  std::int64_t evaluations = 0;
  while (in_order ? !parts.empty() : head < parts.size()) {
    std::pair<double, double> part;
    if (in_order) {
      part = parts.back();
      parts.pop_back();
    } else {
      part = parts[head++];
    }
    const auto [lo, hi] = part;
    const double half = 0.5 * (hi - lo);
    // The box: centred on the part when it fits in one box, else the first box of it in
    // order, the middle one in bisection order.
    const double width = std::min(half, cap);
    const double middle = in_order && half > cap ? lo + cap : lo + half;
    if (++evaluations > CollisionChecker::kMaxPathChecks) return in_order ? lo : 0.0;
    d.sweep_q = q0 + middle * delta;
    d.sweep_h = width * extent;
    ++checks;
    double nearest = 0.0;
    const double t = certify(m, d, d.sweep_q, d.sweep_h, nearest);
    if (t < 0.0) return in_order ? lo : 0.0;  // the robot at `middle` collides
    // A part that fits in one box is covered when the box may keep its full width (decided
    // exactly, not by rounded end points, which could leave slivers that never shrink).
    if (t >= 1.0 && half <= cap) continue;
    const double w = t * width;
    const double left = middle - w, right = middle + w;
    if (left <= lo && right >= hi) continue;
    // Not provable: a sphere that keeps the box from covering the part is within the tolerance
    // of contact (bounds the work near a contact, as the halving limit of sphereMotionCheck).
    if (nearest < tolerance) return in_order ? lo : 0.0;
    if (in_order) {
      if (right < hi) parts.emplace_back(right, hi);
      if (left > lo) parts.emplace_back(lo, left);
    } else {
      if (left > lo) parts.emplace_back(lo, left);
      if (right < hi) parts.emplace_back(right, hi);
    }
  }
  return 1.0;
}

const Eigen::ArrayXd& sphereSweepMargins(const SphereCollisionModel& model, SphereCollisionData& data,
                                         const Eigen::Ref<const Vector>& q, const Eigen::Ref<const Vector>& h) {
  SphereKernels::placeAll(model, data, q);
  data.sweep_h = h;
  SphereKernels::sweepMargins(model, data, data.sweep_h);
  return data.sweep_margin;
}

double sphereMotionAdvance(const SphereCollisionModel& model, SphereCollisionData& data,
                           const Eigen::Ref<const Vector>& q0, const Eigen::Ref<const Vector>& q1,
                           double max_step, double tolerance, bool in_order, std::int64_t& checks) {
  return SphereKernels::advance(model, data, q0, q1, max_step, tolerance, in_order, checks);
}

double sphereMotionCheck(const SphereCollisionModel& model, SphereCollisionData& data,
                         const Eigen::Ref<const Vector>& q0, const Eigen::Ref<const Vector>& q1,
                         double step, double tolerance, bool in_order, std::int64_t& checks) {
  return SphereKernels::motion(model, data, q0, q1, step, tolerance, in_order, checks);
}

// ------------------------------------------------------------------ SphereCollisionChecker

SphereCollisionChecker::SphereCollisionChecker(RobotModelPtr robot, ScenePtr scene,
                                               SphereCheckerOptions options)
    : robot_(std::move(robot)), scene_(std::move(scene)), options_(options) {
  if (!robot_) throw InvalidArgument("robot must not be null");
  if (!scene_) throw InvalidArgument("scene must not be null");
  model_ = std::make_shared<const SphereCollisionModel>(robot_, *scene_, options_);
  data_ = std::make_unique<SphereCollisionData>(*model_);
  scratch_.resize(robot_->dof());
}

SphereCollisionChecker::SphereCollisionChecker(const SphereCollisionChecker& other)
    : robot_(other.robot_), scene_(other.scene_), options_(other.options_), model_(other.model_),
      data_(std::make_unique<SphereCollisionData>(*other.model_)), scratch_(other.robot_->dof()) {}

SphereCollisionChecker& SphereCollisionChecker::operator=(const SphereCollisionChecker& other) {
  if (this != &other) {
    robot_ = other.robot_;
    scene_ = other.scene_;
    options_ = other.options_;
    model_ = other.model_;
    data_ = std::make_unique<SphereCollisionData>(*model_);
    scratch_.resize(robot_->dof());
    checks_ = 0;
  }
  return *this;
}

const SphereCollisionModel& SphereCollisionChecker::model() const { return *model_; }

void SphereCollisionChecker::refresh() {
  if (scene_->version() == model_->sceneVersion()) return;
  model_ = std::make_shared<const SphereCollisionModel>(robot_, *scene_, options_);
  data_ = std::make_unique<SphereCollisionData>(*model_);
}

namespace {
void checkSize(const Eigen::Ref<const Vector>& q, int dof, const char* arg) {
  if (q.size() != dof) {
    std::ostringstream os;
    os << arg << " must have " << dof << " entries (the robot's dof), got " << q.size();
    throw InvalidArgument(os.str());
  }
  if (!q.allFinite()) throw InvalidArgument(std::string(arg) + " contains NaN or inf");
}
}  // namespace

bool SphereCollisionChecker::collides(const Eigen::Ref<const Vector>& q) {
  ++checks_;
  return sphereInCollision(*model_, *data_, q);
}

bool SphereCollisionChecker::inCollision(const Eigen::Ref<const Vector>& q) {
  checkSize(q, robot_->dof(), "q");
  refresh();
  return collides(q);
}

DistanceReport SphereCollisionChecker::distance(const Eigen::Ref<const Vector>& q) {
  checkSize(q, robot_->dof(), "q");
  refresh();
  ++checks_;
  return sphereDistance(*model_, *data_, q);
}

std::vector<bool> SphereCollisionChecker::inCollisionBatch(const Eigen::Ref<const RowMatrix>& configurations) {
  world::checkConfigurations(configurations, robot_->dof());
  refresh();
  std::vector<bool> out(configurations.rows());
  for (Eigen::Index i = 0; i < configurations.rows(); ++i) {
    scratch_ = configurations.row(i).transpose();
    out[i] = collides(scratch_);
  }
  return out;
}

PathCheckReport SphereCollisionChecker::checkSegment(const Eigen::Ref<const Vector>& q0,
                                                     const Eigen::Ref<const Vector>& q1, double resolution) {
  checkSize(q0, robot_->dof(), "q0");
  checkSize(q1, robot_->dof(), "q1");
  refresh();
  return world::sampleSegment(q0, q1, resolution, scratch_, [this](const Vector& q) { return collides(q); });
}

PathCheckReport SphereCollisionChecker::checkPath(const Eigen::Ref<const RowMatrix>& trajectory,
                                                  double resolution) {
  world::checkTrajectory(trajectory, robot_->dof());
  refresh();
  return world::samplePath(trajectory, resolution, scratch_, [this](const Vector& q) { return collides(q); });
}

namespace {
void checkSweep(double step, double tolerance) {
  if (!(step > 0.0 && std::isfinite(step)))
    throw InvalidArgument("step must be positive and finite (radians), got " + std::to_string(step));
  if (!(tolerance > 0.0 && std::isfinite(tolerance)))
    throw InvalidArgument("tolerance must be positive and finite (metres), got " + std::to_string(tolerance));
}
}  // namespace

namespace {
double sweep(SweepMethod method, const SphereCollisionModel& model, SphereCollisionData& data,
             const Eigen::Ref<const Vector>& q0, const Eigen::Ref<const Vector>& q1, double step,
             double tolerance, std::int64_t& checks) {
  return method == SweepMethod::Advance
             ? sphereMotionAdvance(model, data, q0, q1, step, tolerance, true, checks)
             : sphereMotionCheck(model, data, q0, q1, step, tolerance, true, checks);
}
}  // namespace

SweepMethod parseSweepMethod(const std::string& name, const std::string& arg) {
  if (name == "pieces") return SweepMethod::Pieces;
  if (name == "advance") return SweepMethod::Advance;
  throw InvalidArgument(arg + " must be one of pieces, advance; got '" + name + "'");
}

PathCheckReport SphereCollisionChecker::checkMotion(const Eigen::Ref<const Vector>& q0,
                                                    const Eigen::Ref<const Vector>& q1, double step,
                                                    double tolerance, SweepMethod method) {
  checkSize(q0, robot_->dof(), "q0");
  checkSize(q1, robot_->dof(), "q1");
  checkSweep(step, tolerance);
  refresh();
  PathCheckReport report;
  const double f = sweep(method, *model_, *data_, q0, q1, step, tolerance, report.checks);
  checks_ += report.checks;
  if (f < 1.0) {
    report.collision_free = false;
    report.first_colliding_segment = 0;
    report.first_colliding_fraction = f;
  }
  return report;
}

PathCheckReport SphereCollisionChecker::checkPathSwept(const Eigen::Ref<const RowMatrix>& trajectory,
                                                       double step, double tolerance, SweepMethod method) {
  world::checkTrajectory(trajectory, robot_->dof());
  checkSweep(step, tolerance);
  refresh();
  PathCheckReport report;
  const Eigen::Index n = trajectory.rows();
  if (n == 1) {
    ++report.checks;
    scratch_ = trajectory.row(0).transpose();
    if (sphereInCollision(*model_, *data_, scratch_)) {
      report.collision_free = false;
      report.first_colliding_segment = 0;
      report.first_colliding_fraction = 0.0;
    }
  }
  for (Eigen::Index i = 0; i + 1 < n && report.collision_free; ++i) {
    const double f = sweep(method, *model_, *data_, trajectory.row(i).transpose(),
                           trajectory.row(i + 1).transpose(), step, tolerance, report.checks);
    if (f < 1.0) {
      report.collision_free = false;
      report.first_colliding_segment = static_cast<int>(i);
      report.first_colliding_fraction = f;
    }
  }
  checks_ += report.checks;
  return report;
}

// ------------------------------------------------------------------ checker choice

CheckerChoice parseCheckerChoice(const std::string& name, const std::string& arg) {
  if (name == "auto") return CheckerChoice::Auto;
  if (name == "fcl") return CheckerChoice::Fcl;
  if (name == "spheres") return CheckerChoice::Spheres;
  throw InvalidArgument(arg + " must be one of auto, fcl, spheres; got '" + name + "'");
}

std::string toString(CheckerChoice choice) {
  switch (choice) {
    case CheckerChoice::Auto: return "auto";
    case CheckerChoice::Fcl: return "fcl";
    case CheckerChoice::Spheres: return "spheres";
  }
  return "unknown";
}

bool useSphereChecker(CheckerChoice choice, const RobotModel& robot, const Scene& scene,
                      const std::string& arg) {
  switch (choice) {
    case CheckerChoice::Fcl: return false;
    case CheckerChoice::Auto:
      return SphereCollisionModel::robotIsSpheres(robot) && SphereCollisionModel::supports(scene);
    case CheckerChoice::Spheres:
      if (!SphereCollisionModel::supports(scene))
        throw InvalidArgument(arg + "=\"spheres\" needs a scene of primitives; this scene has a mesh "
                                    "(use \"fcl\" or \"auto\")");
      return true;
  }
  return false;
}

}  // namespace legible
