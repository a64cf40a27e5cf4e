// Pointing (thesis Section 8.3): exact ray casting, the quasi-Monte Carlo ray set, the ray
// model R_G (Eq. 8.4), costs and the normalised inference (Eqs. 8.5-8.8), and the search.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/pointing/pointing_model.hpp"
#include "legible/pointing/pointing_search.hpp"
#include "legible/pointing/ray_scene.hpp"
#include "legible/pointing/ray_set.hpp"

using namespace legible;

namespace {

Pose at(double x, double y, double z, const Eigen::Quaterniond& r = Eigen::Quaterniond::Identity()) {
  Pose p = Pose::Identity();
  p.linear() = r.toRotationMatrix();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

// Inside tests of the primitives, in the object's frame (the brute-force reference).
bool inside(const Shape& s, const Eigen::Vector3d& p) {
  switch (s.type) {
    case ShapeType::Box: return (p.cwiseAbs().array() <= 0.5 * s.size.array()).all();
    case ShapeType::Sphere: return p.norm() <= s.radius;
    case ShapeType::Cylinder: return p.head<2>().norm() <= s.radius && std::abs(p.z()) <= 0.5 * s.length;
    case ShapeType::Capsule: {
      const double z = std::max(-0.5 * s.length, std::min(0.5 * s.length, p.z()));
      return (p - Eigen::Vector3d(0, 0, z)).norm() <= s.radius;
    }
    default: return false;
  }
}

std::shared_ptr<Mesh> boxMesh(const Eigen::Vector3d& size) {
  auto m = std::make_shared<Mesh>();
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    m->vertices.emplace_back((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z());
  m->triangles = {{{0, 1, 3}}, {{0, 3, 2}}, {{4, 6, 7}}, {{4, 7, 5}}, {{0, 4, 5}}, {{0, 5, 1}},
                  {{2, 3, 7}}, {{2, 7, 6}}, {{0, 2, 6}}, {{0, 6, 4}}, {{1, 5, 7}}, {{1, 7, 3}}};
  return m;
}

// The 2-D example of Figs. 8.14-8.16: a point pointer in the plane z = 0, two spheres.
struct Example2D {
  RobotModelPtr robot = robots::pointRobot(2, 0.05, 1.0);
  std::shared_ptr<Scene> scene = std::make_shared<Scene>();
  Example2D() {
    scene->addSphere(0.08, at(0.5, 0.3, 0), "goal");
    scene->addSphere(0.08, at(0.5, 0.0, 0), "other");
  }
  PointingModel model(const Vector& start, double lambda = 1.0) const {
    PointingOptions o;
    o.aim = PointerAim::AtGoal;
    o.lambda = lambda;
    o.rays.half_angle = 0.8;
    o.rays.weight.concentration = 4.0;
    return PointingModel(robot, scene, {"goal", "other"}, start, o);
  }
};

}  // namespace

TEST(RayScene, PrimitiveHitsMatchMarchingAlongTheRay) {
  Scene scene;
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  scene.addBox({0.4, 0.2, 0.3}, at(0, 0, 0, r), "box");
  scene.addSphere(0.25, at(0, 0, 0), "sphere");
  scene.addCylinder(0.15, 0.5, at(0, 0, 0, r), "cylinder");
  scene.addCapsule(0.1, 0.3, at(0, 0, 0, r), "capsule");
  const RayScene rays(scene);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  int hits = 0, grazes = 0;
  for (int obj = 0; obj < rays.size(); ++obj) {
    const SceneObject& so = scene.objects()[obj];
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d o = 0.8 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      // Aim near the object so that about half the rays hit.
      const Eigen::Vector3d aim = 0.2 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      const Eigen::Vector3d d = (aim - o).normalized();
      const double t = rays.intersect(obj, o, d);
      double march = std::numeric_limits<double>::infinity();
      for (double s = 0.0; s < 2.0; s += 1e-4)
        if (inside(so.shape, so.pose.inverse() * (o + s * d))) {
          march = s;
          break;
        }
      if (std::isinf(march)) {
        // Only a grazing ray (touching between two samples) may hit while the march misses.
        if (!std::isinf(t)) ++grazes;
        continue;
      }
      ++hits;
      EXPECT_NEAR(t, march, 2e-4) << so.name << " trial " << trial;
    }
  }
  EXPECT_GT(hits, 200);
  EXPECT_LE(grazes, 2);
}

TEST(RayScene, MeshBoxHitsLikeTheBoxPrimitiveAndFirstHitIsTheNearest) {
  Scene scene;
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 1, 1).normalized()));
  scene.addBox({0.3, 0.5, 0.2}, at(0.2, 0, 0, r), "box");
  scene.addMesh(boxMesh({0.3, 0.5, 0.2}), at(0.2, 0, 0, r), "mesh");
  const RayScene rays(scene);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d o = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::Vector3d d = (Eigen::Vector3d(0.2, 0, 0) + 0.2 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) - o).normalized();
    const double tb = rays.intersect(0, o, d), tm = rays.intersect(1, o, d);
    if (std::isinf(tb)) {
      EXPECT_TRUE(std::isinf(tm));
    } else {
      EXPECT_NEAR(tb, tm, 1e-9);
    }
  }
  // Two spheres on a line: the nearer one is the first hit; from inside a sphere, its exit.
  Scene line;
  line.addSphere(0.1, at(1, 0, 0), "near");
  line.addSphere(0.1, at(2, 0, 0), "far");
  const RayScene lr(line);
  const RayHit h = lr.firstHit(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX());
  EXPECT_EQ(lr.name(h.object), "near");
  EXPECT_NEAR(h.distance, 0.9, 1e-12);
  EXPECT_NEAR(lr.intersect(0, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::UnitX()), 0.1, 1e-12);
  EXPECT_EQ(lr.firstHit(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitX()).object, -1);
  EXPECT_THROW(lr.index("nope"), InvalidArgument);
}

