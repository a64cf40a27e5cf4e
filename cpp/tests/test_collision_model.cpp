// CollisionModel / CollisionData: threads sharing one model with data of their own give the
// bits of one thread (run under ThreadSanitizer by `make test-tsan`, which would flag FCL
// objects constructed on a geometry other threads read); the per-robot geometry cache hands out
// the same geometry for the same RobotModel and a new one for another; and the branch-and-bound
// path clearance equals the per-waypoint FCL minimum bit for bit over a matrix of robots
// (WAM, the mesh fixture, a spherized WAM), scenes (empty, primitives, meshes) and trajectories
// (free and penetrating).
#include <gtest/gtest.h>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <cstring>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include "legible/robot/builtin_robots.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/world/collision_model.hpp"
#include "legible/world/world_scenes.hpp"
#include "test_util.hpp"
#include "spherized_wam.hpp"

namespace legible {
namespace {

const std::string kData = LEGIBLE_TEST_DATA_DIR;

Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

/// Bitwise equality of doubles (so +inf == +inf and no tolerance).
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// The fixture with every joint kind and two mesh links (a scaled STL and a scaled OBJ cube).
RobotModelPtr meshFixture() {
  RobotModelOptions opt;
  opt.package_dirs = {kData};
  return std::make_shared<const RobotModel>(
      RobotModel::fromUrdfFile(kData + "/every_joint.urdf", "base", {"l_hand", "r_tip"}, opt));
}

using test::spherizedWam;

/// A closed cube mesh with half side h.
std::shared_ptr<const Mesh> cube(double h) {
  auto mesh = std::make_shared<Mesh>();
  for (int i = 0; i < 8; ++i) mesh->vertices.emplace_back((i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h);
  mesh->triangles = {{{0, 2, 1}}, {{1, 2, 3}}, {{4, 5, 6}}, {{5, 7, 6}}, {{0, 1, 4}}, {{1, 5, 4}},
                     {{2, 6, 3}}, {{3, 6, 7}}, {{0, 4, 2}}, {{2, 4, 6}}, {{1, 3, 5}}, {{3, 7, 5}}};
  return mesh;
}

ScenePtr primitiveScene() {
  auto scene = std::make_shared<Scene>(tableClutterScene(10, 3));
  scene->addSphere(0.12, at(0.3, -0.5, 0.4), "ball");
  scene->addCylinder(0.08, 0.6, poseFromPositionQuaternion({-0.4, 0.3, 0.3}, Eigen::Vector4d(0.6, 0.1, 0, 0.8).normalized()), "pipe");
  scene->addCapsule(0.06, 0.5, poseFromPositionQuaternion({0.0, 0.6, 0.5}, Eigen::Vector4d(0.7, 0, 0, 0.7).normalized()), "rail");
  return scene;
}

ScenePtr meshScene() {
  auto scene = std::make_shared<Scene>();
  scene->addBox({0.8, 1.2, 0.05}, at(0.7, 0.0, -0.3), "table");
  scene->addMesh(cube(0.15), at(0.5, 0.3, 0.1), "crate");
  scene->addMesh(cube(0.1), poseFromPositionQuaternion({0.0, -0.5, 0.5}, Eigen::Vector4d(0.2, -0.1, 0.3, 0.93).normalized()), "box_mesh");
  scene->addSphere(0.1, at(-0.4, 0.3, 0.4), "ball");
  return scene;
}

/// Rows from a to b (straight joint line), `rows` of them.
RowMatrix line(const Vector& a, const Vector& b, int rows) {
  RowMatrix t(rows, a.size());
  for (int i = 0; i < rows; ++i) t.row(i) = (a + (b - a) * (static_cast<double>(i) / (rows - 1))).transpose();
  return t;
}

TEST(CollisionModel, CacheHandsOutTheSameGeometryForTheSameRobotAndANewOneForAnother) {
  const RobotModelPtr a = meshFixture();
  const RobotModelPtr b = meshFixture();  // the same URDF, another model
  const ScenePtr scene = primitiveScene();
  CollisionChecker ca(a, scene), ca2(a, std::make_shared<Scene>()), cb(b, scene);
  EXPECT_EQ(ca.model().robotGeometry().get(), ca2.model().robotGeometry().get());
  EXPECT_EQ(ca.model().robotGeometry().get(), robotCollisionGeometry(a).get());
  EXPECT_NE(ca.model().robotGeometry().get(), cb.model().robotGeometry().get());
  // A copy shares the whole model; an edited scene gives a new model on the same geometry.
  CollisionChecker copy(ca);
  EXPECT_EQ(&copy.model(), &ca.model());
  auto edited = std::make_shared<Scene>(*scene);
  CollisionChecker ce(a, edited);
  const CollisionModel* before = &ce.model();
  edited->addSphere(0.05, at(2, 2, 2), "far");
  ce.inCollision(Vector::Zero(a->dof()));  // re-reads the edited scene
  EXPECT_NE(&ce.model(), before);
  EXPECT_EQ(ce.model().robotGeometry().get(), ca.model().robotGeometry().get());
  EXPECT_EQ(ce.model().numSceneObjects(), static_cast<int>(scene->size()) + 1);
  // The cache holds a robot's geometry only while the robot lives.
  const std::size_t held = robotCollisionGeometryCacheSize();
  std::weak_ptr<const RobotCollisionGeometry> weak_geometry;
  {
    RobotModelPtr c = meshFixture();
    weak_geometry = robotCollisionGeometry(c);
    EXPECT_EQ(robotCollisionGeometryCacheSize(), held + 1);
  }
  EXPECT_EQ(robotCollisionGeometryCacheSize(), held);
  robotCollisionGeometry(a);  // a lookup drops the dead robot's entry
  EXPECT_TRUE(weak_geometry.expired());
  EXPECT_THROW(robotCollisionGeometry(nullptr), InvalidArgument);
}

/// Per configuration: in collision, distance bits; per trajectory: path distance bits.
struct Answers {
  std::vector<bool> collides;
  std::vector<double> distances, path_distances;
  bool operator==(const Answers& o) const {
    if (collides != o.collides || distances.size() != o.distances.size() ||
        path_distances.size() != o.path_distances.size())
      return false;
    for (std::size_t i = 0; i < distances.size(); ++i)
      if (!sameBits(distances[i], o.distances[i])) return false;
    for (std::size_t i = 0; i < path_distances.size(); ++i)
      if (!sameBits(path_distances[i], o.path_distances[i])) return false;
    return true;
  }
};

Answers answer(const CollisionModel& model, CollisionData& data, const std::vector<Vector>& qs,
               const std::vector<RowMatrix>& paths) {
  Answers out;
  for (const Vector& q : qs) {
    out.collides.push_back(fclInCollision(model, data, q));
    out.distances.push_back(fclDistance(model, data, q).distance);
  }
  for (const RowMatrix& t : paths) {
    out.path_distances.push_back(fclPathDistance(model, data, t).closest.distance);
    out.collides.push_back(fclCheckPath(model, data, t, 0.05).collision_free);
  }
  return out;
}

TEST(CollisionModel, ThreadsSharingOneModelGiveTheBitsOfOneThread) {
  for (const RobotModelPtr& robot : {meshFixture(), robots::wam7()}) {
    for (const ScenePtr& scene : {meshScene(), primitiveScene()}) {
      const auto model = std::make_shared<const CollisionModel>(robot, scene);
      std::mt19937_64 rng(11);
      std::vector<Vector> qs;
      for (int i = 0; i < 12; ++i) qs.push_back(test::randomConfiguration(*robot, rng));
      std::vector<RowMatrix> paths;
      for (int i = 0; i + 1 < 6; i += 2) paths.push_back(line(qs[i], qs[i + 1], 8));
      CollisionData sequential_data(*model);
      const Answers sequential = answer(*model, sequential_data, qs, paths);
      constexpr int kThreads = 4;
      std::vector<Answers> results(kThreads);
      std::vector<std::thread> threads;
      // Each thread builds its data (copies of the robot objects) while the others check, and
      // also builds a checker of its own on the same robot (through the geometry cache).
      for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
          CollisionData data(*model);
          results[t] = answer(*model, data, qs, paths);
          CollisionChecker own(robot, scene);
          for (std::size_t i = 0; i < qs.size(); ++i)
            if (!sameBits(own.distance(qs[i]).distance, results[t].distances[i])) results[t].collides.clear();
        });
      for (auto& th : threads) th.join();
      for (int t = 0; t < kThreads; ++t)
        EXPECT_TRUE(results[t] == sequential) << robot->name() << " thread " << t;
    }
  }
}

TEST(CollisionModel, CheckerCopiesInThreadsAgree) {
  const RobotModelPtr robot = meshFixture();
  const CollisionChecker original(robot, meshScene());
  std::mt19937_64 rng(5);
  std::vector<Vector> qs;
  for (int i = 0; i < 20; ++i) qs.push_back(test::randomConfiguration(*robot, rng));
  CollisionChecker reference(original);
  std::vector<double> expected;
  for (const Vector& q : qs) expected.push_back(reference.distance(q).distance);
  std::vector<int> mismatches(3, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t)
    threads.emplace_back([&, t] {
      CollisionChecker mine(original);
      for (std::size_t i = 0; i < qs.size(); ++i)
        if (!sameBits(mine.distance(qs[i]).distance, expected[i])) ++mismatches[t];
      if (mine.numChecks() != static_cast<std::int64_t>(qs.size())) ++mismatches[t];
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 3; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

/// Reference verdict: FK, then fcl::collide on every scene and enabled self pair, no pre-tests.
bool directFclCollides(const RobotModel& robot, const Scene& scene, const Vector& q, bool self) {
  KinematicsData kin(robot);
  forwardKinematics(robot, kin, q);
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  for (const auto& g : robot.collisionGeometry()) {
    const Pose w = kin.link_poses[g.link] * g.origin;
    objects.push_back(std::make_unique<fcl::CollisionObjectd>(makeFclGeometry(g.shape), w.linear(), w.translation()));
  }
  auto collide = [](const fcl::CollisionObjectd* a, const fcl::CollisionObjectd* b) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    return fcl::collide(a, b, request, result) > 0;
  };
  for (const auto& o : objects)
    for (const auto& s : scene.objects())
      if (collide(o.get(), s.fcl_object.get())) return true;
  const auto& g = robot.collisionGeometry();
  if (self)
    for (std::size_t a = 0; a < objects.size(); ++a)
      for (std::size_t b = a + 1; b < objects.size(); ++b)
        if (g[a].link != g[b].link && !robot.selfCollisionDisabled(g[a].link, g[b].link) &&
            collide(objects[a].get(), objects[b].get()))
          return true;
  return false;
}

// The sphere pre-tests of each pair (covering and triangle spheres) only skip FCL where it
// would find no contact: verdicts equal FCL on every pair (scenes without meshes inside which
// a link could hide, so that the ray-parity rule does not apply).
TEST(CollisionModel, PairSpherePreTestsKeepFclsVerdict) {
  auto scene = std::make_shared<Scene>(*primitiveScene());
  scene->addMesh(cube(0.15), at(0.5, 0.3, 0.1), "crate");
  int collisions = 0, total = 0;
  for (const RobotModelPtr& robot : {meshFixture(), robots::wam7()})
    for (Broadphase broadphase : {Broadphase::Manager, Broadphase::AabbLoop})
      for (bool self : {true, false}) {
        CollisionCheckerOptions options;
        options.broadphase = broadphase;
        options.self_collision = self;
        CollisionChecker checker(robot, scene, options);
        std::mt19937_64 rng(19);
        for (int i = 0; i < 150; ++i) {
          const Vector q = test::randomConfiguration(*robot, rng);
          const bool expected = directFclCollides(*robot, *scene, q, self);
          EXPECT_EQ(checker.inCollision(q), expected) << robot->name() << " " << q.transpose();
          collisions += expected;
          ++total;
        }
      }
  EXPECT_GT(collisions, total / 10);
  EXPECT_LT(collisions, total - total / 10);
}

TEST(CollisionModel, PathDistanceEqualsTheMinimumOfThePerWaypointDistances) {
  struct RobotCase {
    std::string name;
    RobotModelPtr robot;
  };
  const std::vector<RobotCase> robots_ = {{"wam", robots::wam7()}, {"mesh fixture", meshFixture()},
                                          {"spherized wam", spherizedWam()}};
  const std::vector<std::pair<std::string, ScenePtr>> scenes = {
      {"empty", std::make_shared<Scene>()}, {"primitives", primitiveScene()}, {"meshes", meshScene()}};
  int penetrating = 0, pruned = 0, cases = 0;
  for (const auto& rc : robots_) {
    for (const auto& [scene_name, scene] : scenes) {
      for (bool self : {true, false}) {
        CollisionCheckerOptions options;
        options.self_collision = self;
        CollisionChecker checker(rc.robot, scene, options);
        std::mt19937_64 rng(7);
        for (int trial = 0; trial < 6; ++trial) {
          const Vector a = test::randomConfiguration(*rc.robot, rng);
          const Vector b = trial % 2 ? test::randomConfiguration(*rc.robot, rng) : Vector(a + 0.1 * Vector::Ones(a.size()));
          const RowMatrix t = line(a, b, trial < 3 ? 20 : 3);
          double brute = std::numeric_limits<double>::infinity();
          int row = -1;
          for (int i = 0; i < t.rows(); ++i) {
            const double d = checker.distance(t.row(i).transpose()).distance;
            if (d < brute) brute = d, row = i;
          }
          const std::int64_t before = checker.numChecks();
          const PathDistanceReport r = checker.pathDistance(t);
          EXPECT_EQ(checker.numChecks() - before, t.rows());
          const std::string where = rc.name + " / " + scene_name + (self ? " / self" : "") + " / trial " +
                                    std::to_string(trial);
          EXPECT_TRUE(sameBits(r.closest.distance, brute)) << where << ": " << r.closest.distance << " vs " << brute;
          if (std::isfinite(brute)) {
            ASSERT_GE(r.waypoint, 0) << where;
            EXPECT_TRUE(sameBits(checker.distance(t.row(r.waypoint).transpose()).distance, brute)) << where;
            EXPECT_FALSE(r.closest.link.empty()) << where;
          } else {
            EXPECT_EQ(r.waypoint, -1) << where;
            EXPECT_EQ(row, -1);
          }
          ++cases;
          if (brute < 0.0) ++penetrating;
          if (r.exact_pairs < r.pairs) ++pruned;
        }
      }
    }
  }
  // The matrix reaches penetrating trajectories, and the bounds do prune.
  EXPECT_GE(penetrating, 10);
  EXPECT_GE(pruned, cases / 2);
  CollisionChecker checker(robots::wam7(), primitiveScene());
  EXPECT_THROW(checker.pathDistance(RowMatrix(0, 7)), InvalidArgument);
  EXPECT_THROW(checker.pathDistance(RowMatrix::Zero(3, 6)), InvalidArgument);
  RowMatrix bad = RowMatrix::Zero(3, 7);
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(checker.pathDistance(bad), InvalidArgument);
}

/// checkPath after pathDistance on the same trajectory reuses the clearance's bounds when it is
/// positive (a pair proven apart at a sample by its bound at a row less its motion is skipped):
/// the reports equal those of a checker that never measured the clearance, over the robots x
/// scenes x self matrix, on trajectories whose waypoints are all free, including ones that
/// collide between two free waypoints (the case a wrong motion bound would miss).
TEST(CollisionModel, CheckPathReusingTheClearanceBoundsGivesTheSameReports) {
  const std::vector<RobotModelPtr> robots_ = {robots::wam7(), meshFixture(), spherizedWam()};
  const std::vector<ScenePtr> scenes = {std::make_shared<Scene>(), primitiveScene(), meshScene()};
  int reused = 0, colliding_between_free_rows = 0;
  for (std::size_t ri = 0; ri < robots_.size(); ++ri)
    for (std::size_t si = 0; si < scenes.size(); ++si)
      for (bool self : {true, false}) {
        CollisionCheckerOptions options;
        options.self_collision = self;
        CollisionChecker with_clearance(robots_[ri], scenes[si], options), alone(robots_[ri], scenes[si], options);
        std::mt19937_64 rng(11 + ri * 7 + si);
        for (int trial = 0; trial < 24; ++trial) {
          const Vector a = test::randomConfiguration(*robots_[ri], rng);
          const Vector b = trial % 3 ? test::randomConfiguration(*robots_[ri], rng)
                                     : Vector(a + 0.3 * Vector::Ones(a.size()));
          const RowMatrix t = line(a, b, 2 + trial % 5);
          const double clearance = with_clearance.pathDistance(t).closest.distance;
          const PathCheckReport x = with_clearance.checkPath(t, 0.02), y = alone.checkPath(t, 0.02);
          const std::string where = "robot " + std::to_string(ri) + " / scene " + std::to_string(si) +
                                    (self ? " / self" : "") + " / trial " + std::to_string(trial);
          EXPECT_EQ(x.collision_free, y.collision_free) << where;
          EXPECT_EQ(x.first_colliding_segment, y.first_colliding_segment) << where;
          EXPECT_TRUE(sameBits(x.first_colliding_fraction, y.first_colliding_fraction)) << where;
          EXPECT_EQ(x.checks, y.checks) << where;
          if (clearance > 1e-5) {
            ++reused;
            if (!y.collision_free) ++colliding_between_free_rows;
          }
          // A later path of the same checker does not reuse the bounds of another trajectory.
          RowMatrix u = t;
          u(0, 0) += 1e-3;
          const PathCheckReport xu = with_clearance.checkPath(u, 0.02), yu = alone.checkPath(u, 0.02);
          EXPECT_EQ(xu.collision_free, yu.collision_free) << where;
          EXPECT_EQ(xu.first_colliding_segment, yu.first_colliding_segment) << where;
        }
      }
  EXPECT_GE(reused, 40);
  EXPECT_GE(colliding_between_free_rows, 5);
}

}  // namespace
}  // namespace legible
