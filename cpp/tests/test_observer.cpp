// Observer goal inference in configuration space (thesis Eqs. 3.11-3.18) and its scores.
#include <gtest/gtest.h>

#include <cmath>

#include "legible/observer/deception_cost.hpp"
#include "legible/observer/legibility_cost.hpp"
#include "legible/observer/observer.hpp"
#include "legible/observer/predictability.hpp"
#include "observer_test_util.hpp"

using namespace legible;
using legible::testing::bumpyLine;
using legible::testing::costGradientError;

namespace {

RowMatrix twoGoals(double spread = 0.5, double reach = 1.0) {
  RowMatrix g(2, 2);
  g << reach, spread, reach, -spread;
  return g;
}

ObserverPtr configObserver(const RowMatrix& goals, ObserverOptions options = {}) {
  return std::make_shared<Observer>(goals, std::make_shared<ConfigurationObservation>(goals.cols()),
                                    std::move(options));
}

Trajectory line(const Vector& a, const Vector& b, int n) {
  Trajectory t(n, a.size());
  for (int i = 0; i < n; ++i) t.row(i) = (a + (b - a) * (double(i) / (n - 1))).transpose();
  return t;
}

}  // namespace

// V_G(y, t_i) = ||G - y||_W^2 / (2 (1 - t_i)) is the cost of the optimal discrete suffix: the
// straight line from y at waypoint i to G in N - 1 - i equal steps (Eq. 3.18's value function).
TEST(ObserverValueFunction, EqualsOptimalDiscreteSuffixCost) {
  ObserverOptions opt;
  opt.weights = Vector(2);
  opt.weights << 2.0, 0.5;
  const auto obs = configObserver(twoGoals(), opt);
  const int n = 40;
  const Trajectory prefix = bumpyLine(Vector::Zero(2), Vector::Constant(2, 0.4), n, 0.3, 3);
  for (int i : {1, 7, 20, 38}) {
    for (int g = 0; g < 2; ++g) {
      Trajectory full = prefix;
      const Vector y = prefix.row(i).transpose();
      const Vector goal = obs->goals().row(g).transpose();
      for (int k = i; k < n; ++k) full.row(k) = (y + (goal - y) * double(k - i) / (n - 1 - i)).transpose();
      const Trajectory head = full.topRows(i + 1);
      // C of the head measured with the full trajectory's dt:
      double head_cost = 0.0;
      for (int k = 0; k < i; ++k)
        head_cost += 0.5 * ((head.row(k + 1) - head.row(k)).array().square() * opt.weights.transpose().array()).sum() * (n - 1);
      const double suffix = obs->cost(full) - head_cost;
      const double t = double(i) / (n - 1);
      EXPECT_NEAR(obs->valueFunction(y, g, t), suffix, 1e-9 * std::max(1.0, suffix));
      // Any other suffix to G costs more (the straight line is optimal).
      Trajectory bent = full;
      if (n - 1 - i >= 2) {
        bent(i + 1, 0) += 0.01;
        EXPECT_GT(obs->cost(bent), obs->cost(full));
      }
    }
  }
}

TEST(ObserverInference, RowsSumToOneStartAtPriorEndOneHot) {
  ObserverOptions opt;
  opt.prior = Vector(3);
  opt.prior << 1.0, 2.0, 1.0;
  RowMatrix goals(3, 2);
  goals << 1, 0.5, 1, 0, 1, -0.5;
  const auto obs = configObserver(goals, opt);
  const Trajectory xi = line(Vector::Zero(2), goals.row(2).transpose(), 50);
  const RowMatrix p = obs->goalProbabilities(xi);
  ASSERT_EQ(p.rows(), 50);
  ASSERT_EQ(p.cols(), 3);
  for (int i = 0; i < 50; ++i) EXPECT_NEAR(p.row(i).sum(), 1.0, 1e-12);
  EXPECT_NEAR(p(0, 1), 0.5, 1e-12);  // the prior, normalised
  EXPECT_NEAR(p(49, 2), 1.0, 1e-12);  // t = 1 limit: the reached goal
  EXPECT_GT(p(40, 2), p(10, 2));      // confidence grows along the straight line
  const RowMatrix logp = obs->logGoalProbabilities(xi);
  EXPECT_NEAR(std::exp(logp(25, 0)), p(25, 0), 1e-12);
}

TEST(ObserverInference, OneGoalGivesOne) {
  RowMatrix goals(1, 2);
  goals << 1, 1;
  const auto obs = configObserver(goals);
  const RowMatrix p = obs->goalProbabilities(bumpyLine(Vector::Zero(2), Vector::Ones(2), 30, 0.5, 1));
  EXPECT_TRUE(((p.array() - 1.0).abs() < 1e-12).all());
}

