// Deception (thesis §8.2, Fig. 8.6) and occlusion (§8.1, Fig. 8.2) with the point robot.
#include <gtest/gtest.h>

#include "legible/robot/builtin_robots.hpp"
#include "legible/observer/observer_planning.hpp"
#include "legible/chomp/trajectory_init.hpp"

using namespace legible;

namespace {

RowMatrix twoGoals() {
  RowMatrix g(2, 2);
  g << 0.4, 1.0, -0.4, 1.0;
  return g;
}

Vector pActual(DeceptionStrategy s) {
  const RowMatrix goals = twoGoals();
  auto obs = std::make_shared<Observer>(goals, std::make_shared<ConfigurationObservation>(2));
  ObserverPlanOptions opt;
  opt.n_waypoints = 60;
  const Vector start = Vector::Zero(2), goal = goals.row(0).transpose();
  opt.trust_region = 2.0 * obs->cost(straightLine(start, goal, 60));
  const Result r = planDeceptive(robots::pointRobot(2), nullptr, start, goal, obs, 0, s, 1, opt);
  EXPECT_TRUE(r.success) << toString(s);
  return obs->goalProbabilities(r.trajectory).col(0);
}

}  // namespace

// Fig. 8.6: P(actual goal) is lowest under decoy, oscillates under switching, and stays
// near 0.5 under ambiguity (until the end, when the trajectory must commit).
TEST(DeceptionFindings, Fig86ProbabilityOfActualGoal) {
  const Vector decoy = pActual(DeceptionStrategy::Decoy);
  const Vector switching = pActual(DeceptionStrategy::Switching);
  const Vector ambiguity = pActual(DeceptionStrategy::Ambiguity);
  const int n = static_cast<int>(decoy.size());
  const int body = static_cast<int>(0.8 * n);  // before the final commitment
  EXPECT_LT(decoy.head(body).mean(), switching.head(body).mean());
  EXPECT_LT(decoy.head(body).mean(), ambiguity.head(body).mean());
  EXPECT_LT(decoy.head(body).mean(), 0.45);  // the straight line's is about 0.63
  EXPECT_LT((ambiguity.head(body).array() - 0.5).abs().maxCoeff(), 0.1);
  // Switching: below 0.5 in the first quarter, above it in the second, below in the third.
  auto mean = [&](double a, double b) {
    const int i0 = static_cast<int>(a * (n - 1)), i1 = static_cast<int>(b * (n - 1));
    return switching.segment(i0, i1 - i0).mean();
  };
  EXPECT_LT(mean(0.1, 0.25), 0.5);
  EXPECT_GT(mean(0.3, 0.5), mean(0.1, 0.25));
  EXPECT_LT(mean(0.55, 0.75), mean(0.3, 0.5));
  // Max entropy keeps the belief near uniform as ambiguity does.
  const Vector entropy = pActual(DeceptionStrategy::MaxEntropy);
  EXPECT_LT((entropy.head(body).array() - 0.5).abs().maxCoeff(), 0.15);
}

// Fig. 8.2: with an occluded band across the middle of the reach, the legible trajectory
// exaggerates less inside it, shifts its exaggeration outside (relative to the inside), and is
// more legible to that observer than the trajectory planned for an unoccluded one (same trust
// region). In this geometry the absolute offset outside does not grow: leaving the band's
// offset costs C, which the smoothness of the path spreads over the visible waypoints.
TEST(DeceptionFindings, Fig82OcclusionMovesExaggerationOutside) {
  const RowMatrix goals = twoGoals();
  const Vector start = Vector::Zero(2), goal = goals.row(0).transpose();
  ObserverOptions hidden;
  Occluder band;
  band.lower = Vector(2);
  band.upper = Vector(2);
  band.lower << -5.0, 0.25;
  band.upper << 5.0, 0.6;
  hidden.occluders.push_back(band);
  auto open = std::make_shared<Observer>(goals, std::make_shared<ConfigurationObservation>(2));
  auto occluded = std::make_shared<Observer>(goals, std::make_shared<ConfigurationObservation>(2), hidden);
  ObserverPlanOptions opt;
  opt.n_waypoints = 60;
  opt.trust_region = 1.3 * open->cost(straightLine(start, goal, 60));
  const Result a = planLegible(robots::pointRobot(2), nullptr, start, goal, open, 0, opt);
  const Result b = planLegible(robots::pointRobot(2), nullptr, start, goal, occluded, 0, opt);
  // Offsets perpendicular to the chord, toward +x (away from the other goal).
  auto offset = [&](const Trajectory& xi, int i) {
    const double s = static_cast<double>(i) / (xi.rows() - 1);
    return xi(i, 0) - s * goal(0);
  };
  double in_a = 0, in_b = 0, out_a = 0, out_b = 0;
  for (int i = 1; i < 59; ++i) {
    const bool inside = b.trajectory(i, 1) >= 0.25 && b.trajectory(i, 1) <= 0.6;
    (inside ? in_a : out_a) += offset(a.trajectory, i);
    (inside ? in_b : out_b) += offset(b.trajectory, i);
  }
  EXPECT_LT(in_b, 0.95 * in_a);
  EXPECT_GT(out_b / in_b, out_a / in_a);
  EXPECT_GT(legibilityScore(*occluded, b.trajectory, 0, TimeWeighting::linear()),
            legibilityScore(*occluded, a.trajectory, 0, TimeWeighting::linear()) + 1e-3);
}
