// DistanceField: values against FCL signed distance (a tiny probe sphere), gradient against
// finite differences and against the direction to the closest point, sign, the extension
// outside the grid, the exact distance transform against brute force, and bad input.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>
#include <random>

#include "../src/world/distance_transform.hpp"
#include "legible/world/distance_field.hpp"

using namespace legible;

namespace {

constexpr double kProbe = 1e-4;

Pose pose(double x, double y, double z, double angle = 0.0, Eigen::Vector3d axis = Eigen::Vector3d::UnitZ()) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

/// A closed axis-aligned box mesh (12 outward triangles) of the given full size.
std::shared_ptr<Mesh> boxMesh(const Eigen::Vector3d& size) {
  auto mesh = std::make_shared<Mesh>();
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    mesh->vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  mesh->triangles = {{{0, 2, 1}}, {{1, 2, 3}}, {{4, 5, 6}}, {{5, 7, 6}}, {{0, 1, 4}}, {{1, 5, 4}},
                     {{2, 6, 3}}, {{3, 6, 7}}, {{0, 4, 2}}, {{2, 4, 6}}, {{1, 3, 5}}, {{3, 7, 5}}};
  return mesh;
}

/// A table-top style scene with every primitive type (rotated) and a mesh.
Scene mixedScene(bool with_mesh) {
  Scene s;
  s.addBox({0.8, 0.5, 0.04}, pose(0.0, 0.0, 0.0), "table");
  s.addBox({0.12, 0.08, 0.2}, pose(0.2, 0.1, 0.15, 0.5, {1, 1, 0}), "tilted_box");
  s.addSphere(0.07, pose(-0.2, -0.1, 0.12), "ball");
  s.addCylinder(0.04, 0.22, pose(-0.25, 0.15, 0.13, 0.3, {1, 0, 0}), "bottle");
  s.addCapsule(0.03, 0.2, pose(0.15, -0.15, 0.2, 1.2, {0, 1, 0}), "capsule");
  if (with_mesh) s.addMesh(boxMesh({0.1, 0.14, 0.1}), pose(-0.05, 0.1, 0.35, 0.4), "crate");
  return s;
}

struct FclDistance {
  double distance;
  Eigen::Vector3d nearest;  ///< closest point on the obstacle (world)
  double second;            ///< distance to the second-nearest object
};

/// Signed distance of point p to the scene by FCL: a tiny sphere probe against each object.
FclDistance fclDistance(const Scene& scene, const Eigen::Vector3d& p) {
  auto probe_geometry = std::make_shared<fcl::Sphered>(kProbe);
  fcl::CollisionObjectd probe(probe_geometry, Eigen::Matrix3d::Identity(), p);
  FclDistance best{std::numeric_limits<double>::infinity(), Eigen::Vector3d::Zero(),
                   std::numeric_limits<double>::infinity()};
  for (const auto& o : scene.objects()) {
    fcl::DistanceRequestd req;
    req.enable_signed_distance = true;
    req.enable_nearest_points = true;
    req.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::DistanceResultd res;
    fcl::distance(o.fcl_object.get(), &probe, req, res);
    const double d = res.min_distance + kProbe;
    if (d < best.distance) {
      best.second = best.distance;
      best.distance = d;
      best.nearest = res.nearest_points[0];
    } else if (d < best.second) {
      best.second = d;
    }
  }
  return best;
}

Eigen::Vector3d randomPoint(std::mt19937& rng, const Eigen::AlignedBox3d& box) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return box.min() + (box.max() - box.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
}

const Eigen::AlignedBox3d kBounds(Eigen::Vector3d(-0.5, -0.35, -0.1), Eigen::Vector3d(0.5, 0.35, 0.5));

}  // namespace