TEST(ObserverInference, FarAndNearGoalsStayFinite) {
  for (double scale : {1e3, 1e-3}) {
    const RowMatrix goals = twoGoals(0.5 * scale, scale);
    const auto obs = configObserver(goals);
    const Trajectory xi = bumpyLine(Vector::Zero(2), goals.row(0).transpose(), 100, 0.2 * scale, 2);
    const RowMatrix p = obs->goalProbabilities(xi);
    EXPECT_TRUE(p.allFinite()) << scale;
    for (int i = 0; i < 100; ++i) EXPECT_NEAR(p.row(i).sum(), 1.0, 1e-12);
    LegibilityCost leg(obs, 0);
    Trajectory g;
    EXPECT_TRUE(std::isfinite(leg.valueAndGradient(xi, g)));
    EXPECT_TRUE(g.allFinite());
  }
}

// Eq. 3.18 written out by hand for one waypoint.
TEST(ObserverInference, MatchesEquation318) {
  const RowMatrix goals = twoGoals();
  const auto obs = configObserver(goals);
  const Trajectory xi = bumpyLine(Vector::Zero(2), goals.row(0).transpose(), 21, 0.2, 5);
  const RowMatrix p = obs->goalProbabilities(xi);
  const int i = 8;
  const double t = i / 20.0;
  double num[2];
  for (int g = 0; g < 2; ++g) {
    const Vector G = goals.row(g).transpose();
    const double vs = 0.5 * (G - xi.row(0).transpose()).squaredNorm();
    const double vq = 0.5 * (G - xi.row(i).transpose()).squaredNorm() / (1 - t);
    num[g] = std::exp(vs - vq) * 0.5;
  }
  EXPECT_NEAR(p(i, 0), num[0] / (num[0] + num[1]), 1e-12);
}

TEST(ObserverScores, PredictabilityIsExpMinusC) {
  const auto obs = configObserver(twoGoals());
  const Trajectory straight = line(Vector::Zero(2), obs->goals().row(0).transpose(), 30);
  // C of a straight line = ||G - S||^2 / 2 (independent of N).
  EXPECT_NEAR(obs->cost(straight), 0.5 * obs->goals().row(0).squaredNorm(), 1e-12);
  EXPECT_NEAR(predictability(*obs, straight), std::exp(-obs->cost(straight)), 1e-15);
  EXPECT_NEAR(logPredictability(*obs, straight), -obs->cost(straight), 1e-15);
}

TEST(ObserverScores, FirstConfidentTime) {
  const auto obs = configObserver(twoGoals());
  const Trajectory straight = line(Vector::Zero(2), obs->goals().row(0).transpose(), 101);
  const double t = firstConfidentTime(*obs, straight, 0, 0.8);
  const RowMatrix p = obs->goalProbabilities(straight);
  const int i = static_cast<int>(std::lround(t * 100));
  EXPECT_GT(p(i, 0), 0.8);
  EXPECT_LE(p(i - 1, 0), 0.8);
}

TEST(ObserverGradients, LegibilityMatchesFiniteDifferences) {
  RowMatrix goals(3, 3);
  goals << 1, 0.4, 0.2, 1, -0.3, 0.1, 0.8, 0.0, -0.5;
  ObserverOptions opt;
  opt.prior = Vector(3);
  opt.prior << 0.2, 0.5, 0.3;
  opt.weights = Vector(3);
  opt.weights << 1.0, 2.0, 0.7;
  const auto obs = configObserver(goals, opt);
  for (unsigned seed = 0; seed < 4; ++seed) {
    const Trajectory xi = bumpyLine(Vector::Zero(3), goals.row(seed % 3).transpose(), 25, 0.3, seed);
    for (auto w : {TimeWeighting::linear(), TimeWeighting::exponential(2.0), TimeWeighting::constant()}) {
      LegibilityCost leg(obs, static_cast<int>(seed % 3), w);
      EXPECT_LT(costGradientError(leg, xi), 1e-5) << "seed " << seed << " " << w.name();
    }
  }
}

TEST(ObserverGradients, PredictabilityMatchesFiniteDifferences) {
  ObserverOptions opt;
  opt.weights = Vector(2);
  opt.weights << 3.0, 0.5;
  const auto obs = configObserver(twoGoals(), opt);
  PredictabilityCost c(obs);
  const Trajectory xi = bumpyLine(Vector::Zero(2), Vector::Ones(2), 30, 0.4, 9);
  EXPECT_LT(costGradientError(c, xi), 1e-5);
}

