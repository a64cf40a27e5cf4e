// ObstacleCost (Eqs. 4.1-4.3): finite-difference gradient on the planar arm and the WAM, the
// workspace cost of Eq. 4.1, arc-length weighting and re-timing invariance of Eq. 4.2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/chomp/obstacle_cost.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "test_util.hpp"

namespace legible {
namespace {

using test::at;

std::shared_ptr<const DistanceField> field(const Scene& scene, double resolution = 0.01) {
  Eigen::AlignedBox3d box = scene.bounds();
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.3);
  return std::make_shared<const DistanceField>(scene, Eigen::AlignedBox3d(box.min() - pad, box.max() + pad),
                                               resolution);
}

double fdRelativeError(ObstacleCost& cost, const Trajectory& xi, double h = 1e-6) {
  Trajectory g;
  cost.valueAndGradient(xi, g);
  const Trajectory fd = test::centralDifferences(xi, [&](const Trajectory& x) { return cost.value(x); }, h);
  EXPECT_GT(g.norm(), 0.0);
  return (g - fd).norm() / g.norm();
}

Trajectory wiggle(const Trajectory& base, double amplitude, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-amplitude, amplitude);
  Trajectory xi = base;
  for (int i = 1; i + 1 < xi.rows(); ++i)
    for (int j = 0; j < xi.cols(); ++j) xi(i, j) += uni(gen);
  return xi;
}

TEST(ObstacleCost, GradientMatchesFiniteDifferencesPlanarArm) {
  auto robot = robots::planarArm({0.5, 0.4, 0.3});
  Scene scene;
  scene.addBox(Eigen::Vector3d(0.2, 0.3, 0.4), at(0.7, 0.35, 0.0));
  scene.addSphere(0.12, at(-0.2, 0.6, 0.0));
  ObstacleCost cost(robot, field(scene), 0.1);
  Vector s(3), e(3);
  s << -0.3, 0.4, 0.2;
  e << 2.0, -0.5, 0.6;
  for (unsigned seed : {1u, 2u, 3u}) {
    const Trajectory xi = wiggle(straightLine(s, e, 20), 0.15, seed);
    EXPECT_GT(cost.value(xi), 0.0);
    EXPECT_LT(fdRelativeError(cost, xi), 1e-5) << "seed " << seed;
  }
}

TEST(ObstacleCost, GradientMatchesFiniteDifferencesWam) {
  auto robot = robots::wam7();
  Scene scene;
  scene.addBox(Eigen::Vector3d(0.3, 0.3, 0.3), at(0.45, 0.0, 0.5));
  scene.addCylinder(0.05, 0.3, at(0.3, 0.35, 0.4));
  ObstacleCost cost(robot, field(scene, 0.02), 0.08);
  Vector s(7), e(7);
  s << -1.0, 0.6, 0.0, 1.2, 0.0, 0.3, 0.0;
  e << 1.0, 0.8, 0.2, 1.0, 0.3, 0.2, 0.5;
  const Trajectory xi = wiggle(straightLine(s, e, 10), 0.1, 4);
  EXPECT_GT(cost.value(xi), 0.0);
  EXPECT_LT(fdRelativeError(cost, xi), 1e-5);
}

TEST(ObstacleCost, GradientMatchesFiniteDifferencesPointRobot) {
  // Prismatic joints: the J^T f accumulation takes its force-only branch.
  auto robot = robots::pointRobot(3, 0.05);
  Scene scene;
  scene.addSphere(0.3, at(0.0, 0.05, 0.0));
  scene.addBox(Eigen::Vector3d(0.2, 0.2, 0.2), at(0.5, -0.1, 0.05));
  ObstacleCost cost(robot, field(scene), 0.1);
  Vector s(3), e(3);
  s << -0.8, 0.1, -0.05;
  e << 0.9, -0.05, 0.1;
  for (unsigned seed : {5u, 6u}) {
    const Trajectory xi = wiggle(straightLine(s, e, 25), 0.05, seed);
    EXPECT_GT(cost.value(xi), 0.0);
    EXPECT_LT(fdRelativeError(cost, xi), 1e-5) << "seed " << seed;
  }
}

