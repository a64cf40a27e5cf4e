// CHOMP micro-benchmark: per-iteration time for the WAM with N = 100 waypoints in a cluttered
// table scene, split into forward kinematics + Jacobians, SDF queries, and the metric solve;
// and the banded A^-1 solve against a dense precomputed A^-1 product, interleaved in one run.
// Writes benchmarks/results/chomp_cpp.{json,md} (or the directory given as argv[1]).
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "legible/robot/builtin_robots.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/chomp/natural_gradient_step.hpp"
#include "legible/chomp/obstacle_cost.hpp"
#include "legible/chomp/smoothness_cost.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "bench_util.hpp"

using namespace legible;
using Clock = std::chrono::steady_clock;

namespace {

using legible::bench::median;

Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() << x, y, z;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out_dir = argc > 1 ? argv[1] : "benchmarks/results";
  const int n = 100, reps = 200;
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>();
  scene->addBox(Eigen::Vector3d(0.8, 1.4, 0.05), at(0.75, 0.0, -0.375), "table");
  scene->addBox(Eigen::Vector3d(0.2, 0.2, 0.3), at(0.7, 0.0, 0.15), "box");
  scene->addCylinder(0.04, 0.25, at(0.6, -0.3, -0.225), "can");
  scene->addBox(Eigen::Vector3d(0.1, 0.1, 0.2), at(0.8, 0.35, -0.25), "block");
  ChompOptions options;
  auto sdf = makeSceneDistanceField(*scene, fieldPadding(options), options.sdf_resolution);
  Vector s(7), e(7);
  s << -1.2, 0.7, 0.0, 1.3, 0.0, 0.4, 0.0;
  e << 1.2, 0.7, 0.0, 1.3, 0.0, 0.4, 0.0;
  const Trajectory xi = straightLine(s, e, n);

  // Per-iteration pieces, interleaved.
  ObstacleCost obstacle(robot, sdf, options.epsilon);
  obstacle.setProfiling(true);
  const auto obstacle_ws = obstacle.makeWorkspace();
  auto& obstacle_data = static_cast<ObstacleCost::Workspace&>(*obstacle_ws);
  const Metric metric = Metric::velocity(n - 2);
  SmoothnessCost smooth(metric);
  const auto smooth_ws = smooth.makeWorkspace();
  NaturalGradientStep rule;
  Trajectory g_obs, g_smooth, delta;
  std::vector<double> t_kin, t_sdf, t_smooth, t_solve, t_total;
  for (int r = 0; r < reps; ++r) {
    obstacle_data.timings = {};
    const auto a = Clock::now();
    obstacle.valueAndGradient(xi, g_obs, *obstacle_ws);
    const auto b = Clock::now();
    smooth.valueAndGradient(xi, g_smooth, *smooth_ws);
    g_smooth += options.obstacle_weight * g_obs;
    const auto c = Clock::now();
    StepContext ctx{xi, g_smooth, metric, options.eta, 1, n - 2};
    rule.step(ctx, delta);
    const auto d = Clock::now();
    t_kin.push_back(obstacle_data.timings.kinematics_s * 1e6);
    t_sdf.push_back(obstacle_data.timings.distance_s * 1e6);
    t_smooth.push_back(std::chrono::duration<double, std::micro>(c - b).count());
    t_solve.push_back(std::chrono::duration<double, std::micro>(d - c).count());
    t_total.push_back(std::chrono::duration<double, std::micro>(d - a).count());
  }
  // Whole solver iterations (no FCL checks in the loop: SDF feasibility only).
  ChompProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.sdf = sdf;
  problem.initial = xi;
  ChompOptions loop_options = options;
  loop_options.verify_with_fcl = false;
  loop_options.relative_tolerance = 0.0;
  // Per-iteration cost as the difference of 150- and 50-iteration runs (setup cancels out).
  std::vector<double> t_iter;
  for (int r = 0; r < 10; ++r) {
    loop_options.max_iterations = 50;
    const Result short_run = solveChomp(problem, loop_options);
    loop_options.max_iterations = 150;
    const Result long_run = solveChomp(problem, loop_options);
    t_iter.push_back((long_run.time_s - short_run.time_s) * 1e6 /
                     std::max(long_run.iterations - short_run.iterations, 1));
  }

