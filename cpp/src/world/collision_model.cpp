#include "legible/world/collision_model.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_map>

#include "legible/robot/body_spheres.hpp"
#include "legible/world/sphere_collision.hpp"
#include "path_sampling.hpp"
#include "sphere_pair_distance.hpp"

namespace legible {

using CollisionObject = fcl::CollisionObject<double>;

struct RobotCollisionGeometry {
  /// One collision shape of the robot.
  struct Object {
    int link = -1;
    Pose origin = Pose::Identity();  ///< shape frame in the link frame
    Shape shape;
    /// Constructed once on the shape's FCL geometry (this computes the geometry's local AABB);
    /// CollisionData copies it, which writes nothing to the geometry.
    std::shared_ptr<const CollisionObject> prototype;
    std::vector<Sphere> spheres;  ///< covering spheres in the shape frame (coveringSpheres)
    /// Meshes only: spheres covering every triangle (FCL's mesh is its surface), of radius at
    /// most kFineRadius, a tighter second bound than the capsule of coveringSpheres.
    std::vector<Sphere> fine;
    /// Groups of consecutive fine spheres (at most kClusterSize) with a ball containing them,
    /// so that a bound visits only the groups whose ball could lower it.
    struct Cluster {
      Sphere ball;
      int begin = 0, end = 0;
    };
    std::vector<Cluster> clusters;
    /// A ball containing the shape, in the shape frame (about its local box's centre).
    Sphere ball;
  };
  std::vector<Object> objects;
  std::vector<std::pair<int, int>> self_pairs;  ///< indices into objects, on enabled link pairs
};

namespace {

/// Largest radius of the spheres covering a mesh's triangles (m).
constexpr double kFineRadius = 0.015;

/// Covers triangle (a, b, c) by spheres about the centroids of its pieces, halving the longest
/// edge until a piece's farthest vertex from its centroid is within kFineRadius (a ball about
/// the centroid through the farthest vertex contains the triangle: both are convex).
void coverTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   std::vector<Sphere>& out, int depth = 0) {
  const Eigen::Vector3d g = (a + b + c) / 3.0;
  const double r = std::sqrt(std::max({(a - g).squaredNorm(), (b - g).squaredNorm(), (c - g).squaredNorm()}));
  if (r <= kFineRadius || depth >= 16) {
    out.push_back({g, r});
    return;
  }
  const double ab = (a - b).squaredNorm(), bc = (b - c).squaredNorm(), ca = (c - a).squaredNorm();
  if (ab >= bc && ab >= ca) {
    const Eigen::Vector3d m = 0.5 * (a + b);
    coverTriangle(a, m, c, out, depth + 1);
    coverTriangle(m, b, c, out, depth + 1);
  } else if (bc >= ca) {
    const Eigen::Vector3d m = 0.5 * (b + c);
    coverTriangle(a, b, m, out, depth + 1);
    coverTriangle(a, m, c, out, depth + 1);
  } else {
    const Eigen::Vector3d m = 0.5 * (c + a);
    coverTriangle(a, b, m, out, depth + 1);
    coverTriangle(m, b, c, out, depth + 1);
  }
}

constexpr std::size_t kClusterSize = 24;

/// Orders spheres[begin, end) into clusters by halving along the longest extent of their
/// centres, and appends each cluster with its containing ball.
void cluster(std::vector<Sphere>& spheres, std::size_t begin, std::size_t end,
             std::vector<RobotCollisionGeometry::Object::Cluster>& out) {
  Eigen::AlignedBox3d box;
  for (std::size_t i = begin; i < end; ++i) box.extend(spheres[i].center);
  if (end - begin <= kClusterSize) {
    RobotCollisionGeometry::Object::Cluster c;
    c.ball.center = box.center();
    for (std::size_t i = begin; i < end; ++i)
      c.ball.radius = std::max(c.ball.radius, (spheres[i].center - c.ball.center).norm() + spheres[i].radius);
    c.begin = static_cast<int>(begin);
    c.end = static_cast<int>(end);
    out.push_back(c);
    return;
  }
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  const std::size_t mid = begin + (end - begin) / 2;
  std::nth_element(spheres.begin() + begin, spheres.begin() + mid, spheres.begin() + end,
                   [axis](const Sphere& x, const Sphere& y) { return x.center[axis] < y.center[axis]; });
  cluster(spheres, begin, mid, out);
  cluster(spheres, mid, end, out);
}

RobotCollisionGeometryPtr buildGeometry(const RobotModel& robot) {
  auto g = std::make_shared<RobotCollisionGeometry>();
  for (const auto& c : robot.collisionGeometry()) {
    RobotCollisionGeometry::Object o;
    o.link = c.link;
    o.origin = c.origin;
    o.shape = c.shape;
    o.prototype = std::make_shared<const CollisionObject>(makeFclGeometry(c.shape));
    o.spheres = coveringSpheres(c.shape, Pose::Identity());
    o.ball = {o.prototype->collisionGeometry()->aabb_center, o.prototype->collisionGeometry()->aabb_radius};
    if (c.shape.type == ShapeType::Mesh)
      for (const auto& t : c.shape.mesh->triangles)
        coverTriangle(c.shape.mesh->vertices[t[0]], c.shape.mesh->vertices[t[1]], c.shape.mesh->vertices[t[2]], o.fine);
    if (!o.fine.empty()) cluster(o.fine, 0, o.fine.size(), o.clusters);
    g->objects.push_back(std::move(o));
  }
  const int n = static_cast<int>(g->objects.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const int la = g->objects[a].link, lb = g->objects[b].link;
      if (la != lb && !robot.selfCollisionDisabled(la, lb)) g->self_pairs.emplace_back(a, b);
    }
  return g;
}

/// Robots by identity (weak pointer: owner and address), with their geometry.
struct GeometryCache {
  std::mutex mutex;
  std::vector<std::pair<std::weak_ptr<const RobotModel>, RobotCollisionGeometryPtr>> entries;
};

GeometryCache& geometryCache() {
  static GeometryCache cache;
  return cache;
}

}  // namespace