TEST(RayScene, BundleCastingAgreesWithSingleRays) {
  // firstHits culls objects outside the cone and rays missing bounding spheres: it must give
  // the same first hit as firstHit for every ray, also from inside an object.
  Scene scene;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 12; ++k) {
    const Eigen::Quaterniond r(Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized()));
    const Pose p = at(u(rng), u(rng), u(rng), r);
    switch (k % 5) {
      case 0: scene.addBox({0.1 + 0.1 * std::abs(u(rng)), 0.2, 0.1}, p); break;
      case 1: scene.addSphere(0.1, p); break;
      case 2: scene.addCylinder(0.05, 0.3, p); break;
      case 3: scene.addCapsule(0.05, 0.2, p); break;
      default: scene.addMesh(boxMesh({0.2, 0.1, 0.15}), p); break;
    }
  }
  const RayScene rays(scene);
  RaySetOptions ro;
  ro.n_rays = 300;
  ro.half_angle = 0.6;
  const RaySet set = makeRaySet(ro);
  std::vector<RayHit> hits;
  int n_hits = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d origin = trial == 0 ? scene.objects()[1].pose.translation() : Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Matrix3Xd dirs = frameAround(axis) * set.directions;
    rays.firstHits(origin, dirs, axis, std::cos(0.6), hits);
    for (Eigen::Index i = 0; i < dirs.cols(); ++i) {
      const RayHit h = rays.firstHit(origin, dirs.col(i));
      ASSERT_EQ(h.object, hits[i].object) << "trial " << trial << " ray " << i;
      if (h.object >= 0) {
        EXPECT_DOUBLE_EQ(h.distance, hits[i].distance);
        ++n_hits;
      }
    }
  }
  EXPECT_GT(n_hits, 500);
}

