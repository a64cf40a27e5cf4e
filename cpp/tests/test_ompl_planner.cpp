// Tests of the OMPL functional baseline (thesis §4.1.4: bi-directional RRT-Connect and RRT*
// with ~2 cm workspace steps, shortcut paths; §7.3.3 uses the same planner).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/functional/ompl_planner.hpp"

namespace legible {
namespace {

Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

Vector vec(std::initializer_list<double> v) {
  Vector out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

/// A 2-D maze in [-1, 1]^2 for a point robot: two walls force an S-shaped path through a gap
/// at the top of the left wall and a gap at the bottom of the right wall.
std::shared_ptr<Scene> mazeScene() {
  auto scene = std::make_shared<Scene>();
  scene->addBox(Eigen::Vector3d(0.1, 1.6, 0.5), at(-0.33, -0.2, 0.0), "left_wall");
  scene->addBox(Eigen::Vector3d(0.1, 1.6, 0.5), at(0.33, 0.2, 0.0), "right_wall");
  return scene;
}

/// Four walls enclosing the point (0.7, 0.7): reachable configurations exist but no path.
std::shared_ptr<Scene> enclosedGoalScene() {
  auto scene = std::make_shared<Scene>();
  scene->addBox(Eigen::Vector3d(0.5, 0.05, 0.5), at(0.7, 0.95, 0.0));
  scene->addBox(Eigen::Vector3d(0.5, 0.05, 0.5), at(0.7, 0.45, 0.0));
  scene->addBox(Eigen::Vector3d(0.05, 0.5, 0.5), at(0.45, 0.7, 0.0));
  scene->addBox(Eigen::Vector3d(0.05, 0.5, 0.5), at(0.95, 0.7, 0.0));
  return scene;
}

FunctionalOptions quick(const std::string& planner = "rrt_connect", double time_limit = 2.0) {
  FunctionalOptions o;
  o.planner = planner;
  o.time_limit = time_limit;
  o.n_waypoints = 50;
  return o;
}

/// Re-checks every segment of `traj` with a fresh checker at `resolution` (rad).
bool freeAtResolution(const RobotModelPtr& robot, const ScenePtr& scene, const Trajectory& traj,
                      double resolution) {
  CollisionChecker checker(robot, scene);
  for (Eigen::Index i = 0; i + 1 < traj.rows(); ++i) {
    const Vector a = traj.row(i).transpose(), b = traj.row(i + 1).transpose();
    if (!checker.checkSegment(a, b, resolution).collision_free) return false;
  }
  return true;
}

TEST(OmplPlanner, RrtConnectSolvesMazeWithFreeSegments) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  auto scene = mazeScene();
  const Vector start = vec({-0.8, -0.8}), goal = vec({0.8, 0.8});
  const Result r = planFunctional(robot, scene, start, goal, quick());
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.collision_free);
  ASSERT_EQ(r.trajectory.rows(), 50);
  ASSERT_EQ(r.trajectory.cols(), 2);
  EXPECT_EQ(Vector(r.trajectory.row(0).transpose()), start);
  EXPECT_EQ(Vector(r.trajectory.row(49).transpose()), goal);
  // Independent re-check at 1 mm, finer than the planner's 1 cm step (2 cm / sum of arms 2).
  EXPECT_TRUE(freeAtResolution(robot, scene, r.trajectory, 1e-3));
  // The walls force a detour: the S path is longer than the straight line.
  EXPECT_GT(r.path_length, (goal - start).norm() + 0.5);
  EXPECT_NEAR(r.path_length, pathLength(r.trajectory), 1e-12);
  // Clearance of the waypoints: positive (free) but small (shortcuts graze the wall corners).
  EXPECT_GT(r.min_clearance, 0.0);
  EXPECT_LT(r.min_clearance, 0.1);
  EXPECT_GT(r.collision_checks, 0);
  EXPECT_GT(r.us_per_check, 0.0);
  EXPECT_GE(r.time_to_first_feasible_s, 0.0);
  EXPECT_LE(r.time_to_first_feasible_s, r.time_s);
}

TEST(OmplPlanner, WaypointsAreUniformInArcLength) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  const Result r = planFunctional(robot, mazeScene(), vec({-0.8, -0.8}), vec({0.8, 0.8}), quick());
  ASSERT_TRUE(r.success) << r.message;
  const Eigen::Index n = r.trajectory.rows();
  const double length = r.scores.at("simplified_path_length");
  // The waypoints lie on the simplified path: same length.
  EXPECT_NEAR(r.path_length, length, 1e-9);
  // Uniform in arc length: chords <= L / (N - 1). Where uniform resampling would cut a corner
  // of a path grazing an obstacle, every vertex is kept and each segment split evenly, which
  // bounds the chords by L / (N - vertices).
  const bool uniform = r.message == "solved";
  const double bound = uniform ? length / (n - 1) : length / (n - r.iterations);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double chord = (r.trajectory.row(i + 1) - r.trajectory.row(i)).norm();
    EXPECT_LE(chord, bound * (1 + 1e-9)) << r.message;
    if (uniform) {
      EXPECT_GT(chord, 0.5 * bound);
    }
  }
}

