// The Observer's GoalInference choices (goal_inference.hpp): closed form (Eq. 3.18), Laplace
// (Eq. 3.17) and soft value iteration (Eq. 3.13), with and without an obstacle potential
// (C' = C + U_obs, Fig. 6.8).
#include <gtest/gtest.h>

#include "legible/observer/closed_form_inference.hpp"
#include "legible/observer/laplace_inference.hpp"
#include "legible/observer/observer.hpp"
#include "legible/observer/obstacle_potential.hpp"
#include "legible/observer/soft_value_iteration_inference.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "observer_test_util.hpp"

using namespace legible;
using legible::testing::bumpyLine;
using legible::testing::centralDifference;
using legible::testing::relativeError;

namespace {

RowMatrix twoGoals() {
  RowMatrix g(2, 2);
  g << 0.4, 1.0, -0.4, 1.0;
  return g;
}

ObserverPtr makeObserver(const RowMatrix& goals, ObservationModelPtr space, GoalInferencePtr inference,
                         ObserverPotentialPtr potential = nullptr, std::vector<Occluder> occluders = {}) {
  ObserverOptions o;
  o.inference = std::move(inference);
  o.potential = std::move(potential);
  o.occluders = std::move(occluders);
  return std::make_shared<Observer>(goals, std::move(space), o);
}

// LEGIBILITY = sum_i f_i P(G_R | xi_{0..i}) with f = 1 - t, and its gradient, through the
// Observer's own infer / backpropagate (what every observer cost does).
double legibility(const Observer& obs, const Trajectory& xi, int goal, Trajectory* gradient) {
  ObserverWorkspace ws;
  obs.infer(xi, ws, gradient != nullptr);
  const int n = static_cast<int>(xi.rows());
  Vector f(n);
  for (int i = 0; i < n; ++i) f(i) = 1.0 - static_cast<double>(i) / (n - 1);
  if (gradient) {
    RowMatrix dlogp = RowMatrix::Zero(n, obs.numGoals());
    dlogp.col(goal) = (f.array() * ws.p.col(goal).array()).matrix();
    obs.backpropagate(xi, ws, dlogp, *gradient);
  }
  return f.dot(ws.p.col(goal));
}

double gradientError(const Observer& obs, const Trajectory& xi, int goal, double h = 1e-6) {
  Trajectory g;
  legibility(obs, xi, goal, &g);
  const Trajectory fd = centralDifference([&](const Trajectory& x) { return legibility(obs, x, goal, nullptr); },
                                          xi, 0, static_cast<int>(xi.rows()) - 1, h);
  return relativeError(g, fd, 0, static_cast<int>(xi.rows()) - 1);
}

std::shared_ptr<ObstaclePotential> obstacle(double x, double y, double radius, double weight) {
  RowMatrix c(1, 2);
  c << x, y;
  return std::make_shared<ObstaclePotential>(c, Vector::Constant(1, radius), weight);
}

Grid2D wideGrid() {
  Grid2D grid;
  grid.lower << -2.0, -1.6;
  grid.upper << 2.0, 2.6;
  grid.resolution = 0.02;
  return grid;
}

}  // namespace

