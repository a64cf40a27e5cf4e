// TrustRegionStep (thesis Eqs. 6.12-6.20) on its own: inactive it is the natural-gradient step
// (Eq. 6.18); active it lands on C = beta (Eq. 6.20 plus the exact-C correction).
#include <gtest/gtest.h>

#include "legible/robot/builtin_robots.hpp"
#include "legible/observer/legibility_cost.hpp"
#include "legible/observer/observer_planning.hpp"
#include "legible/norms/metric.hpp"
#include "legible/chomp/natural_gradient_step.hpp"
#include "legible/observer/predictability.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "legible/observer/trust_region_step.hpp"

using namespace legible;

namespace {

struct Fixture {
  ObserverPtr obs;
  Trajectory xi, grad;
  Metric metric = Metric::velocity(28);
  std::shared_ptr<PredictabilityCost> c;
};

Fixture make() {
  Fixture s;
  RowMatrix g(2, 2);
  g << 0.4, 1.0, -0.4, 1.0;
  s.obs = std::make_shared<Observer>(g, std::make_shared<ConfigurationObservation>(2));
  s.xi = straightLine(Vector::Zero(2), g.row(0).transpose(), 30);
  LegibilityCost leg(s.obs, 0);
  leg.valueAndGradient(s.xi, s.grad);
  s.c = std::make_shared<PredictabilityCost>(s.obs);
  return s;
}

}  // namespace

TEST(TrustRegion, InactiveEqualsNaturalGradient) {
  Fixture s = make();
  StepContext ctx{s.xi, s.grad, s.metric, 1.0, 1, 28};
  Trajectory a, b;
  NaturalGradientStep().step(ctx, a);
  TrustRegionStep wide(s.c, 100.0);
  const auto wide_ws = wide.makeWorkspace();
  wide.step(ctx, b, *wide_ws);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(wide.activeSteps(*wide_ws), 0);
  EXPECT_EQ(wide.lastLambda(*wide_ws), 0.0);
}

TEST(TrustRegion, ActiveStepLandsOnTheBoundary) {
  Fixture s = make();
  const double c0 = s.c->value(s.xi);
  const double beta = 1.05 * c0;
  StepContext ctx{s.xi, s.grad, s.metric, 0.05, 1, 28};  // a large step that would leave the region
  Trajectory free_step, d;
  NaturalGradientStep().step(ctx, free_step);
  ASSERT_GT(s.c->value(s.xi + free_step), beta);
  TrustRegionStep rule(s.c, beta);
  const auto rule_ws = rule.makeWorkspace();
  rule.step(ctx, d, *rule_ws);
  const double c1 = s.c->value(s.xi + d);
  EXPECT_LE(c1, beta);
  EXPECT_GT(c1, beta * (1 - 1e-5));
  EXPECT_GT(rule.lastLambda(*rule_ws), 0.0);
  EXPECT_EQ(rule.violation(s.xi + d), 0.0);
  // The endpoints do not move and legibility still improves.
  EXPECT_EQ(d.row(0).norm() + d.row(29).norm(), 0.0);
  LegibilityCost leg(s.obs, 0);
  EXPECT_LT(leg.value(s.xi + d), leg.value(s.xi));
}

TEST(TrustRegion, BadBeta) {
  Fixture s = make();
  EXPECT_THROW(TrustRegionStep(s.c, -1.0), InvalidArgument);
  EXPECT_THROW(TrustRegionStep(s.c, std::nan("")), InvalidArgument);
  EXPECT_THROW(TrustRegionStep(nullptr, 1.0), InvalidArgument);
}

namespace {

// The example: point robot, goals (+-0.4, 1), observer weights C_W = w I (Eq. 5.20), so
// C's Hessian is w A, not A: the thesis's multiplier lambda = eta overshoots C's minimiser.
struct Weighted {
  ObserverPtr obs;
  std::shared_ptr<PredictabilityCost> c;
  Trajectory line;
};

Weighted weighted(double w) {
  RowMatrix g(2, 2);
  g << -0.4, 1.0, 0.4, 1.0;
  ObserverOptions o;
  o.weights = Vector::Constant(2, w);
  Weighted s;
  s.obs = std::make_shared<Observer>(g, std::make_shared<ConfigurationObservation>(2), o);
  s.c = std::make_shared<PredictabilityCost>(s.obs);
  s.line = straightLine(Vector::Zero(2), g.row(1).transpose(), 40);
  return s;
}

}  // namespace

TEST(TrustRegion, ActiveStepStaysInsideForAnySpdObserverMetric) {
  for (double w : {1.0, 3.0, 10.0, 30.0}) {
    Weighted s = weighted(w);
    Trajectory grad;
    LegibilityCost leg(s.obs, 1);
    leg.valueAndGradient(s.line, grad);
    const double beta = 1.5 * s.c->value(s.line);
    Metric metric = Metric::velocity(38);
    for (double eta : {0.01, 0.1, 1.0}) {
      StepContext ctx{s.line, grad, metric, eta, 1, 38};
      TrustRegionStep rule(s.c, beta);
      Trajectory d;
      rule.step(ctx, d);
      EXPECT_LE(s.c->value(s.line + d), beta) << w << " " << eta;
      EXPECT_EQ(d.row(0).norm() + d.row(39).norm(), 0.0);
    }
  }
}

TEST(TrustRegion, PlanLegibleHoldsTheRegionAndRaisesLegibility) {
  for (double w : {3.0, 10.0}) {
    Weighted s = weighted(w);
    const double beta = 1.5 * s.c->value(s.line);
    ObserverPlanOptions o;
    o.n_waypoints = 40;
    o.trust_region = beta;
    const Result r = planLegible(robots::pointRobot(2), nullptr, Vector::Zero(2), s.line.row(39).transpose(),
                                 s.obs, 1, o);
    ASSERT_EQ(r.status, PlanStatus::Converged) << w << ": " << r.message;
    EXPECT_LE(r.stationarity, r.stationarity_tolerance);
    for (double c : r.cost_history.at("predictability_cost")) EXPECT_LE(c, beta * (1 + 1e-6)) << w;
    const auto& u = r.cost_history.at("legibility");  // -LEGIBILITY per accepted iterate
    for (std::size_t i = 1; i < u.size(); ++i) EXPECT_LE(u[i], u[i - 1]) << w << " " << i;
    LegibilityCost leg(s.obs, 1);
    EXPECT_LT(leg.value(r.trajectory), leg.value(s.line) - 0.05) << w;
    // The optimum presses against the region: C = beta.
    EXPECT_GT(s.c->value(r.trajectory), beta * (1 - 1e-3)) << w;
  }
}