TEST(RaySet, FibonacciConeIsDeterministicEqualAreaAndWeightedByCosine) {
  RaySetOptions o;
  o.n_rays = 500;
  o.half_angle = 0.6;
  const RaySet a = makeRaySet(o), b = makeRaySet(o);
  EXPECT_EQ(a.directions, b.directions);
  o.seed = 1;
  const RaySet c = makeRaySet(o);
  EXPECT_GT((a.directions - c.directions).norm(), 1e-3);
  EXPECT_EQ(a.directions.cols(), 500);
  EXPECT_NEAR(a.weights.sum(), 1.0, 1e-12);
  const double cmin = std::cos(0.6);
  double mean_cos = 0.0;
  for (int i = 0; i < 500; ++i) {
    EXPECT_NEAR(a.directions.col(i).norm(), 1.0, 1e-12);
    EXPECT_GE(a.directions(2, i), cmin - 1e-12);
    mean_cos += a.directions(2, i) / 500;
    if (i > 0) {
      EXPECT_LE(a.weights(i), a.weights(i - 1) + 1e-15);  // cos decreases with i
    }
  }
  EXPECT_NEAR(mean_cos, 0.5 * (1 + cmin), 1e-9);  // uniform over the cap's area
  // The azimuths are spread: the mean direction is (almost) the axis.
  EXPECT_LT(a.directions.topRows<2>().rowwise().mean().norm(), 0.01);
  RaySetOptions v = o;
  v.weight = {RayWeightKind::VonMisesFisher, 20.0};
  const RaySet vm = makeRaySet(v);
  EXPECT_GT(vm.weights(0), vm.weights(499));
  EXPECT_EQ(rayWeightKindFromName("vmf"), RayWeightKind::VonMisesFisher);
  EXPECT_THROW(rayWeightKindFromName("gauss"), InvalidArgument);
  o.n_rays = 0;
  EXPECT_THROW(makeRaySet(o), InvalidArgument);
  o.n_rays = 10;
  o.half_angle = 0.0;
  EXPECT_THROW(makeRaySet(o), InvalidArgument);
  o.half_angle = 0.5;
  o.weight.concentration = -1;
  EXPECT_THROW(makeRaySet(o), InvalidArgument);
}

TEST(PointingModel, RayValueOfAnUnblockedSphereIsItsSolidAngleFraction) {
  // Uniform weights (k = 0): R_G is the fraction of the cone's solid angle the sphere covers.
  auto robot = robots::pointRobot(3, 0.01, 5.0);
  auto scene = std::make_shared<Scene>();
  scene->addSphere(0.2, at(1, 0, 0), "goal");
  PointingOptions o;
  o.aim = PointerAim::AtGoal;
  o.rays.n_rays = 4000;
  o.rays.weight.concentration = 0.0;
  const PointingModel model(robot, scene, {"goal"}, Vector::Zero(3), o);
  KinematicsData data(*robot);
  const PointingEvaluation e = model.evaluate(data, Vector::Zero(3), 0);
  const double alpha = std::asin(0.2 / 1.0);
  EXPECT_NEAR(e.ray_value(0), (1 - std::cos(alpha)) / (1 - std::cos(0.5)), 2e-3);
  EXPECT_NEAR(e.log_probability(0), 0.0, 1e-12);  // one candidate: P = 1
}

