// Tests of the sparse KKT projection step (thesis Eq. 4.13-4.16) on synthetic constraints.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "legible/constraints/cost_bound_constraint.hpp"
#include "legible/constraints/joint_limit_constraint.hpp"
#include "legible/constraints/kkt_projection_step.hpp"
#include "legible/constraints/linear_constraint.hpp"
#include "legible/norms/metric.hpp"
#include "test_util.hpp"

namespace legible {
namespace {

using test::randomTrajectory;

// Block-sparse random linear constraint: `per_row` rows coupling joints of waypoint i and i+1.
std::shared_ptr<LinearConstraint> randomBandedConstraint(const FreeRows& free, int per_waypoint,
                                                         std::mt19937& rng,
                                                         ConstraintKind kind = ConstraintKind::Equality) {
  std::normal_distribution<double> normal;
  std::vector<Triplet> t;
  int row = 0;
  for (int i = free.first; i <= free.last; i += 3)
    for (int r = 0; r < per_waypoint; ++r, ++row)
      for (int di = 0; di < 2 && i + di <= free.last; ++di)
        for (int j = 0; j < free.dof; ++j) t.emplace_back(row, free.column(i + di, j), normal(rng));
  SparseMatrix G(row, free.variables());
  G.setFromTriplets(t.begin(), t.end());
  Vector c(row);
  for (int r = 0; r < row; ++r) c[r] = normal(rng);
  return std::make_shared<LinearConstraint>(G, c, kind);
}

// Dense Kronecker expansion of A for the row-major free-variable order, joint weights applied.
Eigen::MatrixXd expanded(const Metric& metric, int dof) {
  const RowMatrix a = metric.dense();
  const int n = metric.size();
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n * dof, n * dof);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < dof; ++j)
        h(i * dof + j, k * dof + j) =
            a(i, k) * (metric.jointWeights().size() ? metric.jointWeights()[j] : 1.0);
  return h;
}

Vector freeVector(const Trajectory& t, const FreeRows& free) {
  Vector v(free.variables());
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j) v[free.column(i, j)] = t(i, j);
  return v;
}

