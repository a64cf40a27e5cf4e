// One path constraint shared by several threads: evaluation keeps its kinematics scratch per
// call, so concurrent evaluations give bit-identical results to sequential ones.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "legible/robot/builtin_robots.hpp"
#include "legible/constraints/path_constraints.hpp"
#include "test_util.hpp"

using namespace legible;

TEST(PathConstraintThreads, SharedOrientationConstraintIsRaceFree) {
  const RobotModelPtr robot = robots::wam7();
  auto upright = std::make_shared<OrientationConstraint>(robot, Eigen::Vector3d::UnitZ(),
                                                         Eigen::Vector3d::UnitZ());
  const int n_traj = 8, rows = 20;
  std::mt19937 rng(3);
  std::vector<Trajectory> trajectories;
  for (int k = 0; k < n_traj; ++k) trajectories.push_back(test::uniformTrajectory(rows, robot->dof(), rng));
  FreeRows free;
  free.rows = rows;
  free.dof = robot->dof();
  free.first = 1;
  free.last = rows - 2;
  std::vector<Vector> expected;
  for (const auto& t : trajectories) {
    ConstraintBlock b;
    upright->evaluate(t, free, b);
    expected.push_back(b.value);
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int w = 0; w < 4; ++w)
    threads.emplace_back([&, w] {
      for (int rep = 0; rep < 50; ++rep)
        for (int k = 0; k < n_traj; ++k) {
          ConstraintBlock b;
          upright->evaluate(trajectories[(k + w) % n_traj], free, b);
          Vector h(2);
          upright->evaluateConfiguration(trajectories[k].row(3).transpose(), h, nullptr);
          if (!(b.value.array() == expected[(k + w) % n_traj].array()).all() ||
              h[0] != expected[k][4] || h[1] != expected[k][5])
            ++mismatches[w];
        }
    });
  for (auto& t : threads) t.join();
  for (int w = 0; w < 4; ++w) EXPECT_EQ(mismatches[w], 0) << "thread " << w;
}
