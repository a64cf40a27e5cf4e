// Workspace observers (thesis §8.1): end-effector and camera spaces through FK Jacobians and the
// projection Jacobian, extra DOFs, the viewpoint finding, and legible planning for the WAM.
#include <gtest/gtest.h>

#include "legible/robot/builtin_robots.hpp"
#include "legible/observer/deception_cost.hpp"
#include "legible/observer/legibility_cost.hpp"
#include "legible/observer/observer.hpp"
#include "legible/observer/observer_planning.hpp"
#include "legible/observer/predictability.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "observer_test_util.hpp"

using namespace legible;
using legible::testing::costGradientError;

namespace {

Vector wamStart() {
  Vector q(7);
  q << 0, -0.5, 0, 2.0, 0, 0.5, 0;
  return q;
}
Vector wamGoal() {
  Vector q(7);
  q << 0.4, 0.6, 0, 1.6, 0, 0.4, 0;
  return q;
}
RowMatrix bottles() {
  RowMatrix g(2, 3);
  g << 0.65868217, 0.27848635, 0.12477762, 0.65868217, -0.27848635, 0.12477762;
  return g;
}

}  // namespace

TEST(WorkspaceObserver, EndEffectorGradientsMatchFiniteDifferences) {
  auto wam = robots::wam7();
  auto obs = std::make_shared<Observer>(bottles(), std::make_shared<WorkspaceObservation>(wam));
  const Trajectory xi = legible::testing::bumpyLine(wamStart(), wamGoal(), 20, 0.2, 7);
  LegibilityCost leg(obs, 0);
  EXPECT_LT(costGradientError(leg, xi), 1e-5);
  PredictabilityCost c(obs);
  EXPECT_LT(costGradientError(c, xi), 1e-5);
  DeceptionCost amb(obs, DeceptionStrategy::Ambiguity, 0);
  EXPECT_LT(costGradientError(amb, xi), 1e-5);
}

TEST(WorkspaceObserver, CameraAndExtraJointGradientsMatchFiniteDifferences) {
  auto wam = robots::wam7();
  const PinholeCamera cam = lookAtCamera({2.0, 0.5, 1.0}, {0.5, 0.0, 0.2}, {0, 0, 1}, 1.0);
  // Goals carry an extra DOF (joint 6 as a stand-in for the hand aperture, Figs. 8.3-8.4).
  RowMatrix goals(2, 4);
  goals << 0.65868217, 0.27848635, 0.12477762, 0.3, 0.65868217, -0.27848635, 0.12477762, -0.3;
  auto obs = std::make_shared<Observer>(goals, std::make_shared<WorkspaceObservation>(wam, cam, -1,
                                                                                    Eigen::Vector3d::Zero(),
                                                                                    std::vector<int>{6}));
  EXPECT_EQ(obs->observedDim(), 3);
  const Trajectory xi = legible::testing::bumpyLine(wamStart(), wamGoal(), 20, 0.2, 8);
  LegibilityCost leg(obs, 1);
  EXPECT_LT(costGradientError(leg, xi), 1e-5);
  PredictabilityCost c(obs);
  EXPECT_LT(costGradientError(c, xi), 1e-5);
  // Projection: a world goal maps to f (x/z, y/z) in camera coordinates.
  const Eigen::Vector3d pc = cam.pose.inverse() * Eigen::Vector3d(goals.row(0).head<3>().transpose());
  EXPECT_NEAR(obs->goals()(0, 0), pc.x() / pc.z(), 1e-12);
  EXPECT_NEAR(obs->goals()(0, 2), 0.3, 1e-12);
}

