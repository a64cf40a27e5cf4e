#include "legible/world/scene.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_object.h>

#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <atomic>
#include <sstream>

namespace legible {
namespace {

constexpr double kPoseTolerance = 1e-6;

std::uint64_t nextContentId() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

void requirePositiveSize(double v, const std::string& what) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream os;
    os << what << " must be positive and finite, got " << v;
    throw InvalidArgument(os.str());
  }
  if (v > kMaxSceneExtent) {
    std::ostringstream os;
    os << what << " " << v << " m is beyond the limit of " << kMaxSceneExtent
       << " m (FCL's narrow phase loses all precision on such shapes)";
    throw InvalidArgument(os.str());
  }
}

void requireWithinExtent(const Eigen::Vector3d& p, const std::string& what) {
  if (p.cwiseAbs().maxCoeff() > kMaxSceneExtent) {
    std::ostringstream os;
    os << what << " has a coordinate beyond +-" << kMaxSceneExtent << " m";
    throw InvalidArgument(os.str());
  }
}

/// Twice the area of triangle t, and whether it is too small to have a normal: FCL and the
/// inside tests divide by it.
bool degenerate(const Mesh& mesh, const std::array<int, 3>& t) {
  const Eigen::Vector3d& a = mesh.vertices[t[0]];
  const Eigen::Vector3d e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
  const double scale = std::max(e1.squaredNorm(), e2.squaredNorm());
  return !(e1.cross(e2).norm() > 1e-12 * scale) || scale == 0.0;
}

std::shared_ptr<fcl::CollisionObject<double>> makeObject(
    const std::shared_ptr<fcl::CollisionGeometry<double>>& geometry, const Pose& pose) {
  auto object = std::make_shared<fcl::CollisionObject<double>>(geometry, pose.linear(),
                                                              pose.translation());
  object->computeAABB();
  return object;
}

}  // namespace

Pose poseFromPositionQuaternion(const Eigen::Vector3d& position, const Eigen::Vector4d& xyzw,
                                const std::string& arg) {
  requireFinite(position, "position");
  requireFinite(xyzw, arg);
  const double norm = xyzw.norm();
  if (std::abs(norm - 1.0) > kPoseTolerance) {
    std::ostringstream os;
    os << arg << " must be a unit quaternion (x, y, z, w), got norm " << norm;
    throw InvalidArgument(os.str());
  }
  const Eigen::Quaterniond q(xyzw[3] / norm, xyzw[0] / norm, xyzw[1] / norm, xyzw[2] / norm);
  Pose pose = Pose::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = position;
  return pose;
}

void checkPose(const Pose& pose, const std::string& arg) {
  requireFinite(pose.matrix(), arg);
  const Eigen::Matrix3d r = pose.linear();
  const double err = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > kPoseTolerance || r.determinant() < 0.0) {
    std::ostringstream os;
    os << arg << " must have a rotation (orthonormal, determinant +1) as its linear part";
    throw InvalidArgument(os.str());
  }
}

Pose poseFromMatrix(const Eigen::Matrix4d& matrix, const std::string& arg) {
  requireFinite(matrix, arg);
  const Eigen::RowVector4d last(0, 0, 0, 1);
  if ((matrix.row(3) - last).cwiseAbs().maxCoeff() > kPoseTolerance)
    throw InvalidArgument(arg + " must be a 4x4 homogeneous transform with last row (0, 0, 0, 1)");
  Pose pose = Pose::Identity();
  pose.linear() = matrix.topLeftCorner<3, 3>();
  pose.translation() = matrix.topRightCorner<3, 1>();
  checkPose(pose, arg);
  // Remove the tolerated drift so FCL gets an exact rotation.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(pose.linear(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  pose.linear() = svd.matrixU() * svd.matrixV().transpose();
  return pose;
}

void checkShape(const Shape& shape) {
  switch (shape.type) {
    case ShapeType::Box:
      for (int i = 0; i < 3; ++i) requirePositiveSize(shape.size[i], "box size");
      break;
    case ShapeType::Sphere: requirePositiveSize(shape.radius, "sphere radius"); break;
    case ShapeType::Cylinder:
      requirePositiveSize(shape.radius, "cylinder radius");
      requirePositiveSize(shape.length, "cylinder length");
      break;
    case ShapeType::Capsule:
      requirePositiveSize(shape.radius, "capsule radius");
      if (!(shape.length >= 0.0) || !std::isfinite(shape.length))
        throw InvalidArgument("capsule length must be non-negative and finite");
      if (shape.length > 0.0) requirePositiveSize(shape.length, "capsule length");
      break;
    case ShapeType::Mesh: {
      if (!shape.mesh || shape.mesh->triangles.empty())
        throw InvalidArgument("mesh must have at least one triangle");
      const int n = static_cast<int>(shape.mesh->vertices.size());
      for (const auto& v : shape.mesh->vertices) {
        requireFinite(v, "mesh vertices");
        requireWithinExtent(v, "a mesh vertex");
      }
      std::size_t proper = 0;
      for (const auto& t : shape.mesh->triangles) {
        for (int v : t)
          if (v < 0 || v >= n)
            throw InvalidArgument("mesh triangle index " + std::to_string(v) +
                                  " out of range [0, " + std::to_string(n) + ")");
        if (!degenerate(*shape.mesh, t)) ++proper;
      }
      if (proper == 0)
        throw InvalidArgument("mesh has no triangle of non-zero area (" +
                              std::to_string(shape.mesh->triangles.size()) + " degenerate)");
      break;
    }
  }
}

