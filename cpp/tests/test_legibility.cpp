// The thesis's findings about legible motion (§6.1-6.2, Figs. 6.1-6.10), point robot.
#include <gtest/gtest.h>

#include <cmath>

#include "legible/robot/builtin_robots.hpp"
#include "legible/observer/legibility_cost.hpp"
#include "legible/observer/observer.hpp"
#include "legible/observer/observer_planning.hpp"
#include "legible/observer/predictability.hpp"
#include "legible/chomp/trajectory_init.hpp"

using namespace legible;

namespace {

const Vector kStart = Vector::Zero(2);

RowMatrix goalsAt(std::initializer_list<std::pair<double, double>> xy) {
  RowMatrix g(xy.size(), 2);
  int r = 0;
  for (auto [x, y] : xy) { g(r, 0) = x; g(r, 1) = y; ++r; }
  return g;
}

ObserverPtr observerFor(const RowMatrix& goals, ObserverOptions o = {}) {
  return std::make_shared<Observer>(goals, std::make_shared<ConfigurationObservation>(2), std::move(o));
}

// Signed offset of each waypoint from the chord start -> end, positive toward `side`.
Vector offsets(const Trajectory& xi, const Vector& side) {
  const Eigen::Vector2d s = xi.row(0).transpose(), e = xi.row(xi.rows() - 1).transpose();
  const Eigen::Vector2d d = (e - s).normalized();
  Eigen::Vector2d nrm(-d(1), d(0));
  if (nrm.dot(side.head<2>()) < 0) nrm = -nrm;
  Vector out(xi.rows());
  for (Eigen::Index i = 0; i < xi.rows(); ++i) out(i) = (xi.row(i).transpose() - s).dot(nrm);
  return out;
}

Result planFor(const RowMatrix& goals, int goal, std::optional<double> beta_factor, int iterations = 300,
               ObserverOptions o = {}, ScenePtr scene = nullptr) {
  auto obs = observerFor(goals, std::move(o));
  ObserverPlanOptions opt;
  opt.n_waypoints = 60;
  const Vector goal_q = goals.row(goal).transpose();
  const Trajectory straight = straightLine(kStart, goal_q, opt.n_waypoints);
  if (beta_factor) opt.trust_region = *beta_factor * obs->cost(straight);
  opt.optimizer.max_iterations = iterations;
  if (!beta_factor) opt.optimizer.relative_tolerance = 0.0;
  return planLegible(robots::pointRobot(2), scene, kStart, goal_q, obs, goal, opt);
}

}  // namespace

// Fig. 6.1: the legible trajectory bends away from the other goal, LEGIBILITY rises over the
// iterations, and the straight (predictable) line is the more predictable of the two.
TEST(LegibilityFindings, Fig61ExaggeratesAwayFromOtherGoal) {
  const RowMatrix goals = goalsAt({{0.4, 1.0}, {-0.4, 1.0}});
  const Result r = planFor(goals, 0, 1.3);
  ASSERT_EQ(r.status == PlanStatus::TrustRegionInfeasible, false) << r.message;
  const Vector away = (goals.row(0) - goals.row(1)).transpose();
  const Vector off = offsets(r.trajectory, away);
  EXPECT_GT(off.maxCoeff(), 0.03);
  EXPECT_GT(off.minCoeff(), -1e-9);  // never toward the other goal
  auto obs = observerFor(goals);
  const Trajectory straight = straightLine(kStart, goals.row(0).transpose(), 60);
  EXPECT_GT(r.scores.at("legibility"), legibilityScore(*obs, straight, 0, TimeWeighting::linear()) + 0.02);
  EXPECT_GT(predictability(*obs, straight), r.scores.at("predictability"));
  const auto& h = r.cost_history.at("legibility");  // -LEGIBILITY per iteration
  ASSERT_GT(h.size(), 3u);
  EXPECT_LT(h.back(), h.front() - 0.02);
  EXPECT_TRUE(r.success);
}

// Figs. 6.4 and 6.5: more ambiguous scenes (closer goals) and smaller scales need larger
// departures from the predictable trajectory (same number of iterations, no trust region).
TEST(LegibilityFindings, Fig64Fig65AmbiguityAndScale) {
  auto departure = [](const RowMatrix& goals, int iterations) {
    const Result r = planFor(goals, 0, std::nullopt, iterations);
    const double reach = goals.row(0).norm();
    return offsets(r.trajectory, (goals.row(0) - goals.row(1)).transpose()).maxCoeff() / reach;
  };
  const double far = departure(goalsAt({{0.5, 1.0}, {-0.5, 1.0}}), 60);
  const double close = departure(goalsAt({{0.2, 1.0}, {-0.2, 1.0}}), 60);
  EXPECT_GT(close, far);
  const double large = departure(goalsAt({{0.4, 1.0}, {-0.4, 1.0}}), 60);
  const double small = departure(goalsAt({{0.2, 0.5}, {-0.2, 0.5}}), 60);
  EXPECT_GT(small, large);
}

// Fig. 6.6: an f(t) weighted toward the start moves the exaggeration earlier.
TEST(LegibilityFindings, Fig66EarlierWeightingExaggeratesEarlier) {
  const RowMatrix goals = goalsAt({{0.4, 1.0}, {-0.4, 1.0}});
  auto peak = [&](TimeWeighting w) {
    ObserverOptions o;
    o.weighting = w;
    const Result r = planFor(goals, 0, 1.3, 300, o);
    Eigen::Index arg;
    offsets(r.trajectory, (goals.row(0) - goals.row(1)).transpose()).maxCoeff(&arg);
    return static_cast<double>(arg) / (r.trajectory.rows() - 1);
  };
  const double t_early = peak(TimeWeighting::exponential(8.0));
  const double t_flat = peak(TimeWeighting::constant());
  EXPECT_LT(t_early, t_flat - 0.05);
}