TEST(OmplPlanner, SameSeedSamePathOtherSeedOtherPath) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  auto scene = mazeScene();
  const Vector start = vec({-0.8, -0.8}), goal = vec({0.8, 0.8});
  FunctionalOptions o = quick();
  o.seed = 7;
  const Result a = planFunctional(robot, scene, start, goal, o);
  const Result b = planFunctional(robot, scene, start, goal, o);
  o.seed = 8;
  const Result c = planFunctional(robot, scene, start, goal, o);
  ASSERT_TRUE(a.success && b.success && c.success);
  EXPECT_EQ(a.trajectory, b.trajectory);
  EXPECT_EQ(a.collision_checks, b.collision_checks);
  EXPECT_NE(a.trajectory, c.trajectory);
}

// FunctionalOptions::range = 0: RRT-Connect steps 0.075 of the joint-limit box diagonal, the
// other planners keep OMPL's 0.2. Same seed and same step give the same path bit for bit, so
// the derived default must reproduce the explicit value exactly.
TEST(OmplPlanner, DefaultRangeIsAShareOfTheJointBoxDiagonal) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  auto scene = mazeScene();
  const Vector start = vec({-0.8, -0.8}), goal = vec({0.8, 0.8});
  const double diagonal = (robot->upperLimits() - robot->lowerLimits()).norm();
  auto run = [&](const std::string& planner, double range) {
    FunctionalOptions o = quick(planner);
    o.seed = 3;
    o.range = range;
    const Result r = planFunctional(robot, scene, start, goal, o);
    EXPECT_TRUE(r.success) << planner << " range " << range << ": " << r.message;
    return r;
  };
  const Result derived = run("rrt_connect", 0.0);
  const Result share = run("rrt_connect", 0.075 * diagonal);
  const Result ompl = run("rrt_connect", 0.2 * diagonal);
  EXPECT_EQ(derived.trajectory, share.trajectory);
  EXPECT_EQ(derived.collision_checks, share.collision_checks);
  EXPECT_NE(derived.collision_checks, ompl.collision_checks);
  const Result rrt = run("rrt", 0.0);
  const Result rrt_ompl = run("rrt", 0.2 * diagonal);
  EXPECT_EQ(rrt.trajectory, rrt_ompl.trajectory);
  EXPECT_EQ(rrt.collision_checks, rrt_ompl.collision_checks);
}

