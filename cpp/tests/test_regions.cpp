// Goal regions for the observer (thesis Ch. 9 open problem): the closed-form marginal over a
// box/segment against numerical integration and Gauss-Legendre quadrature, the circle's
// trapezoidal rule, collapsed regions against the discrete-goal Observer (to 1e-9), central-
// difference gradients of LEGIBILITY over regions, and legible planning into a grasp circle.
#include <gtest/gtest.h>

#include "legible/chomp/trajectory_init.hpp"
#include "legible/observer/legibility_cost.hpp"
#include "legible/observer/region_planning.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "observer_test_util.hpp"

using namespace legible;
using legible::testing::bumpyLine;
using legible::testing::costGradientError;
using legible::testing::vec;

namespace {

// Composite Simpson of exp(beta s - kappa s^2 / 2) / (hi - lo) on [lo, hi], relative to its peak.
double simpsonLog(double lo, double hi, double beta, double kappa) {
  const int n = 20000;
  const double h = (hi - lo) / n;
  double peak = -1e300;
  for (int i = 0; i <= n; ++i) { const double s = lo + i * h; peak = std::max(peak, beta * s - 0.5 * kappa * s * s); }
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double s = lo + i * h;
    const double c = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += c * std::exp(beta * s - 0.5 * kappa * s * s - peak);
  }
  return peak + std::log(sum * h / 3.0 / (hi - lo));
}

ObserverPtr configurationObserver(const RowMatrix& goals, std::vector<Occluder> occ = {}, Vector w = {}) {
  ObserverOptions o;
  o.occluders = std::move(occ);
  o.weights = std::move(w);
  return std::make_shared<Observer>(goals, std::make_shared<ConfigurationObservation>(static_cast<int>(goals.cols())), o);
}

}  // namespace

TEST(RegionGoal, TruncatedGaussianMatchesSimpsonAndItsMeanIsTheBetaDerivative) {
  // (lo, hi, beta, kappa): interior mode, both tails, a far tail, a wide flat one.
  const double cases[][4] = {{-1, 2, 0.3, 4}, {0, 1, -30, 50}, {0, 1, 80, 50}, {2, 3, -400, 100},
                             {-5, 5, 0.1, 0.01}, {0.2, 0.3, 5, 1e3}};
  for (const auto& c : cases) {
    double mean = 0.0;
    const double v = detail::logTruncatedGaussian(c[0], c[1], c[2], c[3], &mean);
    EXPECT_NEAR(v, simpsonLog(c[0], c[1], c[2], c[3]), 1e-8 * (1 + std::abs(v))) << c[2] << " " << c[3];
    const double h = 1e-5 * (1 + std::abs(c[2]));
    const double fd = (detail::logTruncatedGaussian(c[0], c[1], c[2] + h, c[3], nullptr) -
                       detail::logTruncatedGaussian(c[0], c[1], c[2] - h, c[3], nullptr)) / (2 * h);
    EXPECT_NEAR(mean, fd, 1e-6 * (1 + std::abs(fd)));
    EXPECT_GE(mean, c[0] - 1e-12);
    EXPECT_LE(mean, c[1] + 1e-12);
  }
  // erfcx: its asymptotic branch (x >= 25) agrees with exp(x^2) erfc(x) where both are finite.
  for (double x : {25.0, 26.0})
    EXPECT_NEAR(detail::erfcx(x), std::exp(x * x) * std::erfc(x), 1e-13 * detail::erfcx(x));
}

