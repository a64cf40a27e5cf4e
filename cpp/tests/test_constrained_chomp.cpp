// solveGoalSetChomp / solveConstrainedChomp (constrained_chomp.hpp): the initial goal of a goal
// set is chosen in C++ (nearest member of a finite set, IK into a region) and empty or
// unreachable regions are GoalUnreachable; constraints a fixed endpoint violates are
// ConstraintsInfeasible before anything runs.
#include <gtest/gtest.h>

#include <cmath>

#include "legible/robot/builtin_robots.hpp"
#include "legible/constraints/constrained_chomp.hpp"
#include "legible/constraints/discrete_goal_set.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/constraints/path_constraints.hpp"
#include "legible/chomp/trajectory_init.hpp"

namespace legible {
namespace {

GoalRegion pointRegion(double x, double y, double z) {
  GoalRegion region;
  region.pose.translation() << x, y, z;
  region.bounds.setZero();
  region.bounds.row(3) << -M_PI, M_PI;
  region.bounds.row(4) << -M_PI, M_PI;
  region.bounds.row(5) << -M_PI, M_PI;
  return region;
}

TEST(ConstrainedChomp, GoalSetStartsAtTheNearestMemberAndEndsOnTheSet) {
  auto robot = robots::pointRobot(2);
  RowMatrix goals(2, 2);
  goals << 1.0, 1.0, -3.0, 2.0;
  ChompProblem problem;
  problem.robot = robot;
  const Result r = solveGoalSetChomp(problem, Vector::Zero(2), std::nullopt, 20,
                                     {std::make_shared<DiscreteGoalSet>(goals)}, true, Projection::Kkt, {});
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_LT((r.trajectory.row(19) - goals.row(0)).norm(), 1e-6);
}

TEST(ConstrainedChomp, EmptyOrUnreachableRegionsAreGoalUnreachable) {
  auto wam = robots::wam7();
  Vector start = Vector::Zero(7);
  start[3] = 1.5;
  ChompProblem problem;
  problem.robot = wam;
  GoalRegion empty = pointRegion(0.5, 0.0, 0.5);
  empty.bounds.row(0) << 0.1, -0.1;
  Result r = solveGoalSetChomp(problem, start, std::nullopt, 10,
                               {std::make_shared<GoalRegionConstraint>(wam, empty)}, true, Projection::Kkt, {});
  EXPECT_EQ(r.status, PlanStatus::GoalUnreachable);
  EXPECT_FALSE(r.success);
  r = solveGoalSetChomp(problem, start, std::nullopt, 10,
                        {std::make_shared<GoalRegionConstraint>(wam, pointRegion(5.0, 0.0, 0.5))}, true,
                        Projection::Kkt, {});
  EXPECT_EQ(r.status, PlanStatus::GoalUnreachable);
  EXPECT_EQ(r.trajectory.rows(), 10);
  EXPECT_EQ((r.trajectory.rowwise() - start.transpose()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_THROW(solveGoalSetChomp(problem, start, std::nullopt, 10, {}, true, Projection::Kkt, {}),
               InvalidArgument);
}

TEST(ConstrainedChomp, EndpointViolatingAConstraintIsInfeasible) {
  // The hand's z axis must point along world x at every waypoint; at the start it does not.
  auto wam = robots::wam7();
  Vector start = Vector::Zero(7), goal = Vector::Zero(7);
  start[3] = 1.5;
  goal << 0.5, 0.2, 0.0, 1.2, 0.0, 0.3, 0.0;
  ChompProblem problem;
  problem.robot = wam;
  problem.initial = straightLine(start, goal, 12);
  auto c = std::make_shared<OrientationConstraint>(wam, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  const Result r = solveConstrainedChomp(problem, {c}, true, Projection::Kkt, {});
  EXPECT_EQ(r.status, PlanStatus::ConstraintsInfeasible);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_GT(r.constraint_violation, 1e-3);
  EXPECT_NE(r.message.find("start"), std::string::npos) << r.message;
  EXPECT_THROW(projectionFromString("dense"), InvalidArgument);
}

}  // namespace
}  // namespace legible