TEST(WorkspaceObserver, BadInput) {
  auto wam = robots::wam7();
  EXPECT_THROW(Observer(RowMatrix::Ones(2, 7), std::make_shared<WorkspaceObservation>(wam)), InvalidArgument);
  EXPECT_THROW(WorkspaceObservation(nullptr), InvalidArgument);
  EXPECT_THROW(WorkspaceObservation(wam, -1, Eigen::Vector3d::Zero(), {9}), InvalidArgument);
  EXPECT_THROW(lookAtCamera({0, 0, 0}, {0, 0, 0}, {0, 0, 1}, 1.0), InvalidArgument);
  // A camera that sees the trajectory from behind raises instead of returning garbage.
  const PinholeCamera back = lookAtCamera({-2, 0, 0.3}, {-3, 0, 0.3}, {0, 0, 1}, 1.0);
  EXPECT_THROW(Observer(bottles(), std::make_shared<WorkspaceObservation>(wam, back)), InvalidArgument);
}

// §8.1: the viewpoint changes the direction of exaggeration. A 3-D point robot reaches for
// one of two goals separated in x and z; a camera above sees x, one to the side sees z.
TEST(WorkspaceObserver, Sec81ViewpointChangesExaggerationDirection) {
  auto robot = robots::pointRobot(3);
  RowMatrix goals(2, 3);
  goals << 0.3, 1.0, 0.3, -0.3, 1.0, -0.3;
  const Vector start = Vector::Zero(3);
  const Vector goal = goals.row(0).transpose();
  auto deviation = [&](const PinholeCamera& cam) {
    auto obs = std::make_shared<Observer>(goals, std::make_shared<WorkspaceObservation>(robot, cam));
    ObserverPlanOptions opt;
    opt.n_waypoints = 40;
    opt.trust_region = 1.3 * obs->cost(straightLine(start, goal, 40));
    const Result r = planLegible(robot, nullptr, start, goal, obs, 0, opt);
    EXPECT_NE(r.status, PlanStatus::TrustRegionInfeasible);
    const Trajectory line = straightLine(start, goal, 40);
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (int i = 0; i < 40; ++i) d += (r.trajectory.row(i) - line.row(i)).transpose();
    return Eigen::Vector3d(d / 40.0);
  };
  const Eigen::Vector3d top = deviation(lookAtCamera({0, 0.5, 6}, {0, 0.5, 0}, {0, 1, 0}, 1.0));
  const Eigen::Vector3d side = deviation(lookAtCamera({6, 0.5, 0}, {0, 0.5, 0}, {0, 1, 0}, 1.0));
  EXPECT_GT(std::abs(top.x()), 2.0 * std::abs(top.z()));
  EXPECT_GT(std::abs(side.z()), 2.0 * std::abs(side.x()));
  EXPECT_LT(std::abs(top.normalized().dot(side.normalized())), 0.5);
}

// The WAM reaching for one of two bottles, watched at its hand: the legible trajectory moves
// the hand away from the other bottle and is more legible than the predictable one.
TEST(WorkspaceObserver, WamLegibleReachExaggeratesAtTheHand) {
  auto wam = robots::wam7();
  auto model = std::make_shared<WorkspaceObservation>(wam);
  auto obs = std::make_shared<Observer>(bottles(), model);
  ObserverPlanOptions opt;
  opt.n_waypoints = 40;
  const Result pred = planPredictable(wam, nullptr, wamStart(), wamGoal(), opt);
  opt.initial = pred.trajectory;
  opt.trust_region = 1.5 * obs->cost(pred.trajectory);
  const Result r = planLegible(wam, nullptr, wamStart(), wamGoal(), obs, 0, opt);
  ASSERT_NE(r.status, PlanStatus::TrustRegionInfeasible) << r.message;
  EXPECT_TRUE(r.success);
  EXPECT_LE(r.scores.at("cost"), *opt.trust_region * (1 + 1e-9));
  EXPECT_GT(r.scores.at("legibility"), legibilityScore(*obs, pred.trajectory, 0, TimeWeighting::linear()) + 0.01);
  // Mean hand offset in y (the bottles' separation axis) points away from the other bottle.
  ObserverWorkspace ws_pred, ws_leg;
  obs->infer(pred.trajectory, ws_pred, false);
  obs->infer(r.trajectory, ws_leg, false);
  EXPECT_GT((ws_leg.y.col(1) - ws_pred.y.col(1)).mean(), 0.005);
}