TEST(RegionGoal, ClosedFormBoxAgreesWithGaussLegendreQuadrature) {
  const Vector lo = vec({0.2, -0.3, 0.5}), hi = vec({0.9, 0.4, 0.5});  // a rectangle (zero-width z)
  const auto box = BoxRegion::box(lo, hi);
  const Vector w = vec({1.0, 2.5, 0.7});
  const Vector s = vec({0, 0, 0}), y = vec({0.3, 0.2, 0.25});
  double prev_err = 1e300;
  for (int order : {4, 8, 16, 32}) {
    const auto quad = gaussLegendreBox(lo, hi, order);
    for (double tau : {0.9, 0.6}) {
      Vector m1, m2;
      const double a = box->logMarginal(y, s, tau, w, &m1);
      const double b = quad->logMarginal(y, s, tau, w, &m2);
      if (order == 32) {
        EXPECT_NEAR(a, b, 1e-10);
        EXPECT_LT((m1 - m2).norm(), 1e-10);
      }
      if (tau == 0.6) {
        EXPECT_LE(std::abs(a - b), prev_err + 1e-14);  // converges with the order
        prev_err = std::abs(a - b);
      }
    }
  }
  // A segment (1-D closed form) against a 1-D Gauss-Legendre set of its points.
  const Vector a = vec({0.5, 1.0}), b = vec({1.0, 0.6});
  const auto seg = BoxRegion::segment(a, b);
  Vector x, wq;
  gaussLegendre(40, x, wq);
  RowMatrix pts(40, 2);
  for (int k = 0; k < 40; ++k) pts.row(k) = (a + 0.5 * (x(k) + 1) * (b - a)).transpose();
  SampledRegion sampled(pts, wq);
  const Vector w2 = vec({1.0, 1.0}), y2 = vec({0.4, 0.5}), s2 = vec({0.0, 0.0});
  EXPECT_NEAR(seg->logMarginal(y2, s2, 0.5, w2, nullptr), sampled.logMarginal(y2, s2, 0.5, w2, nullptr), 1e-11);
}

