// Finite configuration-space goal sets (thesis §4.2.3, "a list" of goal configurations) in
// Goal Set CHOMP. The update of Eq. 4.19 projects the endpoint after the unconstrained step
// onto the set; for a finite set that is the member nearest the trial endpoint. Tests: the step
// lands exactly on that member (not the one nearest the current endpoint) with both projection
// rules (Eq. 4.19 and the KKT system of Eq. 4.16); the optimisation can walk from the initial
// goal to a cheaper one (point robot, and the WAM in clutter, collision-free by FCL); one goal
// reproduces fixed-goal CHOMP; an upright path constraint (Fig. 4.13) still holds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/constraints/discrete_goal_set.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/constraints/goal_set.hpp"
#include "legible/constraints/joint_limit_constraint.hpp"
#include "legible/constraints/kkt_projection_step.hpp"
#include "legible/norms/metric.hpp"
#include "legible/constraints/path_constraints.hpp"

namespace legible {
namespace {

constexpr double kPi = 3.14159265358979323846;

Trajectory straightLine(const Vector& start, const Vector& goal, int n) {
  Trajectory line(n, start.size());
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    line.row(i) = ((1 - t) * start + t * goal).transpose();
  }
  return line;
}

// Distance from the endpoint of `t` to the nearest listed goal.
double endDistance(const Trajectory& t, const DiscreteGoalSet& set) {
  return set.distance(t.row(t.rows() - 1).transpose());
}

double totalCost(const Result& r, const ChompOptions& options) {
  const auto obstacle = r.scores.find("obstacle");
  return r.scores.at("smoothness") +
         (obstacle == r.scores.end() ? 0.0 : options.obstacle_weight * obstacle->second);
}

StepRulePtr kktRule(std::vector<ConstraintPtr> constraints) {
  ProjectionOptions options;
  options.free_goal = true;
  return std::make_shared<KktProjectionStep>(std::move(constraints), options);
}

TEST(DiscreteGoalSet, StepLandsOnTheMemberNearestTheTrialEndpoint) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  const int rows = 30, dof = 3;
  for (bool weighted : {false, true}) {
    Trajectory xi(rows, dof), grad(rows, dof);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < dof; ++j) xi(i, j) = normal(rng), grad(i, j) = 4.0 * normal(rng);
    const FreeRows free = FreeRows::of(xi, true);
    Metric metric = Metric::velocity(free.count(), true);
    if (weighted) metric = metric.withJointWeights(Vector::LinSpaced(dof, 0.5, 2.0));
    const double eta = 2.0;
    RowMatrix step = -grad.middleRows(1, free.count()) / eta;
    metric.solveInPlace(step);
    const Vector end = xi.row(rows - 1).transpose();
    const Vector trial = end + step.row(free.count() - 1).transpose();
    ASSERT_GT((trial - end).norm(), 0.1);
    // Member 0 is nearest the current endpoint, member 1 nearest the trial endpoint.
    RowMatrix goals(3, dof);
    goals.row(0) = (end + 0.05 * (trial - end)).transpose();
    goals.row(1) = (trial + Vector::Constant(dof, 0.01)).transpose();
    goals.row(2) = Vector::Constant(dof, 50.0).transpose();
    auto set = std::make_shared<DiscreteGoalSet>(goals);
    ASSERT_EQ(set->nearest(end), 0);

    GoalSetStep eq419({set});
    KktProjectionStep kkt({set}, [] { ProjectionOptions o; o.free_goal = true; return o; }());
    Trajectory d419, dkkt;
    eq419.step(StepContext{xi, grad, metric, eta, 1, rows - 1}, d419);
    EXPECT_EQ(set->target(xi + d419, free), 1);
    const auto kkt_ws = kkt.makeWorkspace();
    kkt.step(StepContext{xi, grad, metric, eta, 1, rows - 1}, dkkt, *kkt_ws);
    EXPECT_EQ(set->target(xi + dkkt, free), 1);
    EXPECT_TRUE(kkt.lastReport(*kkt_ws).feasible);
    const Trajectory next = xi + d419;
    EXPECT_LT((next.row(rows - 1) - goals.row(1)).norm(), 1e-12);
    EXPECT_LT(((xi + dkkt).row(rows - 1) - goals.row(1)).norm(), 1e-10);
    EXPECT_LT((d419 - dkkt).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + d419.cwiseAbs().maxCoeff()));
    // Outside a step the constraint measures the distance to the set (the nearest member).
    EXPECT_NEAR(eq419.violation(next), 0.0, 1e-12);
    EXPECT_NEAR(kkt.violation(xi), (end - goals.row(0).transpose()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(DiscreteGoalSet, BadInput) {
  EXPECT_THROW(DiscreteGoalSet(RowMatrix(0, 3)), InvalidArgument);
  EXPECT_THROW(DiscreteGoalSet(RowMatrix(2, 0)), InvalidArgument);
  RowMatrix nan = RowMatrix::Zero(2, 3);
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DiscreteGoalSet{nan}, InvalidArgument);
  try {
    DiscreteGoalSet{nan};
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("goal_set"), std::string::npos);
  }
  DiscreteGoalSet set(RowMatrix::Zero(2, 3));
  ConstraintBlock block;
  const Trajectory wrong_dof = Trajectory::Zero(10, 4);
  EXPECT_THROW(set.evaluate(wrong_dof, FreeRows::of(wrong_dof, true), block), InvalidArgument);
  const Trajectory t = Trajectory::Zero(10, 3);
  EXPECT_THROW(set.evaluate(t, FreeRows::of(t, false), block), InvalidArgument);  // goal fixed
  EXPECT_THROW(set.nearest(Vector::Zero(2)), InvalidArgument);
}

