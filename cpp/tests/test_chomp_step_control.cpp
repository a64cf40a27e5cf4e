// CHOMP step control (chomp_solver.hpp): on the quadratic U = k/2 ||x - c||_A^2 the natural-
// gradient step of Eq. 4.12 maps x - c to (1 - k/eta)(x - c), so the thesis's fixed step diverges
// for eta < k/2 while the safeguarded step backtracks (eta_k doubles) until U decreases, and
// converges with the stationarity residual ||A^-1 grad U||_A = k ||x - c||_A below tolerance.
// A cost whose gradient points uphill admits no acceptable step: status Stalled.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>

#include "legible/robot/builtin_robots.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/constraints/constrained_chomp.hpp"
#include "legible/constraints/goal_set.hpp"
#include "legible/chomp/trajectory_init.hpp"

namespace legible {
namespace {

/// U = k/2 (x - c)^T A (x - c) over the interior rows, A the velocity metric (all joints).
/// `flip` returns -grad U (a wrong gradient, for the stall test).
class QuadraticCost : public Cost {
 public:
  QuadraticCost(Trajectory target, double k, bool flip = false)
      : target_(std::move(target)), k_(k), flip_(flip),
        metric_(Metric::velocity(static_cast<int>(target_.rows()) - 2)) {}
  std::string name() const override { return "quadratic"; }
  using Cost::value;
  using Cost::valueAndGradient;
  double value(const Trajectory& xi, CostWorkspace&) const override {
    Trajectory g = xi;
    return valueAndGradient(xi, g);
  }
  double valueAndGradient(const Trajectory& xi, Trajectory& gradient, CostWorkspace&) const override {
    const int n = metric_.size();
    const RowMatrix e = xi.middleRows(1, n) - target_.middleRows(1, n);
    RowMatrix ae(n, xi.cols());
    metric_.multiply(e, ae);
    gradient.setZero(xi.rows(), xi.cols());
    gradient.middleRows(1, n) = (flip_ ? -k_ : k_) * ae;
    return 0.5 * k_ * e.cwiseProduct(ae).sum();
  }