TEST(OmplPlanner, EveryPlannerSolvesTheMaze) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  auto scene = mazeScene();
  for (const auto& name : OmplPlanner::plannerNames()) {
    const Result r = planFunctional(robot, scene, vec({-0.8, -0.8}), vec({0.8, 0.8}), quick(name, 0.5));
    EXPECT_EQ(r.status, PlanStatus::Solved) << name << ": " << r.message;
    EXPECT_EQ(r.success, r.collision_free) << name;
    // RRT-Connect and RRT paths are shortcut at the re-check step. The anytime planners
    // (RRT*, the PRMs) keep only a fifth of the budget for that: an edge left unsimplified was
    // validated at the coarser step and may graze an obstacle at the finer one, and must then
    // be reported, not hidden.
    if (name == "rrt_connect" || name == "rrt") {
      EXPECT_TRUE(r.collision_free) << name << ": " << r.message;
    }
  }
}

TEST(OmplPlanner, GoalSetReachesAFreeGoal) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  auto scene = mazeScene();
  RowMatrix goals(3, 2);
  goals << -0.33, 0.0,  // inside the left wall: dropped
      0.8, 0.8,        //
      0.8, -0.8;
  const Result r = planFunctional(robot, scene, vec({-0.8, -0.8}), goals, quick());
  ASSERT_TRUE(r.success) << r.message;
  const Vector end = r.trajectory.row(r.trajectory.rows() - 1).transpose();
  const bool at_goal = (end - vec({0.8, 0.8})).norm() < 1e-9 || (end - vec({0.8, -0.8})).norm() < 1e-9;
  EXPECT_TRUE(at_goal) << end.transpose();
}

TEST(OmplPlanner, EnclosedGoalIsNoSolutionWithinBudget) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = planFunctional(robot, enclosedGoalScene(), vec({-0.8, -0.8}), vec({0.7, 0.7}),
                                  quick("rrt_connect", 0.2));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, PlanStatus::NoSolution);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.trajectory.rows(), 0);
  EXPECT_LT(wall, 2.0);  // generous slack: a bound, not a timing measurement
}

TEST(OmplPlanner, RrtStarUsesItsBudgetButNotMore) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  const Result r = planFunctional(robot, mazeScene(), vec({-0.8, -0.8}), vec({0.8, 0.8}),
                                  quick("rrt_star", 0.3));
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_EQ(r.success, r.collision_free);
  // Planning stops at 80 % of the planning budget (95 % of the limit minus the reserve for
  // verifying the result), then simplification.
  EXPECT_GE(r.time_s, 0.7 * 0.3);
  EXPECT_LT(r.time_s, 2.0);
}

TEST(OmplPlanner, CollidingEndpointsAreStatuses) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  auto scene = mazeScene();
  const Result s = planFunctional(robot, scene, vec({-0.33, 0.0}), vec({0.8, 0.8}), quick());
  EXPECT_EQ(s.status, PlanStatus::StartInCollision);
  EXPECT_FALSE(s.success);
  const Result g = planFunctional(robot, scene, vec({-0.8, -0.8}), vec({0.33, 0.0}), quick());
  EXPECT_EQ(g.status, PlanStatus::GoalInCollision);
  EXPECT_FALSE(g.success);
}

TEST(OmplPlanner, BadInputThrowsNamedErrors) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  auto scene = mazeScene();
  const Vector start = vec({-0.8, -0.8}), goal = vec({0.8, 0.8});
  FunctionalOptions o = quick("rrt_magic");
  try {
    planFunctional(robot, scene, start, goal, o);
    FAIL() << "unknown planner accepted";
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("rrt_magic"), std::string::npos) << msg;
    EXPECT_NE(msg.find("rrt_connect"), std::string::npos) << msg;
    EXPECT_NE(msg.find("rrt_star"), std::string::npos) << msg;
  }
  for (double t : {0.0, -1.0, std::nan("")}) {
    o = quick("rrt_connect", t);
    EXPECT_THROW(planFunctional(robot, scene, start, goal, o), InvalidArgument) << t;
  }
  o = quick();
  EXPECT_THROW(planFunctional(robot, scene, vec({-1.5, 0.0}), goal, o), InvalidArgument);
  EXPECT_THROW(planFunctional(robot, scene, start, vec({0.8, 2.0}), o), InvalidArgument);
  EXPECT_THROW(planFunctional(robot, scene, start, vec({0.8, 0.8, 0.0}), o), InvalidArgument);
  EXPECT_THROW(planFunctional(robot, scene, start, vec({0.8, std::nan("")}), o), InvalidArgument);
  EXPECT_THROW(planFunctional(robot, scene, start, RowMatrix(0, 2), o), InvalidArgument);
  o.n_waypoints = 1;
  EXPECT_THROW(planFunctional(robot, scene, start, goal, o), InvalidArgument);
  o = quick();
  o.resolution = -0.1;
  EXPECT_THROW(planFunctional(robot, scene, start, goal, o), InvalidArgument);
  EXPECT_THROW(OmplPlanner(nullptr, scene), InvalidArgument);
}