std::shared_ptr<fcl::CollisionGeometry<double>> makeFclGeometry(const Shape& shape) {
  checkShape(shape);
  switch (shape.type) {
    case ShapeType::Box:
      return std::make_shared<fcl::Box<double>>(shape.size[0], shape.size[1], shape.size[2]);
    case ShapeType::Sphere: return std::make_shared<fcl::Sphere<double>>(shape.radius);
    case ShapeType::Cylinder:
      return std::make_shared<fcl::Cylinder<double>>(shape.radius, shape.length);
    case ShapeType::Capsule:
      return std::make_shared<fcl::Capsule<double>>(shape.radius, shape.length);
    case ShapeType::Mesh: {
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSS<double>>>();
      // Zero-area triangles (common in exported meshes) have no normal; they bound nothing.
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(shape.mesh->triangles.size());
      for (const auto& t : shape.mesh->triangles)
        if (!degenerate(*shape.mesh, t)) triangles.emplace_back(t[0], t[1], t[2]);
      model->beginModel();
      model->addSubModel(shape.mesh->vertices, triangles);
      model->endModel();
      model->computeLocalAABB();
      return model;
    }
  }
  throw InvalidArgument("unknown shape type");
}

int Scene::find(const std::string& name) const {
  for (std::size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i].name == name) return static_cast<int>(i);
  return -1;
}

int Scene::requireIndex(const std::string& name) const {
  const int i = find(name);
  if (i < 0) {
    std::ostringstream os;
    os << "unknown scene object '" << name << "'; known objects: [";
    for (std::size_t k = 0; k < objects_.size(); ++k) os << (k ? ", " : "") << objects_[k].name;
    os << "]";
    throw InvalidArgument(os.str());
  }
  return i;
}

std::string Scene::add(const Shape& shape, const Pose& pose, const std::string& name) {
  if (objects_.size() >= kMaxSceneObjects)
    throw InvalidArgument("a scene holds at most " + std::to_string(kMaxSceneObjects) + " objects");
  std::string key = name;
  if (key.empty()) {
    do {
      key = toString(shape.type) + "_" + std::to_string(counter_++);
    } while (find(key) >= 0);
  } else if (find(key) >= 0) {
    throw InvalidArgument("scene object name '" + key + "' is already used");
  }
  SceneObject object;
  object.name = key;
  object.shape = shape;
  object.pose = pose;
  try {
    checkPose(pose, "pose");
    requireWithinExtent(pose.translation(), "pose");
    object.fcl_object = makeObject(makeFclGeometry(shape), pose);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("scene object '" + key + "': " + e.what());
  }
  objects_.push_back(std::move(object));
  ++version_;
  content_id_ = nextContentId();
  return key;
}

std::string Scene::addBox(const Eigen::Vector3d& size, const Pose& pose, const std::string& name) {
  return add(Shape::box(size), pose, name);
}
std::string Scene::addSphere(double radius, const Pose& pose, const std::string& name) {
  return add(Shape::sphere(radius), pose, name);
}
std::string Scene::addCylinder(double radius, double length, const Pose& pose,
                               const std::string& name) {
  return add(Shape::cylinder(radius, length), pose, name);
}
std::string Scene::addCapsule(double radius, double length, const Pose& pose,
                              const std::string& name) {
  return add(Shape::capsule(radius, length), pose, name);
}
std::string Scene::addMesh(std::shared_ptr<const Mesh> mesh, const Pose& pose,
                           const std::string& name) {
  return add(Shape::fromMesh(std::move(mesh)), pose, name);
}

void Scene::remove(const std::string& name) {
  objects_.erase(objects_.begin() + requireIndex(name));
  ++version_;
  content_id_ = nextContentId();
}

void Scene::setPose(const std::string& name, const Pose& pose) {
  const int i = requireIndex(name);
  checkPose(pose, "pose");
  requireWithinExtent(pose.translation(), "pose of '" + name + "'");
  SceneObject& object = objects_[i];
  object.pose = pose;
  // A fresh FCL object (sharing the geometry) keeps copies of this scene unaffected.
  // FCL hands out the geometry as const; it is never modified, only shared.
  object.fcl_object = makeObject(
      std::const_pointer_cast<fcl::CollisionGeometry<double>>(object.fcl_object->collisionGeometry()),
      pose);
  ++version_;
  content_id_ = nextContentId();
}

const SceneObject& Scene::object(const std::string& name) const {
  return objects_[requireIndex(name)];
}

std::vector<std::string> Scene::names() const {
  std::vector<std::string> out;
  out.reserve(objects_.size());
  for (const auto& o : objects_) out.push_back(o.name);
  return out;
}

Eigen::AlignedBox3d Scene::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& o : objects_) {
    const auto& aabb = o.fcl_object->getAABB();
    box.extend(aabb.min_);
    box.extend(aabb.max_);
  }
  return box;
}

}  // namespace legible
