// Micro-benchmark of Hilbert-norm adaptation (thesis §5.2.1, Aside 1) and DMPs on a 7-DOF
// demonstration with N = 1000 waypoints, interleaved in one process:
//   influence  - adapt() with the norm's cached endpoint influence (O(N * dof), the library)
//   banded     - a banded Cholesky solve per call via Metric (O(N * dof * bandwidth))
//   refactor   - sparse Cholesky factorisation and solve per call (what caching avoids)
// plus DMP fit and rollout. Usage: bench_demonstrations [out_dir] (default benchmarks/results);
// writes demonstrations_cpp.{json,md}.
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "legible/demonstrations/adaptation_prior_cost.hpp"
#include "legible/demonstrations/dmp.hpp"
#include "legible/demonstrations/hilbert_adaptation.hpp"
#include "legible/norms/metric.hpp"
#include "legible/norms/trajectory_norm.hpp"
#include "bench_util.hpp"

using namespace legible;

namespace {

using legible::bench::median;

}  // namespace

int main(int argc, char** argv) {
  const std::string out_dir = argc > 1 ? argv[1] : "benchmarks/results";
  const int n = 1000, dof = 7, rounds = 200;
  Trajectory demo(n, dof);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < dof; ++j) {
      const double t = double(i) / (n - 1);
      demo(i, j) = t * (j + 1) * 0.3 + 0.2 * std::sin(M_PI * t * (j + 1));
    }
  const Vector start = Vector::LinSpaced(dof, -0.5, 0.5), goal = Vector::LinSpaced(dof, 1.0, -1.0);
  const TrajectoryNorm velocity = TrajectoryNorm::velocity(n), jerk = TrajectoryNorm::jerk(n);
  const Metric banded_velocity = velocity.metric();
  const Metric banded_jerk = jerk.metric();
  Trajectory out(n, dof);
  double sink = 0.0;

  // Per-call banded solve: delta_free = -M_ff^-1 M_fc delta_c, M_fc applied through the bands.
  auto bandedAdapt = [&](const TrajectoryNorm& norm, const Metric& metric) {
    const auto& m = norm.matrix();
    const Eigen::RowVectorXd ds = start.transpose() - demo.row(0);
    const Eigen::RowVectorXd dg = goal.transpose() - demo.row(n - 1);
    RowMatrix rhs = RowMatrix::Zero(n - 2, dof);
    for (int k = 0; k < m.outerSize(); ++k)
      for (TrajectoryNorm::Sparse::InnerIterator it(m, k); it; ++it) {
        const int r = static_cast<int>(it.row()), c = static_cast<int>(it.col());
        if (r < 1 || r > n - 2) continue;
        if (c == 0) rhs.row(r - 1) -= it.value() * ds;
        if (c == n - 1) rhs.row(r - 1) -= it.value() * dg;
      }
    metric.solveInPlace(rhs);
    out = demo;
    out.middleRows(1, n - 2) += rhs;
    out.row(0) = start.transpose();
    out.row(n - 1) = goal.transpose();
  };
  auto refactorAdapt = [&](const TrajectoryNorm& norm) {
    const TrajectoryNorm::Sparse m = norm.matrix();
    const TrajectoryNorm::Sparse ff = m.block(1, 1, n - 2, n - 2);
    Eigen::SimplicialLLT<TrajectoryNorm::Sparse> chol(ff);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n - 2, dof);
    const Eigen::RowVectorXd ds = start.transpose() - demo.row(0);
    const Eigen::RowVectorXd dg = goal.transpose() - demo.row(n - 1);
    rhs -= Eigen::VectorXd(m.block(1, 0, n - 2, 1)) * ds;
    rhs -= Eigen::VectorXd(m.block(1, n - 1, n - 2, 1)) * dg;
    out = demo;
    out.middleRows(1, n - 2) += chol.solve(rhs);
  };

  std::map<std::string, std::function<void()>> cases = {
      {"adapt_velocity_influence", [&] { adaptInto(demo, start, goal, velocity, out); }},
      {"adapt_jerk_influence", [&] { adaptInto(demo, start, goal, jerk, out); }},
      {"adapt_velocity_banded_solve", [&] { bandedAdapt(velocity, banded_velocity); }},
      {"adapt_jerk_banded_solve", [&] { bandedAdapt(jerk, banded_jerk); }},
      {"adapt_velocity_refactorise", [&] { refactorAdapt(velocity); }},
      {"adapt_jerk_refactorise", [&] { refactorAdapt(jerk); }},
  };
  std::map<std::string, std::vector<double>> times;
  for (int r = 0; r < rounds; ++r)
    for (auto& [name, fn] : cases) {  // interleaved
      const auto t0 = std::chrono::steady_clock::now();
      fn();
      times[name].push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      sink += out(n / 2, 0);
    }
  std::vector<double> fit_t, roll_t;
  for (int r = 0; r < 20; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    const Dmp dmp = Dmp::fit(demo, DmpOptions{50});
    auto t1 = std::chrono::steady_clock::now();
    const Trajectory roll = dmp.rollout(start, goal, n);
    auto t2 = std::chrono::steady_clock::now();
    fit_t.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    roll_t.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    sink += roll(n / 2, 0);
  }

  std::ofstream json(out_dir + "/demonstrations_cpp.json");
  std::ofstream md(out_dir + "/demonstrations_cpp.md");
  if (!json || !md) {
    std::fprintf(stderr, "cannot write to %s\n", out_dir.c_str());
    return 1;
  }
  const double base = median(times["adapt_velocity_influence"]);
  json << "{\n  \"n_waypoints\": " << n << ", \"dof\": " << dof << ", \"rounds\": " << rounds
       << ",\n  \"median_us\": {";
  md << "# Demonstrations C++ micro-benchmark (N = " << n << ", dof = " << dof
     << ", medians of " << rounds << " interleaved rounds)\n\n"
     << "Command: `build/<dir>/bench_demonstrations benchmarks/results`\n\n"
     << "| case | median (µs) | ratio to adapt_velocity_influence |\n|---|---|---|\n";
  bool first = true;
  for (auto& [name, v] : times) {
    const double med = median(v);
    json << (first ? "\n" : ",\n") << "    \"" << name << "\": " << med;
    md << "| " << name << " | " << med << " | " << med / base << " |\n";
    first = false;
  }
  json << "\n  },\n  \"dmp_fit_ms\": " << median(fit_t) << ", \"dmp_rollout_ms\": "
       << median(roll_t) << ",\n  \"goal_adapt_us\": 100\n}\n";
  md << "\nDMP (50 basis functions): fit " << median(fit_t) << " ms, rollout " << median(roll_t)
     << " ms. Goal for adaptation: <= 100 µs.\n";
  std::printf("adapt velocity %.2f us, jerk %.2f us; checksum %g\n", base,
              median(times["adapt_jerk_influence"]), sink);
  return 0;
}