TEST(KktProjection, FeasibleTrajectoryWithZeroGradientIsFixed) {
  std::mt19937 rng(1);
  const int rows = 30, dof = 3;
  Trajectory xi = randomTrajectory(rows, dof, rng);
  const FreeRows free = FreeRows::of(xi, false);
  auto c = randomBandedConstraint(free, 2, rng);
  // Make xi feasible: c := G x.
  ConstraintBlock block;
  c->evaluate(xi, free, block);
  SparseMatrix G = constraintJacobian(*c, xi, free);
  auto feasible = std::make_shared<LinearConstraint>(G, G * freeVector(xi, free));
  auto limits = std::make_shared<JointLimitConstraint>(Vector::Constant(dof, -10.0),
                                                       Vector::Constant(dof, 10.0));
  KktProjectionStep rule({feasible, limits});
  const Metric metric = Metric::velocity(free.count());
  const Trajectory zero = Trajectory::Zero(rows, dof);
  Trajectory delta;
  const auto rule_ws = rule.makeWorkspace();
  rule.step(StepContext{xi, zero, metric, 5.0, free.first, free.last}, delta, *rule_ws);
  EXPECT_LT(delta.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(rule.lastReport(*rule_ws).feasible);
  EXPECT_LT(rule.violation(xi), 1e-10);
}

TEST(KktProjection, LinearisedConstraintHoldsAfterOneStepAndMatchesEq416) {
  std::mt19937 rng(2);
  const int rows = 24, dof = 2;
  for (bool weighted : {false, true}) {
    Trajectory xi = randomTrajectory(rows, dof, rng);
    const Trajectory g = randomTrajectory(rows, dof, rng, 10.0);
    const FreeRows free = FreeRows::of(xi, false);
    auto c = randomBandedConstraint(free, 2, rng);
    Metric metric = Metric::velocity(free.count());
    if (weighted) metric = metric.withJointWeights((Vector(2) << 0.5, 3.0).finished());
    const double eta = 7.0;
    KktProjectionStep rule({c});
    Trajectory delta;
    const auto rule_ws = rule.makeWorkspace();
    rule.step(StepContext{xi, g, metric, eta, free.first, free.last}, delta, *rule_ws);
    const SparseMatrix B = constraintJacobian(*c, xi, free);
    ConstraintBlock block;
    c->evaluate(xi, free, block);
    const Vector d = freeVector(delta, free);
    EXPECT_LT((B * d + block.value).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_TRUE(rule.lastReport(*rule_ws).feasible);
    // Eq. 4.16 with dense inverses (small problem only).
    const Eigen::MatrixXd Ainv = expanded(metric, dof).inverse();
    const Eigen::MatrixXd Bd = Eigen::MatrixXd(B);
    const Eigen::MatrixXd S = Bd * Ainv * Bd.transpose();
    const Vector gv = freeVector(g, free);
    const Vector unconstrained = -Ainv * gv / eta;
    const Vector zero_set = Ainv * Bd.transpose() * S.ldlt().solve(Bd * Ainv * gv) / eta;
    const Vector offset = -Ainv * Bd.transpose() * S.ldlt().solve(block.value);
    const Vector expected = unconstrained + zero_set + offset;
    EXPECT_LT((d - expected).norm(), 1e-9 * expected.norm());
    // Rows outside the free range stay untouched.
    EXPECT_EQ(delta.row(0).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(delta.row(rows - 1).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(KktProjection, JointLimitsActiveSetWhereUnconstrainedStepViolates) {
  std::mt19937 rng(3);
  const int rows = 40, dof = 3;
  Trajectory xi = Trajectory::Zero(rows, dof);
  for (int i = 0; i < rows; ++i) xi.row(i) << 0.9 * i / (rows - 1), 0.0, -0.5;
  Trajectory g = randomTrajectory(rows, dof, rng, 1.0);
  g.col(0).array() -= 40.0;  // pushes joint 0 up beyond its limit
  const Vector lower = Vector::Constant(dof, -1.0), upper = Vector::Constant(dof, 1.0);
  auto limits = std::make_shared<JointLimitConstraint>(lower, upper);
  const FreeRows free = FreeRows::of(xi, false);
  const Metric metric = Metric::velocity(free.count());
  const double eta = 1.0;

  Trajectory plain = -g.middleRows(1, free.count()) / eta;
  metric.solveInPlace(plain);
  ASSERT_GT((xi.middleRows(1, free.count()) + plain).col(0).maxCoeff(), 1.0 + 1e-3);

  KktProjectionStep rule({limits});
  Trajectory delta;
  const auto rule_ws = rule.makeWorkspace();
  rule.step(StepContext{xi, g, metric, eta, free.first, free.last}, delta, *rule_ws);
  const Trajectory next = xi + delta;
  EXPECT_LE(next.maxCoeff(), 1.0 + 1e-10);
  EXPECT_GE(next.minCoeff(), -1.0 - 1e-10);
  EXPECT_GT(rule.lastReport(*rule_ws).active_inequalities, 0);
  EXPECT_TRUE(rule.lastReport(*rule_ws).feasible);
  // KKT conditions of the QP: multipliers of inequality rows are >= 0, and zero off the set.
  EXPECT_GE(rule.multipliers(*rule_ws).minCoeff(), -1e-9);
  // The projected step beats clipping the unconstrained step, in the model of Eq. 4.13.
  const Eigen::MatrixXd H = eta * expanded(metric, dof);
  auto model = [&](const Trajectory& step) {
    const Vector d = freeVector(step, free);
    return freeVector(g, free).dot(d) + 0.5 * d.dot(H * d);
  };
  Trajectory clipped = Trajectory::Zero(rows, dof);
  clipped.middleRows(1, free.count()) = plain;
  clipped = ((xi + clipped).cwiseMin(1.0).cwiseMax(-1.0) - xi).eval();
  clipped.row(0).setZero();
  clipped.row(rows - 1).setZero();
  EXPECT_LE(model(delta), model(clipped) + 1e-9);
  // Convex QP: no feasible point nearby has a lower model value.
  std::normal_distribution<double> normal(0.0, 0.05);
  for (int trial = 0; trial < 20; ++trial) {
    Trajectory other = delta;
    for (int i = 1; i < rows - 1; ++i)
      for (int j = 0; j < dof; ++j) other(i, j) += normal(rng);
    other = ((xi + other).cwiseMin(1.0).cwiseMax(-1.0) - xi).eval();
    other.row(0).setZero();
    other.row(rows - 1).setZero();
    EXPECT_LE(model(delta), model(other) + 1e-9);
  }
  // Warm start: a second step at the projected point keeps the limits.
  rule.step(StepContext{next, g, metric, eta, free.first, free.last}, delta, *rule_ws);
  EXPECT_LE((next + delta).maxCoeff(), 1.0 + 1e-10);
}

TEST(KktProjection, RedundantRowsAreFineContradictoryRowsGiveStatusNotNaN) {
  std::mt19937 rng(4);
  const int rows = 12, dof = 2;
  Trajectory xi = randomTrajectory(rows, dof, rng);
  const Trajectory g = randomTrajectory(rows, dof, rng);
  const FreeRows free = FreeRows::of(xi, false);
  const Metric metric = Metric::velocity(free.count());
  auto fix = [&](double value) {
    SparseMatrix G(1, free.variables());
    G.insert(0, free.column(5, 1)) = 1.0;
    return std::make_shared<LinearConstraint>(G, Vector::Constant(1, value));
  };
  Trajectory single, redundant, contradictory;
  KktProjectionStep one({fix(0.3)});
  one.step(StepContext{xi, g, metric, 3.0, free.first, free.last}, single);
  KktProjectionStep two({fix(0.3), fix(0.3)});
  const auto two_ws = two.makeWorkspace();
  two.step(StepContext{xi, g, metric, 3.0, free.first, free.last}, redundant, *two_ws);
  EXPECT_TRUE(two.lastReport(*two_ws).feasible);
  EXPECT_LT((single - redundant).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_NEAR(xi(5, 1) + redundant(5, 1), 0.3, 1e-9);

  KktProjectionStep bad({fix(0.3), fix(0.7)});
  const auto bad_ws = bad.makeWorkspace();
  bad.step(StepContext{xi, g, metric, 3.0, free.first, free.last}, contradictory, *bad_ws);
  EXPECT_FALSE(bad.lastReport(*bad_ws).feasible);
  EXPECT_TRUE(contradictory.allFinite());
  // The regularised least-squares step lands between the two demands.
  EXPECT_NEAR(xi(5, 1) + contradictory(5, 1), 0.5, 1e-3);
}

TEST(KktProjection, BadInput) {
  std::mt19937 rng(5);
  const int rows = 5, dof = 1;
  Trajectory xi = randomTrajectory(rows, dof, rng);
  const FreeRows free = FreeRows::of(xi, false);
  const Metric metric = Metric::velocity(free.count());
  // More equality rows (4) than free variables (3).
  SparseMatrix G(4, free.variables());
  for (int r = 0; r < 4; ++r) G.insert(r, r % 3) = 1.0 + r;
  KktProjectionStep rule({std::make_shared<LinearConstraint>(G, Vector::Zero(4))});
  Trajectory delta;
  const Trajectory zero = Trajectory::Zero(rows, dof);
  EXPECT_THROW(rule.step(StepContext{xi, zero, metric, 1.0, free.first, free.last}, delta),
               InvalidArgument);
  // Constraint for another dof.
  KktProjectionStep wrong({std::make_shared<JointLimitConstraint>(Vector::Zero(3), Vector::Ones(3))});
  EXPECT_THROW(wrong.step(StepContext{xi, zero, metric, 1.0, free.first, free.last}, delta),
               InvalidArgument);
  // Metric of the wrong size, null constraint, bad limits.
  const Metric other = Metric::velocity(free.count() + 2);
  KktProjectionStep none({});
  EXPECT_THROW(none.step(StepContext{xi, zero, other, 1.0, free.first, free.last}, delta),
               InvalidArgument);
  EXPECT_THROW(KktProjectionStep({nullptr}), InvalidArgument);
  EXPECT_THROW(JointLimitConstraint(Vector::Ones(2), Vector::Zero(2)), InvalidArgument);
}

TEST(KktProjection, NoConstraintsIsTheNaturalGradientStep) {
  std::mt19937 rng(6);
  Trajectory xi = randomTrajectory(20, 3, rng);
  const Trajectory g = randomTrajectory(20, 3, rng);
  const FreeRows free = FreeRows::of(xi, false);
  const Metric metric = Metric::velocity(free.count());
  KktProjectionStep rule({});
  Trajectory delta;
  rule.step(StepContext{xi, g, metric, 2.0, free.first, free.last}, delta);
  RowMatrix expected = -g.middleRows(1, free.count()) / 2.0;
  metric.solveInPlace(expected);
  EXPECT_LT((delta.middleRows(1, free.count()) - expected).cwiseAbs().maxCoeff(), 1e-10);
}


// C = 1/2 |xi - 1|^2 over the whole trajectory: the cost bounded by the trust region.
class OffsetCost : public Cost {
 public:
  std::string name() const override { return "offset"; }
  using Cost::value;
  using Cost::valueAndGradient;
  double value(const Trajectory& t, CostWorkspace&) const override { return 0.5 * (t.array() - 1.0).square().sum(); }
  double valueAndGradient(const Trajectory& t, Trajectory& g, CostWorkspace&) const override {
    g = (t.array() - 1.0).matrix();
    return value(t);
  }
};

TEST(KktProjection, CostBoundIsTheTrustRegionOfEq620) {
  std::mt19937 rng(7);
  const int rows = 30, dof = 2;
  Trajectory xi = Trajectory::Constant(rows, dof, 1.0);
  xi += 0.05 * randomTrajectory(rows, dof, rng);
  Trajectory g = randomTrajectory(rows, dof, rng, 50.0);
  const FreeRows free = FreeRows::of(xi, false);
  const Metric metric = Metric::velocity(free.count());
  auto cost = std::make_shared<OffsetCost>();
  const double c0 = cost->value(xi);
  Trajectory cg;
  cost->valueAndGradient(xi, cg);
  // Loose bound: inactive, the plain natural-gradient step (Eq. 6.18).
  KktProjectionStep loose({std::make_shared<CostBoundConstraint>(cost, c0 + 1e6)});
  Trajectory delta;
  const auto loose_ws = loose.makeWorkspace();
  loose.step(StepContext{xi, g, metric, 1.0, free.first, free.last}, delta, *loose_ws);
  RowMatrix plain = -g.middleRows(1, free.count());
  metric.solveInPlace(plain);
  EXPECT_LT((delta.middleRows(1, free.count()) - plain).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(loose.lastReport(*loose_ws).active_rows, 0);
  // Tight bound: active, the linearised cost meets beta exactly (Eq. 6.20).
  const double beta = c0 + 1e-3;
  const double linear_plain = c0 + freeVector(cg, free).dot(freeVector(delta, free));
  ASSERT_GT(linear_plain, beta);
  KktProjectionStep tight({std::make_shared<CostBoundConstraint>(cost, beta)});
  const auto tight_ws = tight.makeWorkspace();
  tight.step(StepContext{xi, g, metric, 1.0, free.first, free.last}, delta, *tight_ws);
  EXPECT_NEAR(c0 + freeVector(cg, free).dot(freeVector(delta, free)), beta, 1e-9);
  EXPECT_GT(tight.multipliers(*tight_ws)[0], 0.0);
}

}  // namespace
}  // namespace legible
