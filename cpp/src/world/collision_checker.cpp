#include "legible/world/collision_checker.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "legible/world/sphere_collision.hpp"
#include "path_sampling.hpp"
#include "sphere_pair_distance.hpp"

namespace legible {

using CollisionObject = fcl::CollisionObject<double>;

struct CollisionChecker::Impl {
  /// One collision shape of the robot, posed every check.
  struct RobotObject {
    int link;
    Pose origin;
    std::unique_ptr<CollisionObject> object;
    Shape shape;
  };
  /// Broadphase callback state: stops at the first colliding pair.
  struct ManagerQuery {
    fcl::CollisionRequest<double> request;
    fcl::CollisionResult<double> result;
    bool hit = false;
  };

  KinematicsData kinematics;
  std::vector<RobotObject> robot_objects;
  std::vector<std::pair<int, int>> self_pairs;  // indices into robot_objects
  // Scene cache, re-read when the scene's version changes; shared pointers keep objects alive
  // even if the scene replaces them.
  std::uint64_t scene_version = std::numeric_limits<std::uint64_t>::max();
  std::vector<std::shared_ptr<CollisionObject>> scene_objects;
  std::vector<std::string> scene_names;
  std::vector<Shape> scene_shapes;
  std::vector<const Mesh*> scene_mesh_data;  // null for primitives
  std::vector<Pose> scene_inverse_pose;
  std::vector<std::shared_ptr<const Mesh>> scene_meshes;  // keeps mesh data alive
  fcl::DynamicAABBTreeCollisionManager<double> manager;
  Vector scratch;
  /// A pair for distance(): AABB gap, robot object, other (scene object or robot object).
  struct Candidate {
    double gap;
    int robot;
    int other;
    bool self;
  };
  std::vector<Candidate> candidates;  // capacity kept across calls
  // Covering-sphere pre-pass of path checks (CollisionCheckerOptions::sphere_prepass), built on first use for
  // the scene version it was built for.
  std::shared_ptr<const SphereCollisionModel> covering;
  std::unique_ptr<SphereCollisionData> covering_data;
  std::uint64_t covering_version = std::numeric_limits<std::uint64_t>::max();
  bool covering_tried = false;

  fcl::CollisionRequest<double> collision_request;
  fcl::CollisionResult<double> collision_result;
  fcl::DistanceRequest<double> distance_request;
  fcl::DistanceResult<double> distance_result;

  explicit Impl(const RobotModel& robot) : kinematics(robot), scratch(robot.dof()) {
    for (const auto& g : robot.collisionGeometry()) {
      auto object = std::make_unique<CollisionObject>(makeFclGeometry(g.shape));
      robot_objects.push_back({g.link, g.origin, std::move(object), g.shape});
    }
    const int n = static_cast<int>(robot_objects.size());
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        const int la = robot_objects[a].link, lb = robot_objects[b].link;
        if (la != lb && !robot.selfCollisionDisabled(la, lb)) self_pairs.emplace_back(a, b);
      }
    distance_request.enable_signed_distance = true;
    distance_request.enable_nearest_points = true;
    distance_request.gjk_solver_type = fcl::GST_LIBCCD;
  }

  void refresh(const Scene& scene) {
    if (scene.version() == scene_version) return;
    manager.clear();
    scene_objects.clear();
    scene_names.clear();
    scene_shapes.clear();
    scene_mesh_data.clear();
    scene_inverse_pose.clear();
    scene_meshes.clear();
    for (const auto& o : scene.objects()) {
      scene_objects.push_back(o.fcl_object);
      const bool mesh = o.shape.type == ShapeType::Mesh;
      scene_names.push_back(o.name);
      scene_shapes.push_back(o.shape);
      scene_meshes.push_back(mesh ? o.shape.mesh : nullptr);
      scene_mesh_data.push_back(scene_meshes.back().get());
      scene_inverse_pose.push_back(o.pose.inverse());
    }
    for (auto& o : scene_objects) manager.registerObject(o.get());
    manager.setup();
    candidates.reserve(robot_objects.size() * scene_objects.size() + self_pairs.size());
    scene_version = scene.version();
  }

  void pose(const RobotModel& robot, const Eigen::Ref<const Vector>& q) {
    forwardKinematics(robot, kinematics, q);
    for (auto& r : robot_objects) {
      const Pose world = kinematics.link_poses[r.link] * r.origin;
      r.object->setTransform(world.linear(), world.translation());
      r.object->computeAABB();
    }
  }

