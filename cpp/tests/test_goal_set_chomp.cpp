// Goal Set CHOMP end to end on the WAM (thesis §4.2.3-4.2.4): the solution ends inside its
// workspace goal region (FK), is collision-free (FCL) and within joint limits, and costs less
// than CHOMP to the fixed goal it started from.
#include <gtest/gtest.h>

#include "legible/robot/builtin_robots.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/constraints/joint_limit_constraint.hpp"
#include "legible/constraints/goal_set.hpp"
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

// The grasp circle of a bottle at the back of the table (hard grasp suite, test problem 108),
// planned to from a pre-grasp goal tilted 0.7 rad down, off the circle: the first projection
// must move the goal onto the circle. Before the correction was backtracked
// (correction_backtracking.hpp) every trial overshot to 1.4 rad off and the KKT solve stopped
// at iteration 0 with ConstraintsInfeasible; Eq. 4.19 did the same on problem 000.
TEST(GoalSetChomp, AnInitialGoalOffTheRegionIsMovedOntoIt) {
  const RobotModelPtr wam = robots::wam7();
  Vector start(7), goal108(7), goal000(7);
  start << -0.76101275422473, 1.0089390123470445, 0.0, 1.8086256629512967, 0.0, 0.5760111045040335, 0.0;
  goal108 << -0.14420560815500222, 1.1926035089314502, 0.4766295626340532, 1.4165296692020704,
      -2.466017347531038, 0.42303251835918254, 2.149708938321266;
  goal000 << 0.3668809370792622, 1.2800384251682229, -0.14518274290454714, 0.9836023371856537,
      -1.640396599697804, -0.08432746746325255, 1.7517069390164073;
  const auto circle = [](double x, double y) {
    GoalRegion region;  // lg.grasp_circle(bottle, 0.12, approach=(x, y, 0))
    region.pose.translation() << x, y, -0.24;
    region.pose.linear() = Eigen::AngleAxisd(std::atan2(y, x), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    region.bounds.setZero();
    region.bounds.row(5) << -kPi, kPi;
    region.offset.translation() << -0.12, 0, 0;
    region.offset.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    return region;
  };
  struct Case {
    GoalRegion region;
    Vector goal;
    bool eq419;
  };
  const std::vector<Case> cases = {{circle(0.9569914279803244, 0.06722398671650193), goal108, false},
                                   {circle(0.9852961837105774, 0.3243729930974438), goal000, true}};
  for (const Case& c : cases) {
    auto goal_constraint = std::make_shared<GoalRegionConstraint>(wam, c.region);
    EXPECT_NEAR(c.region.distance(goal_constraint->tipPose(c.goal)), 0.7, 1e-3);
    const int n = 40;
    ChompProblem problem;
    problem.robot = wam;
    problem.initial.resize(n, 7);
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / (n - 1);
      problem.initial.row(i) = ((1 - t) * start + t * c.goal).transpose();
    }
    problem.free_goal = true;
    ProjectionOptions options;
    options.free_goal = true;
    if (c.eq419)
      problem.step_rule = std::make_shared<GoalSetStep>(std::vector<ConstraintPtr>{goal_constraint});
    else
      problem.step_rule = std::make_shared<KktProjectionStep>(
          std::vector<ConstraintPtr>{goal_constraint, std::make_shared<JointLimitConstraint>(
                                                          wam->lowerLimits(), wam->upperLimits())},
          options);
    const Result result = solveChomp(problem);
    EXPECT_NE(result.status, PlanStatus::ConstraintsInfeasible) << result.message;
    EXPECT_GT(result.iterations, 0);
    EXPECT_LT(result.constraint_violation, 1e-6) << result.message;
    EXPECT_TRUE(c.region.contains(goal_constraint->tipPose(result.trajectory.row(n - 1).transpose()), 1e-6));
  }
}

}  // namespace
}  // namespace legible
