// Goal sets (thesis §4.2.3): the specialised update of Eq. 4.19 equals the general projection
// of Eq. 4.16 for constraints on the last waypoint only.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "legible/constraints/goal_set.hpp"
#include "legible/constraints/kkt_projection_step.hpp"
#include "legible/norms/metric.hpp"
#include "test_util.hpp"

namespace legible {
namespace {

using test::randomTrajectory;

// The sphere |q - center| = radius (one nonlinear row) as a goal manifold.
ConstraintPtr sphereGoal(const Vector& center, double radius) {
  const int dof = static_cast<int>(center.size());
  return std::make_shared<ConfigurationGoalConstraint>(
      [center, radius](const Vector& q, Vector& value, RowMatrix& jacobian) {
        const Vector d = q - center;
        value = Vector::Constant(1, d.norm() - radius);
        jacobian = (d / d.norm()).transpose();
      },
      1, dof, ConstraintKind::Equality, "sphere_goal");
}

TEST(GoalSet, Eq419EqualsGeneralProjectorOnEndpointConstraints) {
  std::mt19937 rng(11);
  const int rows = 40, dof = 4;
  for (bool weighted : {false, true}) {
    const Trajectory xi = randomTrajectory(rows, dof, rng);
    const Trajectory g = randomTrajectory(rows, dof, rng, 5.0);
    const FreeRows free = FreeRows::of(xi, true);
    Metric metric = Metric::velocity(free.count(), true);
    if (weighted) metric = metric.withJointWeights((Vector(4) << 1.0, 2.0, 0.5, 4.0).finished());
    RowMatrix G(2, dof);
    G << 1, 0, 1, 0, 0, 1, 0, -1;
    std::vector<ConstraintPtr> constraints = {
        sphereGoal(Vector::Constant(dof, 0.2), 1.5),
        ConfigurationGoalConstraint::linear(G, (Vector(2) << 0.3, -0.2).finished())};
    GoalSetStep special(constraints);
    KktProjectionStep general(constraints);
    Trajectory a, b;
    const StepContext context{xi, g, metric, 4.0, free.first, free.last};
    const auto special_ws = special.makeWorkspace();
    special.step(context, a, *special_ws);
    const auto general_ws = general.makeWorkspace();
    general.step(context, b, *general_ws);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + b.cwiseAbs().maxCoeff()));
    EXPECT_LT(special.lastLinearisedResidual(*special_ws), 1e-10);
    EXPECT_TRUE(general.lastReport(*general_ws).feasible);
    // The start does not move; the correction is smoothed back linearly (Fig. 4.10).
    EXPECT_EQ(a.row(0).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(GoalSet, EndpointCorrectionInterpolatesLinearlyFromTheStart) {
  // With zero gradient only the offset correction acts: each waypoint moves by t_i * dq
  // (the 1/beta A_1^T smoothing of Eq. 4.19 is linear for the velocity metric).
  const int rows = 21, dof = 2;
  Trajectory xi = Trajectory::Zero(rows, dof);
  const FreeRows free = FreeRows::of(xi, true);
  RowMatrix G = RowMatrix::Identity(2, 2);
  GoalSetStep rule({ConfigurationGoalConstraint::linear(G, (Vector(2) << 1.0, -2.0).finished())});
  const Metric metric = Metric::velocity(free.count(), true);
  Trajectory delta;
  rule.step(StepContext{xi, Trajectory::Zero(rows, dof), metric, 1.0, free.first, free.last}, delta);
  for (int i = 0; i < rows; ++i) {
    const double t = static_cast<double>(i) / (rows - 1);
    EXPECT_NEAR(delta(i, 0), t * 1.0, 1e-9);
    EXPECT_NEAR(delta(i, 1), t * -2.0, 1e-9);
  }
}

TEST(GoalSet, InequalityGoalRowsAgreeWithTheGeneralActiveSet) {
  std::mt19937 rng(12);
  const int rows = 30, dof = 3;
  const Trajectory xi = randomTrajectory(rows, dof, rng);
  Trajectory g = randomTrajectory(rows, dof, rng, 3.0);
  const FreeRows free = FreeRows::of(xi, true);
  const Metric metric = Metric::velocity(free.count(), true);
  // Half-spaces q0 <= 0.1 and q1 >= -0.1 on the goal.
  RowMatrix G(2, dof);
  G << 1, 0, 0, 0, -1, 0;
  const Vector c = (Vector(2) << 0.1, 0.1).finished();
  auto halfspaces = std::make_shared<ConfigurationGoalConstraint>(
      [G, c](const Vector& q, Vector& value, RowMatrix& jacobian) {
        value = G * q - c;
        jacobian = G;
      },
      2, dof, ConstraintKind::Inequality, "halfspaces");
  for (double push : {-30.0, 30.0}) {
    g(rows - 1, 0) = push;
    g(rows - 1, 1) = -push;
    GoalSetStep special({halfspaces});
    KktProjectionStep general({halfspaces});
    Trajectory a, b;
    const StepContext context{xi, g, metric, 2.0, free.first, free.last};
    special.step(context, a);
    general.step(context, b);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-8);
    const Vector end = (xi + a).row(rows - 1).transpose();
    EXPECT_LE(end[0], 0.1 + 1e-9);
    EXPECT_GE(end[1], -0.1 - 1e-9);
  }
}

// atan(q0) = 0 on the goal: Newton's method overshoots from |q0| > 1.39 (the full step from
// q0 = 2 lands at -3.54, where |atan| is 1.30 > atan(2) = 1.11), the textbook case of a
// Gauss-Newton correction that leaves the iterate further off a nonlinear set.
ConstraintPtr atanGoal(int dof) {
  return std::make_shared<ConfigurationGoalConstraint>(
      [dof](const Vector& q, Vector& value, RowMatrix& jacobian) {
        value = Vector::Constant(1, std::atan(q[0]));
        jacobian = RowMatrix::Zero(1, dof);
        jacobian(0, 0) = 1.0 / (1.0 + q[0] * q[0]);
      },
      1, dof, ConstraintKind::Equality, "atan_goal");
}

TEST(GoalSet, FarFromANonlinearGoalSetTheCorrectionLowersTheViolation) {
  const int rows = 20, dof = 2;
  Trajectory xi = Trajectory::Zero(rows, dof);
  for (int i = 0; i < rows; ++i) xi(i, 0) = 2.0 * i / (rows - 1);
  const FreeRows free = FreeRows::of(xi, true);
  const Metric metric = Metric::velocity(free.count(), true);
  const Trajectory zero = Trajectory::Zero(rows, dof);
  const StepContext context{xi, zero, metric, 1.0, free.first, free.last};
  GoalSetStep special({atanGoal(dof)});
  ProjectionOptions options;
  options.free_goal = true;
  KktProjectionStep general({atanGoal(dof)}, options);
  Trajectory a, b;
  const auto special_ws = special.makeWorkspace();
  special.step(context, a, *special_ws);
  const auto general_ws = general.makeWorkspace();
  general.step(context, b, *general_ws);
  for (const Trajectory* delta : {&a, &b}) {
    const double end = xi(rows - 1, 0) + (*delta)(rows - 1, 0);
    EXPECT_LT(std::abs(std::atan(end)), 0.9 * std::atan(2.0)) << "endpoint moved to " << end;
  }
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(special.lastCorrectionScale(*special_ws), 1.0);
  EXPECT_EQ(special.lastCorrectionScale(*special_ws), general.lastReport(*general_ws).correction_scale);
  EXPECT_TRUE(general.lastReport(*general_ws).feasible);

  // Near the set the whole Newton correction is taken: Eq. 4.19 unchanged.
  for (int i = 0; i < rows; ++i) xi(i, 0) = 0.01 * i / (rows - 1);
  const StepContext near{xi, zero, metric, 1.0, free.first, free.last};
  special.step(near, a, *special_ws);
  EXPECT_EQ(special.lastCorrectionScale(*special_ws), 1.0);
  EXPECT_NEAR(a(rows - 1, 0), -std::atan(0.01) * (1.0 + 0.01 * 0.01), 1e-12);
}

TEST(GoalSet, BadInput) {
  const int rows = 10, dof = 2;
  const Trajectory xi = Trajectory::Zero(rows, dof);
  const FreeRows fixed_goal = FreeRows::of(xi, false);
  auto goal = ConfigurationGoalConstraint::linear(RowMatrix::Identity(2, 2), Vector::Zero(2));
  ConstraintBlock block;
  EXPECT_THROW(goal->evaluate(xi, fixed_goal, block), InvalidArgument);
  const FreeRows free_goal = FreeRows::of(Trajectory::Zero(rows, 3), true);
  EXPECT_THROW(goal->evaluate(Trajectory::Zero(rows, 3), free_goal, block), InvalidArgument);
  EXPECT_THROW(ConfigurationGoalConstraint::linear(RowMatrix::Identity(2, 2), Vector::Zero(3)),
               InvalidArgument);
  GoalSetStep rule({goal});
  const Metric metric = Metric::velocity(fixed_goal.count());
  Trajectory delta;
  EXPECT_THROW(rule.step(StepContext{xi, xi, metric, 1.0, fixed_goal.first, fixed_goal.last}, delta),
               InvalidArgument);
}

}  // namespace
}  // namespace legible