// U = 0: the completion's Hessian is the same for every goal and the straight line is optimal,
// so Eq. 3.17 is Eq. 3.18 (to rounding), occluders and weights included, in 2-D and 3-D.
TEST(GoalInference, LaplaceEqualsClosedFormWithoutPotential) {
  for (const double w : {1.0, 7.0}) {
    ObserverOptions o;
    o.weights = Vector::Constant(2, w);
    o.occluders = {{(Vector(2) << 0.1, 0.3).finished(), (Vector(2) << 0.3, 0.5).finished()}};
    auto space = std::make_shared<ConfigurationObservation>(2);
    Observer closed(twoGoals(), space, o);
    o.inference = std::make_shared<LaplaceInference>();
    Observer laplace(twoGoals(), space, o);
    for (unsigned seed = 0; seed < 3; ++seed) {
      const Trajectory xi = bumpyLine(Vector::Zero(2), twoGoals().row(seed % 2).transpose(), 25, 0.2, seed);
      EXPECT_LT((closed.goalProbabilities(xi) - laplace.goalProbabilities(xi)).cwiseAbs().maxCoeff(), 1e-12);
      Trajectory ga, gb;
      legibility(closed, xi, 0, &ga);
      legibility(laplace, xi, 0, &gb);
      EXPECT_LT((ga - gb).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, ga.cwiseAbs().maxCoeff()));
    }
  }
  RowMatrix g3(3, 3);
  g3 << 0.5, 0.2, 1.0, -0.5, 0.1, 1.0, 0.0, -0.4, 0.8;
  auto space3 = std::make_shared<ConfigurationObservation>(3);
  const auto closed3 = makeObserver(g3, space3, nullptr);
  const auto laplace3 = makeObserver(g3, space3, std::make_shared<LaplaceInference>());
  const Trajectory xi = bumpyLine(Vector::Zero(3), g3.row(2).transpose(), 20, 0.2, 5);
  EXPECT_LT((closed3->goalProbabilities(xi) - laplace3->goalProbabilities(xi)).cwiseAbs().maxCoeff(), 1e-12);
}

// The Laplace gradient (envelope theorem on V', implicit differentiation of 1/2 log|H|)
// against central differences, with one and two obstacles, weights and an occluder.
TEST(GoalInference, LaplaceGradientMatchesFiniteDifferences) {
  auto space = std::make_shared<ConfigurationObservation>(2);
  RowMatrix centres(2, 2);
  centres << 0.25, 0.5, -0.3, 0.7;
  auto two = std::make_shared<ObstaclePotential>(centres, (Vector(2) << 0.4, 0.6).finished(), 1.5);
  const std::vector<ObserverPotentialPtr> potentials = {obstacle(0.25, 0.5, 1.0, 3.0), two};
  for (const auto& u : potentials)
    for (int goal = 0; goal < 2; ++goal) {
      const auto obs = makeObserver(twoGoals(), space, std::make_shared<LaplaceInference>(), u,
                                    {{(Vector(2) << -0.5, 0.6).finished(), (Vector(2) << 0.5, 0.7).finished()}});
      const Trajectory xi = bumpyLine(Vector::Zero(2), twoGoals().row(goal).transpose(), 16, 0.15, 7 + goal);
      const double err = gradientError(*obs, xi, goal);
      EXPECT_LT(err, 1e-6) << "goal " << goal;  // measured 7e-9
    }
}

// The log-determinant's share of the gradient is not negligible: dropping it (the envelope
// theorem alone) would be a wrong gradient, which the finite differences above would catch.
TEST(GoalInference, LaplaceLogDeterminantMovesWithTheWaypoint) {
  auto obs = makeObserver(twoGoals(), std::make_shared<ConfigurationObservation>(2),
                          std::make_shared<LaplaceInference>(), obstacle(0.25, 0.5, 0.5, 1.5));
  const auto& laplace = static_cast<const LaplaceInference&>(obs->inference());
  Vector y(2), g(2);
  y << 0.1, 0.3;
  const double h = 1e-6;
  laplace.completion(*obs, y, 0, 5, 20, &g);
  const double v = laplace.completion(*obs, y, 0, 5, 20).second;
  Vector yp = y;
  yp(0) += h;
  const double dld = (laplace.completion(*obs, yp, 0, 5, 20).second - v) / h;
  EXPECT_GT(std::abs(dld), 1e-3);
}

// Soft value iteration through the Observer: the exact Eq. 3.13 matches the closed form for
// U = 0 to grid error, caches its tables per N, and has no gradient (a typed error naming
// the inference, never a silent zero).
TEST(GoalInference, SoftValueIterationThroughTheObserver) {
  auto space = std::make_shared<ConfigurationObservation>(2);
  const auto svi = makeObserver(twoGoals(), space, std::make_shared<SoftValueIterationInference>(wideGrid()));
  const auto closed = makeObserver(twoGoals(), space, nullptr);
  const Trajectory xi = bumpyLine(Vector::Zero(2), twoGoals().row(0).transpose(), 30, 0.15, 3);
  EXPECT_LT((svi->goalProbabilities(xi) - closed->goalProbabilities(xi)).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(svi->goalProbabilities(xi), svi->goalProbabilities(xi));
  Trajectory g;
  try {
    legibility(*svi, xi, 0, &g);
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("inference 'soft_value_iteration'"), std::string::npos) << e.what();
  }
  Trajectory outside = xi;
  outside(10, 0) = 5.0;
  EXPECT_THROW(svi->goalProbabilities(outside), InvalidArgument);
}