// Fig. 6.7: with three goals in a row, the middle goal's legible trajectory stays close to the
// predictable one, while an outer goal's departs.
TEST(LegibilityFindings, Fig67MiddleGoalStaysPredictable) {
  const RowMatrix goals = goalsAt({{-0.5, 1.0}, {0.0, 1.0}, {0.5, 1.0}});
  const Result middle = planFor(goals, 1, 1.3);
  const Result outer = planFor(goals, 2, 1.3);
  const double dev_middle = middle.trajectory.col(0).cwiseAbs().maxCoeff();
  Vector side(2);
  side << 1, 0;
  const double dev_outer = offsets(outer.trajectory, side).maxCoeff();
  EXPECT_LT(dev_middle, 0.3 * dev_outer);
  EXPECT_LT(dev_middle, 0.02);
}

// §6.2: without a trust region C keeps growing; with one C <= beta holds and the legibility
// reached does not decrease as beta grows (beta over the predictable cost + 0, 10 .. 320 in
// units of C_pred / 100, the geometric sweep of §6.3).
TEST(LegibilityFindings, Sec62TrustRegionBoundsC) {
  const RowMatrix goals = goalsAt({{0.4, 1.0}, {-0.4, 1.0}});
  const Result free_run = planFor(goals, 0, std::nullopt, 200);
  const auto& c = free_run.cost_history.at("predictability_cost");
  ASSERT_GT(c.size(), 100u);
  for (std::size_t i = 20; i < c.size(); i += 20) EXPECT_GT(c[i], c[i - 20]);
  auto obs = observerFor(goals);
  const double c_pred = obs->cost(straightLine(kStart, goals.row(0).transpose(), 60));
  double last = -1.0;
  for (double b : {0.0, 10.0, 20.0, 40.0, 80.0, 160.0, 320.0}) {
    const double factor = 1.0 + b / 100.0;
    const Result r = planFor(goals, 0, factor);
    EXPECT_NE(r.status, PlanStatus::TrustRegionInfeasible) << b;
    EXPECT_LE(r.scores.at("cost"), factor * c_pred * (1 + 1e-9)) << b;
    EXPECT_GE(r.scores.at("legibility"), last - 1e-4) << b;
    last = r.scores.at("legibility");
  }
  EXPECT_GT(c.back(), 4.2 * c_pred);  // the unconstrained run left even the widest region
}

TEST(LegibilityFindings, BetaBelowPredictableIsInfeasible) {
  const RowMatrix goals = goalsAt({{0.4, 1.0}, {-0.4, 1.0}});
  const Result r = planFor(goals, 0, 0.5);
  EXPECT_EQ(r.status, PlanStatus::TrustRegionInfeasible);
  EXPECT_FALSE(r.success);
  const Trajectory straight = straightLine(kStart, goals.row(0).transpose(), 60);
  EXPECT_LT((r.trajectory - straight).cwiseAbs().maxCoeff(), 1e-6);
  auto obs = observerFor(goals);
  ObserverPlanOptions opt;
  opt.trust_region = -1.0;
  EXPECT_THROW(planLegible(robots::pointRobot(2), nullptr, kStart, goals.row(0).transpose(), obs, 0, opt),
               InvalidArgument);
  EXPECT_THROW(planLegible(robots::pointRobot(2), nullptr, kStart, goals.row(0).transpose(), obs, 5, {}),
               InvalidArgument);
}

// Fig. 3.13 / 6.8: a wall that is not a goal does not stop the exaggeration toward it; the
// trajectory bends toward the wall and stays collision-free (Eq. 6.11 with U_obs).
TEST(LegibilityFindings, Fig613ExaggeratesTowardWall) {
  const RowMatrix goals = goalsAt({{0.4, 1.0}, {-0.4, 1.0}});
  auto scene = std::make_shared<Scene>();
  Pose wall = Pose::Identity();
  wall.translation() << 0.75, 0.5, 0.0;
  scene->addBox(Eigen::Vector3d(0.1, 1.2, 1.0), wall, "wall");
  const Result r = planFor(goals, 0, 1.3, 300, {}, scene);
  EXPECT_TRUE(r.collision_free);
  EXPECT_GT(offsets(r.trajectory, (goals.row(0) - goals.row(1)).transpose()).maxCoeff(), 0.03);
  EXPECT_LT(r.trajectory.col(0).maxCoeff(), 0.7 - 0.05 + 1e-6);  // the point's radius clears the wall
}

// Multi-start keeps the best of several local optima (Fig. 6.9): never worse than one start.
TEST(LegibilityFindings, Fig69MultiStartNeverWorse) {
  const RowMatrix goals = goalsAt({{0.4, 1.0}, {-0.4, 1.0}, {0.1, 1.2}});
  auto obs = observerFor(goals);
  ObserverPlanOptions opt;
  opt.n_waypoints = 40;
  opt.trust_region = 1.5 * obs->cost(straightLine(kStart, goals.row(0).transpose(), 40));
  const Result one = planLegible(robots::pointRobot(2), nullptr, kStart, goals.row(0).transpose(), obs, 0, opt);
  opt.multi_start = 3;
  const Result many = planLegible(robots::pointRobot(2), nullptr, kStart, goals.row(0).transpose(), obs, 0, opt);
  EXPECT_GE(many.scores.at("legibility"), one.scores.at("legibility") - 1e-9);
  const Result again = planLegible(robots::pointRobot(2), nullptr, kStart, goals.row(0).transpose(), obs, 0, opt);
  EXPECT_EQ((again.trajectory - many.trajectory).cwiseAbs().maxCoeff(), 0.0);  // deterministic
}