TEST(PrimitiveSignedDistance, MatchesFclInsideAndOutside) {
  Scene s = mixedScene(false);
  std::mt19937 rng(3);
  int inside = 0;
  for (int n = 0; n < 400; ++n) {
    const Eigen::Vector3d p = randomPoint(rng, kBounds);
    double exact = std::numeric_limits<double>::infinity();
    for (const auto& o : s.objects())
      exact = std::min(exact, primitiveSignedDistance(o.shape, o.pose.inverse() * p));
    inside += exact < 0.0;
    EXPECT_NEAR(exact, fclDistance(s, p).distance, 2e-3) << p.transpose();
  }
  EXPECT_GT(inside, 5);
  EXPECT_THROW(primitiveSignedDistance(Shape::fromMesh(boxMesh({1, 1, 1})), Eigen::Vector3d::Zero()),
               InvalidArgument);
}

TEST(DistanceField, ValuesWithinOneVoxelOfFclOnAMixedScene) {
  const Scene s = mixedScene(true);
  const double h = 0.02;
  const DistanceField field(s, kBounds, h);
  EXPECT_EQ(field.gridSize(), Eigen::Vector3i(51, 36, 31));
  std::mt19937 rng(7);
  std::vector<Eigen::Vector3d> points;
  for (int n = 0; n < 600; ++n) points.push_back(randomPoint(rng, kBounds));
  // Points well inside each primitive exercise the sign and depth.
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (const auto& o : s.objects())
    if (o.shape.type != ShapeType::Mesh)
      for (int n = 0; n < 15; ++n) points.push_back(o.pose * Eigen::Vector3d(u(rng), u(rng), u(rng) * 0.5));
  int inside = 0, outside = 0;
  for (const Eigen::Vector3d& p : points) {
    const FclDistance ref = fclDistance(s, p);
    // FCL reports no depth for meshes; skip points within the crate's box.
    if (s.object("crate").fcl_object->getAABB().contain(p)) continue;
    const double v = field.value(p);
    EXPECT_NEAR(v, ref.distance, h) << p.transpose();
    if (std::abs(ref.distance) > h) {
      EXPECT_EQ(v < 0.0, ref.distance < 0.0) << "sign at " << p.transpose();
      (ref.distance < 0 ? inside : outside)++;
    }
  }
  EXPECT_GT(inside, 40);
  EXPECT_GT(outside, 300);
}

TEST(DistanceField, BlockPruningKeepsEveryNodeExact) {
  // Every node equals the minimum over all primitives: the skipped objects never mattered.
  const Scene s = mixedScene(false);
  const DistanceField field(s, kBounds, 0.015);
  const Eigen::Vector3i n = field.gridSize();
  double worst = 0.0;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const Eigen::Vector3d p = field.bounds().min() + 0.015 * Eigen::Vector3d(i, j, k);
        double exact = std::numeric_limits<double>::infinity();
        for (const auto& o : s.objects())
          exact = std::min(exact, primitiveSignedDistance(o.shape, o.pose.inverse() * p));
        worst = std::max(worst, std::abs(field.sample(i, j, k) - exact));
      }
  EXPECT_LT(worst, 1e-6);
}

TEST(DistanceField, MeshDistanceTransformMatchesTheSameBoxWithinAVoxel) {
  // A rotated box given as a closed mesh goes through the parity fill and the two-way EDT;
  // its field must agree with the analytic box inside and outside.
  const Pose pose_box = pose(0.03, -0.02, 0.1, 0.6, {1, 2, 3});
  Scene mesh_scene;
  mesh_scene.addMesh(boxMesh({0.3, 0.2, 0.16}), pose_box, "crate");
  const double h = 0.01;
  const DistanceField field(mesh_scene, Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-0.3), Eigen::Vector3d::Constant(0.4)), h);
  const Shape box = Shape::box({0.3, 0.2, 0.16});
  std::mt19937 rng(13);
  const Eigen::AlignedBox3d near(Eigen::Vector3d::Constant(-0.25), Eigen::Vector3d::Constant(0.35));
  int inside = 0;
  for (int n = 0; n < 500; ++n) {
    const Eigen::Vector3d p = randomPoint(rng, near);
    const double exact = primitiveSignedDistance(box, pose_box.inverse() * p);
    inside += exact < -h;
    EXPECT_NEAR(field.value(p), exact, h) << p.transpose();
  }
  EXPECT_GT(inside, 10);
}

