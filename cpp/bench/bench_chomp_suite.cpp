// CHOMP per-iteration cost on a problem suite (issue 10): the WAM with N = 100 waypoints on the
// grasp-in-clutter problems that benchmarks/bench_core.py writes to a text file, solved as
// `legible.chomp` solves them (plan(), straight-line start, eta 5, alpha 20, cap 1000), with the
// step control given on the command line.
//
// "Per iteration" is the whole solve time (Result::time_s: prepare, iterate and finalise, with
// the SDF already cached) over the accepted iterations. The break-down is the solver's own
// stage timers (ChompOptions::timings); "other" is what they do not cover (bookkeeping,
// histories, the acceptance test).
//
// Usage: bench_chomp_suite <problems.txt> <fixed|safeguarded> <repeats> [max_iterations]
//        [zero_tolerance (0|1)] [problem name]
// zero_tolerance 1 sets both stationarity tolerances to 0 (every solve runs to the cap); a
// problem name runs that problem alone.
// Prints one JSON object per problem (median over repeats of the solve time) and a summary.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "legible/chomp/chomp_solver.hpp"
#include "legible/chomp/distance_field_cache.hpp"
#include "legible/chomp/obstacle_cost.hpp"
#include "legible/chomp/plan.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "bench_util.hpp"

using namespace legible;
using Clock = std::chrono::steady_clock;

namespace {

struct SuiteProblem {
  std::string name;
  Vector start, goal;
  ScenePtr scene;
};

Vector readVector(std::istringstream& in, int n) {
  Vector v(n);
  for (int i = 0; i < n; ++i) in >> v[i];
  return v;
}

Pose readPose(std::istringstream& in) {
  Pose p = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) in >> p.matrix()(r, c);
  return p;
}

/// The format bench_core.py writes: "problem <name>", "start <7>", "goal <7>", then one line per
/// object ("box <name> sx sy sz <3x4 pose>", "cylinder <name> r l <pose>", "sphere <name> r
/// <pose>"), and "end".
std::vector<SuiteProblem> readSuite(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path);
  std::vector<SuiteProblem> out;
  std::shared_ptr<Scene> scene;
  std::string line;
  while (std::getline(file, line)) {
    std::istringstream in(line);
    std::string key, name;
    in >> key;
    if (key == "problem") {
      out.emplace_back();
      in >> out.back().name;
      scene = std::make_shared<Scene>();
    } else if (key == "start") {
      out.back().start = readVector(in, 7);
    } else if (key == "goal") {
      out.back().goal = readVector(in, 7);
    } else if (key == "box") {
      Eigen::Vector3d size;
      in >> name >> size[0] >> size[1] >> size[2];
      scene->addBox(size, readPose(in), name);
    } else if (key == "cylinder") {
      double r, l;
      in >> name >> r >> l;
      scene->addCylinder(r, l, readPose(in), name);
    } else if (key == "sphere") {
      double r;
      in >> name >> r;
      scene->addSphere(r, readPose(in), name);
    } else if (key == "end") {
      out.back().scene = scene;
    }
  }
  return out;
}

