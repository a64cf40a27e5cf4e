// The shortcuts behind CHOMP's per-iteration cost (issue 10): DistanceField::lowerBound (block
// minima of the samples), ObstacleCost skipping the exact query of spheres whose bound clears
// the band, and the deferred FCL checks of safeguarded solves. Each must leave the results
// exactly as they were: the bound never exceeds the field, skipping changes no bit of U_obs
// (Eqs. 4.1-4.2) or its gradient, and deferring changes no trajectory or status.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "legible/chomp/chomp_solver.hpp"
#include "legible/chomp/obstacle_cost.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "test_util.hpp"

namespace legible {
namespace {

using test::at;

/// A table with clutter in front of the WAM (the layout of the grasp-in-clutter scenes).
std::shared_ptr<Scene> clutter() {
  auto scene = std::make_shared<Scene>();
  scene->addBox(Eigen::Vector3d(0.8, 1.4, 0.05), at(0.75, 0.0, -0.375), "table");
  scene->addCylinder(0.035, 0.22, at(0.62, -0.15, -0.24), "bottle");
  scene->addBox(Eigen::Vector3d(0.08, 0.06, 0.3), at(0.5, 0.1, -0.2), "box");
  scene->addCylinder(0.04, 0.25, at(0.6, -0.35, -0.225), "can");
  Pose tilted = at(0.45, -0.05, 0.1);
  tilted.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  scene->addBox(Eigen::Vector3d(0.1, 0.2, 0.05), tilted, "tilted");
  scene->addSphere(0.06, at(0.35, 0.3, 0.0), "ball");
  return scene;
}

std::shared_ptr<const DistanceField> fieldOf(const Scene& scene, double resolution) {
  return makeSceneDistanceField(scene, 0.1, resolution);
}

TEST(DistanceFieldLowerBound, NeverExceedsTheFieldInsideOrOutsideTheGrid) {
  const auto scene = clutter();
  for (double resolution : {0.02, 0.037}) {
    const auto sdf = fieldOf(*scene, resolution);
    const Eigen::AlignedBox3d box = sdf->bounds();
    const Eigen::Vector3d lo = box.min() - Eigen::Vector3d::Constant(0.3);
    const Eigen::Vector3d hi = box.max() + Eigen::Vector3d::Constant(0.3);
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    int tight = 0;
    for (int k = 0; k < 50000; ++k) {
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) p[a] = lo[a] + uni(gen) * (hi[a] - lo[a]);
      if (k % 10 == 0) p = box.max();  // the last node, where the clamped cell index is capped
      const double v = sdf->value(p), b = sdf->lowerBound(p);
      ASSERT_LE(b, v + 1e-12) << "at " << p.transpose() << ", resolution " << resolution;
      // 1-Lipschitz samples: within a block diagonal (plus a cell) of the field.
      tight += v - b < (DistanceField::kBoundBlock + 1) * std::sqrt(3.0) * resolution;
    }
    // Away from the grid's border the bound is within a block of the field.
    EXPECT_GT(tight, 15000) << "resolution " << resolution;
  }
  const Eigen::Vector3d nan(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  EXPECT_EQ(fieldOf(*scene, 0.05)->lowerBound(nan), -std::numeric_limits<double>::infinity());
}

TEST(DistanceFieldLowerBound, IsTheSmallestSampleOfTheBlock) {
  const auto sdf = fieldOf(*clutter(), 0.03);
  const Eigen::Vector3i n = sdf->gridSize();
  const int b = DistanceField::kBoundBlock;
  std::mt19937 gen(3);
  for (int trial = 0; trial < 200; ++trial) {
    int cell[3];
    for (int a = 0; a < 3; ++a) cell[a] = std::uniform_int_distribution<int>(0, n[a] - 2)(gen);
    // The block of that cell, nodes faces included.
    double smallest = std::numeric_limits<double>::infinity();
    int first[3], last[3];
    for (int a = 0; a < 3; ++a) {
      first[a] = cell[a] / b * b;
      last[a] = std::min(first[a] + b, n[a] - 1);
    }
    for (int i = first[0]; i <= last[0]; ++i)
      for (int j = first[1]; j <= last[1]; ++j)
        for (int k = first[2]; k <= last[2]; ++k) smallest = std::min(smallest, double(sdf->sample(i, j, k)));
    const Eigen::Vector3d p =
        sdf->bounds().min() + sdf->resolution() * Eigen::Vector3d(cell[0] + 0.5, cell[1] + 0.5, cell[2] + 0.5);
    EXPECT_EQ(sdf->lowerBound(p), smallest);
  }
}

/// WAM trajectories through the clutter: random smooth wiggles of a sweep over the table.
Trajectory sweep(unsigned seed) {
  Vector s(7), e(7);
  s << -1.0, 0.9, 0.0, 1.6, 0.0, 0.5, 0.0;
  e << 1.0, 0.9, 0.2, 1.4, 0.0, 0.6, 0.0;
  Trajectory xi = straightLine(s, e, 60);
  std::mt19937 gen(seed);
  std::normal_distribution<double> noise(0.0, 0.15);
  for (int j = 0; j < 7; ++j) {
    const double a = noise(gen), f = 1.0 + (seed % 3);
    for (int i = 1; i + 1 < xi.rows(); ++i) xi(i, j) += a * std::sin(f * M_PI * i / (xi.rows() - 1));
  }
  return xi;
}

TEST(ObstacleCostBounds, SkippingFarSpheresChangesNoBitOfValueOrGradient) {
  auto robot = robots::wam7();
  const auto sdf = fieldOf(*clutter(), 0.02);
  for (double epsilon : {0.02, 0.05, 0.2}) {
    ObstacleCost cost(robot, sdf, epsilon);
    auto fast = cost.makeWorkspace(), exact = cost.makeWorkspace();
    auto& fw = static_cast<ObstacleCost::Workspace&>(*fast);
    auto& ew = static_cast<ObstacleCost::Workspace&>(*exact);
    ew.exact_clearance = true;
    int in_band = 0, bounded = 0;
    for (unsigned seed = 0; seed < 6; ++seed) {
      const Trajectory xi = sweep(seed);
      Trajectory gf, ge;
      const double uf = cost.valueAndGradient(xi, gf, *fast), ue = cost.valueAndGradient(xi, ge, *exact);
      EXPECT_EQ(uf, ue);
      EXPECT_EQ(cost.value(xi, *fast), ue);
      EXPECT_TRUE((gf.array() == ge.array()).all()) << "seed " << seed;
      for (std::size_t i = 0; i < ew.waypoint_clearance.size(); ++i) {
        const double df = fw.waypoint_clearance[i], de = ew.waypoint_clearance[i];
        if (de <= epsilon) {
          EXPECT_EQ(df, de) << "waypoint " << i;  // exact in the band and inside obstacles
          ++in_band;
        } else {
          EXPECT_GT(df, epsilon);
          EXPECT_LE(df, de);
          bounded += df < de;
        }
      }
      EXPECT_EQ(fw.last_min_clearance <= epsilon, ew.last_min_clearance <= epsilon);
      EXPECT_EQ(fw.last_min_clearance < 0.0, ew.last_min_clearance < 0.0);
    }
    EXPECT_GT(in_band, 0) << "no waypoint near the clutter: the test would not see the band";
    if (epsilon < 0.1) {
      EXPECT_GT(bounded, 0) << "no sphere was skipped";
    }
  }
}

TEST(ObstacleCostBounds, GradientMatchesCentralFiniteDifferencesWithSkipping) {
  auto robot = robots::wam7();
  ObstacleCost cost(robot, fieldOf(*clutter(), 0.02), 0.05);
  auto ws = cost.makeWorkspace();
  Trajectory xi, g;
  for (unsigned seed = 0; seed < 6 && !(g.norm() > 0.0); ++seed) {
    xi = sweep(seed);
    cost.valueAndGradient(xi, g, *ws);
  }
  ASSERT_GT(g.norm(), 0.0) << "no sweep reaches the clutter";
  const Trajectory fd = test::centralDifferences(xi, [&](const Trajectory& x) { return cost.value(x, *ws); });
  // The interpolant's gradient jumps across cell faces: a few entries may straddle one.
  EXPECT_LT((g - fd).norm() / g.norm(), 2e-3);
}

ChompProblem wamProblem(const std::shared_ptr<Scene>& scene, const Vector& s, const Vector& e) {
  ChompProblem problem;
  problem.robot = robots::wam7();
  problem.scene = scene;
  problem.initial = straightLine(s, e, 100);
  return problem;
}

TEST(ChompDeferredChecks, SameTrajectoryAndStatusWithFewerChecks) {
  const auto scene = clutter();
  Vector s(7), e(7);
  int fewer = 0, cases = 0;
  for (int k = 0; k < 4; ++k) {
    s << -1.0 + 0.1 * k, 0.9, 0.0, 1.6, 0.0, 0.5, 0.0;
    e << 1.0, 0.8 + 0.05 * k, 0.2, 1.4, 0.0, 0.6, 0.0;
    const ChompProblem problem = wamProblem(scene, s, e);
    for (int cap : {7, 200}) {
      ChompOptions options;
      options.eta = 5.0;
      options.obstacle_weight = 20.0;
      options.max_iterations = cap;
      options.check_interval = 2;
      ChompOptions eager = options;
      eager.defer_checks = false;
      const Result a = solveChomp(problem, options), b = solveChomp(problem, eager);
      ++cases;
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.success, b.success);
      EXPECT_EQ(a.iterations, b.iterations);
      EXPECT_EQ(a.cost_history.at("total"), b.cost_history.at("total"));
      EXPECT_TRUE((a.trajectory.array() == b.trajectory.array()).all()) << "case " << k << ", cap " << cap;
      EXPECT_EQ(a.time_to_first_feasible_s >= 0.0, b.time_to_first_feasible_s >= 0.0);
      EXPECT_LE(a.collision_checks, b.collision_checks);
      fewer += a.collision_checks < b.collision_checks;
    }
  }
  EXPECT_GT(fewer, cases / 2) << "deferral saved no check: the test does not exercise it";
}

TEST(ChompDeferredChecks, AnInfeasibleFinalIterateReturnsTheNewestFeasibleOne) {
  // The SDF the solver descends on lacks a block that FCL sees, right where the straight line
  // passes: from an initial trajectory bent away from it, the smoothness prior pulls the
  // iterates into the block, so the final iterate collides and the deferred queue must be
  // walked back to the newest feasible iterate, as checking at once would have kept.
  auto robot = robots::wam7();
  auto table = std::make_shared<Scene>();
  table->addBox(Eigen::Vector3d(0.8, 1.4, 0.05), at(0.75, 0.0, -0.375), "table");
  Vector s(7), e(7);
  s << -1.0, 0.9, 0.0, 1.6, 0.0, 0.5, 0.0;
  e << 1.0, 0.9, 0.0, 1.6, 0.0, 0.5, 0.0;
  KinematicsData data(*robot);
  forwardKinematics(*robot, data, (0.5 * (s + e)).eval());
  const Eigen::Vector3d tip = data.link_poses.back().translation();
  int checked = 0;
  for (double size : {0.1, 0.15, 0.2}) {
    auto scene = std::make_shared<Scene>(*table);
    scene->addBox(Eigen::Vector3d::Constant(size), at(tip.x(), tip.y(), tip.z()), "block");
    ChompProblem problem = wamProblem(scene, s, e);
    problem.sdf = fieldOf(*table, 0.02);
    for (int i = 1; i + 1 < 100; ++i) problem.initial(i, 1) -= 0.7 * std::sin(M_PI * i / 99.0);
    CollisionChecker checker(robot, scene);
    if (!checker.checkPath(problem.initial, 0.01).collision_free) continue;
    if (checker.checkPath(straightLine(s, e, 100), 0.01).collision_free) continue;
    ChompOptions options;
    options.eta = 20.0;  // steps of 1/20 of the prior's Newton step: a gradual approach
    options.max_iterations = 80;
    options.relative_tolerance = 0.0;
    options.check_interval = 3;
    ChompOptions eager = options;
    eager.defer_checks = false;
    const Result a = solveChomp(problem, options), b = solveChomp(problem, eager);
    ++checked;
    std::printf("block %.2f: %s, %d iterations, %lld vs %lld checks; %s\n", size, toString(a.status).c_str(),
                a.iterations, static_cast<long long>(a.collision_checks), static_cast<long long>(b.collision_checks),
                a.message.c_str());
    EXPECT_EQ(a.status, b.status) << "block " << size;
    EXPECT_EQ(a.success, b.success);
    EXPECT_EQ(a.message, b.message);
    EXPECT_TRUE((a.trajectory.array() == b.trajectory.array()).all()) << "block " << size;
    EXPECT_TRUE(a.success) << a.message;
    EXPECT_TRUE(checker.checkPath(a.trajectory, 0.01).collision_free);
    // The returned iterate is an earlier one (higher U): the final iterate collided.
    const double u_returned = a.scores.at("smoothness") + options.obstacle_weight * a.scores.at("obstacle");
    EXPECT_LT(a.cost_history.at("total").back(), u_returned) << a.message;
  }
  EXPECT_GT(checked, 0) << "no block size gave a free start and a colliding straight line";
}

}  // namespace
}  // namespace legible
