// Closed-form sphere-primitive signed distances (world/sphere_pair_distance.hpp): they agree
// with FCL's GJK/libccd on separated and shallowly penetrating pairs, and are exact where
// libccd does not terminate (concentric spheres) or for deep overlaps.
#include <gtest/gtest.h>

#include <fcl/narrowphase/distance.h>

#include <random>

#include "../src/world/sphere_pair_distance.hpp"
#include "legible/world/scene.hpp"

using namespace legible;

namespace {

Pose randomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  Pose p = Pose::Identity();
  p.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  p.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return p;
}

double fclDistance(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb) {
  fcl::CollisionObject<double> oa(makeFclGeometry(a), pa.linear(), pa.translation());
  fcl::CollisionObject<double> ob(makeFclGeometry(b), pb.linear(), pb.translation());
  fcl::DistanceRequest<double> request;
  request.enable_signed_distance = true;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResult<double> result;
  fcl::distance(&oa, &ob, request, result);
  return result.min_distance;
}

}  // namespace

TEST(SpherePairDistance, MatchesFclOnSeparatedPairs) {
  std::srand(7);  // Eigen's UnitRandom draws from rand()
  std::mt19937 rng(7);
  const std::vector<Shape> shapes = {Shape::sphere(0.2), Shape::box({0.3, 0.5, 0.2}),
                                     Shape::cylinder(0.15, 0.4), Shape::capsule(0.1, 0.3)};
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Shape& other = shapes[trial % shapes.size()];
    const Pose pose = randomPose(rng, 0.5);
    const Pose sphere_pose = randomPose(rng, 1.0);
    const double r = 0.1;
    double d = 0.0;
    Eigen::Vector3d on_sphere, on_other;
    ASSERT_TRUE(detail::spherePrimitiveDistance(sphere_pose.translation(), r, other, pose, d,
                                                on_sphere, on_other));
    if (d < 0.02) continue;  // separated pairs only: FCL's distance is exact there
    // FCL's GJK (libccd) stops at a tolerance and approaches the distance from above (its
    // value is realised by a pair of points): the exact value is at most a little below it.
    const double reference = fclDistance(Shape::sphere(r), sphere_pose, other, pose);
    EXPECT_LE(d, reference + 1e-9) << trial;
    EXPECT_GT(d, reference - 1e-4) << trial;
    // The point found on the other body lies on its surface.
    double on_surface = 1.0;
    Eigen::Vector3d s, n;
    ASSERT_TRUE(detail::pointPrimitiveDistance(on_other, other, pose, on_surface, s, n));
    EXPECT_NEAR(on_surface, 0.0, 1e-9) << trial;
    // The nearest points are d apart and lie on the two surfaces.
    EXPECT_NEAR((on_sphere - on_other).norm(), d, 1e-9);
    EXPECT_NEAR((on_sphere - sphere_pose.translation()).norm(), r, 1e-9);
    ++compared;
  }
  EXPECT_GT(compared, 150);
}

TEST(SpherePairDistance, InsidePointsGiveTheDepthToTheNearestFace) {
  double d = 0.0;
  Eigen::Vector3d s, n;
  const Pose id = Pose::Identity();
  ASSERT_TRUE(detail::pointPrimitiveDistance({0.1, 0.0, 0.0}, Shape::box({1.0, 2.0, 2.0}), id, d, s, n));
  EXPECT_DOUBLE_EQ(d, -0.4);
  EXPECT_TRUE(n.isApprox(Eigen::Vector3d::UnitX()));
  ASSERT_TRUE(detail::pointPrimitiveDistance({0.0, 0.0, 0.15}, Shape::cylinder(0.5, 0.4), id, d, s, n));
  EXPECT_DOUBLE_EQ(d, -0.05);  // the cap at z = 0.2 is nearer than the wall
  ASSERT_TRUE(detail::pointPrimitiveDistance({0.0, 0.3, 0.0}, Shape::cylinder(0.5, 2.0), id, d, s, n));
  EXPECT_DOUBLE_EQ(d, -0.2);
  ASSERT_TRUE(detail::pointPrimitiveDistance({0.0, 0.0, 0.0}, Shape::capsule(0.2, 1.0), id, d, s, n));
  EXPECT_DOUBLE_EQ(d, -0.2);
}

TEST(SpherePairDistance, ConcentricAndDeepPairsAreExact) {
  double d = 0.0;
  Eigen::Vector3d a, b;
  // Concentric spheres (FCL's libccd penetration search does not return for this pair).
  ASSERT_TRUE(detail::spherePrimitiveDistance(Eigen::Vector3d::Zero(), 0.1, Shape::sphere(1.0),
                                              Pose::Identity(), d, a, b));
  EXPECT_DOUBLE_EQ(d, -1.1);
  // A sphere of radius 1000 around a small box: depth = distance to the far side.
  ASSERT_TRUE(detail::spherePrimitiveDistance(Eigen::Vector3d::Zero(), 1000.0, Shape::box({1, 1, 1}),
                                              Pose::Identity(), d, a, b));
  EXPECT_DOUBLE_EQ(d, -1000.5);
}