TEST(ObserverGradients, DeceptionMatchesFiniteDifferences) {
  RowMatrix goals(3, 2);
  goals << 1, 0.5, 1, -0.5, 0.6, 0.9;
  const auto obs = configObserver(goals);
  for (auto s : {DeceptionStrategy::Decoy, DeceptionStrategy::Switching, DeceptionStrategy::Ambiguity,
                 DeceptionStrategy::MaxEntropy}) {
    for (unsigned seed = 0; seed < 3; ++seed) {
      DeceptionCost cost(obs, s, 0, 1);
      const Trajectory xi = bumpyLine(Vector::Zero(2), goals.row(0).transpose(), 24, 0.3, 20 + seed);
      EXPECT_LT(costGradientError(cost, xi), 1e-5) << toString(s) << " seed " << seed;
    }
  }
}

TEST(ObserverOcclusion, BeliefFreezesAtLastVisibleWaypoint) {
  ObserverOptions opt;
  Occluder box;
  box.lower = Vector(2);
  box.upper = Vector(2);
  box.lower << 0.3, -5;
  box.upper << 0.6, 5;
  opt.occluders.push_back(box);
  const RowMatrix goals = twoGoals();
  const auto obs = configObserver(goals, opt);
  const auto open = configObserver(goals);
  const Trajectory xi = bumpyLine(Vector::Zero(2), goals.row(0).transpose(), 51, 0.2, 4);
  const RowMatrix p = obs->goalProbabilities(xi);
  const RowMatrix q = open->goalProbabilities(xi);
  const std::vector<bool> vis = obs->visibility(xi);
  int last_visible = 0, hidden = 0;
  for (int i = 0; i < 51; ++i) {
    if (vis[i]) {
      EXPECT_NEAR(p(i, 0), q(i, 0), 1e-12);  // the quadratic C's belief depends on y_i only
      last_visible = i;
    } else {
      ++hidden;
      EXPECT_EQ(p(i, 0), p(last_visible, 0));
    }
  }
  EXPECT_GT(hidden, 5);
  // The gradient ignores hidden waypoints (the mask is held fixed) and matches central
  // differences on a trajectory whose waypoints are away from the box faces.
  LegibilityCost leg(obs, 0);
  Trajectory g;
  leg.valueAndGradient(xi, g);
  for (int i = 1; i < 50; ++i)
    if (!vis[i]) {
      EXPECT_EQ(g.row(i).norm(), 0.0);
    }
  EXPECT_LT(costGradientError(leg, xi, 1e-7), 1e-5);
}

TEST(ObserverInput, BadInputThrowsNamingTheArgument) {
  auto model = std::make_shared<ConfigurationObservation>(2);
  auto expectThrow = [](auto&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no exception for " << needle;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectThrow([&] { Observer(RowMatrix(0, 2), model); }, "goals");
  expectThrow([&] { Observer(RowMatrix::Ones(2, 3), model); }, "goals must have shape");
  expectThrow([&] { Observer(RowMatrix::Ones(2, 2), model); }, "distinct");
  RowMatrix nan = twoGoals();
  nan(0, 0) = std::nan("");
  expectThrow([&] { Observer(nan, model); }, "goals");
  ObserverOptions bad_prior;
  bad_prior.prior = Vector::Ones(3);
  expectThrow([&] { Observer(twoGoals(), model, bad_prior); }, "prior");
  ObserverOptions neg_weights;
  neg_weights.weights = -Vector::Ones(2);
  expectThrow([&] { Observer(twoGoals(), model, neg_weights); }, "weights");
  const auto obs = configObserver(twoGoals());
  expectThrow([&] { LegibilityCost(obs, 2); }, "goal_index");
  expectThrow([&] { LegibilityCost(obs, -1); }, "goal_index");
  expectThrow([&] { obs->goalProbabilities(Trajectory::Ones(10, 3)); }, "trajectory");
  Trajectory t = Trajectory::Ones(10, 2);
  t(3, 1) = std::numeric_limits<double>::infinity();
  expectThrow([&] { obs->goalProbabilities(t); }, "trajectory");
  expectThrow([&] { TimeWeighting::custom(Vector::Ones(5)).normalized(10); }, "weighting");
  expectThrow([&] { TimeWeighting::fromName("cubic"); }, "weighting");
  expectThrow([&] { deceptionStrategyFromName("bluff"); }, "strategy");
  expectThrow([&] { DeceptionCost(obs, DeceptionStrategy::Decoy, 0, 0); }, "decoy_index");
}
