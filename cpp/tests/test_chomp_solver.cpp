// solveChomp (§4.1.3): Lemma 1 and the exact natural-gradient step, the two basins of
// Fig. 4.15, a WAM problem verified by FCL and bit-identical on repeat, joint limits, goal-free
// rows, extra costs, and the bad-input list.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "legible/robot/builtin_robots.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "test_util.hpp"

namespace legible {
namespace {

using test::at;

Vector vec(std::initializer_list<double> v) {
  Vector out(v.size());
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

/// A perturbed straight line: a smooth bump plus noise on the interior rows.
Trajectory perturbedLine(const Vector& s, const Vector& e, int n, unsigned seed) {
  Trajectory xi = straightLine(s, e, n);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-0.2, 0.2);
  for (int i = 1; i + 1 < n; ++i)
    for (int j = 0; j < xi.cols(); ++j) xi(i, j) += uni(gen) + 0.3 * std::sin(M_PI * i / (n - 1.0));
  return xi;
}

TEST(ChompSolver, Lemma1OneNaturalGradientStepWithUnitStepReturnsTheLine) {
  for (auto robot : {robots::pointRobot(2), robots::wam7()}) {
    const int dof = robot->dof();
    Vector s = Vector::Zero(dof), e = Vector::Constant(dof, 0.4);
    s[0] = -0.5;
    ChompProblem problem;
    problem.robot = robot;
    problem.initial = perturbedLine(s, e, 40, 7);
    ChompOptions options;
    options.eta = 1.0;
    options.max_iterations = 1;
    const Result r = solveChomp(problem, options);
    EXPECT_EQ(r.iterations, 1);
    EXPECT_LT((r.trajectory - straightLine(s, e, 40)).cwiseAbs().maxCoeff(), 1e-10) << robot->name();
    EXPECT_TRUE(r.success);
    // The straight line at constant speed is the optimum: its cost is 1/2 |e - s|^2.
    EXPECT_NEAR(r.cost_history.at("smoothness").back(), 0.5 * (e - s).squaredNorm(), 1e-10);
  }
}

TEST(ChompSolver, Lemma1SmallStepsConvergeToTheLine) {
  auto robot = robots::pointRobot(2);
  const Vector s = vec({-1.0, 0.0}), e = vec({1.0, 0.5});
  ChompProblem problem;
  problem.robot = robot;
  problem.initial = perturbedLine(s, e, 30, 3);
  ChompOptions options;
  options.eta = 3.0;
  options.relative_tolerance = 0.0;
  options.max_iterations = 200;
  const Result r = solveChomp(problem, options);
  EXPECT_LT((r.trajectory - straightLine(s, e, 30)).cwiseAbs().maxCoeff(), 1e-8);
  const auto& h = r.cost_history.at("total");
  for (std::size_t k = 1; k < h.size(); ++k) EXPECT_LE(h[k], h[k - 1] + 1e-12);
}

TEST(ChompSolver, Figure415TwoBasinsGiveTwoLocalOptima) {
  // One obstacle slightly above the line from start to goal: initialised to the left (above)
  // or to the right (below), CHOMP ends in two different collision-free optima.
  auto robot = robots::pointRobot(2, 0.05);
  auto scene = std::make_shared<Scene>();
  scene->addSphere(0.3, at(0.0, 0.04, 0.0));
  const Vector s = vec({-1.0, 0.0}), e = vec({1.0, 0.0});
  const int n = 50;
  Result results[2];
  for (int side = 0; side < 2; ++side) {
    ChompProblem problem;
    problem.robot = robot;
    problem.scene = scene;
    problem.initial = straightLine(s, e, n);
    for (int i = 1; i + 1 < n; ++i)
      problem.initial(i, 1) = (side == 0 ? 1.0 : -1.0) * 0.25 * std::sin(M_PI * i / (n - 1.0));
    ChompOptions options;
    options.epsilon = 0.15;
    results[side] = solveChomp(problem, options);
    EXPECT_TRUE(results[side].collision_free) << "side " << side << ": " << results[side].message;
  }
  EXPECT_GT(results[0].trajectory(n / 2, 1), 0.04 + 0.35);
  EXPECT_LT(results[1].trajectory(n / 2, 1), 0.04 - 0.35);
  const double c0 = results[0].cost_history.at("total").back();
  const double c1 = results[1].cost_history.at("total").back();
  EXPECT_GT(c0, c1 * 1.05);  // going around the far side of the obstacle costs more
}

TEST(ChompSolver, WamAroundABoxIsCollisionFreeAndDeterministic) {
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>();
  const Vector s = vec({-1.2, 0.7, 0.0, 1.3, 0.0, 0.4, 0.0});
  const Vector e = vec({1.2, 0.7, 0.0, 1.3, 0.0, 0.4, 0.0});
  scene->addBox(Eigen::Vector3d(0.2, 0.2, 0.3), at(0.7, 0.0, 0.15), "box");
  CollisionChecker checker(robot, scene);
  const Trajectory line = straightLine(s, e, 60);
  ASSERT_FALSE(checker.checkPath(line, 0.01).collision_free) << "the box must block the straight line";
  ChompProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.initial = line;
  ChompOptions options;
  const Result a = solveChomp(problem, options);
  const Result b = solveChomp(problem, options);
  ASSERT_TRUE(a.success) << a.message;
  EXPECT_TRUE(checker.checkPath(a.trajectory, 0.005).collision_free);
  EXPECT_GT(a.min_clearance, 0.0);
  EXPECT_GT(a.time_to_first_feasible_s, 0.0);
  EXPECT_GT(a.path_length, (e - s).norm() - 1e-9);
  EXPECT_TRUE(a.trajectory == b.trajectory);  // bit-identical
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.cost_history, b.cost_history);
  const Vector lo = robot->lowerLimits(), hi = robot->upperLimits();
  for (int i = 0; i < a.trajectory.rows(); ++i)
    for (int j = 0; j < 7; ++j) {
      EXPECT_GE(a.trajectory(i, j), lo[j]);
      EXPECT_LE(a.trajectory(i, j), hi[j]);
    }
}

TEST(ChompSolver, JointLimitsHoldWhenTheObstaclePushesOutward) {
  auto robot = robots::pointRobot(2, 0.05, 0.5);
  auto scene = std::make_shared<Scene>();
  scene->addSphere(0.15, at(0.0, 0.3, 0.0));
  ChompProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.initial = straightLine(vec({-0.45, 0.35}), vec({0.45, 0.35}), 40);
  for (int i = 1; i < 39; ++i) problem.initial(i, 1) += 0.1 * std::sin(M_PI * i / 39.0);
  ChompOptions options;
  const Result r = solveChomp(problem, options);
  EXPECT_LE(r.trajectory.col(1).maxCoeff(), 0.5);
  EXPECT_GE(r.trajectory.col(1).minCoeff(), -0.5);
  EXPECT_GT(r.trajectory.col(1).maxCoeff(), 0.5 - 1e-6);  // the obstacle pushed it to the limit
}

TEST(ChompSolver, FreeGoalRowMovesWithoutObstacles) {
  // With the last row free and only the velocity prior, the optimum is to stay at the start.
  auto robot = robots::pointRobot(2);
  ChompProblem problem;
  problem.robot = robot;
  problem.free_goal = true;
  problem.initial = straightLine(vec({0.0, 0.0}), vec({1.0, 1.0}), 20);
  ChompOptions options;
  options.eta = 1.0;
  options.max_iterations = 1;
  const Result r = solveChomp(problem, options);
  EXPECT_LT(r.trajectory.cwiseAbs().maxCoeff(), 1e-10);
}

/// Pulls the middle waypoint towards a target: 1/2 |xi_mid - target|^2.
class PullCost : public Cost {
 public:
  explicit PullCost(Vector target) : target_(std::move(target)) {}
  std::string name() const override { return "pull"; }
  using Cost::value;
  using Cost::valueAndGradient;
  double value(const Trajectory& xi, CostWorkspace&) const override {
    return 0.5 * (xi.row(xi.rows() / 2).transpose() - target_).squaredNorm();
  }
  double valueAndGradient(const Trajectory& xi, Trajectory& g, CostWorkspace&) const override {
    g.setZero(xi.rows(), xi.cols());
    g.row(xi.rows() / 2) = xi.row(xi.rows() / 2) - target_.transpose();
    return value(xi);
  }