TEST(ObstacleCost, WorkspaceCostOfEq41) {
  // A point robot (sphere radius 0.05) resting at distance d from a wall: U_obs of a tiny
  // segment is c(d) times its length.
  auto robot = robots::pointRobot(2, 0.05);
  Scene scene;
  scene.addBox(Eigen::Vector3d(1.0, 1.0, 1.0), at(-0.5, 0.0, 0.0));  // face at x = 0
  const double eps = 0.2;
  ObstacleCost cost(robot, field(scene, 0.01), eps);
  for (double clearance : {-0.04, 0.05, 0.15, 0.3}) {
    const double x = clearance + 0.05;
    Trajectory xi(3, 2);
    xi << x, -0.01, x, 0.0, x, 0.01;  // length 0.02
    const double c = clearance < 0 ? -clearance + eps / 2
                                   : (clearance <= eps ? std::pow(clearance - eps, 2) / (2 * eps) : 0.0);
    EXPECT_NEAR(cost.value(xi), c * 0.02, 2e-4) << "clearance " << clearance;
  }
}

TEST(ObstacleCost, ArcLengthWeightingIsRetimingInvariant) {
  // Eq. 4.2: the same path at a different speed profile accumulates the same cost.
  auto robot = robots::pointRobot(2, 0.05);
  Scene scene;
  scene.addSphere(0.3, at(0.0, 0.1, 0.0));
  ObstacleCost cost(robot, field(scene, 0.005), 0.2);
  const int n = 400;
  Trajectory uniform(n, 2), eased(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    const double s = t * t * (3 - 2 * t);  // slow at both ends
    uniform.row(i) << -1.0 + 2.0 * t, 0.0;
    eased.row(i) << -1.0 + 2.0 * s, 0.0;
  }
  const double a = cost.value(uniform), b = cost.value(eased);
  EXPECT_GT(a, 0.1);
  EXPECT_NEAR(a, b, 2e-3 * a);
  // Doubling the path through the obstacle doubles the cost; halving N changes little.
  Trajectory coarse(n / 4, 2);
  for (int i = 0; i < n / 4; ++i) coarse.row(i) << -1.0 + 2.0 * i / (n / 4 - 1.0), 0.0;
  EXPECT_NEAR(cost.value(coarse), a, 1e-2 * a);
}

TEST(ObstacleCost, DiscreteGradientConvergesToEq43) {
  // The exact gradient of the discrete U_obs, divided by dt, approaches the functional gradient
  // of Eq. 4.3, |x'| [(I - x^ x^T) grad c - c kappa], as N grows (point robot: J = I).
  auto robot = robots::pointRobot(2, 0.05);
  Scene scene;
  scene.addSphere(0.2, at(0.0, 0.0, 0.0));
  const double eps = 0.6;  // the whole path lies in the smooth band 0 < d < eps
  auto sdf = std::make_shared<const DistanceField>(
      scene, Eigen::AlignedBox3d(Eigen::Vector3d(-0.8, -0.3, -0.02), Eigen::Vector3d(0.8, 0.8, 0.02)), 0.0025);
  ObstacleCost cost(robot, sdf, eps);
  double previous = std::numeric_limits<double>::infinity(), first = 0.0;
  for (int n : {25, 50, 100, 200}) {
    const double dt = 1.0 / (n - 1);
    Trajectory xi(n, 2);
    for (int i = 0; i < n; ++i) {
      const double t = i * dt;
      xi.row(i) << -0.6 + 1.2 * t, 0.32 + 0.1 * std::sin(M_PI * t);
    }
    Trajectory g;
    cost.valueAndGradient(xi, g);
    double err = 0.0, norm = 0.0;
    for (int i = 2; i + 2 < n; ++i) {
      const Eigen::Vector2d v = (xi.row(i + 1) - xi.row(i - 1)).transpose() / (2 * dt);
      const Eigen::Vector2d a = (xi.row(i + 1) - 2 * xi.row(i) + xi.row(i - 1)).transpose() / (dt * dt);
      Eigen::Vector3d grad3;
      const double d = sdf->valueAndGradient(Eigen::Vector3d(xi(i, 0), xi(i, 1), 0.0), grad3) - 0.05;
      ASSERT_GT(d, 0.0);
      ASSERT_LT(d, eps);
      const double c = 0.5 * (d - eps) * (d - eps) / eps;
      const Eigen::Vector2d grad_c = ((d - eps) / eps) * grad3.head<2>();
      const Eigen::Vector2d u = v.normalized();
      const Eigen::Matrix2d project = Eigen::Matrix2d::Identity() - u * u.transpose();
      const Eigen::Vector2d kappa = project * a / v.squaredNorm();
      const Eigen::Vector2d continuous = v.norm() * (project * grad_c - c * kappa);
      err += (g.row(i).transpose() / dt - continuous).squaredNorm();
      norm += continuous.squaredNorm();
    }
    const double relative = std::sqrt(err / norm);
    std::printf("N = %3d: relative difference to Eq. 4.3 = %.2e\n", n, relative);
    // Falls with N down to the floor set by the SDF's voxel interpolation.
    EXPECT_LT(relative, 1.02 * previous);
    if (n == 25) first = relative;
    previous = relative;
  }
  EXPECT_LT(previous, 0.5 * first);
  EXPECT_LT(previous, 0.01);
}