/// CPU time of the calling thread (s): unlike wall time it leaves out the time the thread
/// waits for a core, which on a loaded machine is most of it.
double threadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s problems.txt fixed|safeguarded repeats [max_iterations] [zero_tolerance] [name]\n",
                 argv[0]);
    return 2;
  }
  std::vector<SuiteProblem> suite = readSuite(argv[1]);
  if (argc > 6)
    suite.erase(std::remove_if(suite.begin(), suite.end(), [&](const SuiteProblem& p) { return p.name != argv[6]; }),
                suite.end());
  const StepControl control = stepControlFromString(argv[2]);
  const int repeats = std::max(1, std::atoi(argv[3]));
  const int cap = argc > 4 ? std::atoi(argv[4]) : 1000;
  const auto robot = robots::wam7();
  ChompOptions options;
  options.eta = 5.0;
  options.obstacle_weight = 20.0;
  options.max_iterations = cap;
  options.step_control = control;
  if (argc > 5 && std::atoi(argv[5]) != 0) options.relative_tolerance = options.absolute_tolerance = 0.0;

  ChompTimings total;
  std::vector<double> t_exact, t_bounded;  // U_obs with its gradient at the final trajectories
  // Of the default evaluation: forward kinematics of the N waypoints alone, and the cost's own
  // split (kinematics with sphere placement and the gradient pass / distance queries).
  std::vector<double> t_fk, t_kinematics, t_distance;
  double sum_time = 0.0, sum_cpu = 0.0;
  long sum_iterations = 0, sum_rejected = 0;
  std::printf("[\n");
  for (const SuiteProblem& sp : suite) {
    TrajectoryProblem problem;
    problem.robot = robot;
    problem.scene = sp.scene;
    problem.start = sp.start;
    problem.goal = sp.goal;
    problem.n_waypoints = 100;
    problem.sdf = sharedDistanceFieldCache().get(*sp.scene, fieldPadding(options), options.sdf_resolution,
                                                 Clock::now() + std::chrono::seconds(60));
    // The median solve by time, with its own stage timings.
    std::vector<std::pair<double, ChompTimings>> runs;
    std::vector<double> cpu;
    Result r;
    for (int rep = 0; rep < repeats; ++rep) {
      ChompTimings timings;
      ChompOptions o = options;
      o.timings = &timings;
      const double c0 = threadSeconds();
      r = plan(problem, o);
      cpu.push_back(threadSeconds() - c0);
      runs.emplace_back(r.time_s, timings);
    }
    std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    // The obstacle term at the final trajectory, every sphere looked up exactly (as before the
    // lower bounds) vs the default, interleaved.
    {
      ObstacleCost obstacle(robot, problem.sdf, options.epsilon);
      auto fast = obstacle.makeWorkspace(), exact = obstacle.makeWorkspace();
      static_cast<ObstacleCost::Workspace&>(*exact).exact_clearance = true;
      Trajectory g;
      for (int rep = 0; rep < 20; ++rep) {
        const auto a = Clock::now();
        obstacle.valueAndGradient(r.trajectory, g, *exact);
        const auto b = Clock::now();
        obstacle.valueAndGradient(r.trajectory, g, *fast);
        const auto c = Clock::now();
        t_exact.push_back(std::chrono::duration<double, std::micro>(b - a).count());
        t_bounded.push_back(std::chrono::duration<double, std::micro>(c - b).count());
      }
      KinematicsData data(*robot);
      for (int rep = 0; rep < 20; ++rep) {
        const auto a = Clock::now();
        for (Eigen::Index i = 0; i < r.trajectory.rows(); ++i)
          forwardKinematics(*robot, data, r.trajectory.row(i).transpose());
        t_fk.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
      }
      obstacle.setProfiling(true);
      auto& fw = static_cast<ObstacleCost::Workspace&>(*fast);
      for (int rep = 0; rep < 20; ++rep) {
        fw.timings = {};
        obstacle.valueAndGradient(r.trajectory, g, *fast);
        t_kinematics.push_back(1e6 * fw.timings.kinematics_s);
        t_distance.push_back(1e6 * fw.timings.distance_s);
      }
    }
    const auto& [t, tm] = runs[runs.size() / 2];
    sum_time += t;
    sum_cpu += bench::median(cpu);
    sum_iterations += r.iterations;
    sum_rejected += r.rejected_steps;
    total.prepare_s += tm.prepare_s;
    total.finalise_s += tm.finalise_s;
    total.evaluations_s += tm.evaluations_s;
    total.steps_s += tm.steps_s;
    total.checks_s += tm.checks_s;
    total.evaluations += tm.evaluations;
    total.steps += tm.steps;
    total.path_checks += tm.path_checks;
    std::printf("  {\"problem\": \"%s\", \"status\": \"%s\", \"iterations\": %d, \"rejected\": %d, "
                "\"final_U\": %.17g, \"time_us\": %.1f, \"us_per_iteration\": %.1f, \"evaluations\": %d, "
                "\"path_checks\": %d, \"collision_checks\": %lld, "
                "\"trajectory_sum\": %.17g},\n",
                sp.name.c_str(), toString(r.status).c_str(), r.iterations, r.rejected_steps,
                r.cost_history.at("total").back(), 1e6 * t, 1e6 * t / std::max(r.iterations, 1),
                tm.evaluations, tm.path_checks,
                static_cast<long long>(r.collision_checks), r.trajectory.sum());
  }
  const double it = static_cast<double>(std::max(sum_iterations, 1L));
  const double known =
      total.prepare_s + total.finalise_s + total.evaluations_s + total.steps_s + total.checks_s;
  std::printf("  {\"summary\": true, \"step_control\": \"%s\", \"problems\": %zu, \"iterations\": %ld, "
              "\"rejected\": %ld, \"time_us\": %.1f, \"us_per_iteration\": %.2f, \"cpu_us_per_iteration\": %.2f, "
              "\"counts\": {\"evaluations\": %d, \"steps\": %d, "
              "\"path_checks\": %d}, \"us_per_iteration_by_stage\": {\"prepare\": %.2f, "
              "\"evaluations\": %.2f, \"steps_and_solves\": %.2f, "
              "\"fcl_path_checks\": %.2f, \"finalise\": %.2f, \"other\": %.2f}, "
              "\"obstacle_value_and_gradient_us\": {\"every_sphere_exact\": %.2f, \"with_lower_bounds\": %.2f, "
              "\"forward_kinematics_alone\": %.2f, \"kinematics_placement_and_gradient_pass\": %.2f, "
              "\"distance_queries\": %.2f}}\n]\n",
              toString(control).c_str(), suite.size(), sum_iterations, sum_rejected, 1e6 * sum_time,
              1e6 * sum_time / it, 1e6 * sum_cpu / it, total.evaluations, total.steps,
              total.path_checks, 1e6 * total.prepare_s / it, 1e6 * total.evaluations_s / it,
              1e6 * total.steps_s / it, 1e6 * total.checks_s / it,
              1e6 * total.finalise_s / it, 1e6 * (sum_time - known) / it, bench::median(t_exact),
              bench::median(t_bounded), bench::median(t_fk), bench::median(t_kinematics),
              bench::median(t_distance));
  return 0;
}