TEST(DistanceField, SignInsideEveryObjectAndPositiveFarAway) {
  const Scene s = mixedScene(true);
  const DistanceField field(s, kBounds, 0.01);
  for (const auto& o : s.objects()) EXPECT_LT(field.value(o.pose.translation()), 0.0) << o.name;
  // The crate's centre lies 0.05 m deep (half its smallest extent) within a voxel.
  EXPECT_NEAR(field.value(s.object("crate").pose.translation()), -0.05, 0.01);
  EXPECT_NEAR(field.value(Eigen::Vector3d(0.45, 0.3, 0.45)), fclDistance(s, {0.45, 0.3, 0.45}).distance, 0.01);
}

TEST(DistanceField, GradientIsTheDerivativeOfTheInterpolant) {
  const Scene s = mixedScene(true);
  const double h = 0.02;
  const DistanceField field(s, kBounds, h);
  std::mt19937 rng(11);
  const double eps = 1e-7;
  int tested = 0;
  for (int n = 0; n < 300; ++n) {
    // Include points outside the grid: the extension has a gradient too.
    Eigen::AlignedBox3d wide(kBounds.min().array() - 0.2, kBounds.max().array() + 0.2);
    const Eigen::Vector3d p = randomPoint(rng, wide);
    const Eigen::Vector3d u = (p - field.bounds().min()) / h;
    const Eigen::Vector3d frac = u - u.array().floor().matrix();
    if ((frac.array() < 1e-4).any() || (frac.array() > 1 - 1e-4).any()) continue;  // cell faces
    Eigen::Vector3d g;
    const double v = field.valueAndGradient(p, g);
    EXPECT_DOUBLE_EQ(v, field.value(p));
    Eigen::Vector3d fd;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[a] = eps;
      fd[a] = (field.value(p + dp) - field.value(p - dp)) / (2 * eps);
    }
    EXPECT_LT((g - fd).norm() / std::max(1.0, fd.norm()), 1e-5) << p.transpose();
    ++tested;
  }
  EXPECT_GT(tested, 250);
}

TEST(DistanceField, GradientPointsAwayFromTheClosestObstacle) {
  const Scene s = mixedScene(false);
  const double h = 0.01;
  const DistanceField field(s, kBounds, h);
  std::mt19937 rng(5);
  int tested = 0;
  for (int n = 0; n < 500; ++n) {
    const Eigen::Vector3d p = randomPoint(rng, kBounds);
    const FclDistance ref = fclDistance(s, p);
    // Away from the surface and from medial surfaces between two objects.
    if (ref.distance < 3 * h || ref.second < ref.distance + 4 * h) continue;
    Eigen::Vector3d g;
    field.valueAndGradient(p, g);
    const Eigen::Vector3d expected = (p - ref.nearest).normalized();
    EXPECT_GT(g.normalized().dot(expected), 0.95) << p.transpose();
    EXPECT_NEAR(g.norm(), 1.0, 0.1);
    ++tested;
  }
  EXPECT_GT(tested, 100);
}

