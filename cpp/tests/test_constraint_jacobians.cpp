// Analytic Jacobians of every kinematic constraint against central finite differences, on the
// 7-DOF WAM (relative error < 1e-5 on random configurations), and their bad-input checks.
#include <gtest/gtest.h>

#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/constraints/cost_bound_constraint.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/constraints/path_constraints.hpp"

namespace legible {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vector randomConfiguration(const RobotModel& robot, std::mt19937& rng) {
  Vector q(robot.dof());
  for (int j = 0; j < robot.dof(); ++j) {
    std::uniform_real_distribution<double> u(0.8 * robot.lowerLimits()[j], 0.8 * robot.upperLimits()[j]);
    q[j] = u(rng);
  }
  return q;
}

// Compares the sparse Jacobian of `c` with central differences of its value.
void expectJacobianMatchesFiniteDifferences(Constraint& c, const Trajectory& xi, const FreeRows& free) {
  const SparseMatrix B = constraintJacobian(c, xi, free);
  const Eigen::MatrixXd analytic(B);
  ConstraintBlock block;
  Eigen::MatrixXd numeric(analytic.rows(), analytic.cols());
  const double h = 1e-6;
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j) {
      Trajectory plus = xi, minus = xi;
      plus(i, j) += h;
      minus(i, j) -= h;
      c.evaluate(plus, free, block);
      const Vector vp = block.value;
      c.evaluate(minus, free, block);
      numeric.col(free.column(i, j)) = (vp - block.value) / (2 * h);
    }
  const double scale = std::max(1.0, numeric.norm());
  EXPECT_LT((analytic - numeric).norm() / scale, 1e-5) << c.name();
}

Trajectory randomTrajectory(const RobotModel& robot, int rows, std::mt19937& rng) {
  Trajectory xi(rows, robot.dof());
  for (int i = 0; i < rows; ++i) xi.row(i) = randomConfiguration(robot, rng).transpose();
  return xi;
}

TEST(ConstraintJacobians, PathConstraintsOnTheWam) {
  std::mt19937 rng(21);
  const RobotModelPtr wam = robots::wam7();
  const Trajectory xi = randomTrajectory(*wam, 6, rng);
  const FreeRows free = FreeRows::of(xi, false);
  OrientationConstraint upright(wam, {0, 0, 1}, {0, 0, 1});
  OrientationConstraint sideways(wam, {1, 0, 0}, {0.3, -1, 0.2}, "wam_link5");
  PlaneConstraint plane(wam, {0.5, 0, 0.8}, {0.2, 0.1, 1.0}, "", {0.0, 0.0, 0.05});
  LineConstraint line(wam, {0.4, 0.1, 0.6}, {1, 1, 0}, "wam_link6");
  Pose rel = Pose::Identity();
  rel.translation() << 0.1, -0.2, 0.3;
  rel.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  RelativeTransformConstraint relative(wam, "wam_link3", "wam_hand", rel);
  for (Constraint* c : std::vector<Constraint*>{&upright, &sideways, &plane, &line, &relative}) {
    expectJacobianMatchesFiniteDifferences(*c, xi, free);
    EXPECT_EQ(c->robotModel(), wam.get());
  }
  EXPECT_EQ(upright.size(free), 2 * free.count());
  EXPECT_EQ(relative.size(free), 6 * free.count());
}

TEST(ConstraintJacobians, RelativeTransformIsZeroAtItsOwnConfiguration) {
  std::mt19937 rng(22);
  const RobotModelPtr wam = robots::wam7();
  const Vector q = randomConfiguration(*wam, rng);
  const Pose rel = RelativeTransformConstraint::relativeAt(wam, "wam_link2", "wam_hand", q);
  RelativeTransformConstraint c(wam, "wam_link2", "wam_hand", rel);
  Vector value(6);
  c.evaluateConfiguration(q, value, nullptr);
  EXPECT_LT(value.norm(), 1e-12);
}

GoalRegion bottleGrasps() {
  // A bottle at (0.6, 0.2, 0.4), grasped from any direction at 0.12 m from its axis, with the
  // hand approaching horizontally: yaw free, small height band.
  GoalRegion region;
  region.pose.translation() << 0.6, 0.2, 0.4;
  region.bounds << 0, 0, 0, 0, -0.03, 0.03, 0, 0, 0, 0, -kPi, kPi;
  region.offset.translation() << -0.12, 0, 0;
  region.offset.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return region;
}

TEST(ConstraintJacobians, GoalRegionRowsAndJacobian) {
  std::mt19937 rng(23);
  const RobotModelPtr wam = robots::wam7();
  GoalRegion region = bottleGrasps();
  GoalRegionConstraint grasp(wam, region);
  EXPECT_EQ(grasp.rows(), 2 + 2 + 2);  // x, y equalities; z band; roll, pitch equalities
  GoalRegion box;
  box.pose.translation() << 0.5, -0.3, 0.2;
  box.pose.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.bounds << -0.1, 0.1, -0.15, 0.15, -0.05, 0.05, -0.3, 0.3, -0.4, 0.2, -1.0, 1.0;
  GoalRegionConstraint bin(wam, box, "wam_link7");
  for (GoalRegionConstraint* c : {&grasp, &bin}) {
    const Trajectory xi = randomTrajectory(*wam, 4, rng);
    const FreeRows free = FreeRows::of(xi, true);
    expectJacobianMatchesFiniteDifferences(*c, xi, free);
    EXPECT_THROW(c->size(FreeRows::of(xi, false)), InvalidArgument);
  }
}