// Goals on the line x = 2, y in [-1, 1]; from the start (0, 0) the straight line to (2, 1)
// costs more than the one to (2, 0). Each step moves the endpoint to the member nearest the
// trial endpoint, so it walks down the list.
TEST(DiscreteGoalSet, PointRobotMovesToACheaperGoal) {
  const RobotModelPtr point = robots::pointRobot(2);
  RowMatrix goals(21, 2);
  for (int m = 0; m < 21; ++m) goals.row(m) << 2.0, -1.0 + 0.1 * m;
  auto set = std::make_shared<DiscreteGoalSet>(goals);
  Vector start(2), initial_goal(2);
  start << 0.0, 0.0;
  initial_goal = goals.row(20).transpose();
  ChompProblem fixed;
  fixed.robot = point;
  fixed.initial = straightLine(start, initial_goal, 30);
  ChompOptions options;
  const Result single = solveChomp(fixed, options);
  ASSERT_TRUE(single.success);

  Result results[2];
  for (int r = 0; r < 2; ++r) {
    ChompProblem free = fixed;
    free.free_goal = true;
    free.step_rule = r == 0 ? StepRulePtr(std::make_shared<GoalSetStep>(std::vector<ConstraintPtr>{set}))
                            : kktRule({set});
    results[r] = solveChomp(free, options);
    const Result& res = results[r];
    ASSERT_TRUE(res.success);
    EXPECT_LT(endDistance(res.trajectory, *set), 1e-12);
    const int reached = set->nearest(res.trajectory.row(29).transpose());
    EXPECT_NE(reached, 20);
    // Smoothness alone: the unconstrained step moves the endpoint 1/eta of the way to the start,
    // so the walk goes on while y / eta exceeds half the 0.1 spacing, and stops at y = 0.5.
    EXPECT_NEAR(goals(reached, 1), 0.5, 1e-9);
    EXPECT_LT(totalCost(res, options), totalCost(single, options));
    EXPECT_LT(res.constraint_violation, 1e-12);
  }
  // The two projection rules agree on the whole run.
  EXPECT_LT((results[0].trajectory - results[1].trajectory).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(DiscreteGoalSet, OneGoalEqualsFixedGoalChomp) {
  const RobotModelPtr point = robots::pointRobot(2, 0.05);
  auto scene = std::make_shared<Scene>();
  Pose p = Pose::Identity();
  p.translation() << 1.0, 0.08, 0.0;
  scene->addSphere(0.2, p, "ball");
  Vector start(2), goal(2);
  start << 0.0, 0.0;
  goal << 2.0, 0.0;
  ChompProblem fixed;
  fixed.robot = point;
  fixed.scene = scene;
  fixed.initial = straightLine(start, goal, 40);
  ChompOptions options;
  options.max_iterations = 60;
  options.relative_tolerance = 0.0;  // same iteration count in every run
  const Result single = solveChomp(fixed, options);
  ASSERT_TRUE(single.success);
  ASSERT_GT((single.trajectory - fixed.initial).cwiseAbs().maxCoeff(), 0.05);  // it did move

  auto set = std::make_shared<DiscreteGoalSet>(RowMatrix(goal.transpose()));
  for (int r = 0; r < 2; ++r) {
    ChompProblem free = fixed;
    free.free_goal = true;
    free.step_rule = r == 0 ? StepRulePtr(std::make_shared<GoalSetStep>(std::vector<ConstraintPtr>{set}))
                            : kktRule({set});
    const Result res = solveChomp(free, options);
    ASSERT_TRUE(res.success);
    EXPECT_EQ(res.iterations, single.iterations);
    EXPECT_LT((res.trajectory - single.trajectory).cwiseAbs().maxCoeff(), 1e-8) << r;
  }
}

// The WAM grasping a bottle in clutter: the goal set is the collision-free IK solutions of 64
// grasps around the bottle (a discretised circle of grasps, §4.2.4). From the straight line to
// the grasp farthest from the start, the endpoint moves to another grasp and the total cost
// drops. (The set must be fine enough that one unconstrained step, 1/eta of the way towards
// the unconstrained optimum, comes nearer another member: with 16 grasps, ~0.8 rad apart, the
// endpoint stays where it started.)
TEST(DiscreteGoalSet, WamMovesToACheaperCollisionFreeGrasp) {
  const RobotModelPtr wam = robots::wam7();
  auto scene = std::make_shared<Scene>();
  Pose p = Pose::Identity();
  p.translation() << 0.55, 0.3, 0.37;
  scene->addBox({0.3, 0.3, 0.02}, p, "table");
  p.translation() << 0.55, 0.15, 0.5;
  scene->addBox({0.05, 0.05, 0.25}, p, "clutter");
  CollisionChecker checker(wam, scene);
  Vector start(7);
  start << -0.6, 0.3, 0.0, 1.8, 0.0, 0.0, 0.0;

  std::vector<Vector> members;
  Vector seed = start;
  for (int m = 0; m < 64; ++m) {
    GoalRegion grasp;
    grasp.pose.translation() << 0.55, 0.3, 0.5;
    const double yaw = -kPi + 2 * kPi * m / 64;
    grasp.bounds.row(5) << yaw, yaw;
    grasp.offset.translation() << -0.1, 0, 0;
    grasp.offset.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    GoalRegionConstraint c(wam, grasp);
    const auto q = solveGoalRegionIk(c, seed);
    if (!q || checker.inCollision(*q)) continue;
    members.push_back(*q);
    seed = *q;
  }
  ASSERT_GE(members.size(), 4u);
  RowMatrix goals(members.size(), 7);
  for (std::size_t m = 0; m < members.size(); ++m) goals.row(m) = members[m].transpose();
  auto set = std::make_shared<DiscreteGoalSet>(goals);

  // The initial goal: the member farthest from the start.
  int far = 0;
  for (int m = 1; m < set->count(); ++m)
    if ((goals.row(m).transpose() - start).norm() > (goals.row(far).transpose() - start).norm())
      far = m;
  const int n = 40;
  ChompProblem fixed;
  fixed.robot = wam;
  fixed.scene = scene;
  fixed.initial = straightLine(start, goals.row(far).transpose(), n);
  ChompOptions options;
  const Result single = solveChomp(fixed, options);

  ChompProblem free = fixed;
  free.free_goal = true;
  free.step_rule = kktRule({set, std::make_shared<JointLimitConstraint>(wam->lowerLimits(),
                                                                         wam->upperLimits())});
  const Result res = solveChomp(free, options);
  ASSERT_TRUE(res.success);
  EXPECT_LT(endDistance(res.trajectory, *set), 1e-9);
  EXPECT_NE(set->nearest(res.trajectory.row(n - 1).transpose()), far);
  EXPECT_TRUE(checker.checkPath(res.trajectory, 0.01).collision_free);
  if (single.success) {
    EXPECT_LT(totalCost(res, options), totalCost(single, options));
  }
}

// An upright path constraint (2 rows per waypoint, Fig. 4.13) with a finite set of upright side
// grasps: the path constraint still holds at every waypoint and the endpoint is a member.
TEST(DiscreteGoalSet, UprightPathConstraintStillHolds) {
  const RobotModelPtr wam = robots::wam7();
  Eigen::Matrix3d side;
  side << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // hand z along world x, hand x down
  auto ik = [&](double x, double y, double z, const Vector& seed) {
    GoalRegion pose;
    pose.pose.translation() << x, y, z;
    pose.pose.linear() = side;
    GoalRegionConstraint c(wam, pose);
    return solveGoalRegionIk(c, seed);
  };
  Vector seed(7);
  seed << 0, 0.9, 0, 1.6, 0, -0.9, 0;
  const auto start = ik(0.6, -0.1, 0.45, seed);
  ASSERT_TRUE(start.has_value());
  std::vector<Vector> members;
  Vector s = *start;
  for (int m = 0; m < 5; ++m) {
    const auto q = ik(0.35, 0.15 + 0.06 * m, 0.5, s);
    if (!q) continue;
    members.push_back(*q);
    s = *q;
  }
  ASSERT_GE(members.size(), 3u);
  RowMatrix goals(members.size(), 7);
  for (std::size_t m = 0; m < members.size(); ++m) goals.row(m) = members[m].transpose();
  auto set = std::make_shared<DiscreteGoalSet>(goals);
  auto upright = std::make_shared<OrientationConstraint>(wam, Eigen::Vector3d(-1, 0, 0),
                                                         Eigen::Vector3d(0, 0, 1));
  Vector h(2);
  for (const Vector& q : members) {
    upright->evaluateConfiguration(q, h, nullptr);
    ASSERT_LT(h.cwiseAbs().maxCoeff(), 1e-6);
  }
  const int n = 40;
  ChompProblem problem;
  problem.robot = wam;
  problem.free_goal = true;
  problem.initial = straightLine(*start, goals.row(goals.rows() - 1).transpose(), n);
  // The straight line is not upright; the projection makes it so from the first step.
  problem.step_rule = kktRule({set, upright, std::make_shared<JointLimitConstraint>(
                                                  wam->lowerLimits(), wam->upperLimits())});
  ChompOptions options;
  const Result res = solveChomp(problem, options);
  ASSERT_TRUE(res.success);
  EXPECT_LT(endDistance(res.trajectory, *set), 1e-9);
  for (int i = 0; i < n; ++i) {
    upright->evaluateConfiguration(res.trajectory.row(i).transpose(), h, nullptr);
    EXPECT_LT(h.cwiseAbs().maxCoeff(), 1e-6) << "waypoint " << i;
  }
}

}  // namespace
}  // namespace legible