TEST(OmplPlanner, JointResolutionBoundsWorkspaceMotionOfWam) {
  auto robot = robots::wam7();
  const OmplPlanner planner(robot, std::make_shared<Scene>());
  const double step = planner.jointResolution(0.02);
  EXPECT_GT(step, 1e-4);
  EXPECT_LT(step, 0.02);
  // Random configurations and random max-norm steps of that size: no body sphere moves > 2 cm.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vector lo = robot->lowerLimits(), hi = robot->upperLimits();
  KinematicsData d0(*robot), d1(*robot);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Vector q(robot->dof()), dq(robot->dof());
    for (int j = 0; j < robot->dof(); ++j) {
      q[j] = lo[j] + unit(rng) * (hi[j] - lo[j]);
      dq[j] = unit(rng) < 0.5 ? -step : step;
    }
    forwardKinematics(*robot, d0, q);
    forwardKinematics(*robot, d1, q + dq);
    for (const auto& s : robot->bodySpheres()) {
      const Eigen::Vector3d a = d0.link_poses[s.link] * s.center;
      const Eigen::Vector3d b = d1.link_poses[s.link] * s.center;
      worst = std::max(worst, (a - b).norm());
    }
  }
  EXPECT_LE(worst, 0.02);
  EXPECT_GT(worst, 0.002);  // a bound, but not a uselessly loose one
}

TEST(OmplPlanner, PointRobotResolutionIsHalfTheWorkspaceStep) {
  const OmplPlanner planner(robots::pointRobot(2, 0.05, 1.0), std::make_shared<Scene>());
  EXPECT_DOUBLE_EQ(planner.jointResolution(0.02), 0.01);
}

TEST(OmplPlanner, RrtConnectSolvesWamAroundAnObstacle) {
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>();
  // A post in front of the robot between the start and goal reach directions.
  scene->addBox(Eigen::Vector3d(0.1, 0.1, 1.0), at(0.55, 0.0, 0.5), "post");
  Vector start = Vector::Zero(7), goal = Vector::Zero(7);
  start << -0.8, 0.9, 0.0, 1.2, 0.0, 0.3, 0.0;
  goal << 0.8, 0.9, 0.0, 1.2, 0.0, 0.3, 0.0;
  const Vector lo = robot->lowerLimits(), hi = robot->upperLimits();
  start = start.cwiseMax(lo).cwiseMin(hi);
  goal = goal.cwiseMax(lo).cwiseMin(hi);
  CollisionChecker checker(robot, scene);
  ASSERT_FALSE(checker.inCollision(start));
  ASSERT_FALSE(checker.inCollision(goal));
  FunctionalOptions o = quick("rrt_connect", 5.0);
  const Result r = planFunctional(robot, scene, start, goal, o);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_TRUE(r.collision_free);
  const double fine = OmplPlanner(robot, scene).jointResolution(0.005);
  EXPECT_TRUE(freeAtResolution(robot, scene, r.trajectory, fine));
  EXPECT_EQ(Vector(r.trajectory.row(r.trajectory.rows() - 1).transpose()), goal);
}