  /// FCL treats meshes as surfaces; a robot part wholly inside a closed scene mesh touches no
  /// triangle. Its origin (inside the convex part) is then inside the mesh: ray parity tells.
  bool insideSceneMesh(const CollisionObject* robot_object, int s) const {
    const Mesh* mesh = scene_mesh_data[s];
    if (!mesh || !robot_object->getAABB().overlap(scene_objects[s]->getAABB())) return false;
    const Eigen::Vector3d p = scene_inverse_pose[s] * robot_object->getTranslation();
    // A direction off every axis and diagonal keeps the ray clear of edges of regular meshes.
    const Eigen::Vector3d dir = Eigen::Vector3d(0.5773502, 0.2113249, 0.7886751).normalized();
    int hits = 0;
    for (const auto& t : mesh->triangles) {
      const Eigen::Vector3d& a = mesh->vertices[t[0]];
      const Eigen::Vector3d e1 = mesh->vertices[t[1]] - a, e2 = mesh->vertices[t[2]] - a;
      const Eigen::Vector3d pv = dir.cross(e2);
      const double det = e1.dot(pv);
      if (std::abs(det) < 1e-15) continue;
      const Eigen::Vector3d tv = p - a;
      const double u = tv.dot(pv) / det;
      if (u < 0.0 || u > 1.0) continue;
      const Eigen::Vector3d qv = tv.cross(e1);
      const double v = dir.dot(qv) / det;
      if (v < 0.0 || u + v > 1.0) continue;
      if (e2.dot(qv) / det > 0.0) ++hits;
    }
    return hits % 2 == 1;
  }

  bool insideAnySceneMesh() const {
    for (const auto& r : robot_objects)
      for (int s = 0; s < static_cast<int>(scene_objects.size()); ++s)
        if (insideSceneMesh(r.object.get(), s)) return true;
    return false;
  }

  bool pairCollides(const CollisionObject* a, const CollisionObject* b) {
    if (!a->getAABB().overlap(b->getAABB())) return false;
    collision_result.clear();
    return fcl::collide(a, b, collision_request, collision_result) > 0;
  }

  static bool managerCallback(CollisionObject* o1, CollisionObject* o2, void* data) {
    auto* query = static_cast<ManagerQuery*>(data);
    query->result.clear();
    if (fcl::collide(o1, o2, query->request, query->result) > 0) query->hit = true;
    return query->hit;  // true stops the traversal
  }

  bool sceneCollides(Broadphase broadphase) {
    if (scene_objects.empty()) return false;
    if (broadphase == Broadphase::Manager) {
      ManagerQuery query;
      for (auto& r : robot_objects) {
        manager.collide(r.object.get(), &query, &Impl::managerCallback);
        if (query.hit) return true;
      }
      return insideAnySceneMesh();
    }
    for (const auto& r : robot_objects)
      for (int s = 0; s < static_cast<int>(scene_objects.size()); ++s)
        if (pairCollides(r.object.get(), scene_objects[s].get()) || insideSceneMesh(r.object.get(), s))
          return true;
    return false;
  }

  bool selfCollides() {
    for (const auto& [a, b] : self_pairs)
      if (pairCollides(robot_objects[a].object.get(), robot_objects[b].object.get())) return true;
    return false;
  }

  /// Signed distance of one pair. FCL computes no signed distance for meshes: a colliding mesh
  /// pair reports minus the deepest contact depth FCL gives, and at least 1e-9 m below zero
  /// (the sign is right; the magnitude is a lower bound of the penetration).
  double pairDistance(const CollisionObject* a, const Shape& sa, const CollisionObject* b,
                      const Shape& sb, Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
    // A sphere against a primitive: closed form (libccd may not terminate on such pairs).
    double d = 0.0;
    if (sa.type == ShapeType::Sphere &&
        detail::spherePrimitiveDistance(a->getTranslation(), sa.radius, sb, b->getTransform(), d, pa, pb))
      return d;
    if (sb.type == ShapeType::Sphere &&
        detail::spherePrimitiveDistance(b->getTranslation(), sb.radius, sa, a->getTransform(), d, pb, pa))
      return d;
    const bool mesh = sa.type == ShapeType::Mesh || sb.type == ShapeType::Mesh;
    if (mesh && contactDepth(a, b, d, pa, pb)) return d;
    distance_result.clear();
    try {
      fcl::distance(a, b, distance_request, distance_result);
    } catch (const std::exception&) {
      // libccd's EPA throws for some exactly coincident pairs (two equal boxes folded onto
      // each other give a zero-area polytope face). Only penetrating pairs reach EPA, so the
      // contact depth is the answer; failing that, the sign alone.
      try {
        if (contactDepth(a, b, d, pa, pb)) return d;
      } catch (const std::exception&) {
      }
      pa = pb = 0.5 * (a->getTranslation() + b->getTranslation());
      return -1e-9;
    }
    pa = distance_result.nearest_points[0];
    pb = distance_result.nearest_points[1];
    return distance_result.min_distance;
  }

