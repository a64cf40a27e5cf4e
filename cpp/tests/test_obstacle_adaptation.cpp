// Adaptation among obstacles (thesis §5.2.3): with nothing in reach CHOMP returns the
// obstacle-free adaptation (Eq. 5.1) it starts from, since that minimises its prior; with a
// sphere on that adaptation it ends collision-free at the requested endpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "legible/core/errors.hpp"
#include "legible/demonstrations/hilbert_adaptation.hpp"
#include "legible/demonstrations/obstacle_adaptation.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "legible/world/collision_checker.hpp"

namespace legible {
namespace {

constexpr double kPi = 3.14159265358979323846;

Trajectory arcDemo(int n) {
  Trajectory demo(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    demo.row(i) << t, 0.3 * std::sin(kPi * t);
  }
  return demo;
}

TEST(ObstacleAdaptation, IsTheAdaptationWithoutObstaclesAndClearsASphereOnIt) {
  const int n = 40;
  const RobotModelPtr robot = robots::pointRobot(2, 0.05);
  const Trajectory demo = arcDemo(n);
  Vector start(2), goal(2);
  start << 0.0, -0.5;
  goal << 2.0, -0.5;
  const TrajectoryNorm jerk = TrajectoryNorm::jerk(n);

  const Result free = adaptWithObstacles(robot, std::make_shared<Scene>(), demo, start, goal, jerk);
  EXPECT_TRUE(free.success) << free.message;
  EXPECT_LE((free.trajectory - adapt(demo, start, goal, jerk)).cwiseAbs().maxCoeff(), 1e-9);

  auto scene = std::make_shared<Scene>();
  Pose p = Pose::Identity();
  p.translation() << 1.0, -0.3, 0.0;
  scene->addSphere(0.25, p);
  const TrajectoryNorm velocity = TrajectoryNorm::velocity(n);
  CollisionChecker checker(robot, scene);
  const Trajectory crossing = adapt(demo, start, goal, velocity);
  bool crosses = false;
  for (int i = 0; i < n; ++i) crosses = crosses || checker.inCollision(crossing.row(i).transpose());
  ASSERT_TRUE(crosses);

  ChompOptions options;
  options.obstacle_weight = 10.0;
  const Result avoided = adaptWithObstacles(robot, scene, demo, start, goal, velocity, options);
  EXPECT_TRUE(avoided.success) << avoided.message;
  for (int i = 0; i < n; ++i) EXPECT_FALSE(checker.inCollision(avoided.trajectory.row(i).transpose())) << i;
  EXPECT_EQ(avoided.trajectory.row(0), start.transpose());
  EXPECT_EQ(avoided.trajectory.row(n - 1), goal.transpose());
}

TEST(ObstacleAdaptation, TypedErrorsNameTheArgument) {
  const int n = 10;
  const TrajectoryNorm norm = TrajectoryNorm::velocity(n);
  const Vector start = Vector::Zero(2), goal = Vector::Ones(2);
  try {
    adaptWithObstacles(nullptr, nullptr, arcDemo(n), start, goal, norm);
    FAIL() << "a null robot was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("robot"), std::string::npos);
  }
  try {
    adaptWithObstacles(robots::pointRobot(3), nullptr, arcDemo(n), Vector::Zero(3), Vector::Ones(3), norm);
    FAIL() << "a demo of the wrong width was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("demo"), std::string::npos);
  }
}

}  // namespace
}  // namespace legible