TEST(OmplPlanner, ContinuousJointsGoTheShortWayRound) {
  const std::string urdf = R"(<robot name="spinner">
  <link name="base"/>
  <link name="arm"><collision><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.05 0.05"/></geometry></collision></link>
  <joint name="spin" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
</robot>)";
  auto robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(urdf, "base", {"arm"}));
  const Result r = planFunctional(robot, std::make_shared<Scene>(), vec({3.0}), vec({-3.0}), quick());
  ASSERT_TRUE(r.success) << r.message;
  // Across +-pi the short way is 2 pi - 6 = 0.283 rad, not 6 rad.
  EXPECT_NEAR(r.path_length, 2 * M_PI - 6.0, 1e-6);
  EXPECT_DOUBLE_EQ(r.trajectory(0, 0), 3.0);
  EXPECT_NEAR(std::remainder(r.trajectory(r.trajectory.rows() - 1, 0) + 3.0, 2 * M_PI), 0.0, 1e-9);
}

TEST(OmplPlanner, WamReachesAWorkspaceGoalRegion) {
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>();
  scene->addBox(Eigen::Vector3d(0.1, 0.1, 1.0), at(0.55, 0.0, 0.5), "post");
  Vector start(7), reference(7);
  start << -0.8, 0.9, 0.0, 1.2, 0.0, 0.3, 0.0;
  reference << 0.8, 0.9, 0.0, 1.2, 0.0, 0.3, 0.0;
  KinematicsData data(*robot);
  forwardKinematics(*robot, data, reference);
  const int tip = robot->tips()[0];
  // A grasp-like region: the reference tip pose, 2 cm of slack in z, yaw about z free.
  GoalRegion region;
  region.pose = data.link_poses[tip];
  region.bounds.row(2) << -0.02, 0.02;
  region.bounds.row(5) << -M_PI, M_PI;
  const OmplPlanner planner(robot, scene);
  GoalSamplingOptions sampling;
  sampling.samples = 4;
  const Result r = planner.planToRegion(start, region, quick("rrt_connect", 5.0), sampling);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_GE(r.scores.at("goal_samples"), 1.0);
  forwardKinematics(*robot, data, r.trajectory.row(r.trajectory.rows() - 1).transpose());
  EXPECT_TRUE(region.contains(data.link_poses[tip], 1e-4));
  EXPECT_EQ(Vector(r.trajectory.row(0).transpose()), start);

  GoalRegion far = region;
  far.pose.translation() += Eigen::Vector3d(10.0, 0.0, 0.0);
  sampling.attempts = 4;
  const Result none = planner.planToRegion(start, far, quick(), sampling);
  EXPECT_EQ(none.status, PlanStatus::GoalUnreachable);
  EXPECT_FALSE(none.success);
}

TEST(ResampleUniform, KeepsEndpointsAndEqualArcSpacing) {
  Trajectory path(3, 2);
  path << 0, 0, 1, 0, 1, 2;
  const Trajectory r = resampleUniform(path, 7);
  ASSERT_EQ(r.rows(), 7);
  EXPECT_EQ(Vector(r.row(0).transpose()), vec({0, 0}));
  EXPECT_EQ(Vector(r.row(6).transpose()), vec({1, 2}));
  // Total length 3 at 7 points: arc spacing 0.5; the point at s = 1.5 is (1, 0.5).
  EXPECT_NEAR(r(3, 0), 1.0, 1e-12);
  EXPECT_NEAR(r(3, 1), 0.5, 1e-12);
  EXPECT_NEAR(r(1, 0), 0.5, 1e-12);
  EXPECT_THROW(resampleUniform(path, 1), InvalidArgument);
  EXPECT_THROW(resampleUniform(Trajectory(0, 2), 5), InvalidArgument);
}

}  // namespace
}  // namespace legible