TEST(PointingModel, OtherObjectsAndCandidatesBlockRays) {
  auto robot = robots::pointRobot(3, 0.01, 5.0);
  auto scene = std::make_shared<Scene>();
  scene->addSphere(0.2, at(2, 0, 0), "goal");
  scene->addSphere(0.2, at(1, 0, 0), "other");
  scene->addBox({0.05, 2, 2}, at(-1, 0, 0), "wall");
  PointingOptions o;
  o.aim = PointerAim::AtGoal;
  const PointingModel model(robot, scene, {"goal", "other"}, Vector::Zero(3), o);
  KinematicsData data(*robot);
  // The other candidate sits on the line of sight and covers the goal completely.
  const PointingEvaluation e = model.evaluate(data, Vector::Zero(3), 0);
  EXPECT_EQ(e.ray_value(0), 0.0);
  EXPECT_GT(e.ray_value(1), 0.1);
  EXPECT_GT(e.log_probability(1), e.log_probability(0));
  // From behind the wall nothing is hit.
  PointerFrame p;
  p.origin = Eigen::Vector3d(-2, 0, 0);
  p.frame = frameAround(Eigen::Vector3d::UnitX());
  EXPECT_EQ(model.rayValues(p).sum(), 0.0);
  // Cost terms of Eq. 8.5: C = 1 - R + lambda/M ||S - P||^2.
  const Vector q = Eigen::Vector3d(0, 0.5, 0.2);
  const PointingEvaluation f = model.evaluate(data, q, 0);
  EXPECT_NEAR(model.normalizer(), 3 * 25.0, 1e-12);
  EXPECT_NEAR(f.proximity, q.squaredNorm() / 75.0, 1e-12);
  EXPECT_NEAR(f.cost(0), 1 - f.ray_value(0) + f.proximity, 1e-12);
}

TEST(PointingModel, LegibilityDoesNotDependOnTheStart) {
  // Section 8.3.2: the proximity term is common to every candidate and cancels in Eq. 8.8.
  const Example2D ex;
  const PointingModel near_start = ex.model(Eigen::Vector2d(0.9, 0.6));
  const PointingModel far_start = ex.model(Eigen::Vector2d(-0.9, -0.8));
  KinematicsData data(*ex.robot);
  double max_cost_gap = 0.0;
  for (double x = -1.0; x <= 1.0; x += 0.25)
    for (double y = -1.0; y <= 1.0; y += 0.25) {
      const Vector q = Eigen::Vector2d(x, y);
      const auto a = near_start.evaluate(data, q, 0), b = far_start.evaluate(data, q, 0);
      EXPECT_NEAR(a.log_probability(0), b.log_probability(0), 1e-12);
      max_cost_gap = std::max(max_cost_gap, std::abs(a.cost(0) - b.cost(0)));
    }
  EXPECT_GT(max_cost_gap, 0.1);  // while C_G itself does depend on S
}

TEST(PointingSearch, FindsTheGridOptimumOfThe2DExample) {
  const Example2D ex;
  const Vector start = Eigen::Vector2d(-0.6, -0.6);
  const PointingModel model = ex.model(start, 2.0);
  KinematicsData data(*ex.robot);
  CollisionChecker checker(ex.robot, ex.scene);
  double grid_cost = 1e9, grid_legibility = -1e9;
  for (double x = -1.0; x <= 1.0 + 1e-9; x += 0.025)
    for (double y = -1.0; y <= 1.0 + 1e-9; y += 0.025) {
      const Vector q = Eigen::Vector2d(x, y);
      if (checker.inCollision(q)) continue;
      const auto e = model.evaluate(data, q, 0);
      grid_cost = std::min(grid_cost, e.cost(0));
      grid_legibility = std::max(grid_legibility, std::exp(e.log_probability(0)));
    }
  PointingSearchOptions o;
  const PointingResult pred = optimizePointing(model, 0, PointingObjective::Predictable, o);
  const PointingResult leg_alone = optimizePointing(model, 0, PointingObjective::Legible, o);
  EXPECT_GE(leg_alone.objective, grid_legibility - 1e-9);
  o.initial = {pred.q};  // seeded with the predictable pointer, as in the Python API
  const PointingResult leg = optimizePointing(model, 0, PointingObjective::Legible, o);
  ASSERT_TRUE(pred.success) << pred.message;
  ASSERT_TRUE(leg.success) << leg.message;
  EXPECT_FALSE(checker.inCollision(pred.q));
  EXPECT_FALSE(checker.inCollision(leg.q));
  EXPECT_LE(pred.objective, grid_cost + 1e-9);
  EXPECT_GE(leg.objective, grid_legibility - 1e-9);
  // Legibility spends cost (distance from S, Eq. 8.5) for clarity.
  EXPECT_GE(leg.objective, std::exp(pred.evaluation.log_probability(0)));
  EXPECT_GE(leg.objective, leg_alone.objective - 1e-12);
  EXPECT_LE(pred.evaluation.cost(0), leg.evaluation.cost(0) + 1e-12);
  // Deterministic for a seed.
  const PointingResult again = optimizePointing(model, 0, PointingObjective::Legible, o);
  EXPECT_EQ(again.q, leg.q);
}

