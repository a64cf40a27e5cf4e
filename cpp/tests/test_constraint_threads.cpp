// Constraints are stateless (constraint.hpp): one constraint object shared by several threads,
// each with its own workspace from makeWorkspace(), gives bit-identical values and Jacobians to
// sequential evaluations, for every kind of constraint (kinematic ones with FK scratch, a cost
// bound with its cost's workspace, goal sets, linear rows). `make test-tsan` runs this too.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "legible/chomp/smoothness_cost.hpp"
#include "legible/constraints/cost_bound_constraint.hpp"
#include "legible/constraints/discrete_goal_set.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/constraints/goal_set.hpp"
#include "legible/constraints/joint_limit_constraint.hpp"
#include "legible/constraints/linear_constraint.hpp"
#include "legible/constraints/path_constraints.hpp"
#include "legible/norms/metric.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "test_util.hpp"

using namespace legible;

namespace {

struct Evaluation {
  Vector value;
  std::vector<Triplet> jacobian;
  bool operator==(const Evaluation& o) const {
    if (value.size() != o.value.size() || !(value.array() == o.value.array()).all()) return false;
    if (jacobian.size() != o.jacobian.size()) return false;
    for (std::size_t t = 0; t < jacobian.size(); ++t)
      if (jacobian[t].row() != o.jacobian[t].row() || jacobian[t].col() != o.jacobian[t].col() ||
          jacobian[t].value() != o.jacobian[t].value())
        return false;
    return true;
  }
};

Evaluation evaluateWith(const Constraint& c, const Trajectory& t, const FreeRows& free,
                        ConstraintWorkspace& workspace) {
  ConstraintBlock block;
  c.evaluate(t, free, block, workspace);
  return {block.value, block.jacobian};
}

std::vector<ConstraintPtr> everyKind(const RobotModelPtr& robot, int rows, bool free_goal) {
  const int dof = robot->dof();
  const int n_free = free_goal ? rows - 1 : rows - 2;
  std::vector<ConstraintPtr> all{
      std::make_shared<OrientationConstraint>(robot, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()),
      std::make_shared<PlaneConstraint>(robot, Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d::UnitZ()),
      std::make_shared<RelativeTransformConstraint>(robot, robot->links()[2].name, robot->links()[5].name,
                                                    Pose::Identity()),
      std::make_shared<JointLimitConstraint>(robot->lowerLimits(), robot->upperLimits()),
      std::make_shared<LinearConstraint>(RowMatrix::Identity(2, n_free * dof).sparseView(), Vector::Zero(2)),
      std::make_shared<CostBoundConstraint>(std::make_shared<SmoothnessCost>(Metric::velocity(n_free, free_goal)),
                                            0.5, true)};
  if (free_goal) {
    GoalRegion region;
    region.pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.4);
    region.bounds << -0.05, 0.05, -0.05, 0.05, 0, 0, -0.2, 0.2, -0.2, 0.2, -3.14159, 3.14159;
    all.push_back(std::make_shared<GoalRegionConstraint>(robot, region));
    all.push_back(std::make_shared<DiscreteGoalSet>(RowMatrix::Random(3, dof)));
    all.push_back(ConfigurationGoalConstraint::linear(RowMatrix::Identity(2, dof), Vector::Ones(2)));
  }
  return all;
}

}  // namespace

TEST(ConstraintThreads, EveryConstraintKindIsSharedRaceFree) {
  const RobotModelPtr robot = robots::wam7();
  const int rows = 12, n_traj = 4;
  std::mt19937 rng(11);
  std::vector<Trajectory> trajectories;
  for (int k = 0; k < n_traj; ++k) trajectories.push_back(test::uniformTrajectory(rows, robot->dof(), rng));
  for (bool free_goal : {false, true}) {
    const FreeRows free = FreeRows::of(trajectories[0], free_goal);
    const std::vector<ConstraintPtr> constraints = everyKind(robot, rows, free_goal);
    // Sequential reference, one workspace per constraint.
    std::vector<std::vector<Evaluation>> expected(constraints.size());
    for (std::size_t c = 0; c < constraints.size(); ++c) {
      const auto workspace = constraints[c]->makeWorkspace();
      for (const Trajectory& t : trajectories) expected[c].push_back(evaluateWith(*constraints[c], t, free, *workspace));
    }
    std::vector<int> mismatches(4, 0);
    std::vector<std::thread> threads;
    for (int w = 0; w < 4; ++w)
      threads.emplace_back([&, w] {
        ConstraintScratch scratch(constraints);
        for (int rep = 0; rep < 10; ++rep)
          for (int k = 0; k < n_traj; ++k)
            for (std::size_t c = 0; c < constraints.size(); ++c) {
              const int which = (k + w) % n_traj;
              if (!(evaluateWith(*constraints[c], trajectories[which], free, *scratch.workspaces[c]) ==
                    expected[c][which]))
                ++mismatches[w];
            }
      });
    for (auto& t : threads) t.join();
    for (int w = 0; w < 4; ++w) EXPECT_EQ(mismatches[w], 0) << "thread " << w << ", free_goal " << free_goal;
  }
}

TEST(ConstraintThreads, AWorkspaceOfAnotherConstraintIsRejected) {
  const RobotModelPtr robot = robots::wam7();
  const Trajectory t = Trajectory::Zero(6, robot->dof());
  const FreeRows free = FreeRows::of(t, false);
  OrientationConstraint upright(robot, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ());
  LinearConstraint linear(RowMatrix::Identity(1, free.variables()).sparseView(), Vector::Zero(1));
  const auto foreign = linear.makeWorkspace();
  ConstraintBlock block;
  EXPECT_THROW(upright.evaluate(t, free, block, *foreign), InvalidArgument);
  const auto own = upright.makeWorkspace();
  EXPECT_THROW(linear.evaluate(t, free, block, *own), InvalidArgument);
  EXPECT_NO_THROW(upright.evaluate(t, free, block, *own));
}
