// Goal features of thesis §4.3.2 on a hand-built scene: a 3-D point robot whose goals lie on
// the x axis, a wall whose face is at x = 0.425 and a target sphere between start and goals.
#include <gtest/gtest.h>

#include "legible/robot/builtin_robots.hpp"
#include "legible/core/errors.hpp"
#include "legible/learning/goal_features.hpp"

namespace legible::learning {
namespace {

struct Corridor {
  RobotModelPtr robot = robots::pointRobot(3, 0.05);
  std::shared_ptr<Scene> scene = std::make_shared<Scene>();
  GoalRegion region;
  Vector start = Vector::Zero(3);
  GoalFeatureOptions options;

  Corridor() {
    Pose wall = Pose::Identity();
    wall.translation() = Eigen::Vector3d(0.475, 0.0, 0.0);
    scene->addBox(Eigen::Vector3d(0.1, 1.0, 1.0), wall, "wall");
    Pose target = Pose::Identity();
    target.translation() = Eigen::Vector3d(0.0, 1.0, 0.0);
    scene->addSphere(0.1, target, "target");
    region.bounds(0, 0) = -1.0;
    region.bounds(0, 1) = 1.0;
    start << 0.0, 2.0, 0.0;
    options.n_waypoints = 21;
    options.target_waypoints = 15;
    options.radius_steps = 5;
    options.radius_step = 0.1;
    options.elbow_link = "point";
    options.epsilon = 0.1;
  }
  RowMatrix features(const RowMatrix& goals) {
    return goalFeatures(robot, scene, start, goals, region, "target", options);
  }
};

TEST(GoalFeatures, KnownValuesOnTheCorridor) {
  Corridor c;
  RowMatrix goals(3, 3);
  goals << 0.0, 0.0, 0.0, 0.3, 0.0, 0.0, -0.8, 0.0, 0.0;
  const RowMatrix f = c.features(goals);
  ASSERT_EQ(f.rows(), 3);
  ASSERT_EQ(f.cols(), kNumGoalFeatures);
  EXPECT_DOUBLE_EQ(f(0, kStartGoalDistance), 2.0);
  EXPECT_NEAR(f(0, kGoalObstacleCost), 0.0, 1e-12);
  EXPECT_NEAR(f(1, kGoalObstacleCost), 0.025 * 0.025 / 0.2, 2e-5);  // Eq. 4.1 in the band
  EXPECT_GT(f(0, kLineObstacleCost), 0.01);                          // passes through the target
  EXPECT_EQ(f(0, kGoalRadius), 3.0);  // x = 0.1, 0.2, 0.3 free on the right; 0.4 hits the wall
  EXPECT_EQ(f(1, kGoalRadius), 0.0);
  EXPECT_EQ(f(2, kGoalRadius), 2.0);  // the region ends at x = -1
  EXPECT_NEAR(f(0, kElbowRoom), 0.425, 2e-3);
  EXPECT_DOUBLE_EQ(f(0, kTargetCollision), 3.0 / 15.0);
}

TEST(GoalFeatures, BadInputThrows) {
  Corridor c;
  EXPECT_THROW(c.features(RowMatrix(0, 3)), InvalidArgument);
  EXPECT_THROW(c.features(RowMatrix::Zero(1, 4)), InvalidArgument);
  RowMatrix nan = RowMatrix::Zero(1, 3);
  nan(0, 1) = std::nan("");
  EXPECT_THROW(c.features(nan), InvalidArgument);
  EXPECT_THROW(goalFeatures(c.robot, c.scene, c.start, RowMatrix::Zero(1, 3), c.region, "bottle", c.options),
               InvalidArgument);
  c.options.elbow_link = "elbow";
  EXPECT_THROW(c.features(RowMatrix::Zero(1, 3)), ModelError);
  EXPECT_THROW(goalRegionFreeAxis(c.region, 2), InvalidArgument);  // z does not move
  EXPECT_EQ(goalRegionFreeAxis(c.region), 0);
}

}  // namespace
}  // namespace legible::learning