// A free goal's dwell (obstacle_cost.hpp): the last waypoint's cost counted once more, times
// the dwell length. The gradient, including the last row's, still matches finite differences,
// and the added cost is linear in the dwell.
TEST(ObstacleCost, GoalDwellAddsTheRestingConfigurationsCost) {
  auto robot = robots::planarArm({0.5, 0.4, 0.3});
  Vector s(3), e(3);
  s << -0.3, 0.4, 0.2;
  e << 1.2, -0.5, 0.6;
  KinematicsData end(*robot);
  forwardKinematics(*robot, end, e);
  const Eigen::Vector3d tip = end.link_poses.back().translation();
  Scene scene;
  scene.addSphere(0.1, at(tip.x() + 0.1, tip.y(), 0.0));
  const auto sdf = field(scene);
  const Trajectory xi = wiggle(straightLine(s, e, 20), 0.1, 4u);
  ObstacleCost plain(robot, sdf, 0.1), dwell(robot, sdf, 0.1, 0.3), twice(robot, sdf, 0.1, 0.6);
  const double added = dwell.value(xi) - plain.value(xi);
  EXPECT_GT(added, 0.0);
  EXPECT_NEAR(twice.value(xi) - plain.value(xi), 2.0 * added, 1e-12);
  auto w = dwell.makeWorkspace();
  dwell.value(xi, *w);
  EXPECT_NEAR(ObstacleCost::workspace(*w).last_goal_dwell_cost, added, 1e-12);
  EXPECT_LT(fdRelativeError(dwell, xi), 1e-5);
  Trajectory g_plain, g_dwell;
  plain.valueAndGradient(xi, g_plain);
  dwell.valueAndGradient(xi, g_dwell);
  EXPECT_GT((g_dwell.row(19) - g_plain.row(19)).norm(), 0.0);
  EXPECT_EQ((g_dwell.topRows(19) - g_plain.topRows(19)).norm(), 0.0);
}

TEST(ObstacleCost, BadInput) {
  auto robot = robots::pointRobot(2);
  Scene scene;
  scene.addSphere(0.1, at(0, 0, 0));
  auto sdf = field(scene, 0.02);
  EXPECT_THROW(ObstacleCost(robot, nullptr, 0.1), InvalidArgument);
  EXPECT_THROW(ObstacleCost(robot, sdf, 0.0), InvalidArgument);
  EXPECT_THROW(ObstacleCost(nullptr, sdf, 0.1), InvalidArgument);
  EXPECT_THROW(ObstacleCost(robot, sdf, 0.1, -0.1), InvalidArgument);
  EXPECT_THROW(ObstacleCost(robot, sdf, 0.1, std::nan("")), InvalidArgument);
  ObstacleCost cost(robot, sdf, 0.1);
  EXPECT_THROW(cost.value(Trajectory::Zero(5, 3)), InvalidArgument);
  Trajectory nan = Trajectory::Zero(5, 2);
  nan(2, 1) = std::nan("");
  EXPECT_THROW(cost.value(nan), InvalidArgument);
}

}  // namespace
}  // namespace legible
