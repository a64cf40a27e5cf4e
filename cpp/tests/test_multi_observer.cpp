// Several observers (thesis Ch. 9 open problem): the expected, weighted and soft-min worst-case
// combinations of LEGIBILITY, their gradients against central differences, the soft-min's
// bounds and its limit T -> 0, and the max-min finding: the worst-case plan gives the less-
// served observer more legibility than either single-observer plan gives its less-served one.
#include <gtest/gtest.h>

#include "legible/observer/multi_observer_planning.hpp"
#include "legible/observer/observer_planning.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "observer_test_util.hpp"

using namespace legible;
using legible::testing::bumpyLine;
using legible::testing::costGradientError;
using legible::testing::vec;

namespace {

ObserverPtr observer2d(std::initializer_list<std::initializer_list<double>> goals, std::vector<Occluder> occ = {}) {
  RowMatrix g(static_cast<Eigen::Index>(goals.size()), 2);
  Eigen::Index r = 0;
  for (const auto& row : goals) g.row(r++) = vec(row).transpose();
  ObserverOptions o;
  o.occluders = std::move(occ);
  return std::make_shared<Observer>(g, std::make_shared<ConfigurationObservation>(2), o);
}

// Two people on opposite sides of the table: each sees the robot's target G = (0, 1) and the
// one distractor on their own side (the other is hidden from them by the table's centrepiece);
// person A also cannot see the hand while it is beyond y = 0.75 (a lamp).
struct Scenario {
  ObserverPtr a = observer2d({{0.0, 1.0}, {-0.3, 1.0}}, {{vec({-5, 0.75}), vec({5, 5})}});
  ObserverPtr b = observer2d({{0.0, 1.0}, {0.45, 0.9}});
  std::vector<ObserverPtr> both{a, b};
  std::vector<int> goals{0, 0};
};

}  // namespace

TEST(MultiObserver, CombinationsAndTheirGradients) {
  Scenario s;
  const Trajectory xi = bumpyLine(vec({0, 0}), vec({0, 1}), 25, 0.2, 3);
  const Vector w = vec({0.3, 0.7});
  MultiObserverLegibilityCost expected(s.both, s.goals, MultiObserverMode::Expected, w);
  MultiObserverLegibilityCost weighted(s.both, s.goals, MultiObserverMode::Weighted, w);
  MultiObserverLegibilityCost worst(s.both, s.goals, MultiObserverMode::Worst, w, 0.05);
  const Vector l = expected.legibilities(xi);
  EXPECT_NEAR(-expected.value(xi), w.dot(l) / w.sum(), 1e-14);
  EXPECT_NEAR(-weighted.value(xi), w.dot(l), 1e-14);
  const double soft = -worst.value(xi);
  EXPECT_GE(soft, l.minCoeff() - 1e-14);
  EXPECT_LE(soft, l.minCoeff() - 0.05 * std::log(w.minCoeff() / w.sum()) + 1e-14);
  for (Cost* c : std::initializer_list<Cost*>{&expected, &weighted, &worst})
    EXPECT_LT(costGradientError(*c, xi), 1e-5) << c->name();
  // T -> 0: the minimum; T -> inf: the expectation.
  MultiObserverLegibilityCost cold(s.both, s.goals, MultiObserverMode::Worst, w, 1e-6);
  MultiObserverLegibilityCost hot(s.both, s.goals, MultiObserverMode::Worst, w, 1e6);
  EXPECT_NEAR(-cold.value(xi), l.minCoeff(), 1e-5);
  EXPECT_NEAR(-hot.value(xi), w.dot(l) / w.sum(), 1e-6);
  EXPECT_THROW(MultiObserverLegibilityCost(s.both, {0}, MultiObserverMode::Worst), InvalidArgument);
  EXPECT_THROW(MultiObserverLegibilityCost(s.both, s.goals, MultiObserverMode::Worst, vec({0, 0})), InvalidArgument);
  EXPECT_THROW(MultiObserverLegibilityCost(s.both, s.goals, MultiObserverMode::Worst, {}, 0.0), InvalidArgument);
  EXPECT_THROW(multiObserverModeFromString("best"), InvalidArgument);
}

TEST(MultiObserver, WorstCasePlanServesTheLessServedObserverBetterThanEitherSinglePlan) {
  Scenario s;
  auto robot = robots::pointRobot(2);
  const Vector start = vec({0, 0}), goal = vec({0, 1});
  ObserverPlanOptions single;
  single.n_waypoints = 40;
  const double c_pred = planPredictable(robot, nullptr, start, goal, single).scores.at("smoothness");
  single.trust_region = 1.6 * c_pred;  // configuration observers: C is the smoothness cost
  const Result ra = planLegible(robot, nullptr, start, goal, s.a, 0, single);
  const Result rb = planLegible(robot, nullptr, start, goal, s.b, 0, single);
  ASSERT_TRUE(ra.success && rb.success);
  MultiObserverPlanOptions multi;
  multi.n_waypoints = 40;
  multi.trust_ratio = 1.6;
  multi.mode = MultiObserverMode::Worst;
  const Result rw = planLegibleMulti(robot, nullptr, start, goal, s.both, s.goals, multi);
  ASSERT_TRUE(rw.success) << toString(rw.status) << " " << rw.message;
  MultiObserverLegibilityCost score(s.both, s.goals, MultiObserverMode::Expected);
  const Vector la = score.legibilities(ra.trajectory), lb = score.legibilities(rb.trajectory);
  const Vector lw = score.legibilities(rw.trajectory);
  // Each single plan serves its own observer and costs the other one.
  EXPECT_GT(la(0), lb(0));
  EXPECT_GT(lb(1), la(1));
  EXPECT_GT(lw.minCoeff(), std::max(la.minCoeff(), lb.minCoeff()));
  EXPECT_NEAR(rw.scores.at("min_legibility"), lw.minCoeff(), 1e-12);
  for (int k = 0; k < 2; ++k)
    EXPECT_LE(rw.scores.at("cost_" + std::to_string(k)),
              1.6 * s.both[k]->cost(planPredictable(robot, nullptr, start, goal, single).trajectory) * (1 + 1e-5));
}