RobotCollisionGeometryPtr robotCollisionGeometry(const RobotModelPtr& robot) {
  if (!robot) throw InvalidArgument("robot must not be null");
  GeometryCache& cache = geometryCache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  auto& entries = cache.entries;
  entries.erase(std::remove_if(entries.begin(), entries.end(), [](const auto& e) { return e.first.expired(); }),
                entries.end());
  for (const auto& [key, geometry] : entries)
    if (!key.owner_before(robot) && !robot.owner_before(key) && key.lock().get() == robot.get()) return geometry;
  RobotCollisionGeometryPtr geometry = buildGeometry(*robot);
  entries.emplace_back(robot, geometry);
  return geometry;
}

std::size_t robotCollisionGeometryCacheSize() {
  GeometryCache& cache = geometryCache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  return static_cast<std::size_t>(std::count_if(cache.entries.begin(), cache.entries.end(),
                                                [](const auto& e) { return !e.first.expired(); }));
}

/// The scene's objects as of one version.
struct CollisionModel::Scene_ {
  std::vector<std::shared_ptr<CollisionObject>> objects;
  std::unordered_map<const CollisionObject*, int> index;  ///< position in objects
  std::vector<std::string> names;
  std::vector<Shape> shapes;  ///< keeps mesh data alive
  std::vector<Pose> poses, inverse_poses;
};

struct CollisionModel::Covering {
  std::once_flag once;
  std::shared_ptr<const SphereCollisionModel> model;
};

CollisionModel::CollisionModel(RobotModelPtr robot, ScenePtr scene, CollisionCheckerOptions options)
    : robot_(std::move(robot)), scene_(std::move(scene)), options_(options) {
  if (!robot_) throw InvalidArgument("robot must not be null");
  if (!scene_) throw InvalidArgument("scene must not be null");
  geometry_ = robotCollisionGeometry(robot_);
  scene_version_ = scene_->version();
  scene_objects_ = std::make_unique<Scene_>();
  for (const auto& o : scene_->objects()) {
    scene_objects_->objects.push_back(o.fcl_object);
    scene_objects_->names.push_back(o.name);
    scene_objects_->shapes.push_back(o.shape);
    scene_objects_->poses.push_back(o.pose);
    scene_objects_->inverse_poses.push_back(o.pose.inverse());
    scene_objects_->index.emplace(o.fcl_object.get(), static_cast<int>(scene_objects_->objects.size()) - 1);
  }
  covering_ = std::make_unique<Covering>();
}

CollisionModel::~CollisionModel() = default;

int CollisionModel::numRobotObjects() const { return static_cast<int>(geometry_->objects.size()); }
int CollisionModel::numSceneObjects() const { return static_cast<int>(scene_objects_->objects.size()); }
int CollisionModel::numSelfPairs() const {
  return options_.self_collision ? static_cast<int>(geometry_->self_pairs.size()) : 0;
}

const SphereCollisionModel* CollisionModel::covering() const {
  std::call_once(covering_->once, [this] {
    if (!options_.sphere_prepass || robot_->collisionGeometry().empty() ||
        SphereCollisionModel::robotIsSpheres(*robot_) || !SphereCollisionModel::supports(*scene_))
      return;
    SphereCheckerOptions o;
    o.self_collision = options_.self_collision;
    covering_->model = std::make_shared<const SphereCollisionModel>(robot_, *scene_, o);
  });
  return covering_->model.get();
}

struct CollisionData::Impl {
  /// Broadphase callback state: stops at the first colliding pair.
  struct ManagerQuery {
    fcl::CollisionRequest<double> request;
    fcl::CollisionResult<double> result;
    bool hit = false;
    const CollisionModel* model = nullptr;
    Impl* data = nullptr;
    int robot = -1;  ///< the robot object being queried
  };
  /// A pair for distance(): AABB gap, robot object, other (scene object or robot object).
  struct Candidate {
    double gap;
    int robot;
    int other;
    bool self;
  };
  /// A (row, pair) of pathDistance with a lower bound `key` of its distance. stage 0: bound
  /// from the boxes only; 1: refined by the covering spheres; 2: by the triangle spheres of
  /// meshes (or no finer bound exists). prunable: the key is a positive bound (a pair whose
  /// key cannot be pruned has key -inf).
  struct Item {
    double key;
    double gap;
    int row;
    int robot;
    int other;
    bool self;
    bool prunable;
    int stage;
    int pair;  ///< index of the pair in a row (scene pairs r * S + s first, then self pairs)
  };

  explicit Impl(const CollisionModel& model)
      : kinematics(model.robot()), scratch(model.robot().dof()) {
    for (const auto& o : model.robotGeometry()->objects) robot.push_back(std::make_unique<CollisionObject>(*o.prototype));
    const auto& scene = *model.scene_objects_;
    for (const auto& o : scene.objects) manager.registerObject(o.get());
    manager.setup();
    candidates.reserve(robot.size() * scene.objects.size() + model.robotGeometry()->self_pairs.size());
    distance_request.enable_signed_distance = true;
    distance_request.enable_nearest_points = true;
    distance_request.gjk_solver_type = fcl::GST_LIBCCD;
  }

