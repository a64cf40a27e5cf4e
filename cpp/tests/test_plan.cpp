// plan() (chomp/plan.hpp): one problem, one pipeline. The step rule follows from the problem;
// plan on an unconstrained problem is solveChomp bit for bit; joint weights C_W (Eq. 5.20) act
// with every step rule (the goal-set optimum moves where the weighted cost says); the SDF comes
// from the one shared cache and its build counts inside the time budget.
#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <thread>

#include "legible/chomp/distance_field_cache.hpp"
#include "legible/chomp/plan.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "legible/constraints/cost_bound_constraint.hpp"
#include "legible/constraints/discrete_goal_set.hpp"
#include "legible/constraints/goal_set.hpp"
#include "legible/constraints/linear_constraint.hpp"
#include "legible/chomp/obstacle_cost.hpp"
#include "legible/chomp/smoothness_cost.hpp"
#include "legible/observer/legibility_cost.hpp"
#include "legible/observer/observation_model.hpp"
#include "legible/observer/observer.hpp"
#include "legible/robot/builtin_robots.hpp"

namespace legible {
namespace {

ScenePtr sphereScene(double x, double y, double z, double r) {
  auto scene = std::make_shared<Scene>();
  Pose pose = Pose::Identity();
  pose.translation() << x, y, z;
  scene->addSphere(r, pose);
  return scene;
}

TEST(Plan, UnconstrainedProblemIsSolveChompBitForBit) {
  auto robot = robots::pointRobot(3);
  const ScenePtr scene = sphereScene(0.5, 0.02, 0.0, 0.15);
  const Vector start = Vector::Zero(3), goal = (Vector(3) << 1.0, 0.0, 0.0).finished();
  TrajectoryProblem p;
  p.robot = robot;
  p.scene = scene;
  p.start = start;
  p.goal = goal;
  p.n_waypoints = 25;
  ChompOptions o;
  o.max_iterations = 60;
  const Result a = plan(p, o);
  ChompProblem c;
  c.robot = robot;
  c.scene = scene;
  c.initial = straightLine(start, goal, 25);
  const Result b = solveChomp(c, o);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_GT(a.iterations, 0);
  EXPECT_EQ((a.trajectory - b.trajectory).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((a.trajectory - c.initial).cwiseAbs().maxCoeff(), 1e-3);  // the obstacle moved it
}

TEST(Plan, TheStepRuleFollowsFromTheProblem) {
  auto robot = robots::pointRobot(2);
  TrajectoryProblem p;
  p.robot = robot;
  const Trajectory line = straightLine(Vector::Zero(2), Vector::Ones(2), 10);
  EXPECT_EQ(chooseStepRule(p, line), nullptr);  // the natural gradient of Eq. 4.12
  auto smooth = std::make_shared<SmoothnessCost>(Metric::velocity(8));
  p.constraints = {std::make_shared<CostBoundConstraint>(smooth, 2.0, true)};
  EXPECT_EQ(chooseStepRule(p, line)->name(), "trust_region");  // a lone cost bound
  p.constraints.push_back(std::make_shared<CostBoundConstraint>(smooth, 3.0, true));
  EXPECT_EQ(chooseStepRule(p, line)->name(), "kkt_projection");  // with others: one KKT system
  p.constraints.clear();
  p.goal_set = {std::make_shared<DiscreteGoalSet>(RowMatrix::Ones(1, 2))};
  EXPECT_EQ(chooseStepRule(p, line)->name(), "kkt_projection");
  p.projection = Projection::GoalSet;
  EXPECT_EQ(chooseStepRule(p, line)->name(), "goal_set");  // Eq. 4.19
  p.goal_set.clear();
  EXPECT_THROW(chooseStepRule(p, line), InvalidArgument);  // Eq. 4.19 needs a goal set
}

// Goal manifold x + y = 2 from the origin: with C_W = diag(w) the best endpoint minimises
// w_x a^2 + w_y b^2 on a + b = 2, i.e. a = 2 w_y / (w_x + w_y) (Eq. 5.20); the unweighted
// optimum is (1, 1). Both projections (Eq. 4.16 KKT, Eq. 4.19 goal set) must find it.
TEST(Plan, JointWeightsMoveTheGoalSetOptimumWithEveryProjection) {
  auto robot = robots::pointRobot(2);
  RowMatrix G(1, 2);
  G << 1.0, 1.0;
  ChompOptions o;
  o.eta = 1.0;
  o.max_iterations = 3000;
  o.relative_tolerance = 1e-7;
  for (Projection projection : {Projection::Kkt, Projection::GoalSet}) {
    for (const Vector& w : {Vector((Vector(2) << 1.0, 3.0).finished()), Vector(Vector::Ones(2))}) {
      TrajectoryProblem p;
      p.robot = robot;
      p.start = Vector::Zero(2);
      p.goal = (Vector(2) << 2.0, 0.0).finished();  // on the manifold, not its optimum
      p.goal_set = {ConfigurationGoalConstraint::linear(G, Vector::Constant(1, 2.0))};
      p.n_waypoints = 12;
      p.joint_weights = w;
      p.projection = projection;
      const Result r = plan(p, o);
      ASSERT_EQ(r.status, PlanStatus::Converged) << toString(projection) << ": " << r.message;
      const double a = 2.0 * w[1] / (w[0] + w[1]);
      EXPECT_NEAR(r.trajectory(11, 0), a, 1e-4) << toString(projection) << " w = " << w.transpose();
      EXPECT_NEAR(r.trajectory(11, 1), 2.0 - a, 1e-4);
    }
  }
}

TEST(Plan, PreparedOnceWithClearErrors) {
  auto robot = robots::pointRobot(2);
  TrajectoryProblem p;
  p.robot = robot;
  p.start = Vector::Zero(2);
  EXPECT_THROW(plan(p), InvalidArgument);  // no goal
  p.goal = Vector::Ones(2);
  p.joint_weights = Vector::Ones(3);
  EXPECT_THROW(plan(p), InvalidArgument);
  p.joint_weights = (Vector(2) << 1.0, -1.0).finished();
  EXPECT_THROW(plan(p), InvalidArgument);
  p.joint_weights.resize(0);
  p.initial = straightLine(Vector::Ones(2), Vector::Ones(2) * 2.0, 5);
  EXPECT_THROW(plan(p), InvalidArgument);  // does not start at start
  p.initial = straightLine(Vector::Zero(2), Vector::Ones(2), 5);
  p.initial(0, 0) = 1e-12;  // within rounding: snapped onto the start
  const Result r = plan(p);
  EXPECT_EQ(r.trajectory(0, 0), 0.0);
  EXPECT_TRUE(r.success) << r.message;
}

TEST(DistanceFieldCache, KeyedByContentSharedByCopiesAndThreads) {
  DistanceFieldCache cache(4);
  auto scene = std::make_shared<Scene>(*sphereScene(0.0, 0.0, 0.0, 0.2));
  const auto a = cache.get(*scene, 0.1, 0.05);
  const Scene copy = *scene;
  EXPECT_EQ(cache.get(copy, 0.1, 0.05), a);   // a copy has the same contents
  EXPECT_NE(cache.get(copy, 0.1, 0.04), a);   // another resolution is another field
  scene->addSphere(0.1, Pose::Identity());
  EXPECT_NE(cache.get(*scene, 0.1, 0.05), a);  // an edit is another field
  std::vector<std::shared_ptr<const DistanceField>> got(4);
  const Scene edited = *scene;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) threads.emplace_back([&, t] { got[t] = cache.get(edited, 0.2, 0.05); });
  for (auto& t : threads) t.join();
  for (int t = 1; t < 4; ++t) EXPECT_EQ(got[t], got[0]);  // one build, shared
  EXPECT_LE(cache.size(), 4u);
}

ScenePtr manySpheres(unsigned seed) {
  auto scene = std::make_shared<Scene>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1500; ++i) {
    Pose pose = Pose::Identity();
    pose.translation() << 1.2 * u(rng), 1.2 * u(rng), 2.0 + 0.3 * u(rng);
    scene->addSphere(0.03, pose);
  }
  return scene;
}

TEST(DistanceFieldCache, AbandonedBuildsAreCancelledAndBuiltAgainOnDemand) {
  std::atomic<bool> stop{true};
  EXPECT_THROW(makeSceneDistanceField(*manySpheres(1), 0.1, 0.02, &stop), PlanningError);
  DistanceFieldCache cache(4);
  std::vector<ScenePtr> scenes = {manySpheres(1), manySpheres(2), manySpheres(3)};
  for (const ScenePtr& s : scenes)  // nobody waits: abandoned at once
    EXPECT_EQ(cache.get(*s, 0.1, 0.01, std::chrono::steady_clock::now()), nullptr);
  // The first two were cancelled when later builds started; asking again builds the field.
  const auto field = cache.get(*scenes[0], 0.1, 0.01);
  ASSERT_NE(field, nullptr);
  const auto direct = makeSceneDistanceField(*scenes[0], 0.1, 0.01);
  const Eigen::Vector3d p(0.1, -0.2, 2.05);
  EXPECT_EQ(field->value(p), direct->value(p));
  EXPECT_LE(cache.size(), 3u);
}

// The field is built inside the time budget: a scene whose field takes far longer to build
// than the budget returns TimeLimit at about the budget (the build goes on and is cached).
TEST(Plan, SdfBuildCountsInsideTheTimeLimit) {
  auto robot = robots::pointRobot(3);
  const ScenePtr scene = manySpheres(0);
  TrajectoryProblem p;
  p.robot = robot;
  p.scene = scene;
  p.start = Vector::Zero(3);
  p.goal = (Vector(3) << 0.5, 0.0, 0.0).finished();
  p.n_waypoints = 10;
  ChompOptions o;
  o.sdf_resolution = 0.01;
  o.time_limit_s = 0.02;
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = plan(p, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, PlanStatus::TimeLimit) << r.message;
  EXPECT_FALSE(r.success);
  EXPECT_LT(wall, o.time_limit_s + 1.0);
  EXPECT_NE(r.message.find("signed distance field"), std::string::npos) << r.message;
}

// Costs are stateless (core/cost.hpp): one legibility term, one obstacle term and one
// smoothness prior shared by four concurrent solves give the bits of four sequential solves.
TEST(Plan, OneCostObjectServesConcurrentSolvesBitForBit) {
  auto robot = robots::pointRobot(2);
  RowMatrix goals(2, 2);
  goals << 1.0, 0.3, 1.0, -0.3;
  auto observer = std::make_shared<Observer>(goals, std::make_shared<ConfigurationObservation>(2));
  const CostPtr legibility = std::make_shared<LegibilityCost>(observer, 0);
  const ScenePtr scene = sphereScene(0.5, -0.05, 0.0, 0.1);
  auto sdf = sharedDistanceFieldCache().get(*scene, 0.1, 0.02);
  const CostPtr obstacle = std::make_shared<ObstacleCost>(robot, sdf, 0.05);
  const CostPtr prior = std::make_shared<SmoothnessCost>(Metric::velocity(28));
  auto solve = [&](int k) {
    TrajectoryProblem p;
    p.robot = robot;
    p.start = Vector::Zero(2);
    p.goal = goals.row(0).transpose() * (1.0 + 0.1 * k);
    p.n_waypoints = 30;
    p.prior = prior;
    p.costs = {{legibility, 0.5}, {obstacle, 5.0}};
    ChompOptions o;
    o.eta = 1.0;
    o.max_iterations = 80;
    o.relative_tolerance = 1e-9;
    return plan(p, o);
  };
  std::vector<Result> sequential, concurrent(4);
  for (int k = 0; k < 4; ++k) sequential.push_back(solve(k));
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) threads.emplace_back([&, k] { concurrent[k] = solve(k); });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 4; ++k) {
    EXPECT_GE(sequential[k].iterations, 3) << sequential[k].message;
    EXPECT_GT((sequential[k].trajectory - straightLine(Vector::Zero(2), goals.row(0).transpose() * (1.0 + 0.1 * k), 30))
                  .cwiseAbs().maxCoeff(), 1e-2);  // legibility and the obstacle moved it
    EXPECT_EQ(sequential[k].iterations, concurrent[k].iterations);
    EXPECT_EQ((sequential[k].trajectory - concurrent[k].trajectory).cwiseAbs().maxCoeff(), 0.0) << k;
    EXPECT_EQ(sequential[k].cost_history.at("legibility"), concurrent[k].cost_history.at("legibility"));
  }
  // And a workspace from another cost is refused, not misread.
  auto wrong = prior->makeWorkspace();
  EXPECT_THROW(obstacle->value(straightLine(Vector::Zero(2), Vector::Ones(2), 30), *wrong), InvalidArgument);
}

}  // namespace
}  // namespace legible