 private:
  Trajectory target_;
  double k_;
  bool flip_;
  Metric metric_;
};

struct Case {
  ChompProblem problem;
  Trajectory target;
};

Case quadraticCase(double k, bool flip = false) {
  auto robot = robots::pointRobot(2);
  Vector s(2), e(2);
  s << -1.0, 0.0;
  e << 1.0, 0.0;
  Case c;
  c.target = straightLine(s, e, 30);
  for (int i = 1; i + 1 < 30; ++i) c.target(i, 1) = 0.5 * std::sin(M_PI * i / 29.0);
  c.problem.robot = robot;
  c.problem.initial = straightLine(s, e, 30);
  c.problem.prior = std::make_shared<QuadraticCost>(c.target, k, flip);
  return c;
}

TEST(ChompStepControl, FixedStepDivergesOnAStiffQuadratic) {
  Case c = quadraticCase(10.0);
  ChompOptions o;
  o.eta = 4.0;  // |1 - k / eta| = 1.5: every fixed step multiplies the error by 1.5
  o.max_iterations = 5;
  o.step_control = StepControl::Fixed;
  const Result r = solveChomp(c.problem, o);
  const auto& u = r.cost_history.at("total");
  ASSERT_EQ(u.size(), 6u);
  for (std::size_t i = 1; i < u.size(); ++i) EXPECT_NEAR(u[i] / u[i - 1], 2.25, 1e-9);
  EXPECT_EQ(r.status, PlanStatus::IterationLimit);
  EXPECT_GT(r.stationarity, r.stationarity_tolerance);
}

TEST(ChompStepControl, SafeguardedStepBacktracksAndConverges) {
  Case c = quadraticCase(10.0);
  ChompOptions o;
  o.eta = 1.0;
  o.relative_tolerance = 1e-8;
  const Result r = solveChomp(c.problem, o);
  ASSERT_EQ(r.status, PlanStatus::Converged) << r.message;
  EXPECT_GT(r.rejected_steps, 0);
  const auto& u = r.cost_history.at("total");
  for (std::size_t i = 1; i < u.size(); ++i) EXPECT_LE(u[i], u[i - 1]) << i;
  EXPECT_LE(r.stationarity, r.stationarity_tolerance);
  // Stationarity means the minimiser: r = k ||x - c||_A, so x is within r / k of c in the A-norm.
  EXPECT_LT((r.trajectory - c.target).cwiseAbs().maxCoeff(), 1e-6);
  // eta_k = 8 is the first accepted trial from 1 (|1 - 10/8| = 1/4); afterwards eta_k moves
  // between the accepted range (5, inf) and back, contracting the error by at most 0.9 per
  // accepted step: 1e-8 of r_0 takes a bounded number of them.
  EXPECT_LE(r.iterations, 100);
}

TEST(ChompStepControl, ResidualIsTheNaturalGradientNorm) {
  // One safeguarded iteration from the line: r_0 = k ||x_0 - c||_A, reported when max_iterations = 0.
  Case c = quadraticCase(3.0);
  ChompOptions o;
  o.max_iterations = 0;
  const Result r = solveChomp(c.problem, o);
  const Metric a = Metric::velocity(28);
  const RowMatrix e = c.problem.initial.middleRows(1, 28) - c.target.middleRows(1, 28);
  EXPECT_NEAR(r.stationarity, 3.0 * std::sqrt(a.squaredNorm(e)), 1e-9 * r.stationarity);
  EXPECT_NEAR(r.stationarity_tolerance, o.relative_tolerance * r.stationarity, 1e-12);
}

TEST(ChompStepControl, UphillGradientStalls) {
  Case c = quadraticCase(1.0, /*flip=*/true);
  ChompOptions o;
  o.max_backtracks = 12;
  const Result r = solveChomp(c.problem, o);
  EXPECT_EQ(r.status, PlanStatus::Stalled) << r.message;
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.rejected_steps, 12);
  // Nothing was accepted: the initial trajectory comes back.
  EXPECT_EQ((r.trajectory - c.problem.initial).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ChompStepControl, ExtremeOptions) {
  Case c = quadraticCase(1.0);
  ChompOptions o;
  o.eta = 5e-324;  // 1/eta overflows
  EXPECT_THROW(solveChomp(c.problem, o), InvalidArgument);
  o = ChompOptions{};
  o.max_iterations = INT_MAX;  // must not overflow any size computation
  const Result r = solveChomp(c.problem, o);
  EXPECT_EQ(r.status, PlanStatus::Converged) << r.message;
  EXPECT_THROW(stepControlFromString("newton"), InvalidArgument);
  EXPECT_EQ(stepControlFromString(toString(StepControl::Fixed)), StepControl::Fixed);
}

// A curved goal set: the end of a point robot's path on the circle |q - (2, 0)| = 1, started at
// its top (2, 1); the smoothness prior slides the end toward (1, 0). The projected step of
// Eq. 4.16 meets the circle only to first order, so a full step from the circle leaves it by
// ~|delta|^2: without the second-order correction the filter rejected every full step (500
// iterations, 192 rejected trials, not converged; the fixed step converges in 29). With it the
// safeguarded step keeps pace with the fixed step and ends on the circle.
TEST(ChompStepControl, CurvedGoalSetTakesFullSteps) {
  auto circle = std::make_shared<ConfigurationGoalConstraint>(
      [](const Vector& q, Vector& value, RowMatrix& jacobian) {
        value.resize(1);
        jacobian.resize(1, 2);
        value[0] = (q[0] - 2.0) * (q[0] - 2.0) + q[1] * q[1] - 1.0;
        jacobian << 2.0 * (q[0] - 2.0), 2.0 * q[1];
      },
      1, 2);
  Vector start = Vector::Zero(2), goal(2);
  goal << 2.0, 1.0;
  auto solve = [&](StepControl control) {
    ChompProblem problem;
    problem.robot = robots::pointRobot(2);
    ChompOptions o;
    o.step_control = control;
    o.max_iterations = 500;
    return solveGoalSetChomp(problem, start, goal, 30, {circle}, true, Projection::Kkt, o);
  };
  const Result fixed = solve(StepControl::Fixed);
  const Result safe = solve(StepControl::Safeguarded);
  ASSERT_EQ(fixed.status, PlanStatus::Converged) << fixed.message;
  ASSERT_EQ(safe.status, PlanStatus::Converged) << safe.message;
  EXPECT_LE(safe.constraint_violation, 1e-6);
  EXPECT_LE(safe.iterations, fixed.iterations + 5);
  EXPECT_LE(safe.rejected_steps, 2);
  const Vector end = safe.trajectory.row(29).transpose();
  EXPECT_NEAR((end - Vector((Vector(2) << 2.0, 0.0).finished())).norm(), 1.0, 1e-3);
  EXPECT_LT(end[0], 1.5);  // it slid from the top toward (1, 0)
  const std::vector<double>& u = safe.cost_history.at("total");
  for (size_t i = 1; i < u.size(); ++i) EXPECT_LE(u[i], u[i - 1]);
}

}  // namespace
}  // namespace legible