TEST(PointingSearch, ReportsInfeasibleAndHiddenGoalsInItsStatus) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  {
    // The goal sits inside a box: every ray hits the box first.
    auto scene = std::make_shared<Scene>();
    scene->addSphere(0.05, at(0.5, 0, 0), "goal");
    scene->addBox({0.3, 0.3, 0.3}, at(0.5, 0, 0), "crate");
    PointingOptions o;
    o.aim = PointerAim::AtGoal;
    const PointingModel model(robot, scene, {"goal"}, Eigen::Vector2d(-0.5, 0), o);
    const PointingResult r = optimizePointing(model, 0, PointingObjective::Legible);
    EXPECT_EQ(r.status, PointingStatus::GoalNotHit);
    EXPECT_FALSE(r.success);
  }
  {
    // The whole joint box is inside an obstacle.
    auto scene = std::make_shared<Scene>();
    scene->addSphere(0.05, at(3, 0, 0), "goal");
    scene->addBox({3, 3, 3}, at(0, 0, 0), "block");
    PointingOptions o;
    o.aim = PointerAim::AtGoal;
    const PointingModel model(robot, scene, {"goal"}, Eigen::Vector2d(0, 0), o);
    const PointingResult r = optimizePointing(model, 0, PointingObjective::Predictable);
    EXPECT_EQ(r.status, PointingStatus::NoFeasibleStart);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.feasible_starts, 0);
  }
}

TEST(PointingModel, RejectsBadInputNamingTheArgument) {
  const Example2D ex;
  PointingOptions o;
  auto expectThrow = [&](auto&& f, const std::string& word) {
    try {
      f();
      ADD_FAILURE() << "no throw, expected " << word;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  const Vector s = Eigen::Vector2d(0, 0);
  expectThrow([&] { PointingModel(ex.robot, ex.scene, {"nope"}, s, o); }, "candidates[0]");
  expectThrow([&] { PointingModel(ex.robot, ex.scene, {"goal", "goal"}, s, o); }, "twice");
  expectThrow([&] { PointingModel(ex.robot, ex.scene, {}, s, o); }, "candidates");
  expectThrow([&] { PointingModel(ex.robot, ex.scene, {"goal"}, Eigen::Vector2d(9, 0), o); }, "start");
  expectThrow([&] { PointingModel(ex.robot, nullptr, {"goal"}, s, o); }, "scene");
  PointingOptions bad = o;
  bad.axis.setZero();
  expectThrow([&] { PointingModel(ex.robot, ex.scene, {"goal"}, s, bad); }, "axis");
  bad = o;
  bad.lambda = -1;
  expectThrow([&] { PointingModel(ex.robot, ex.scene, {"goal"}, s, bad); }, "lambda");
  bad = o;
  bad.link = "nope";
  EXPECT_THROW(PointingModel(ex.robot, ex.scene, {"goal"}, s, bad), ModelError);
  const PointingModel model = ex.model(s);
  KinematicsData data(*ex.robot);
  expectThrow([&] { model.evaluate(data, s, 2); }, "goal");
  PointingSearchOptions so;
  so.min_step = 0.0;
  expectThrow([&] { optimizePointing(model, 0, PointingObjective::Legible, so); }, "min_step");
  expectThrow([&] { pointerAimFromName("up"); }, "aim");
  expectThrow([&] { pointingObjectiveFromName("fast"); }, "objective");
}