TEST(DistanceField, OutsideTheGridAddsTheDistanceToTheBoxAndPointsOutward) {
  Scene s;
  s.addSphere(0.1, pose(0, 0, 0));
  const DistanceField field(s, Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-0.3), Eigen::Vector3d::Constant(0.3)), 0.01);
  for (double x : {0.31, 0.5, 2.0, 10.0}) {
    Eigen::Vector3d g;
    // Along an axis through the centre the extension is exact.
    EXPECT_NEAR(field.valueAndGradient({x, 0, 0}, g), x - 0.1, 1e-3);
    // x is a clamped axis: exactly the distance term's slope. y, z sit on a node, where the
    // interpolant's one-sided slope of the curved sphere field is O(h / 0.3).
    EXPECT_DOUBLE_EQ(g.x(), 1.0);
    EXPECT_LT(std::abs(g.y()) + std::abs(g.z()), 0.05);
  }
  // Off axis it is continuous and an upper bound of the true distance, with unit gradient.
  const Eigen::Vector3d corner(0.8, -0.9, 0.7);
  Eigen::Vector3d g;
  const double v = field.valueAndGradient(corner, g);
  EXPECT_GE(v, corner.norm() - 0.1 - 1e-3);
  EXPECT_NEAR(g.norm(), 1.0, 1e-2);
  EXPECT_GT(g.dot(corner.normalized()), 0.5);
  EXPECT_NEAR(field.value({0.3 + 1e-9, 0.1, 0.05}), field.value({0.3 - 1e-9, 0.1, 0.05}), 1e-6);
  EXPECT_TRUE(std::isfinite(field.value({1e12, -1e12, 3e11})));
}

TEST(DistanceField, EmptySceneIsTheFarConstant) {
  const Scene s;
  const DistanceField field(s, Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()), 0.1);
  Eigen::Vector3d g;
  EXPECT_DOUBLE_EQ(field.valueAndGradient({0.5, 0.5, 0.5}, g), DistanceField::kFarDistance);
  EXPECT_EQ(g, Eigen::Vector3d::Zero());
}

TEST(DistanceField, BoundsRoundUpToWholeVoxels) {
  const Scene s;
  const DistanceField field(s, Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.55, 0.3)), 0.1);
  EXPECT_EQ(field.gridSize(), Eigen::Vector3i(11, 7, 4));
  EXPECT_NEAR(field.bounds().max().y(), 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(field.resolution(), 0.1);
}

TEST(DistanceField, BadInputThrows) {
  const Scene s = mixedScene(false);
  const Eigen::AlignedBox3d unit(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  EXPECT_THROW(DistanceField(s, unit, 0.0), InvalidArgument);
  EXPECT_THROW(DistanceField(s, unit, -0.1), InvalidArgument);
  EXPECT_THROW(DistanceField(s, unit, std::nan("")), InvalidArgument);
  EXPECT_THROW(DistanceField(s, Eigen::AlignedBox3d(), 0.1), InvalidArgument);  // empty box
  EXPECT_THROW(DistanceField(s, Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 1)), 0.1),
               InvalidArgument);  // flat box
  EXPECT_THROW(DistanceField(s, unit, 1e-5), InvalidArgument);  // 1e15 nodes
  const DistanceField field(s, unit, 0.1);
  EXPECT_THROW(field.value({NAN, 0, 0}), InvalidArgument);
}

TEST(DistanceTransform, MatchesBruteForceOnARandomGrid) {
  const Eigen::Vector3i n(7, 5, 9);
  std::mt19937 rng(2);
  std::bernoulli_distribution feature(0.05);
  std::vector<double> grid(n.prod());
  std::vector<Eigen::Vector3i> features;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const bool f = feature(rng);
        grid[(i * n[1] + j) * n[2] + k] = f ? 0.0 : detail::kNoFeature;
        if (f) features.emplace_back(i, j, k);
      }
  ASSERT_FALSE(features.empty());
  detail::squaredDistanceTransform(grid, n);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        double best = std::numeric_limits<double>::infinity();
        for (const auto& f : features) best = std::min(best, double((f - Eigen::Vector3i(i, j, k)).squaredNorm()));
        EXPECT_DOUBLE_EQ(grid[(i * n[1] + j) * n[2] + k], best);
      }
  std::vector<double> none(n.prod(), detail::kNoFeature);
  detail::squaredDistanceTransform(none, n);
  EXPECT_TRUE(std::isinf(none[17]));
}