  // Banded solve vs dense A^-1 product, interleaved.
  const Eigen::MatrixXd a_inv = metric.dense().inverse();
  RowMatrix block = RowMatrix::Random(n - 2, 7), x1 = block;
  Eigen::MatrixXd x2(n - 2, 7);
  std::vector<double> t_banded, t_dense;
  double checksum = 0.0;
  for (int r = 0; r < 2000; ++r) {
    x1 = block;
    const auto a = Clock::now();
    metric.solveInPlace(x1);
    const auto b = Clock::now();
    x2.noalias() = a_inv * block;
    const auto c = Clock::now();
    checksum += x1(0, 0) + x2(0, 0);
    t_banded.push_back(std::chrono::duration<double, std::micro>(b - a).count());
    t_dense.push_back(std::chrono::duration<double, std::micro>(c - b).count());
  }
  const double agree = (Eigen::MatrixXd(x1) - x2).norm() / x2.norm();

  const double m_kin = median(t_kin), m_sdf = median(t_sdf), m_smooth = median(t_smooth),
               m_solve = median(t_solve), m_total = median(t_total), m_iter = median(t_iter),
               m_banded = median(t_banded), m_dense = median(t_dense);
  std::ofstream json(out_dir + "/chomp_cpp.json");
  json << "{\n  \"robot\": \"wam7\", \"waypoints\": " << n << ", \"body_spheres\": "
       << robot->bodySpheres().size() << ",\n"
       << "  \"median_us\": {\"kinematics_and_jacobians\": " << m_kin << ", \"sdf_queries\": " << m_sdf
       << ", \"smoothness\": " << m_smooth << ", \"metric_solve\": " << m_solve
       << ", \"gradient_and_step\": " << m_total << ", \"solver_iteration\": " << m_iter << "},\n"
       << "  \"solve_vs_dense_inverse\": {\"banded_us\": " << m_banded << ", \"dense_us\": " << m_dense
       << ", \"ratio_dense_over_banded\": " << m_dense / m_banded << ", \"relative_difference\": " << agree
       << "},\n  \"checksum\": " << checksum << "\n}\n";
  std::ofstream md(out_dir + "/chomp_cpp.md");
  md << "# CHOMP per-iteration cost (WAM, N = " << n << ", " << robot->bodySpheres().size()
     << " body spheres, table + 3 objects)\n\n"
     << "| piece | median (us) |\n|---|---|\n"
     << "| forward kinematics + sphere Jacobians | " << m_kin << " |\n"
     << "| SDF queries (value + gradient) | " << m_sdf << " |\n"
     << "| smoothness value + gradient | " << m_smooth << " |\n"
     << "| metric solve A^-1 g (banded) | " << m_solve << " |\n"
     << "| gradient + step total | " << m_total << " |\n"
     << "| full solver iteration (incl. joint limits, history) | " << m_iter << " |\n\n"
     << "| A^-1 X, (98 x 7) block | median (us) |\n|---|---|\n"
     << "| banded Cholesky solve | " << m_banded << " |\n"
     << "| dense precomputed A^-1 product | " << m_dense << " |\n"
     << "| ratio dense / banded | " << m_dense / m_banded << " |\n";
  std::printf("kin %.1f us, sdf %.1f us, smooth %.1f us, solve %.1f us, total %.1f us, iteration %.1f us\n",
              m_kin, m_sdf, m_smooth, m_solve, m_total, m_iter);
  std::printf("banded %.2f us vs dense %.2f us: ratio %.1f (difference %.1e)\n", m_banded, m_dense,
              m_dense / m_banded, agree);
  return 0;
}