  KinematicsData kinematics;
  std::vector<std::unique_ptr<CollisionObject>> robot;  ///< posed copies of the prototypes
  fcl::DynamicAABBTreeCollisionManager<double> manager;
  Vector scratch;
  std::vector<Candidate> candidates;  // capacity kept across calls
  std::unique_ptr<SphereCollisionData> covering_data;
  fcl::CollisionRequest<double> collision_request;
  fcl::CollisionResult<double> collision_result;
  fcl::DistanceRequest<double> distance_request;
  fcl::DistanceResult<double> distance_result;
  // pathDistance: world pose of every robot object at every row, and the items.
  std::vector<Pose> path_poses;
  std::vector<Item> items;
  std::vector<std::pair<double, int>> cluster_order;  ///< (ball distance, cluster) of a bound
  std::vector<Eigen::Vector3d> coarse_centers;        ///< world centres of a self bound's covering spheres
  // The last pathDistance with a positive clearance: its trajectory and a lower bound of every
  // (row, pair) distance (rows x pairs), reused by checkPath on the same trajectory.
  RowMatrix bounds_trajectory;
  std::vector<double> pair_bounds;
  bool bounds_valid = false;
  std::vector<double> motion_a, motion_b;  ///< per robot object: displacement bound from rows i, i + 1
};

CollisionData::CollisionData(const CollisionModel& model) : impl(std::make_unique<Impl>(model)) {}
CollisionData::~CollisionData() = default;

/// The checks, with access to the model's and data's internals.
struct CollisionKernels {
  using Impl = CollisionData::Impl;

  static Pose worldPose(const RobotCollisionGeometry::Object& o, const KinematicsData& k) {
    return k.link_poses[o.link] * o.origin;
  }

  static void place(CollisionObject& object, const Pose& world) {
    object.setTransform(world.linear(), world.translation());
    object.computeAABB();
  }

  static void pose(const CollisionModel& model, Impl& im, const Eigen::Ref<const Vector>& q) {
    forwardKinematics(model.robot(), im.kinematics, q);
    const auto& objects = model.geometry_->objects;
    for (std::size_t r = 0; r < objects.size(); ++r) place(*im.robot[r], worldPose(objects[r], im.kinematics));
  }