 private:
  Vector target_;
};

TEST(ChompSolver, ExtraCostsPlugInAndAreRecorded) {
  auto robot = robots::pointRobot(2);
  ChompProblem problem;
  problem.robot = robot;
  problem.initial = straightLine(vec({-1.0, 0.0}), vec({1.0, 0.0}), 21);
  problem.extra_costs.push_back({std::make_shared<PullCost>(vec({0.0, 1.0})), 10.0});
  const Result r = solveChomp(problem, ChompOptions{});
  ASSERT_EQ(r.cost_history.count("pull"), 1u);
  EXPECT_EQ(r.cost_history.at("pull").size(), r.cost_history.at("total").size());
  EXPECT_GT(r.trajectory(10, 1), 0.3);
  EXPECT_LT(r.cost_history.at("total").back(), r.cost_history.at("total").front());
}

TEST(ChompSolver, SeededRestartsAreReproducibleAndHelpShortRuns) {
  // Two iterations cannot bend the straight line out of the disc; smooth random restarts
  // (perturbation up to 0.8) start some runs in the free space beside it.
  auto robot = robots::pointRobot(2, 0.05);
  auto scene = std::make_shared<Scene>();
  scene->addSphere(0.3, at(0.0, 0.0, 0.0));
  ChompProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.initial = straightLine(vec({-1.0, 0.0}), vec({1.0, 0.0}), 40);
  ChompOptions options;
  options.max_iterations = 2;
  options.perturbation = 0.8;
  const Result plain = solveChomp(problem, options);
  EXPECT_FALSE(plain.success);
  options.restarts = 8;
  options.seed = 11;
  const Result a = solveChomp(problem, options);
  const Result b = solveChomp(problem, options);
  EXPECT_TRUE(a.success) << a.message;
  EXPECT_GT(a.iterations, plain.iterations);
  EXPECT_TRUE(a.trajectory == b.trajectory);
  options.seed = 12;
  const Result c = solveChomp(problem, options);
  EXPECT_TRUE(c.success);
  EXPECT_FALSE(c.trajectory == a.trajectory);
}

TEST(ChompSolver, StoppingRules) {
  auto robot = robots::pointRobot(2, 0.05);
  auto scene = std::make_shared<Scene>();
  scene->addSphere(0.3, at(0.0, 0.04, 0.0));
  ChompProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.initial = straightLine(vec({-1.0, 0.0}), vec({1.0, 0.0}), 40);
  for (int i = 1; i < 39; ++i) problem.initial(i, 1) = -0.25 * std::sin(M_PI * i / 39.0);
  ChompOptions options;
  options.time_limit_s = 1e-9;
  EXPECT_EQ(solveChomp(problem, options).status, PlanStatus::TimeLimit);
  options = ChompOptions{};
  options.relative_tolerance = 0.0;
  options.max_iterations = 7;
  const Result capped = solveChomp(problem, options);
  EXPECT_EQ(capped.status, PlanStatus::IterationLimit);
  EXPECT_EQ(capped.iterations, 7);
  options = ChompOptions{};
  options.stop_when_feasible = true;
  const Result first = solveChomp(problem, options);
  const Result full = solveChomp(problem, ChompOptions{});
  ASSERT_TRUE(first.success && full.success);
  EXPECT_LT(first.iterations, full.iterations);
  EXPECT_EQ(full.status, PlanStatus::Converged);
}

TEST(ChompSolver, BadInputThrowsNamingTheArgument) {
  auto robot = robots::pointRobot(2, 0.05, 1.0);
  auto solve = [&](Trajectory initial, ChompOptions o = {}, std::optional<Metric> metric = {}) {
    ChompProblem p;
    p.robot = robot;
    p.initial = std::move(initial);
    p.metric = metric;
    return solveChomp(p, o);
  };
  const Trajectory ok = straightLine(vec({-0.5, 0.0}), vec({0.5, 0.0}), 10);
  EXPECT_THROW(solve(Trajectory::Zero(10, 3)), InvalidArgument);  // dof mismatch
  Trajectory nan = ok;
  nan(4, 1) = std::nan("");
  EXPECT_THROW(solve(nan), InvalidArgument);
  EXPECT_THROW(solve(ok.topRows(2)), InvalidArgument);  // N < 3
  Trajectory outside = ok;
  outside(0, 0) = -2.0;
  try {
    solve(outside);
    ADD_FAILURE() << "start outside the limits accepted";
  } catch (const InvalidArgument& err) {
    EXPECT_NE(std::string(err.what()).find("start"), std::string::npos) << err.what();
  }
  Trajectory goal_outside = ok;
  goal_outside(9, 1) = 1.5;
  EXPECT_THROW(solve(goal_outside), InvalidArgument);
  EXPECT_THROW(solve(ok, {}, Metric::velocity(5)), InvalidArgument);  // wrong metric size
  ChompOptions bad;
  bad.eta = 0.0;
  EXPECT_THROW(solve(ok, bad), InvalidArgument);
  EXPECT_THROW(solveChomp(ChompProblem{}, ChompOptions{}), InvalidArgument);  // null robot
}

TEST(ChompSolver, StartInCollisionIsAStatus) {
  auto robot = robots::pointRobot(2);
  auto scene = std::make_shared<Scene>();
  scene->addSphere(0.2, at(-1.0, 0.0, 0.0));
  ChompProblem p;
  p.robot = robot;
  p.scene = scene;
  p.initial = straightLine(vec({-1.0, 0.0}), vec({1.0, 0.0}), 10);
  const Result r = solveChomp(p, ChompOptions{});
  EXPECT_EQ(r.status, PlanStatus::StartInCollision);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.iterations, 0);
  p.initial = straightLine(vec({1.0, 0.0}), vec({-1.0, 0.0}), 10);
  EXPECT_EQ(solveChomp(p, ChompOptions{}).status, PlanStatus::GoalInCollision);
}

}  // namespace
}  // namespace legible