  /// For a colliding pair: minus the deepest contact depth FCL's collision query reports (at
  /// least 1e-9), with the contact point; false if the pair does not collide.
  static bool contactDepth(const CollisionObject* a, const CollisionObject* b, double& d,
                           Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
    fcl::CollisionRequest<double> request(16, true);
    fcl::CollisionResult<double> result;
    if (fcl::collide(a, b, request, result) == 0) return false;
    double depth = 0.0;
    for (std::size_t c = 0; c < result.numContacts(); ++c) {
      const auto& contact = result.getContact(c);
      if (contact.penetration_depth >= depth) {
        depth = contact.penetration_depth;
        pa = pb = contact.pos;
      }
    }
    if (result.numContacts() > 0 && depth == 0.0) pa = pb = result.getContact(0).pos;
    d = -std::max(depth, 1e-9);
    return true;
  }
};

CollisionChecker::CollisionChecker(RobotModelPtr robot, ScenePtr scene, CollisionCheckerOptions options)
    : robot_(std::move(robot)), scene_(std::move(scene)), options_(options) {
  if (!robot_) throw InvalidArgument("robot must not be null");
  if (!scene_) throw InvalidArgument("scene must not be null");
  impl_ = std::make_shared<Impl>(*robot_);
}

CollisionChecker::CollisionChecker(const CollisionChecker& other)
    : robot_(other.robot_), scene_(other.scene_), options_(other.options_),
      impl_(std::make_shared<Impl>(*other.robot_)) {}

CollisionChecker& CollisionChecker::operator=(const CollisionChecker& other) {
  if (this != &other) {
    robot_ = other.robot_;
    scene_ = other.scene_;
    options_ = other.options_;
    impl_ = std::make_shared<Impl>(*robot_);
    checks_ = 0;
  }
  return *this;
}

void CollisionChecker::setScene(ScenePtr scene) {
  if (!scene) throw InvalidArgument("scene must not be null");
  scene_ = std::move(scene);
  impl_->scene_version = std::numeric_limits<std::uint64_t>::max();
}

int CollisionChecker::numSelfPairs() const {
  return options_.self_collision ? static_cast<int>(impl_->self_pairs.size()) : 0;
}

void CollisionChecker::checkQ(const Eigen::Ref<const Vector>& q, const char* arg) const {
  if (q.size() != robot_->dof()) {
    std::ostringstream os;
    os << arg << " must have " << robot_->dof() << " entries (the robot's dof), got " << q.size();
    throw InvalidArgument(os.str());
  }
  if (!q.allFinite()) throw InvalidArgument(std::string(arg) + " contains NaN or inf");
}

bool CollisionChecker::collides(const Eigen::Ref<const Vector>& q) {
  ++checks_;
  impl_->pose(*robot_, q);
  if (impl_->sceneCollides(options_.broadphase)) return true;
  return options_.self_collision && impl_->selfCollides();
}

bool CollisionChecker::inCollision(const Eigen::Ref<const Vector>& q) {
  checkQ(q, "q");
  impl_->refresh(*scene_);
  return collides(q);
}

