// Assistive teleoperation (thesis §8.4): the prediction is the observer's Eq. 3.18, the
// arbitration functions of Fig. 8.22, policy blending, the controller's tick, and the theorem of
// §8.4.2 on the controller itself.
#include <gtest/gtest.h>

#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/observer/observer.hpp"
#include "legible/teleop/arbitration.hpp"
#include "legible/teleop/goal_predictor.hpp"
#include "legible/teleop/teleop_controller.hpp"
#include "test_util.hpp"

using namespace legible;
using namespace legible::teleop;

namespace {

Vector wamStart() {
  Vector q(7);
  q << 0, -0.5, 0, 2.0, 0, 0.5, 0;
  return q;
}

RowMatrix wamGoals() {
  RowMatrix g(2, 7);
  g << 0.4, 0.6, 0, 1.6, 0, 0.4, 0, -0.4, 0.6, 0, 1.6, 0, 0.4, 0;
  return g;
}

}  // namespace

TEST(TeleopPrediction, ObserverPredictorEqualsObserverAtTheWaypoint) {
  // Eq. 3.18 depends on the start and the current waypoint only: the adapter's answer at
  // (U, t_i) must equal the Observer's row i of a whole trajectory passing through U at t_i.
  auto wam = robots::wam7();
  std::mt19937 rng(3);
  RowMatrix goals_x(3, 3);
  goals_x << 0.6, 0.3, 0.1, 0.6, -0.3, 0.1, 0.8, 0.0, 0.3;
  const RowMatrix goals_q = test::randomTrajectory(3, 7, rng, 0.5);
  auto conf = std::make_shared<Observer>(goals_q, std::make_shared<ConfigurationObservation>(7));
  auto ee = std::make_shared<Observer>(goals_x, std::make_shared<WorkspaceObservation>(wam));
  for (const ObserverPtr& obs : {ObserverPtr(conf), ObserverPtr(ee)}) {
    ObserverGoalPredictor predictor(obs);
    Trajectory xi = test::randomTrajectory(11, 7, rng, 0.4);
    const RowMatrix p = obs->goalProbabilities(xi);
    Vector mine(3);
    for (int i = 0; i < 10; ++i) {
      predictor.predict(xi.row(0).transpose(), xi.row(i).transpose(), i / 10.0, mine);
      EXPECT_LT((mine.transpose() - p.row(i)).cwiseAbs().maxCoeff(), 1e-12) << obs->model().space() << " i=" << i;
    }
    EXPECT_THROW(predictor.predict(xi.row(0).transpose(), xi.row(1).transpose(), 1.0, mine), InvalidArgument);
  }
}

TEST(TeleopPrediction, AmnesicPicksTheClosestGoalInWorkspace) {
  auto wam = robots::wam7();
  KinematicsData data(*wam);
  const Vector q = wamStart();
  forwardKinematics(*wam, data, q);
  const Eigen::Vector3d x = data.link_poses[wam->tips().front()].translation();
  RowMatrix goals(3, 3);
  goals.row(0) = (x + Eigen::Vector3d(0.3, 0, 0)).transpose();
  goals.row(1) = (x + Eigen::Vector3d(0, 0.1, 0)).transpose();
  goals.row(2) = (x + Eigen::Vector3d(0, 0, -0.2)).transpose();
  AmnesicGoalPredictor amnesic(wam, goals);
  Vector p(3);
  amnesic.predict(q, q, 0.3, p);
  EXPECT_DOUBLE_EQ(p[1], 1.0);
  EXPECT_DOUBLE_EQ(p.sum(), 1.0);
  EXPECT_THROW(AmnesicGoalPredictor(wam, RowMatrix::Zero(2, 2)), InvalidArgument);
}

