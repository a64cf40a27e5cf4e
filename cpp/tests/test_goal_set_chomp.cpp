// Goal Set CHOMP end to end on the WAM (thesis §4.2.3-4.2.4): the solution ends inside its
// workspace goal region (FK), is collision-free (FCL) and within joint limits, and costs less
// than CHOMP to the fixed goal it started from.
#include <gtest/gtest.h>

#include "legible/robot/builtin_robots.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/constraints/joint_limit_constraint.hpp"
#include "legible/constraints/kkt_projection_step.hpp"

namespace legible {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(GoalSetChomp, EndsInRegionCollisionFreeAndCheaperThanFixedGoal) {
  const RobotModelPtr wam = robots::wam7();
  auto scene = std::make_shared<Scene>();
  Pose p = Pose::Identity();
  p.translation() << 0.55, 0.3, 0.37;
  scene->addBox({0.3, 0.3, 0.02}, p, "table");
  p.translation() << 0.55, 0.15, 0.5;
  scene->addBox({0.05, 0.05, 0.25}, p, "clutter");

  // Circle of grasps around a bottle at (0.55, 0.3, 0.5), 0.1 m from its axis, yaw free.
  GoalRegion region;
  region.pose.translation() << 0.55, 0.3, 0.5;
  region.bounds.setZero();
  region.bounds.row(5) << -kPi, kPi;
  region.offset.translation() << -0.1, 0, 0;
  region.offset.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  auto goal_constraint = std::make_shared<GoalRegionConstraint>(wam, region);

  Vector start(7);
  start << -0.6, 0.3, 0.0, 1.8, 0.0, 0.0, 0.0;
  const auto goal = solveGoalRegionIk(*goal_constraint, start);
  ASSERT_TRUE(goal.has_value());
  const int n = 40;
  Trajectory line(n, 7);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    line.row(i) = ((1 - t) * start + t * *goal).transpose();
  }

  ChompProblem fixed;
  fixed.robot = wam;
  fixed.scene = scene;
  fixed.initial = line;
  const Result single = solveChomp(fixed);

  ChompProblem goal_set = fixed;
  goal_set.free_goal = true;
  ProjectionOptions options;
  options.free_goal = true;
  goal_set.step_rule = std::make_shared<KktProjectionStep>(
      std::vector<ConstraintPtr>{goal_constraint, std::make_shared<JointLimitConstraint>(
                                                      wam->lowerLimits(), wam->upperLimits())},
      options);
  const Result result = solveChomp(goal_set);

  ASSERT_TRUE(result.success);
  EXPECT_LT(result.constraint_violation, 1e-6);
  const Vector end = result.trajectory.row(n - 1).transpose();
  EXPECT_TRUE(region.contains(goal_constraint->tipPose(end), 1e-6));
  CollisionChecker checker(wam, scene);
  EXPECT_TRUE(checker.checkPath(result.trajectory, 0.01).collision_free);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 7; ++j) {
      EXPECT_GE(result.trajectory(i, j), wam->lowerLimits()[j] - 1e-9);
      EXPECT_LE(result.trajectory(i, j), wam->upperLimits()[j] + 1e-9);
    }
  // §4.2.4: the extra freedom lowers the smoothness cost from the same initial trajectory.
  ASSERT_TRUE(single.success);
  EXPECT_LT(result.scores.at("smoothness"), single.scores.at("smoothness"));
}

}  // namespace
}  // namespace legible
