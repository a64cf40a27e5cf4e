// One TrajectoryProblem, with its constraints, solved by four threads at once (issue 10):
// costs, constraints and step rules are stateless (cost.hpp, constraint.hpp, step_rule.hpp) and
// every solve owns its workspaces, so concurrent plan() calls on one shared problem give the
// same bits as the same calls in a row. The problem is legible motion on the WAM with the
// trust region C <= beta (a CostBoundConstraint, Eq. 6.12), an upright hand (Fig. 4.13) and a
// goal region (§4.2.3), all projected together (Eq. 4.16). A second test shares one step rule
// object (trust region, KKT projection) between concurrent solveChomp calls. `make test-tsan`
// runs both under ThreadSanitizer.
#include <gtest/gtest.h>

#include <thread>

#include "legible/chomp/plan.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "legible/constraints/constrained_chomp.hpp"
#include "legible/constraints/cost_bound_constraint.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/constraints/path_constraints.hpp"
#include "legible/observer/legibility_cost.hpp"
#include "legible/observer/observer.hpp"
#include "legible/observer/predictability.hpp"
#include "legible/observer/trust_region_step.hpp"
#include "legible/robot/builtin_robots.hpp"

using namespace legible;

namespace {

struct Shared {
  RobotModelPtr wam = robots::wam7();
  Vector start, goal;
  ObserverPtr observer;
  CostPtr predictability, legibility;
  ConstraintPtr upright;
};

Shared setup() {
  Shared s;
  s.start.resize(7);
  s.start << 0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0;
  RowMatrix goals(2, 7);
  goals.row(0) = s.start.transpose();
  goals(0, 0) += 0.8;
  goals.row(1) = s.start.transpose() + (Vector(7) << 0.4, 0.3, 0.0, -0.6, 0.0, 0.5, 0.0).finished().transpose();
  s.goal = goals.row(0).transpose();
  ObserverOptions o;
  o.weights = Vector::Constant(7, 3.0);
  s.observer = std::make_shared<Observer>(goals, std::make_shared<ConfigurationObservation>(7), o);
  s.predictability = std::make_shared<PredictabilityCost>(s.observer);
  s.legibility = std::make_shared<LegibilityCost>(s.observer, 0);
  // The hand axis that is vertical at the start stays vertical (turning about the base axis
  // keeps it so, so the straight line to goal 0 satisfies it).
  KinematicsData data(*s.wam);
  forwardKinematics(*s.wam, data, s.start);
  const Eigen::Vector3d tip_axis = data.link_poses[s.wam->tips().front()].linear().transpose() * Eigen::Vector3d::UnitZ();
  s.upright = std::make_shared<OrientationConstraint>(s.wam, tip_axis, Eigen::Vector3d::UnitZ());
  return s;
}

bool sameBits(const Result& a, const Result& b) {
  return a.status == b.status && a.iterations == b.iterations && a.trajectory.rows() == b.trajectory.rows() &&
         a.trajectory.cols() == b.trajectory.cols() && (a.trajectory.array() == b.trajectory.array()).all() &&
         a.constraint_violation == b.constraint_violation;
}

/// Runs `solve` sequentially twice and on four threads at once; every result must match the
/// first sequential one bit for bit.
template <typename Solve>
void expectSameBitsOnFourThreads(const Solve& solve) {
  const Result reference = solve();
  ASSERT_TRUE(sameBits(reference, solve()));
  std::vector<Result> results(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) threads.emplace_back([&, t] { results[t] = solve(); });
  for (auto& t : threads) t.join();
  for (int t = 0; t < 4; ++t) EXPECT_TRUE(sameBits(reference, results[t])) << "thread " << t;
}

ChompOptions budget() {
  ChompOptions options;
  options.max_iterations = 25;
  options.time_limit_s = 1e6;  // iteration-bounded, so the runs are deterministic
  return options;
}

}  // namespace

TEST(PlanThreads, OneProblemWithTrustRegionUprightAndGoalRegionOnFourThreads) {
  const Shared s = setup();
  TrajectoryProblem problem;
  problem.robot = s.wam;
  problem.start = s.start;
  problem.n_waypoints = 16;
  // A goal region around the hand's position at goal 0 (orientation free).
  KinematicsData data(*s.wam);
  forwardKinematics(*s.wam, data, s.goal);
  GoalRegion region;
  region.pose.translation() = data.link_poses[s.wam->tips().front()].translation();
  const double pi = 3.14159265358979323846;
  region.bounds << -0.03, 0.03, -0.03, 0.03, -0.03, 0.03, -pi, pi, -pi, pi, -pi, pi;
  problem.goal_set = {std::make_shared<GoalRegionConstraint>(s.wam, region)};
  problem.goal = s.goal;
  const double beta = 1.5 * s.predictability->value(straightLine(s.start, s.goal, problem.n_waypoints));
  problem.constraints = {std::make_shared<CostBoundConstraint>(s.predictability, beta, true), s.upright};
  problem.costs = {{s.legibility, 1.0}};
  const ChompOptions options = budget();
  const Result reference = plan(problem, options);
  EXPECT_GT(reference.iterations, 0) << reference.message;
  EXPECT_LE(reference.constraint_violation, 1e-6) << reference.message;
  expectSameBitsOnFourThreads([&] { return plan(problem, options); });
}

TEST(PlanThreads, OneStepRuleObjectServesFourConcurrentSolves) {
  const Shared s = setup();
  const Trajectory line = straightLine(s.start, s.goal, 16);
  const double beta = 1.5 * s.predictability->value(line);
  ChompProblem problem;
  problem.robot = s.wam;
  problem.initial = line;
  problem.extra_costs = {{s.legibility, 1.0}};
  const ChompOptions options = budget();
  problem.step_rule = std::make_shared<TrustRegionStep>(s.predictability, beta * (1 + 1e-9));
  expectSameBitsOnFourThreads([&] { return solveChomp(problem, options); });
  problem.step_rule = makeProjectionRule(*s.wam, {std::make_shared<CostBoundConstraint>(s.predictability, beta, true), s.upright},
                                         false, true, Projection::Kkt);
  expectSameBitsOnFourThreads([&] { return solveChomp(problem, options); });
}