TEST(TeleopArbitration, TimidPlateausAndAggressiveTakesCharge) {
  const TimidArbitration timid(0.5, 0.6);
  const AggressiveArbitration aggressive(0.3, 0.1, 1.0);
  double last_t = 0.0, last_a = 0.0;
  for (int i = 0; i <= 100; ++i) {
    const double c = i / 100.0;
    const double at = timid.alpha(c), aa = aggressive.alpha(c);
    EXPECT_GE(at, last_t);
    EXPECT_GE(aa, last_a);
    EXPECT_LE(at, 0.5);
    if (c < 0.3) {
      EXPECT_EQ(aa, 0.0);
    }
    if (c >= 0.4) {
      EXPECT_DOUBLE_EQ(aa, 1.0);
    }
    last_t = at;
    last_a = aa;
  }
  EXPECT_DOUBLE_EQ(timid.alpha(0.3), 0.25);
  EXPECT_DOUBLE_EQ(timid.alpha(1.0), 0.5);
  EXPECT_DOUBLE_EQ(aggressive.alpha(0.35), 0.5);
  // "The aggressive mode reaches a higher maximum value earlier" (Fig. 8.22).
  EXPECT_GT(aggressive.alpha(0.45), timid.alpha(1.0));
  EXPECT_THROW(timid.alpha(1.5), InvalidArgument);
  EXPECT_THROW(TimidArbitration(1.0), InvalidArgument);
  const FunctionArbitration bad([](double c) { return 2.0 * c; }, "double");
  EXPECT_DOUBLE_EQ(bad.alpha(0.25), 0.5);
  EXPECT_THROW(bad.alpha(0.75), InvalidArgument);
}

TEST(TeleopArbitration, ConfidenceAndBlend) {
  EXPECT_DOUBLE_EQ(distanceConfidence(0.0, 0.3), 1.0);
  EXPECT_DOUBLE_EQ(distanceConfidence(0.15, 0.3), 0.5);
  EXPECT_DOUBLE_EQ(distanceConfidence(0.6, 0.3), 0.0);
  EXPECT_THROW(distanceConfidence(-0.1, 0.3), InvalidArgument);
  Vector u(2), p(2);
  u << 1, 0;
  p << 0, 1;
  EXPECT_TRUE(blend(u, p, 0.25).isApprox(Vector::Map(std::vector<double>{0.75, 0.25}.data(), 2)));
  EXPECT_THROW(blend(u, Vector::Zero(3), 0.5), InvalidArgument);
  EXPECT_THROW(blend(u, p, -0.1), InvalidArgument);
}