TEST(RegionGoal, CheckedLogMarginalValidatesEveryArgumentAndMatchesTheFastPath) {
  const auto box = BoxRegion::box(vec({0.2, -0.3}), vec({0.9, 0.4}));
  const Vector w = vec({1.0, 2.5}), s = vec({0, 0}), y = vec({0.3, 0.2});
  Vector m1, m2;
  EXPECT_EQ(box->checkedLogMarginal(y, s, 0.6, w, &m1), box->logMarginal(y, s, 0.6, w, &m2));
  EXPECT_EQ(m1, m2);
  auto message = [&](const Vector& yy, const Vector& ss, double tau, const Vector& ww) -> std::string {
    try {
      box->checkedLogMarginal(yy, ss, tau, ww, nullptr);
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(vec({0.3}), s, 0.6, w).find("y must have 2 entries"), std::string::npos);
  EXPECT_NE(message(y, vec({0, NAN}), 0.6, w).find("start contains NaN"), std::string::npos);
  EXPECT_NE(message(y, s, 0.6, vec({1, 2, 3})).find("weights must have 2 entries"), std::string::npos);
  for (double tau : {0.0, 1.0, -0.5, double(NAN)})
    EXPECT_NE(message(y, s, tau, w).find("tau must be in (0, 1)"), std::string::npos) << tau;
  // Directions that are not W-orthogonal: the closed form refuses them.
  RowMatrix d(2, 2);
  d << 1.0, 1.0, 0.0, 1.0;
  const BoxRegion skew(vec({0, 0}), d, vec({0, 0}), vec({1, 1}));
  EXPECT_THROW(skew.checkedLogMarginal(y, s, 0.5, w, nullptr), InvalidArgument);
}

TEST(RegionGoal, CircleTrapezoidalRuleConvergesGeometrically) {
  const Vector c = vec({1.0, 0.5}), u = vec({1, 0}), v = vec({0, 1});
  CircleRegion fine(c, u, v, 0.3, 512);
  const Vector w = vec({1, 1}), s = vec({0, 0}), y = vec({0.5, 0.3});
  const double ref = fine.logMarginal(y, s, 0.5, w, nullptr);
  double e16 = std::abs(CircleRegion(c, u, v, 0.3, 16).logMarginal(y, s, 0.5, w, nullptr) - ref);
  double e32 = std::abs(CircleRegion(c, u, v, 0.3, 32).logMarginal(y, s, 0.5, w, nullptr) - ref);
  EXPECT_LT(e32, 1e-12);
  EXPECT_LT(e16, 1e-6);
  // Membership: a point on the circle satisfies it, one off it does not.
  Vector h;
  std::vector<ConstraintKind> k;
  RowMatrix j;
  fine.membership(c + 0.3 * u, w, h, k, j);
  EXPECT_NEAR(h.cwiseAbs().maxCoeff(), 0.0, 1e-14);
  fine.membership(c + 0.5 * u, w, h, k, j);
  EXPECT_NEAR(h(0), 0.2, 1e-14);
}

TEST(RegionObserver, CollapsedRegionsGiveTheDiscreteObserverBack) {
  RowMatrix goals(3, 2);
  goals << 1.0, 1.0, -0.5, 1.2, 0.3, 1.6;
  std::vector<Occluder> occ{{vec({0.2, 0.35}), vec({1.0, 0.55})}};
  const Vector w = vec({1.0, 2.0});
  auto base = configurationObserver(goals, occ, w);
  std::vector<ObserverRegionPtr> regions{BoxRegion::box(goals.row(0).transpose(), goals.row(0).transpose()),
                                         BoxRegion::segment(goals.row(1).transpose(), goals.row(1).transpose()),
                                         std::make_shared<SampledRegion>(goals.row(2))};
  auto ro = std::make_shared<RegionObserver>(regions, base);
  for (unsigned seed : {1u, 2u, 3u}) {
    const Trajectory xi = bumpyLine(vec({0, 0}), goals.row(seed % 3).transpose(), 25, 0.3, seed);
    const RowMatrix a = ro->logGoalProbabilities(xi), b = base->logGoalProbabilities(xi);
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      for (Eigen::Index g = 0; g < a.cols(); ++g) {
        if (std::isinf(b(i, g))) EXPECT_TRUE(std::isinf(a(i, g)));
        else EXPECT_NEAR(a(i, g), b(i, g), 1e-9);
      }
    for (int g = 0; g < 3; ++g) {
      RegionLegibilityCost rc(ro, g);
      LegibilityCost lc(base, g);
      Trajectory ga, gb;
      EXPECT_NEAR(rc.valueAndGradient(xi, ga), lc.valueAndGradient(xi, gb), 1e-9);
      EXPECT_LT((ga - gb).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(RegionObserver, LegibilityGradientMatchesCentralDifferences) {
  // Configuration space (3-D) with a box, a segment and a circle, non-uniform W and an occluder.
  const Vector w = vec({1.0, 0.5, 2.0});
  RowMatrix dummy(1, 3);
  dummy << 9, 9, 9;
  auto base = configurationObserver(dummy, {{vec({0.3, -1, -1}), vec({0.5, 1, 1})}}, w);
  std::vector<ObserverRegionPtr> regions{
      BoxRegion::box(vec({0.8, 0.2, 0.0}), vec({1.1, 0.6, 0.3})),
      BoxRegion::segment(vec({0.7, -0.6, 0.1}), vec({1.2, -0.2, 0.1})),
      std::make_shared<CircleRegion>(vec({1.0, 0.0, 0.6}), vec({1, 0, 0}), vec({0, 1, 0}), 0.2, 32)};
  auto ro = std::make_shared<RegionObserver>(regions, base, vec({1, 2, 1}));
  for (int r = 0; r < 3; ++r) {
    RegionLegibilityCost cost(ro, r);
    const Trajectory xi = bumpyLine(vec({0, 0, 0}), regions[r]->centre(), 20, 0.3, 10 + r);
    EXPECT_LT(costGradientError(cost, xi), 1e-5) << "region " << r;
  }
  // End-effector observer of the WAM: tip-position boxes through the FK Jacobian.
  auto wam = robots::wam7();
  RowMatrix tipgoal(1, 3);
  tipgoal << 0.5, 0.0, 0.0;
  auto ee = std::make_shared<Observer>(tipgoal, std::make_shared<WorkspaceObservation>(wam));
  std::vector<ObserverRegionPtr> tips{BoxRegion::box(vec({0.4, -0.4, -0.3}), vec({0.6, -0.2, -0.2})),
                                      BoxRegion::box(vec({0.4, 0.2, -0.3}), vec({0.6, 0.4, -0.2}))};
  auto rw = std::make_shared<RegionObserver>(tips, ee);
  Vector q0(7), q1(7);
  q0 << 0, -0.5, 0, 2.0, 0, 0.5, 0;
  q1 << 0.4, 0.6, 0, 1.6, 0, 0.4, 0;
  RegionLegibilityCost wc(rw, 1);
  EXPECT_LT(costGradientError(wc, bumpyLine(q0, q1, 15, 0.1, 4)), 1e-5);
}

TEST(RegionObserver, RejectsBadInput) {
  RowMatrix g(1, 2);
  g << 1, 1;
  auto base = configurationObserver(g, {}, vec({1.0, 3.0}));
  EXPECT_THROW(RegionObserver({}, base), InvalidArgument);
  EXPECT_THROW(RegionObserver({BoxRegion::box(vec({0, 0, 0}), vec({1, 1, 1}))}, base), InvalidArgument);
  RowMatrix d(2, 2);
  d << 1, 1, 0, 1;  // not W-orthogonal
  EXPECT_THROW(RegionObserver({std::make_shared<BoxRegion>(vec({0, 0}), d, vec({0, 0}), vec({1, 1}))}, base),
               InvalidArgument);
  EXPECT_THROW(BoxRegion::box(vec({1, 0}), vec({0, 1})), InvalidArgument);
  EXPECT_THROW(CircleRegion(vec({0, 0}), vec({1, 0}), vec({1, 0}), 0.2), InvalidArgument);
  EXPECT_THROW(gaussLegendreBox(vec({0, 0, 0, 0, 0}), vec({1, 1, 1, 1, 1}), 20), InvalidArgument);
  EXPECT_THROW(RegionObserver({BoxRegion::box(vec({0, 0}), vec({1, 1}))}, base, vec({-1})), InvalidArgument);
}

TEST(RegionPlanning, LegibleEndpointInAGraspCircleMovesAwayFromTheOtherObject) {
  // Two objects on a table seen from above (2-D point robot = the hand's position), each with a
  // circle of grasp positions around it; the robot reaches for object B.
  auto robot = robots::pointRobot(2);
  const Vector a = vec({-0.4, 1.0}), b = vec({0.4, 1.0});
  const Vector ex = vec({1, 0}), ey = vec({0, 1});
  RowMatrix dummy(1, 2);
  dummy << 5, 5;
  auto base = configurationObserver(dummy);
  auto ro = std::make_shared<RegionObserver>(
      std::vector<ObserverRegionPtr>{std::make_shared<CircleRegion>(a, ex, ey, 0.25, 48),
                                     std::make_shared<CircleRegion>(b, ex, ey, 0.25, 48)},
      base);
  const Vector start = vec({0, 0});
  const Vector guess = b - 0.25 * b.normalized();
  RegionPlanOptions o;
  o.n_waypoints = 40;
  const Result pred = planPredictableRegion(robot, nullptr, start, guess, ro, 1, o);
  ASSERT_TRUE(pred.success) << toString(pred.status) << " " << pred.message;
  o.trust_region = 1.4 * pred.scores.at("cost");
  const Result leg = planLegibleRegion(robot, nullptr, start, guess, ro, 1, o);
  ASSERT_TRUE(leg.success) << toString(leg.status) << " " << leg.message;
  const Vector ep = pred.trajectory.row(39).transpose(), el = leg.trajectory.row(39).transpose();
  EXPECT_NEAR((ep - b).norm(), 0.25, 1e-5);
  EXPECT_NEAR((el - b).norm(), 0.25, 1e-5);
  // The predictable end is the circle's point nearest the start; the legible end moves away from A.
  EXPECT_LT((ep - guess).norm(), 1e-3);
  EXPECT_GT((el - a).norm(), (ep - a).norm() + 0.02);
  EXPECT_GT(leg.scores.at("region_legibility"), pred.scores.at("region_legibility") + 0.02);
  EXPECT_LE(leg.scores.at("cost"), *o.trust_region * (1 + 1e-5));
}