DistanceReport CollisionChecker::distance(const Eigen::Ref<const Vector>& q) {
  checkQ(q, "q");
  impl_->refresh(*scene_);
  ++checks_;
  Impl& im = *impl_;
  im.pose(*robot_, q);
  DistanceReport report;
  report.distance = std::numeric_limits<double>::infinity();
  int best_robot = -1, best_other = -1;
  bool best_self = false;
  Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
  // Candidate pairs nearest-AABB first, so the best distance drops fast and the positive AABB
  // gaps (lower bounds of the pair distances) cut the rest. Overlapping boxes bound nothing
  // (the pair may penetrate deeply), so all of them are measured.
  auto& candidates = im.candidates;
  candidates.clear();
  for (int r = 0; r < static_cast<int>(im.robot_objects.size()); ++r)
    for (int s = 0; s < static_cast<int>(im.scene_objects.size()); ++s)
      candidates.push_back({im.robot_objects[r].object->getAABB().distance(im.scene_objects[s]->getAABB()), r, s, false});
  if (options_.self_collision)
    for (const auto& [a, b] : im.self_pairs)
      candidates.push_back({im.robot_objects[a].object->getAABB().distance(im.robot_objects[b].object->getAABB()), a, b, true});
  std::sort(candidates.begin(), candidates.end(),
            [](const Impl::Candidate& x, const Impl::Candidate& y) { return x.gap < y.gap; });
  for (const auto& c : candidates) {
    if (c.gap > 0.0 && c.gap >= report.distance) break;
    const Impl::RobotObject& robot_object = im.robot_objects[c.robot];
    const CollisionObject* other = c.self ? im.robot_objects[c.other].object.get() : im.scene_objects[c.other].get();
    const Shape& other_shape = c.self ? im.robot_objects[c.other].shape : im.scene_shapes[c.other];
    double d = im.pairDistance(robot_object.object.get(), robot_object.shape, other, other_shape, pa, pb);
    // Wholly inside a scene mesh: FCL measured the gap to its surface; the pair penetrates.
    if (!c.self && d > 0.0 && im.insideSceneMesh(robot_object.object.get(), c.other)) d = -d;
    if (d < report.distance) {
      report.distance = d;
      report.point_on_link = pa;
      report.point_on_other = pb;
      best_robot = c.robot;
      best_other = c.other;
      best_self = c.self;
    }
  }
  if (best_robot >= 0) {
    const auto& links = robot_->links();
    report.link = links[im.robot_objects[best_robot].link].name;
    report.self = best_self;
    report.other = best_self ? links[im.robot_objects[best_other].link].name : im.scene_names[best_other];
  }
  return report;
}

std::vector<bool> CollisionChecker::inCollisionBatch(const Eigen::Ref<const RowMatrix>& configurations) {
  world::checkConfigurations(configurations, robot_->dof());
  impl_->refresh(*scene_);
  std::vector<bool> out(configurations.rows());
  for (Eigen::Index i = 0; i < configurations.rows(); ++i)
    out[i] = collides(configurations.row(i).transpose());
  return out;
}


bool CollisionChecker::prepass() {
  Impl& im = *impl_;
  if (!options_.sphere_prepass) return false;
  if (im.covering_tried && im.covering_version == scene_->version()) return im.covering != nullptr;
  im.covering_tried = true;
  im.covering_version = scene_->version();
  im.covering.reset();
  im.covering_data.reset();
  const RobotModel& r = *robot_;
  if (r.collisionGeometry().empty() || SphereCollisionModel::robotIsSpheres(r) ||
      !SphereCollisionModel::supports(*scene_))
    return false;
  SphereCheckerOptions o;
  o.self_collision = options_.self_collision;
  im.covering = std::make_shared<const SphereCollisionModel>(robot_, *scene_, o);
  im.covering_data = std::make_unique<SphereCollisionData>(*im.covering);
  return true;
}

bool CollisionChecker::collidesWithPrepass(const Eigen::Ref<const Vector>& q) {
  Impl& im = *impl_;
  if (im.covering && !sphereInCollision(*im.covering, *im.covering_data, q)) {
    ++checks_;
    return false;
  }
  return collides(q);
}

PathCheckReport CollisionChecker::checkSegment(const Eigen::Ref<const Vector>& q0,
                                               const Eigen::Ref<const Vector>& q1, double resolution) {
  checkQ(q0, "q0");
  checkQ(q1, "q1");
  impl_->refresh(*scene_);
  prepass();
  return world::sampleSegment(q0, q1, resolution, impl_->scratch,
                              [this](const Vector& q) { return collidesWithPrepass(q); });
}

PathCheckReport CollisionChecker::checkPath(const Eigen::Ref<const RowMatrix>& trajectory, double resolution) {
  world::checkTrajectory(trajectory, robot_->dof());
  impl_->refresh(*scene_);
  prepass();
  return world::samplePath(trajectory, resolution, impl_->scratch,
                           [this](const Vector& q) { return collidesWithPrepass(q); });
}

}  // namespace legible