TEST(TeleopController, BlendsTheUserStepWithThePolicyStep) {
  auto wam = robots::wam7();
  TeleopOptions options;
  options.rate_hz = 100.0;
  options.max_joint_speed = 1.0;
  auto known = std::make_shared<KnownGoalPredictor>(2, 0, 7);
  TeleopController c(wam, nullptr, wamGoals(), known, std::make_shared<ConstantArbitration>(0.25), options);
  c.reset(wamStart());
  Vector U = wamStart();
  U[2] += 1.0;  // the user pushes joint 2; the policy heads for goal 0
  const TickReport& r = c.tick(U);
  EXPECT_NEAR(r.u.cwiseAbs().maxCoeff(), 0.01, 1e-15);
  EXPECT_NEAR(r.p.cwiseAbs().maxCoeff(), 0.01, 1e-15);
  EXPECT_TRUE(r.step.isApprox(0.75 * r.u + 0.25 * r.p, 1e-14));
  EXPECT_TRUE(r.q.isApprox(wamStart() + r.step));
  EXPECT_EQ(r.predicted_goal, 0);
  EXPECT_FALSE(r.blocked);
  // Alpha = 0: the robot follows the user exactly and reaches U.
  TeleopController direct(wam, nullptr, wamGoals(), known, std::make_shared<ConstantArbitration>(0.0), options);
  direct.reset(wamStart());
  for (int k = 0; k < 150; ++k) direct.tick(U);
  EXPECT_LT((direct.configuration() - U).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(direct.tick(Vector::Zero(3)), InvalidArgument);
}

TEST(TeleopController, AggressiveAssistanceCompletesAGraspTheUserCannotReach) {
  // The user stops short (their reach limit, §8.4.3's hard tasks); aggressive assistance
  // with a right prediction takes the robot the rest of the way, the timid one does not.
  auto wam = robots::wam7();
  const RowMatrix goals = wamGoals();
  const Vector short_of_goal = wamStart() + 0.8 * (goals.row(0).transpose() - wamStart());
  auto known = std::make_shared<KnownGoalPredictor>(2, 0, 7);
  TeleopOptions options;
  options.confidence_distance = 0.5;
  TeleopController aggressive(wam, nullptr, goals, known, std::make_shared<AggressiveArbitration>(), options);
  TeleopController timid(wam, nullptr, goals, known, std::make_shared<TimidArbitration>(), options);
  aggressive.reset(wamStart());
  timid.reset(wamStart());
  for (int k = 0; k < 400; ++k) {
    aggressive.tick(short_of_goal);
    timid.tick(short_of_goal);
  }
  EXPECT_LT((aggressive.configuration() - goals.row(0).transpose()).norm(), 1e-9);
  EXPECT_GT((timid.configuration() - goals.row(0).transpose()).norm(), 0.05);
}

TEST(TeleopController, CollidingStepsAreNotTaken) {
  auto point = robots::pointRobot(2, 0.05);
  auto scene = std::make_shared<Scene>();
  Pose box = Pose::Identity();
  box.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  scene->addBox({0.2, 2.0, 2.0}, box);
  RowMatrix goals(1, 2);
  goals << 1.0, 0.0;
  TeleopController c(point, scene, goals, std::make_shared<KnownGoalPredictor>(1, 0, 2),
                     std::make_shared<ConstantArbitration>(0.5));
  Vector start(2);
  start << 0.0, 0.0;
  c.reset(start);
  int blocked = 0;
  for (int k = 0; k < 200; ++k) blocked += c.tick(goals.row(0).transpose()).blocked;
  EXPECT_GT(blocked, 0);
  EXPECT_LT(c.configuration()[0], 0.4 - 0.05 + 1e-9);
  Vector inside(2);
  inside << 0.5, 0.0;
  EXPECT_THROW(c.reset(inside), InvalidArgument);
}

TEST(TeleopController, TheUserCanAlwaysEscapeANonAdversarialArbitration) {
  // §8.4.2 on the controller: from random states, random goals, random predictors' choices and
  // random monotone or arbitrary (non-adversarial) arbitration functions, some input among the
  // 2 dof axis directions moves the robot.
  auto wam = robots::wam7();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    RowMatrix goals(3, 7);
    for (int g = 0; g < 3; ++g) goals.row(g) = test::randomConfiguration(*wam, rng).transpose();
    const double a0 = unit(rng), a1 = unit(rng);
    auto arbitration = std::make_shared<FunctionArbitration>([a0, a1](double c) { return std::clamp(a0 + a1 * std::sin(7 * c), 0.0, 1.0); });
    TeleopOptions options;
    options.confidence = trial % 2 ? ConfidenceKind::Probability : ConfidenceKind::Distance;
    auto obs = std::make_shared<Observer>(goals, std::make_shared<ConfigurationObservation>(7));
    TeleopController c(wam, nullptr, goals, std::make_shared<ObserverGoalPredictor>(obs), arbitration, options);
    Vector q = test::randomConfiguration(*wam, rng);
    q = q.cwiseMax((wam->lowerLimits().array() + 0.1).matrix()).cwiseMin((wam->upperLimits().array() - 0.1).matrix());
    bool escaped = false;
    for (int j = 0; j < 7 && !escaped; ++j)
      for (double sign : {1.0, -1.0}) {
        c.reset(q);
        Vector U = q;
        U[j] += sign * 0.5;
        if (c.tick(U).step.cwiseAbs().maxCoeff() > 1e-12) { escaped = true; break; }
      }
    EXPECT_TRUE(escaped) << "trial " << trial;
  }
}

TEST(TeleopController, FixedRateLoopRunsAndStops) {
  auto wam = robots::wam7();
  TeleopController c(wam, nullptr, wamGoals(), std::make_shared<KnownGoalPredictor>(2, 1, 7),
                     std::make_shared<AggressiveArbitration>());
  c.reset(wamStart());
  const Vector target = wamGoals().row(1).transpose();
  const LoopLog log = runFixedRate(c, [&](const TickReport*) { return target; }, 1000, false,
                                   [&](const TickReport& r) { return (r.q - target).norm() < 1e-9; });
  EXPECT_LT(log.ticks, 1000);
  EXPECT_EQ(log.q.rows(), log.ticks + 1);
  EXPECT_LT((log.q.bottomRows(1).transpose() - target).norm(), 1e-9);
  EXPECT_THROW(runFixedRate(c, nullptr, 10), InvalidArgument);
  // Paced at the controller's rate: every tick runs and is logged (timing is the benchmark's job).
  c.reset(wamStart());
  const LoopLog paced = runFixedRate(c, [&](const TickReport* r) { return r ? r->q : wamStart(); }, 5, true);
  EXPECT_EQ(paced.ticks, 5);
  EXPECT_GE(paced.overruns, 0);
  EXPECT_LT((paced.q.bottomRows(1).transpose() - wamStart()).norm(), 1e-12);
}