  /// FCL treats meshes as surfaces; a robot part wholly inside a closed scene mesh touches no
  /// triangle. Its origin (inside the convex part) is then inside the mesh: ray parity tells.
  static bool insideSceneMesh(const CollisionModel& model, const CollisionObject* robot_object, int s) {
    const auto& scene = *model.scene_objects_;
    const Shape& shape = scene.shapes[s];
    if (shape.type != ShapeType::Mesh || !robot_object->getAABB().overlap(scene.objects[s]->getAABB()))
      return false;
    const Mesh& mesh = *shape.mesh;
    const Eigen::Vector3d p = scene.inverse_poses[s] * robot_object->getTranslation();
    // A direction off every axis and diagonal keeps the ray clear of edges of regular meshes.
    const Eigen::Vector3d dir = Eigen::Vector3d(0.5773502, 0.2113249, 0.7886751).normalized();
    int hits = 0;
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d& a = mesh.vertices[t[0]];
      const Eigen::Vector3d e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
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

  static bool insideAnySceneMesh(const CollisionModel& model, const Impl& im) {
    for (const auto& r : im.robot)
      for (int s = 0; s < model.numSceneObjects(); ++s)
        if (insideSceneMesh(model, r.get(), s)) return true;
    return false;
  }

  static bool pairCollides(Impl& im, const CollisionObject* a, const CollisionObject* b) {
    if (!a->getAABB().overlap(b->getAABB())) return false;
    im.collision_result.clear();
    return fcl::collide(a, b, im.collision_request, im.collision_result) > 0;
  }

  static bool managerCallback(CollisionObject* o1, CollisionObject* o2, void* data) {
    auto* query = static_cast<Impl::ManagerQuery*>(data);
    const auto& index = query->model->scene_objects_->index;
    const CollisionObject* scene_object = o1 == query->data->robot[query->robot].get() ? o2 : o1;
    const auto found = index.find(scene_object);
    if (found != index.end() && spheresApart(*query->model, *query->data, query->robot, found->second, false))
      return false;
    query->result.clear();
    if (fcl::collide(o1, o2, query->request, query->result) > 0) query->hit = true;
    return query->hit;  // true stops the traversal
  }

  static bool sceneCollides(const CollisionModel& model, Impl& im) {
    const auto& scene = *model.scene_objects_;
    if (scene.objects.empty()) return false;
    if (model.options_.broadphase == Broadphase::Manager) {
      Impl::ManagerQuery query;
      query.model = &model;
      query.data = &im;
      for (std::size_t r = 0; r < im.robot.size(); ++r) {
        query.robot = static_cast<int>(r);
        im.manager.collide(im.robot[r].get(), &query, &CollisionKernels::managerCallback);
        if (query.hit) return true;
      }
      return insideAnySceneMesh(model, im);
    }
    for (std::size_t r = 0; r < im.robot.size(); ++r)
      for (int s = 0; s < static_cast<int>(scene.objects.size()); ++s) {
        const CollisionObject* a = im.robot[r].get();
        if (insideSceneMesh(model, a, s)) return true;
        if (!a->getAABB().overlap(scene.objects[s]->getAABB()) || spheresApart(model, im, static_cast<int>(r), s, false))
          continue;
        if (pairCollides(im, a, scene.objects[s].get())) return true;
      }
    return false;
  }

  static bool selfCollides(const CollisionModel& model, Impl& im) {
    for (const auto& [a, b] : model.geometry_->self_pairs) {
      if (!im.robot[a]->getAABB().overlap(im.robot[b]->getAABB()) || spheresApart(model, im, a, b, true)) continue;
      if (pairCollides(im, im.robot[a].get(), im.robot[b].get())) return true;
    }
    return false;
  }

  static bool collides(const CollisionModel& model, CollisionData& data, const Eigen::Ref<const Vector>& q) {
    ++data.checks;
    Impl& im = *data.impl;
    pose(model, im, q);
    if (sceneCollides(model, im)) return true;
    return model.options_.self_collision && selfCollides(model, im);
  }

  /// collides(q) after the covering-sphere pre-pass (when it applies).
  static bool collidesWithPrepass(const CollisionModel& model, const SphereCollisionModel* covering,
                                  CollisionData& data, const Eigen::Ref<const Vector>& q) {
    if (covering && !sphereInCollision(*covering, *data.impl->covering_data, q)) {
      ++data.checks;
      return false;
    }
    return collides(model, data, q);
  }

  /// The pre-pass model, with this data's scratch for it.
  static const SphereCollisionModel* prepass(const CollisionModel& model, Impl& im) {
    const SphereCollisionModel* covering = model.covering();
    if (covering && !im.covering_data) im.covering_data = std::make_unique<SphereCollisionData>(*covering);
    return covering;
  }

  /// For a colliding pair: minus the deepest contact depth FCL's collision query reports (at
  /// least 1e-9), with the contact point; false if the pair does not collide.
  static bool contactDepth(const CollisionObject* a, const CollisionObject* b, double& d, Eigen::Vector3d& pa,
                           Eigen::Vector3d& pb) {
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

  /// Signed distance of one pair. FCL computes no signed distance for meshes: a colliding mesh
  /// pair reports minus the deepest contact depth FCL gives, and at least 1e-9 m below zero
  /// (the sign is right; the magnitude is a lower bound of the penetration).
  /// Mesh pairs at least this far apart under FCL's distance query do not touch (m).
  static constexpr double kApartDistance = 1e-6;

  /// With a positive finite `cutoff`, FCL's distance query starts from it as the best value
  /// (its traversal prunes what cannot beat it) and `cutoff` comes back when the pair does not
  /// beat it; a value below it is the same as without the cutoff (the same narrow-phase
  /// computations on the pair that holds the minimum).
  static double pairDistance(Impl& im, const CollisionObject* a, const Shape& sa, const CollisionObject* b,
                             const Shape& sb, Eigen::Vector3d& pa, Eigen::Vector3d& pb,
                             double cutoff = std::numeric_limits<double>::infinity()) {
    // A sphere against a primitive: closed form (libccd may not terminate on such pairs).
    double d = 0.0;
    if (sa.type == ShapeType::Sphere &&
        detail::spherePrimitiveDistance(a->getTranslation(), sa.radius, sb, b->getTransform(), d, pa, pb))
      return d;
    if (sb.type == ShapeType::Sphere &&
        detail::spherePrimitiveDistance(b->getTranslation(), sb.radius, sa, a->getTransform(), d, pb, pa))
      return d;
    const bool mesh = sa.type == ShapeType::Mesh || sb.type == ShapeType::Mesh;
    const bool seeded = cutoff > 0.0 && std::isfinite(cutoff);
    if (seeded && sa.type == ShapeType::Mesh && sb.type == ShapeType::Mesh) {
      // Two meshes: FCL's BVH distance (closed-form triangle distances) is 0 for intersecting
      // triangles, so a clearly positive value means FCL's collision query finds no contact,
      // and the contact query below can be skipped with the same answer.
      im.distance_result.clear();
      im.distance_result.min_distance = cutoff;
      fcl::distance(a, b, im.distance_request, im.distance_result);
      const double md = im.distance_result.min_distance;
      if (md > kApartDistance) {
        if (!(md < cutoff)) return cutoff;
        pa = im.distance_result.nearest_points[0];
        pb = im.distance_result.nearest_points[1];
        return md;
      }
    }
    if (mesh && contactDepth(a, b, d, pa, pb)) return d;
    im.distance_result.clear();
    if (seeded) im.distance_result.min_distance = cutoff;
    try {
      fcl::distance(a, b, im.distance_request, im.distance_result);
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
    if (seeded && !(im.distance_result.min_distance < cutoff)) return cutoff;
    pa = im.distance_result.nearest_points[0];
    pb = im.distance_result.nearest_points[1];
    return im.distance_result.min_distance;
  }

  /// The signed distance fclDistance gives a pair at the current pose (a robot object wholly
  /// inside a scene mesh counts as penetrating).
  /// With a cutoff (pairDistance), a pair that cannot beat it reports the cutoff instead.
  static double measure(const CollisionModel& model, Impl& im, int r, int other, bool self, Eigen::Vector3d& pa,
                        Eigen::Vector3d& pb, double cutoff = std::numeric_limits<double>::infinity()) {
    const auto& objects = model.geometry_->objects;
    const auto& scene = *model.scene_objects_;
    const CollisionObject* a = im.robot[r].get();
    const CollisionObject* b = self ? im.robot[other].get() : scene.objects[other].get();
    const Shape& sb = self ? objects[other].shape : scene.shapes[other];
    if (!self && std::isfinite(cutoff) && insideSceneMesh(model, a, other))
      cutoff = std::numeric_limits<double>::infinity();  // its gap is negated below: measure it
    double d = pairDistance(im, a, objects[r].shape, b, sb, pa, pb, cutoff);
    // Wholly inside a scene mesh: FCL measured the gap to its surface; the pair penetrates.
    if (!self && d > 0.0 && insideSceneMesh(model, a, other)) d = -d;
    return d;
  }

  static void name(const CollisionModel& model, int r, int other, bool self, DistanceReport& report) {
    const auto& links = model.robot().links();
    const auto& objects = model.geometry_->objects;
    report.link = links[objects[r].link].name;
    report.self = self;
    report.other = self ? links[objects[other].link].name : model.scene_objects_->names[other];
  }

  static DistanceReport distance(const CollisionModel& model, CollisionData& data, const Eigen::Ref<const Vector>& q) {
    ++data.checks;
    Impl& im = *data.impl;
    pose(model, im, q);
    const auto& scene = *model.scene_objects_;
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
    for (int r = 0; r < static_cast<int>(im.robot.size()); ++r)
      for (int s = 0; s < static_cast<int>(scene.objects.size()); ++s)
        candidates.push_back({im.robot[r]->getAABB().distance(scene.objects[s]->getAABB()), r, s, false});
    if (model.options_.self_collision)
      for (const auto& [a, b] : model.geometry_->self_pairs)
        candidates.push_back({im.robot[a]->getAABB().distance(im.robot[b]->getAABB()), a, b, true});
    std::sort(candidates.begin(), candidates.end(),
              [](const Impl::Candidate& x, const Impl::Candidate& y) { return x.gap < y.gap; });
    for (const auto& c : candidates) {
      if (c.gap > 0.0 && c.gap >= report.distance) break;
      const double d = measure(model, im, c.robot, c.other, c.self, pa, pb);
      if (d < report.distance) {
        report.distance = d;
        report.point_on_link = pa;
        report.point_on_other = pb;
        best_robot = c.robot;
        best_other = c.other;
        best_self = c.self;
      }
    }
    if (best_robot >= 0) name(model, best_robot, best_other, best_self, report);
    return report;
  }

  /// FCL's GJK distance tolerance (GJKSolver_libccd::distance_tolerance): a sphere bound is
  /// lowered by it before it may prune, so that FCL's rounding cannot let a pruned pair hold
  /// the minimum.
  static constexpr double kSphereBoundSlack = 1e-6;

  /// Lower bound of the distance between sphere sets x (placed by wx) and y (by wy); -inf
  /// once it reaches kSphereBoundSlack (touching or penetrating spheres bound nothing).
  static double setBound(const std::vector<Sphere>& x, const Pose& wx, const std::vector<Sphere>& y, const Pose& wy) {
    double bound = std::numeric_limits<double>::infinity();
    for (const Sphere& u : x) {
      const Eigen::Vector3d cu = wx * u.center;
      for (const Sphere& v : y) {
        bound = std::min(bound, (cu - wy * v.center).norm() - u.radius - v.radius);
        if (bound <= kSphereBoundSlack) return -std::numeric_limits<double>::infinity();
      }
    }
    return x.empty() || y.empty() ? -std::numeric_limits<double>::infinity() : bound - kSphereBoundSlack;
  }

  /// Lower bound of the distance between sphere set x (placed by wx) and a scene primitive.
  static double primitiveBound(const std::vector<Sphere>& x, const Pose& wx, const Shape& shape, const Pose& pose) {
    double bound = std::numeric_limits<double>::infinity();
    Eigen::Vector3d pa, pb;
    for (const Sphere& u : x) {
      double d = 0.0;
      if (!detail::spherePrimitiveDistance(wx * u.center, u.radius, shape, pose, d, pa, pb))
        return -std::numeric_limits<double>::infinity();
      bound = std::min(bound, d);
      if (bound <= kSphereBoundSlack) return -std::numeric_limits<double>::infinity();
    }
    return x.empty() ? -std::numeric_limits<double>::infinity() : bound - kSphereBoundSlack;
  }

  /// Lower bound over the fine spheres of `o` (placed by wx) of `distance(centre, radius)`, a
  /// signed distance to the other side that is exact or a lower bound for each sphere: groups
  /// in increasing order of their ball's distance (a ball's distance bounds its spheres'),
  /// stopping when no group left can lower it. -inf once it reaches kSphereBoundSlack.
  template <typename Distance>
  static double clusterBound(const RobotCollisionGeometry::Object& o, const Pose& wx, Impl& im, Distance distance) {
    auto& order = im.cluster_order;
    order.clear();
    for (std::size_t k = 0; k < o.clusters.size(); ++k)
      order.emplace_back(distance(wx * o.clusters[k].ball.center, o.clusters[k].ball.radius), static_cast<int>(k));
    std::sort(order.begin(), order.end());
    double bound = std::numeric_limits<double>::infinity();
    for (const auto& [ball, k] : order) {
      if (ball >= bound) break;
      const auto& c = o.clusters[k];
      for (int i = c.begin; i < c.end; ++i) {
        bound = std::min(bound, distance(wx * o.fine[i].center, o.fine[i].radius));
        if (bound <= kSphereBoundSlack) return -std::numeric_limits<double>::infinity();
      }
    }
    return o.clusters.empty() ? -std::numeric_limits<double>::infinity() : bound - kSphereBoundSlack;
  }

  /// Whether a (row, pair) has a bound of stage `stage` (1: covering spheres, 2: triangle spheres).
  static bool hasStage(const CollisionModel& model, const Impl::Item& item, int stage) {
    return hasStage(model, item.robot, item.other, item.self, stage);
  }
  static bool hasStage(const CollisionModel& model, int r, int other, bool self, int stage) {
    const auto& objects = model.geometry_->objects;
    if (!self && model.scene_objects_->shapes[other].type == ShapeType::Mesh) return false;
    if (stage == 1) return true;
    return !objects[r].fine.empty() || (self && !objects[other].fine.empty());
  }

  /// True if the spheres prove robot object r apart from scene object `other` (or robot object
  /// `other`) at the current poses: a positive bound, so FCL's collision query would find no
  /// contact (the spheres contain the shape, for meshes its triangles, which are what FCL tests).
  static bool spheresApart(const CollisionModel& model, Impl& im, int r, int other, bool self) {
    if (!model.options_.pair_spheres) return false;
    const Pose& wa = im.robot[r]->getTransform();
    const Pose& wb = self ? im.robot[other]->getTransform() : wa;
    for (int stage = 1; stage <= 2; ++stage)
      if (hasStage(model, r, other, self, stage) && pairBound(model, im, r, other, self, wa, wb, stage) > 0.0)
        return true;
    return false;
  }

  /// Lower bound of the distance of a (row, pair) at stage 1 or 2 (hasStage); -inf when the
  /// spheres touch or penetrate.
  static double sphereBound(const CollisionModel& model, Impl& im, const Impl::Item& item, int stage) {
    const std::size_t m = model.geometry_->objects.size();
    const std::size_t row = static_cast<std::size_t>(item.row) * m;
    return pairBound(model, im, item.robot, item.other, item.self, im.path_poses[row + item.robot],
                     item.self ? im.path_poses[row + item.other] : im.path_poses[row + item.robot], stage);
  }

  /// The stage-1 or stage-2 sphere bound of robot object r (at world pose wa) against scene
  /// object `other` or, if self, robot object `other` (at wb); the pair must have the stage.
  static double pairBound(const CollisionModel& model, Impl& im, int r, int other, bool self, const Pose& wa,
                          const Pose& wb, int stage) {
    const auto& objects = model.geometry_->objects;
    const auto& oa = objects[r];
    if (self) {
      const auto& ob = objects[other];
      if (stage == 1) return setBound(oa.spheres, wa, ob.spheres, wb);
      // Triangle spheres of one side against the covering spheres of the other (all pairs of
      // triangle spheres would cost more than FCL's own query).
      double bound = -std::numeric_limits<double>::infinity();
      auto against = [&im](const std::vector<Sphere>& coarse, const Pose& w) {
        auto& centers = im.coarse_centers;
        centers.clear();
        for (const Sphere& v : coarse) centers.push_back(w * v.center);
        return [&coarse, &centers](const Eigen::Vector3d& c, double r) {
          double d = std::numeric_limits<double>::infinity();
          for (std::size_t j = 0; j < coarse.size(); ++j) d = std::min(d, (c - centers[j]).norm() - r - coarse[j].radius);
          return d;
        };
      };
      if (!oa.fine.empty()) bound = std::max(bound, clusterBound(oa, wa, im, against(ob.spheres, wb)));
      if (!ob.fine.empty()) bound = std::max(bound, clusterBound(ob, wb, im, against(oa.spheres, wa)));
      return bound;
    }
    const auto& scene = *model.scene_objects_;
    const Shape& shape = scene.shapes[other];
    const Pose& pose = scene.poses[other];
    if (stage == 1) return primitiveBound(oa.spheres, wa, shape, pose);
    return clusterBound(oa, wa, im, [&shape, &pose](const Eigen::Vector3d& c, double r) {
      double d = 0.0;
      Eigen::Vector3d pa, pb;
      detail::spherePrimitiveDistance(c, r, shape, pose, d, pa, pb);  // a primitive: never false here
      return d;
    });
  }

  /// With the best value found below -kPruneDepth, a pair FCL finds apart cannot hold the
  /// minimum: its signed distance is not below -kPruneDepth (libccd's sign near contact is
  /// within this of FCL's boolean query; a robot object wholly inside a scene mesh is apart
  /// for FCL yet penetrating, so that test comes first).
  static constexpr double kPruneDepth = 1e-6;

  static bool apart(const CollisionModel& model, Impl& im, const Impl::Item& item) {
    const auto& scene = *model.scene_objects_;
    const CollisionObject* a = im.robot[item.robot].get();
    const CollisionObject* b = item.self ? im.robot[item.other].get() : scene.objects[item.other].get();
    if (!item.self && insideSceneMesh(model, a, item.other)) return false;
    im.collision_result.clear();
    return fcl::collide(a, b, im.collision_request, im.collision_result) == 0;
  }

  static PathDistanceReport pathDistance(const CollisionModel& model, CollisionData& data,
                                         const Eigen::Ref<const RowMatrix>& trajectory) {
    Impl& im = *data.impl;
    const auto& objects = model.geometry_->objects;
    const auto& scene = *model.scene_objects_;
    const std::size_t m = objects.size();
    const int rows = static_cast<int>(trajectory.rows());
    PathDistanceReport out;
    out.closest.distance = std::numeric_limits<double>::infinity();
    data.checks += rows;
    // Pass 1: every row's object poses and boxes, every (row, pair) with its box gap.
    im.path_poses.resize(static_cast<std::size_t>(rows) * m);
    auto& items = im.items;
    items.clear();
    const double minus_inf = -std::numeric_limits<double>::infinity();
    const int num_scene = static_cast<int>(scene.objects.size());
    auto add = [&](int row, int r, int other, bool self, double gap, int pair) {
      // fclDistance prunes a pair by its gap only when the gap is positive; so does this.
      items.push_back({gap > 0.0 ? gap : minus_inf, gap, row, r, other, self, gap > 0.0, 0, pair});
    };
    for (int i = 0; i < rows; ++i) {
      forwardKinematics(model.robot(), im.kinematics, trajectory.row(i).transpose());
      for (std::size_t r = 0; r < m; ++r) {
        const Pose world = worldPose(objects[r], im.kinematics);
        im.path_poses[i * m + r] = world;
        place(*im.robot[r], world);
      }
      for (std::size_t r = 0; r < m; ++r)
        for (int s = 0; s < static_cast<int>(scene.objects.size()); ++s)
          add(i, static_cast<int>(r), s, false, im.robot[r]->getAABB().distance(scene.objects[s]->getAABB()),
              static_cast<int>(r) * num_scene + s);
      if (model.options_.self_collision)
        for (std::size_t j = 0; j < model.geometry_->self_pairs.size(); ++j) {
          const auto [a, b] = model.geometry_->self_pairs[j];
          add(i, a, b, true, im.robot[a]->getAABB().distance(im.robot[b]->getAABB()),
              static_cast<int>(m) * num_scene + static_cast<int>(j));
        }
    }
    const std::size_t pairs_per_row = rows > 0 ? items.size() / static_cast<std::size_t>(rows) : 0;
    im.bounds_valid = false;
    im.pair_bounds.assign(items.size(), minus_inf);
    auto bound = [&](const Impl::Item& item) -> double& {
      return im.pair_bounds[static_cast<std::size_t>(item.row) * pairs_per_row + static_cast<std::size_t>(item.pair)];
    };
    out.pairs = static_cast<std::int64_t>(items.size());
    // Pass 2: lowest bound first; refine a box bound by the spheres before measuring.
    const auto later = [](const Impl::Item& x, const Impl::Item& y) { return x.key > y.key; };
    std::make_heap(items.begin(), items.end(), later);
    int posed_row = -1;
    Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
    int best_robot = -1, best_other = -1;
    bool best_self = false;
    while (!items.empty()) {
      std::pop_heap(items.begin(), items.end(), later);
      Impl::Item item = items.back();
      items.pop_back();
      if (item.prunable && item.key >= out.closest.distance) {  // no bound left can win
        bound(item) = item.key;
        break;
      }
      // Refine the bound stage by stage; a better bound goes back into the heap.
      bool refined = false;
      while (item.stage < 2 && !refined) {
        ++item.stage;
        if (!hasStage(model, item, item.stage)) continue;
        const double sphere = sphereBound(model, im, item, item.stage);
        if (sphere > 0.0 && sphere > item.key) {
          item.key = sphere;
          item.prunable = true;
          refined = true;
        }
      }
      if (refined) {
        items.push_back(item);
        std::push_heap(items.begin(), items.end(), later);
        continue;
      }
      if (item.row != posed_row) {
        for (std::size_t r = 0; r < m; ++r) place(*im.robot[r], im.path_poses[item.row * m + r]);
        posed_row = item.row;
      }
      if (out.closest.distance < -kPruneDepth && apart(model, im, item)) continue;
      ++out.exact_pairs;
      const double d = measure(model, im, item.robot, item.other, item.self, pa, pb, out.closest.distance);
      bound(item) = d;
      if (d < out.closest.distance) {
        out.closest.distance = d;
        out.closest.point_on_link = pa;
        out.closest.point_on_other = pb;
        out.waypoint = item.row;
        best_robot = item.robot;
        best_other = item.other;
        best_self = item.self;
      }
    }
    if (best_robot >= 0) name(model, best_robot, best_other, best_self, out.closest);
    // With a positive clearance no pair was skipped as apart: every (row, pair) was measured
    // (its value, or the cutoff it could not beat) or keeps a positive bound in the heap.
    if (out.closest.distance > kReuseMargin && rows > 1) {
      for (const auto& item : items) bound(item) = item.key;
      im.bounds_trajectory = trajectory;
      im.bounds_valid = true;
    }
    return out;
  }

  /// A sample proven free by the bounds of pathDistance must have every pair's bound, less the
  /// motion since the row, above this (m): FCL's GJK tolerance (1e-6) and rounding, with room.
  static constexpr double kReuseMargin = 1e-5;

  /// Bound of how far any point of robot object r moves between world poses `from` and `to`:
  /// the ball (c, rho) containing it moves its centre by |from c - to c| and every other point
  /// by at most rho |R_from - R_to| more (Frobenius norm >= spectral norm).
  static double motion(const RobotCollisionGeometry::Object& o, const Pose& from, const Pose& to) {
    return (from * o.ball.center - to * o.ball.center).norm() + o.ball.radius * (from.linear() - to.linear()).norm();
  }

  /// checkPath on the trajectory of the last pathDistance with a positive clearance. A sample
  /// on segment i is q(t) between rows i and i + 1; a pair's distance moves by at most the sum
  /// of its objects' motions (a scene object: one), so a pair whose bound at row i or i + 1,
  /// less that motion, stays above kReuseMargin is apart at the sample (and no robot object
  /// crossed into a scene mesh). The other pairs get the checks collides() gives them (box
  /// overlap, sphere pre-test, FCL), so the verdicts are FCL's. Samples are visited by
  /// samplePath, in its order (segment i's samples k = 1..steps, row 0 first).
  static PathCheckReport checkPathReusingBounds(const CollisionModel& model, CollisionData& data,
                                                const Eigen::Ref<const RowMatrix>& trajectory, double resolution) {
    Impl& im = *data.impl;
    const auto& objects = model.geometry_->objects;
    const auto& scene = *model.scene_objects_;
    const std::size_t m = objects.size();
    const int num_scene = static_cast<int>(scene.objects.size());
    const auto& self_pairs = model.geometry_->self_pairs;
    const std::size_t per_row = im.pair_bounds.size() / static_cast<std::size_t>(trajectory.rows());
    im.motion_a.resize(m);
    im.motion_b.resize(m);
    Eigen::Index segment = 0;
    std::int64_t k = -1, steps = 0;
    return world::samplePath(trajectory, resolution, im.scratch, [&](const Vector& q) {
      // Track samplePath's (segment, k): k runs 0..steps on segment 0, 1..steps after.
      if (k < 0) {
        k = 0;
      } else if (++k > steps) {
        ++segment;
        k = 1;
      }
      steps = static_cast<std::int64_t>(world::segmentSteps(
          (trajectory.row(segment + 1) - trajectory.row(segment)).cwiseAbs().maxCoeff(), resolution));
      ++data.checks;
      pose(model, im, q);
      const std::size_t ra = static_cast<std::size_t>(segment) * m, rb = ra + m;
      for (std::size_t r = 0; r < m; ++r) {
        const Pose& now = im.robot[r]->getTransform();
        im.motion_a[r] = motion(objects[r], im.path_poses[ra + r], now);
        im.motion_b[r] = motion(objects[r], im.path_poses[rb + r], now);
      }
      const double* ba = im.pair_bounds.data() + static_cast<std::size_t>(segment) * per_row;
      const double* bb = ba + per_row;
      auto proven = [&](int pair, int r, int other, bool self) {
        const double ma = im.motion_a[r] + (self ? im.motion_a[other] : 0.0);
        const double mb = im.motion_b[r] + (self ? im.motion_b[other] : 0.0);
        return ba[pair] - ma > kReuseMargin || bb[pair] - mb > kReuseMargin;
      };
      for (int r = 0; r < static_cast<int>(m); ++r)
        for (int s = 0; s < num_scene; ++s) {
          if (proven(r * num_scene + s, r, s, false)) continue;
          const CollisionObject* a = im.robot[r].get();
          if (insideSceneMesh(model, a, s)) return true;
          if (!a->getAABB().overlap(scene.objects[s]->getAABB()) || spheresApart(model, im, r, s, false)) continue;
          if (pairCollides(im, a, scene.objects[s].get())) return true;
        }
      if (!model.options_.self_collision) return false;
      for (std::size_t j = 0; j < self_pairs.size(); ++j) {
        const auto [a, b] = self_pairs[j];
        if (proven(static_cast<int>(m) * num_scene + static_cast<int>(j), a, b, true)) continue;
        if (!im.robot[a]->getAABB().overlap(im.robot[b]->getAABB()) || spheresApart(model, im, a, b, true)) continue;
        if (pairCollides(im, im.robot[a].get(), im.robot[b].get())) return true;
      }
      return false;
    });
  }

  static bool reusesBounds(const Impl& im, const Eigen::Ref<const RowMatrix>& trajectory) {
    return im.bounds_valid && im.bounds_trajectory.rows() == trajectory.rows() &&
           im.bounds_trajectory.cols() == trajectory.cols() && im.bounds_trajectory == trajectory;
  }
};

bool fclInCollision(const CollisionModel& model, CollisionData& data, const Eigen::Ref<const Vector>& q) {
  return CollisionKernels::collides(model, data, q);
}

DistanceReport fclDistance(const CollisionModel& model, CollisionData& data, const Eigen::Ref<const Vector>& q) {
  return CollisionKernels::distance(model, data, q);
}

PathDistanceReport fclPathDistance(const CollisionModel& model, CollisionData& data,
                                   const Eigen::Ref<const RowMatrix>& trajectory) {
  return CollisionKernels::pathDistance(model, data, trajectory);
}

PathCheckReport fclCheckSegment(const CollisionModel& model, CollisionData& data, const Eigen::Ref<const Vector>& q0,
                                const Eigen::Ref<const Vector>& q1, double resolution) {
  const SphereCollisionModel* covering = CollisionKernels::prepass(model, *data.impl);
  return world::sampleSegment(q0, q1, resolution, data.impl->scratch, [&](const Vector& q) {
    return CollisionKernels::collidesWithPrepass(model, covering, data, q);
  });
}

PathCheckReport fclCheckPath(const CollisionModel& model, CollisionData& data,
                             const Eigen::Ref<const RowMatrix>& trajectory, double resolution) {
  if (CollisionKernels::reusesBounds(*data.impl, trajectory))
    return CollisionKernels::checkPathReusingBounds(model, data, trajectory, resolution);
  const SphereCollisionModel* covering = CollisionKernels::prepass(model, *data.impl);
  return world::samplePath(trajectory, resolution, data.impl->scratch, [&](const Vector& q) {
    return CollisionKernels::collidesWithPrepass(model, covering, data, q);
  });
}

}  // namespace legible
