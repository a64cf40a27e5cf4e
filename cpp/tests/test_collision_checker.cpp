// CollisionChecker: agreement with direct FCL calls (every pair, no pre-tests) and with the
// distance field's sign at the body spheres on random WAM configurations in clutter, both
// broadphase modes, self-collision, segment and path checks, scene edits, bad input.
#include <gtest/gtest.h>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>
#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/world/distance_field.hpp"
#include "legible/world/world_scenes.hpp"

using namespace legible;

namespace {

Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

Vector randomConfiguration(const RobotModel& robot, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vector q(robot.dof());
  const Vector lo = robot.lowerLimits(), hi = robot.upperLimits();
  for (int i = 0; i < robot.dof(); ++i) q[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
  return q;
}

/// Reference: FK, then fcl::collide / fcl::distance on every pair, no AABB pre-tests.
struct DirectFcl {
  explicit DirectFcl(const RobotModel& r, const Scene& s) : robot(r), scene(s), kin(r) {
    for (const auto& g : robot.collisionGeometry())
      objects.push_back(std::make_unique<fcl::CollisionObjectd>(makeFclGeometry(g.shape)));
  }
  void pose(const Vector& q) {
    forwardKinematics(robot, kin, q);
    const auto& geometry = robot.collisionGeometry();
    for (std::size_t i = 0; i < geometry.size(); ++i) {
      const Pose w = kin.link_poses[geometry[i].link] * geometry[i].origin;
      objects[i]->setTransform(w.linear(), w.translation());
      objects[i]->computeAABB();
    }
  }
  bool selfPair(std::size_t a, std::size_t b) const {
    const int la = robot.collisionGeometry()[a].link, lb = robot.collisionGeometry()[b].link;
    return la != lb && !robot.selfCollisionDisabled(la, lb);
  }
  bool sceneCollision(const Vector& q) {
    pose(q);
    for (const auto& r : objects)
      for (const auto& o : scene.objects()) {
        fcl::CollisionRequestd req;
        fcl::CollisionResultd res;
        if (fcl::collide(r.get(), o.fcl_object.get(), req, res)) return true;
      }
    return false;
  }
  bool selfCollision(const Vector& q) {
    pose(q);
    for (std::size_t a = 0; a < objects.size(); ++a)
      for (std::size_t b = a + 1; b < objects.size(); ++b) {
        if (!selfPair(a, b)) continue;
        fcl::CollisionRequestd req;
        fcl::CollisionResultd res;
        if (fcl::collide(objects[a].get(), objects[b].get(), req, res)) return true;
      }
    return false;
  }
  double distance(const Vector& q) {
    pose(q);
    fcl::DistanceRequestd req;
    req.enable_signed_distance = true;
    req.gjk_solver_type = fcl::GST_LIBCCD;
    double best = std::numeric_limits<double>::infinity();
    auto measure = [&](const fcl::CollisionObjectd* a, const fcl::CollisionObjectd* b) {
      fcl::DistanceResultd res;
      fcl::distance(a, b, req, res);
      best = std::min(best, res.min_distance);
    };
    for (const auto& r : objects)
      for (const auto& o : scene.objects()) measure(r.get(), o.fcl_object.get());
    for (std::size_t a = 0; a < objects.size(); ++a)
      for (std::size_t b = a + 1; b < objects.size(); ++b)
        if (selfPair(a, b)) measure(objects[a].get(), objects[b].get());
    return best;
  }
  const RobotModel& robot;
  const Scene& scene;
  KinematicsData kin;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
};

/// The arm stretched out nearly horizontally (joint 2 at 1.3 rad) and swung about joint 1.
Vector stretched(double yaw) {
  Vector q = Vector::Zero(7);
  q[0] = yaw;
  q[1] = 1.3;
  return q;
}

}  // namespace

TEST(CollisionChecker, AgreesWithDirectFclOnRandomWamConfigurationsInClutter) {
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>(tableClutterScene(19, 42));
  ASSERT_EQ(scene->size(), 20u);
  CollisionChecker loop(robot, scene);
  CollisionChecker tree(robot, scene, {Broadphase::Manager, true});
  DirectFcl direct(*robot, *scene);
  std::mt19937 rng(1);
  int scene_hits = 0, self_hits = 0, free = 0;
  for (int n = 0; n < 200; ++n) {
    const Vector q = randomConfiguration(*robot, rng);
    const bool scene_hit = direct.sceneCollision(q), self_hit = direct.selfCollision(q);
    const bool expected = scene_hit || self_hit;
    scene_hits += scene_hit;
    self_hits += self_hit;
    free += !expected;
    EXPECT_EQ(loop.inCollision(q), expected) << q.transpose();
    EXPECT_EQ(tree.inCollision(q), expected) << q.transpose();
    const DistanceReport report = loop.distance(q);
    // Sphere pairs are measured in closed form, the direct FCL reference uses GJK/EPA, which
    // stops at a tolerance of about 1e-6 m (test_sphere_pair_distance checks the closed form).
    EXPECT_NEAR(report.distance, direct.distance(q), 2e-6) << q.transpose();
    if (std::abs(report.distance) > 1e-6) {
      EXPECT_EQ(report.distance < 0.0, expected) << q.transpose();
    }
    EXPECT_FALSE(report.link.empty());
    EXPECT_FALSE(report.other.empty());
    // The reported points are on the pair and as far apart as the distance says.
    if (report.distance > 1e-6) {
      EXPECT_NEAR((report.point_on_link - report.point_on_other).norm(), report.distance, 1e-6);
    }
  }
  EXPECT_GT(scene_hits, 10);
  EXPECT_GT(self_hits, 3);
  EXPECT_GT(free, 20);
  EXPECT_EQ(loop.numChecks(), 400);
  loop.resetCounters();
  EXPECT_EQ(loop.numChecks(), 0);
}

TEST(CollisionChecker, AgreesWithTheDistanceFieldSignAtTheBodySpheres) {
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>(tableClutterScene(19, 7));
  const double h = 0.02;
  const DistanceField field(*scene, Eigen::AlignedBox3d(Eigen::Vector3d(-1.2, -1.2, -1.0), Eigen::Vector3d(1.2, 1.2, 1.2)), h);
  CollisionChecker checker(robot, scene, {Broadphase::AabbLoop, false});
  KinematicsData kin(*robot);
  std::mt19937 rng(9);
  int clear = 0, deep = 0;
  for (int n = 0; n < 800; ++n) {
    const Vector q = randomConfiguration(*robot, rng);
    forwardKinematics(*robot, kin, q);
    double min_clearance = std::numeric_limits<double>::infinity();
    double min_centre = std::numeric_limits<double>::infinity();
    for (const auto& s : robot->bodySpheres()) {
      const double d = field.value(kin.link_poses[s.link] * s.center);
      min_clearance = std::min(min_clearance, d - s.radius);
      min_centre = std::min(min_centre, d);
    }
    // Sphere centres lie inside the link geometry; the spheres cover it.
    if (min_centre < -h) {
      EXPECT_TRUE(checker.inCollision(q)) << q.transpose();
      ++deep;
    } else if (min_clearance > h) {
      EXPECT_FALSE(checker.inCollision(q)) << q.transpose();
      ++clear;
    }
  }
  EXPECT_GT(clear, 80);
  EXPECT_GT(deep, 5);
}

TEST(CollisionChecker, SelfCollisionForAFoldedArmNotAtZero) {
  auto robot = robots::wam7();
  auto empty = std::make_shared<Scene>();
  CollisionChecker checker(robot, empty);
  EXPECT_GT(checker.numSelfPairs(), 10);
  EXPECT_FALSE(checker.inCollision(Vector::Zero(7)));
  const DistanceReport zero = checker.distance(Vector::Zero(7));
  EXPECT_GT(zero.distance, 0.0);
  EXPECT_TRUE(zero.self);
  // Elbow folded to its limit with the wrist bent back: the hand meets the upper arm.
  Vector folded = Vector::Zero(7);
  folded[3] = 3.1;
  folded[5] = 1.5;
  EXPECT_TRUE(checker.inCollision(folded));
  const DistanceReport report = checker.distance(folded);
  EXPECT_LT(report.distance, 0.0);
  EXPECT_TRUE(report.self);
  // Without self-collision the same configuration is free (the scene is empty).
  CollisionChecker scene_only(robot, empty, {Broadphase::AabbLoop, false});
  EXPECT_FALSE(scene_only.inCollision(folded));
  EXPECT_TRUE(std::isinf(scene_only.distance(folded).distance));
}

TEST(CollisionChecker, SegmentCollisionInTheMiddleWithFreeEndpoints) {
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>();
  // A block at the elbow of the arm swung to yaw 0, midway between the endpoints.
  KinematicsData kin(*robot);
  forwardKinematics(*robot, kin, stretched(0.0));
  const Eigen::Vector3d elbow = kin.link_poses[robot->linkIndex("wam_link4")].translation();
  Pose block = Pose::Identity();
  block.translation() = elbow;
  scene->addBox({0.1, 0.1, 0.1}, block, "block");
  CollisionChecker checker(robot, scene);
  const Vector q0 = stretched(-1.0), q1 = stretched(1.0);
  ASSERT_FALSE(checker.inCollision(q0));
  ASSERT_FALSE(checker.inCollision(q1));
  const PathCheckReport report = checker.checkSegment(q0, q1, 0.01);
  EXPECT_FALSE(report.collision_free);
  EXPECT_EQ(report.first_colliding_segment, 0);
  EXPECT_GT(report.first_colliding_fraction, 0.3);
  EXPECT_LT(report.first_colliding_fraction, 0.5);
  EXPECT_EQ(report.checks, std::lround(report.first_colliding_fraction * 200) + 1);
  // Too coarse a resolution only sees the endpoints.
  const PathCheckReport coarse = checker.checkSegment(q0, q1, 5.0);
  EXPECT_TRUE(coarse.collision_free);
  EXPECT_EQ(coarse.checks, 2);
  // A path whose second segment crosses the block.
  RowMatrix path(3, 7);
  path.row(0) = stretched(-2.0).transpose();
  path.row(1) = q0.transpose();
  path.row(2) = q1.transpose();
  const PathCheckReport on_path = checker.checkPath(path, 0.01);
  EXPECT_FALSE(on_path.collision_free);
  EXPECT_EQ(on_path.first_colliding_segment, 1);
  EXPECT_NEAR(on_path.first_colliding_fraction, report.first_colliding_fraction, 1e-12);
  // Moving the block out of the way is seen without rebuilding the checker.
  scene->setPose("block", at(0.0, 0.0, -2.0));
  EXPECT_TRUE(checker.checkSegment(q0, q1, 0.01).collision_free);
  const PathCheckReport free_path = checker.checkPath(path, 0.01);
  EXPECT_TRUE(free_path.collision_free);
  EXPECT_EQ(free_path.checks, 301);  // 100 + 200 steps, the shared waypoint once
  scene->remove("block");
  EXPECT_TRUE(std::isfinite(checker.distance(q0).distance));  // self pairs remain
}

TEST(CollisionChecker, BatchMatchesSingleChecks) {
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>(tableClutterScene(9, 3));
  CollisionChecker checker(robot, scene);
  std::mt19937 rng(4);
  RowMatrix batch(50, 7);
  for (int i = 0; i < 50; ++i) batch.row(i) = randomConfiguration(*robot, rng).transpose();
  const std::vector<bool> flags = checker.inCollisionBatch(batch);
  ASSERT_EQ(flags.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(flags[i], checker.inCollision(batch.row(i).transpose()));
  EXPECT_EQ(checker.numChecks(), 100);
  // A copy has its own workspace and counter and gives the same answers.
  CollisionChecker copy = checker;
  EXPECT_EQ(copy.numChecks(), 0);
  EXPECT_EQ(copy.inCollisionBatch(batch), flags);
  EXPECT_EQ(checker.numChecks(), 100);
}

TEST(CollisionChecker, PointRobotDistancesAreExact) {
  auto robot = robots::pointRobot(3, 0.05);
  auto scene = std::make_shared<Scene>();
  CollisionChecker checker(robot, scene);
  EXPECT_TRUE(std::isinf(checker.distance(Vector::Zero(3)).distance));  // nothing to measure
  EXPECT_FALSE(checker.inCollision(Vector::Zero(3)));
  scene->addBox({0.2, 0.2, 0.2}, at(0, 0, 0), "cube");
  const DistanceReport far = checker.distance(Eigen::Vector3d(0.3, 0, 0));
  EXPECT_NEAR(far.distance, 0.15, 1e-6);
  EXPECT_EQ(far.other, "cube");
  EXPECT_FALSE(far.self);
  EXPECT_NEAR(far.point_on_other.x(), 0.1, 1e-6);
  EXPECT_NEAR(checker.distance(Eigen::Vector3d(0.14, 0, 0)).distance, -0.01, 1e-4);
  EXPECT_TRUE(checker.inCollision(Eigen::Vector3d(0.14, 0, 0)));
  EXPECT_FALSE(checker.inCollision(Eigen::Vector3d(0.16, 0, 0)));
}

TEST(CollisionChecker, MeshObstaclesCollideLikeTheirPrimitive) {
  auto robot = robots::pointRobot(3, 0.05);
  auto mesh = std::make_shared<Mesh>();
  for (int i = 0; i < 8; ++i) mesh->vertices.emplace_back((i & 1) ? 0.1 : -0.1, (i & 2) ? 0.1 : -0.1, (i & 4) ? 0.1 : -0.1);
  mesh->triangles = {{{0, 2, 1}}, {{1, 2, 3}}, {{4, 5, 6}}, {{5, 7, 6}}, {{0, 1, 4}}, {{1, 5, 4}},
                     {{2, 6, 3}}, {{3, 6, 7}}, {{0, 4, 2}}, {{2, 4, 6}}, {{1, 3, 5}}, {{3, 7, 5}}};
  auto mesh_scene = std::make_shared<Scene>();
  mesh_scene->addMesh(mesh, at(0, 0, 0), "crate");
  auto box_scene = std::make_shared<Scene>();
  box_scene->addBox({0.2, 0.2, 0.2}, at(0, 0, 0), "crate");
  CollisionChecker with_mesh(robot, mesh_scene), with_box(robot, box_scene);
  CollisionChecker tree(robot, mesh_scene, {Broadphase::Manager, true});
  EXPECT_TRUE(tree.inCollision(Eigen::Vector3d::Zero()));  // inside, no triangle touched
  EXPECT_TRUE(with_mesh.inCollision(Eigen::Vector3d::Zero()));
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int n = 0; n < 200; ++n) {
    const Vector q = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double d = with_box.distance(q).distance;
    if (std::abs(d) < 1e-3) continue;
    EXPECT_EQ(with_mesh.inCollision(q), d < 0) << q.transpose();
    const double dm = with_mesh.distance(q).distance;
    if (d > 0) {
      EXPECT_NEAR(dm, d, 1e-4);  // FCL's triangle distances carry a GJK tolerance
    } else {
      EXPECT_LT(dm, 0.0);  // also when the sphere is wholly inside, touching no triangle
    }
  }
}

TEST(CollisionChecker, BadInputThrowsInvalidArgument) {
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>(tableClutterScene(3, 1));
  EXPECT_THROW(CollisionChecker(nullptr, scene), InvalidArgument);
  EXPECT_THROW(CollisionChecker(robot, nullptr), InvalidArgument);
  CollisionChecker checker(robot, scene);
  try {
    checker.inCollision(Vector::Zero(6));
    FAIL() << "wrong length accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("7 entries"), std::string::npos);
  }
  Vector nan_q = Vector::Zero(7);
  nan_q[2] = std::nan("");
  EXPECT_THROW(checker.inCollision(nan_q), InvalidArgument);
  EXPECT_THROW(checker.distance(nan_q), InvalidArgument);
  EXPECT_THROW(checker.checkSegment(Vector::Zero(7), Vector::Zero(7), 0.0), InvalidArgument);
  EXPECT_THROW(checker.checkSegment(Vector::Zero(7), Vector::Zero(7), -1.0), InvalidArgument);
  EXPECT_THROW(checker.checkSegment(Vector::Zero(7), nan_q, 0.1), InvalidArgument);
  EXPECT_THROW(checker.checkSegment(Vector::Zero(7), Vector::Zero(3), 0.1), InvalidArgument);
  EXPECT_THROW(checker.checkPath(RowMatrix::Zero(0, 7), 0.1), InvalidArgument);
  EXPECT_THROW(checker.checkPath(RowMatrix::Zero(4, 6), 0.1), InvalidArgument);
  EXPECT_THROW(checker.checkPath(RowMatrix::Zero(4, 7), std::nan("")), InvalidArgument);
  EXPECT_THROW(checker.inCollisionBatch(RowMatrix::Zero(4, 3)), InvalidArgument);
  RowMatrix bad = RowMatrix::Zero(2, 7);
  bad(1, 1) = INFINITY;
  EXPECT_THROW(checker.inCollisionBatch(bad), InvalidArgument);
  EXPECT_EQ(checker.numChecks(), 0);
  EXPECT_THROW(tableClutterScene(-1, 0), InvalidArgument);
}