TEST(GoalInference, BadChoicesThrowNamingTheArgument) {
  auto space = std::make_shared<ConfigurationObservation>(2);
  auto expectThrow = [](const std::function<void()>& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectThrow([] { makeGoalInference("exact"); }, "inference must be");
  expectThrow([] { LaplaceOptions o; o.max_iterations = 0; LaplaceInference l(o); }, "inference_options");
  expectThrow([] { Grid2D g = wideGrid(); g.resolution = 1e-5; SoftValueIterationInference s(g); },
              "inference_options");
  expectThrow([&] { makeObserver(twoGoals(), space, std::make_shared<ClosedFormInference>(), obstacle(0, 0.5, 0.2, 1.0)); },
              "inference 'closed_form'");
  EXPECT_EQ(makeObserver(twoGoals(), space, nullptr, obstacle(0, 0.5, 0.2, 1.0))->inference().name(), "laplace");
  RowMatrix g3(2, 3);
  g3 << 0, 0, 1, 1, 0, 1;
  expectThrow([&] {
    makeObserver(g3, std::make_shared<ConfigurationObservation>(3), std::make_shared<SoftValueIterationInference>(wideGrid()));
  }, "2-D observed space");
  expectThrow([&] {
    makeObserver(g3, std::make_shared<ConfigurationObservation>(3), std::make_shared<LaplaceInference>(),
                 obstacle(0, 0.5, 0.2, 1.0));
  }, "obstacles");
  expectThrow([] { obstacle(0, 0, -1.0, 1.0); }, "radii");
  expectThrow([] { obstacle(0, 0, 1.0, -1.0); }, "obstacle_weight");
}

// Thesis Fig. 6.8 / §6.3: for an observer who expects obstacle avoidance (C' = C + U_obs),
// "legibility will move the predictable trajectory much closer to the obstacle in order to
// disambiguate": heading at an obstacle that lies between the start and G0 only makes sense
// for G0, whose every cheap completion from the start had to pay for the detour (v_G0(S) is
// raised, and that cost is sunk once the robot is committed). So along the straight line to G0
// the obstacle-aware observer believes G0 more than the plain one. The exact inference (soft
// value iteration) shows it (measured +0.004 .. +0.04 over waypoints 6-24) and so does Laplace,
// which overstates it (+0.05 .. +0.18): its one Gaussian around the detour on one side ignores
// the completions through and around the other side of the soft obstacle.
TEST(GoalInference, ObstacleAwareObserverReadsTheLineIntoTheObstacleAsG0) {
  auto space = std::make_shared<ConfigurationObservation>(2);
  const auto wall = obstacle(0.3, 0.5, 0.2, 6.0);
  const auto plain = makeObserver(twoGoals(), space, nullptr);
  const auto laplace = makeObserver(twoGoals(), space, std::make_shared<LaplaceInference>(), wall);
  const auto exact = makeObserver(twoGoals(), space, std::make_shared<SoftValueIterationInference>(wideGrid()), wall);
  const int n = 30;
  Trajectory line(n, 2);
  for (int i = 0; i < n; ++i) line.row(i) = (twoGoals().row(0) * (static_cast<double>(i) / (n - 1)));
  const RowMatrix p0 = plain->goalProbabilities(line), pl = laplace->goalProbabilities(line);
  const RowMatrix pe = exact->goalProbabilities(line);
  for (int i = 6; i <= 24; ++i) {
    EXPECT_GT(pe(i, 0), p0(i, 0) + 0.003) << i;
    EXPECT_GT(pl(i, 0), p0(i, 0) + 0.02) << i;
  }
}