TEST(ConstraintJacobians, GoalRegionIkLandsInsideTheRegion) {
  const RobotModelPtr wam = robots::wam7();
  GoalRegionConstraint grasp(wam, bottleGrasps());
  Vector seed = Vector::Zero(7);
  seed << 0.3, 0.8, 0.0, 1.5, 0.0, 0.5, 0.0;
  const auto q = solveGoalRegionIk(grasp, seed);
  ASSERT_TRUE(q.has_value());
  EXPECT_TRUE(grasp.region().contains(grasp.tipPose(*q), 1e-6));
  // Sampled goals lie in the region.
  Eigen::Matrix<double, 6, 1> u;
  u << 0.5, 0.5, 0.2, 0.5, 0.5, 0.8;
  EXPECT_TRUE(grasp.region().contains(grasp.region().sample(u), 1e-9));
  // Unreachable: 5 m away.
  GoalRegion far = bottleGrasps();
  far.pose.translation() << 5.0, 0, 0;
  GoalRegionConstraint unreachable(wam, far);
  EXPECT_FALSE(solveGoalRegionIk(unreachable, seed).has_value());
  // Empty region.
  GoalRegion empty = bottleGrasps();
  empty.bounds(2, 0) = 0.1;
  empty.bounds(2, 1) = -0.1;
  EXPECT_TRUE(empty.empty());
  GoalRegionConstraint none(wam, empty);
  EXPECT_FALSE(solveGoalRegionIk(none, seed).has_value());
}

// A quadratic cost sum |xi - target|^2 / 2 for the cost-bound row.
class QuadraticCost : public Cost {
 public:
  std::string name() const override { return "quadratic"; }
  using Cost::value;
  using Cost::valueAndGradient;
  double value(const Trajectory& t, CostWorkspace&) const override { return 0.5 * (t.array() - 0.3).square().sum(); }
  double valueAndGradient(const Trajectory& t, Trajectory& g, CostWorkspace&) const override {
    g = (t.array() - 0.3).matrix();
    return value(t);
  }
};

TEST(ConstraintJacobians, RotationBoundsWithARoundedPiMeanTheWholeCircle) {
  GoalRegion region;
  region.bounds.setZero();
  region.bounds.row(5) << -3.14159, 3.14159;  // pi to five decimals: the whole circle
  region.bounds.row(4) << -3.1, 3.1;           // a real gap of 0.08 rad stays a bound
  EXPECT_TRUE(region.freeRotation(5));
  EXPECT_FALSE(region.freeRotation(4));
  EXPECT_FALSE(region.freeRotation(3));
  // A yaw of pi, in the sliver the rounded bounds leave out, is inside the region.
  Pose tip = Pose::Identity();
  tip.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(region.contains(tip));
}

TEST(ConstraintJacobians, CostBoundAndBadInput) {
  std::mt19937 rng(24);
  const RobotModelPtr wam = robots::wam7();
  const Trajectory xi = randomTrajectory(*wam, 5, rng);
  const FreeRows free = FreeRows::of(xi, false);
  CostBoundConstraint bound(std::make_shared<QuadraticCost>(), 1.0);
  expectJacobianMatchesFiniteDifferences(bound, xi, free);
  EXPECT_THROW(CostBoundConstraint(nullptr, 1.0), InvalidArgument);
  // Wrong robot (dof), wrong link, degenerate axes.
  const RobotModelPtr point = robots::pointRobot(3);
  OrientationConstraint on_point(point, {0, 0, 1}, {0, 0, 1});
  ConstraintBlock block;
  EXPECT_THROW(on_point.evaluate(xi, free, block), InvalidArgument);
  EXPECT_THROW(OrientationConstraint(wam, {0, 0, 1}, {0, 0, 1}, "no_such_link"), ModelError);
  EXPECT_THROW(OrientationConstraint(wam, {0, 0, 0}, {0, 0, 1}), InvalidArgument);
  EXPECT_THROW(RelativeTransformConstraint(wam, "wam_hand", "wam_hand", Pose::Identity()),
               InvalidArgument);
  GoalRegion bad = bottleGrasps();
  bad.bounds(3, 1) = 4.0;
  EXPECT_THROW(GoalRegionConstraint(wam, bad), InvalidArgument);
  bad = bottleGrasps();
  bad.bounds(0, 0) = std::nan("");
  EXPECT_THROW(GoalRegionConstraint(wam, bad), InvalidArgument);
}

}  // namespace
}  // namespace legible
