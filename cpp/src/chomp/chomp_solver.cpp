#include "legible/chomp_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "legible/collision_checker.hpp"
#include "legible/natural_gradient_step.hpp"
#include "legible/obstacle_cost.hpp"
#include "legible/smoothness_cost.hpp"

namespace legible {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

/// One weighted objective term and its history.
struct Term {
  CostPtr cost;
  double weight;
  std::vector<double>* history;
};

/// Everything mutable during a solve, allocated once.
struct Workspace {
  Trajectory xi, gradient, term_gradient, delta, violation, best;
  std::vector<Term> terms;
  std::vector<double>* total_history = nullptr;
};

/// U and dU/dxi at ws.xi; appends each term's value to its history when `record`.
double evaluate(Workspace& ws, bool record) {
  ws.gradient.setZero();
  double total = 0.0;
  for (Term& t : ws.terms) {
    const double v = t.cost->valueAndGradient(ws.xi, ws.term_gradient);
    ws.gradient += t.weight * ws.term_gradient;
    total += t.weight * v;
    if (record) t.history->push_back(v);
  }
  if (record) ws.total_history->push_back(total);
  return total;
}

/// Moves the free rows back inside the joint limits. Each round smooths the violation through
/// A^-1 and scales it so that the worst violated entry lands on its limit (as in CHOMP); the
/// last round clamps whatever small violation remains.
void enforceJointLimits(Workspace& ws, const Metric& metric, const Vector& lower,
                        const Vector& upper, int first, int n, int rounds) {
  auto free = ws.xi.middleRows(first, n);
  auto v = ws.violation.middleRows(first, n);
  for (int round = 0; round < rounds; ++round) {
    bool any = false;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < free.cols(); ++j) {
        const double q = free(i, j);
        v(i, j) = q < lower[j] ? lower[j] - q : (q > upper[j] ? upper[j] - q : 0.0);
        any = any || v(i, j) != 0.0;
      }
    if (!any) return;
    // Scale so the largest violation is fully corrected by the smoothed profile.
    int bi = 0, bj = 0;
    v.cwiseAbs().maxCoeff(&bi, &bj);
    const double target = v(bi, bj);
    metric.solveInPlace(v);
    if (v(bi, bj) == 0.0 || !std::isfinite(v(bi, bj))) break;
    free += (target / v(bi, bj)) * v;
  }
  for (int j = 0; j < free.cols(); ++j)
    free.col(j) = free.col(j).cwiseMax(lower[j]).cwiseMin(upper[j]);
}

}  // namespace

void validate(const ChompOptions& o) {
  require(o.max_iterations >= 0, "max_iterations must be >= 0");
  require(o.eta > 0.0 && std::isfinite(o.eta), "eta must be positive and finite");
  require(o.obstacle_weight >= 0.0 && std::isfinite(o.obstacle_weight),
          "obstacle_weight must be >= 0 and finite");
  require(o.epsilon > 0.0 && std::isfinite(o.epsilon), "epsilon must be positive (metres)");
  require(o.relative_tolerance >= 0.0, "relative_tolerance must be >= 0");
  require(o.time_limit_s > 0.0, "time_limit_s must be positive (seconds)");
  require(o.collision_check_resolution > 0.0 && std::isfinite(o.collision_check_resolution),
          "collision_check_resolution must be positive (radians)");
  require(o.check_interval >= 1, "check_interval must be >= 1");
  require(o.restarts >= 0, "restarts must be >= 0");
  require(o.perturbation >= 0.0 && std::isfinite(o.perturbation), "perturbation must be >= 0");
  require(o.sdf_resolution > 0.0 && std::isfinite(o.sdf_resolution),
          "sdf_resolution must be positive (metres)");
  require(o.joint_limit_iterations >= 0, "joint_limit_iterations must be >= 0");
}

double fieldPadding(const ChompOptions& options) { return std::max(2.0 * options.epsilon, 0.1); }

std::shared_ptr<const DistanceField> makeSceneDistanceField(const Scene& scene, double padding,
                                                            double resolution) {
  require(padding >= 0.0 && std::isfinite(padding), "padding must be >= 0 (metres)");
  Eigen::AlignedBox3d box = scene.bounds();
  if (box.isEmpty()) box = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(padding + 2.0 * resolution);
  return std::make_shared<const DistanceField>(
      scene, Eigen::AlignedBox3d(box.min() - pad, box.max() + pad), resolution);
}

Result solveChomp(const ChompProblem& problem, const ChompOptions& options) {
  const Clock::time_point t0 = Clock::now();
  validate(options);
  require(problem.robot != nullptr, "robot must not be null");
  const RobotModel& robot = *problem.robot;
  const int dof = robot.dof();
  const Trajectory& init = problem.initial;
  const int n_points = static_cast<int>(init.rows());
  require(n_points >= 3, "initial trajectory must have at least 3 rows (waypoints), got " +
                             std::to_string(n_points));
  require(init.cols() == dof, "initial trajectory must have " + std::to_string(dof) +
                                  " columns (robot dof), got " + std::to_string(init.cols()));
  requireFinite(init, "initial trajectory");
  robot.checkConfiguration(init.row(0).transpose(), "start", true);
  if (!problem.free_goal) robot.checkConfiguration(init.row(n_points - 1).transpose(), "goal", true);
  const Vector lower = robot.lowerLimits(), upper = robot.upperLimits();
  for (int i = 0; i < n_points; ++i)
    for (int j = 0; j < dof; ++j)
      require(init(i, j) >= lower[j] - 1e-9 && init(i, j) <= upper[j] + 1e-9,
              "initial trajectory row " + std::to_string(i) + " joint " + std::to_string(j) +
                  " lies outside the joint limits");
  const int first = 1;
  const int last = problem.free_goal ? n_points - 1 : n_points - 2;
  const int n_free = last - first + 1;
  const Metric metric = problem.metric ? *problem.metric : Metric::velocity(n_free, problem.free_goal);
  require(metric.size() == n_free, "metric must be " + std::to_string(n_free) + " x " +
                                       std::to_string(n_free) + " (free waypoints), got size " +
                                       std::to_string(metric.size()));
  for (const auto& [cost, weight] : problem.extra_costs)
    require(cost != nullptr && std::isfinite(weight), "extra_costs must hold non-null costs with finite weights");

  Result result;
  // Feasibility is judged by FCL on the scene (an empty one when none is given: self-collision).
  const ScenePtr scene = problem.scene ? problem.scene : std::make_shared<const Scene>();
  CollisionChecker checker(problem.robot, scene);
  if (options.verify_with_fcl) {
    if (checker.inCollision(init.row(0).transpose())) {
      result.trajectory = init;
      result.status = PlanStatus::StartInCollision;
      result.message = "the start configuration is in collision";
      result.time_s = since(t0);
      return result;
    }
    if (!problem.free_goal && checker.inCollision(init.row(n_points - 1).transpose())) {
      result.trajectory = init;
      result.status = PlanStatus::GoalInCollision;
      result.message = "the goal configuration is in collision";
      result.time_s = since(t0);
      return result;
    }
  }

  // Objective terms.
  Workspace ws;
  CostPtr prior = problem.prior;
  if (!prior) {
    prior = metric.hasDifferencing() && metric.trajectoryLength() == n_points
                ? std::make_shared<SmoothnessCost>(metric)
                : std::make_shared<SmoothnessCost>(Metric::velocity(n_free, problem.free_goal));
  }
  std::shared_ptr<ObstacleCost> obstacle;
  if (!scene->empty() && options.obstacle_weight > 0.0) {
    auto sdf = problem.sdf ? problem.sdf
                           : makeSceneDistanceField(*scene, fieldPadding(options), options.sdf_resolution);
    obstacle = std::make_shared<ObstacleCost>(problem.robot, sdf, options.epsilon);
  }
  const int reserve = options.max_iterations * (options.restarts + 1) + options.restarts + 2;
  auto add_term = [&](CostPtr cost, double weight) {
    auto& h = result.cost_history[cost->name()];
    h.reserve(reserve);
    ws.terms.push_back({cost, weight, &h});
  };
  add_term(prior, 1.0);
  if (obstacle) add_term(obstacle, options.obstacle_weight);
  for (const auto& [cost, weight] : problem.extra_costs) add_term(cost, weight);
  ws.total_history = &result.cost_history["total"];
  ws.total_history->reserve(reserve);

  ws.gradient.setZero(n_points, dof);
  ws.term_gradient.setZero(n_points, dof);
  ws.delta.setZero(n_points, dof);
  ws.violation.setZero(n_points, dof);
  ws.best = init;
  NaturalGradientStep default_rule;
  StepRule& rule = problem.step_rule ? *problem.step_rule : default_rule;

  bool have_feasible = false;
  double best_cost = std::numeric_limits<double>::infinity();
  int last_check = 0;
  bool converged = false, out_of_time = false;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal;

  double check_seconds = 0.0;
  // Whether the body spheres of the free rows clear the SDF, allowing the penetration the
  // fixed rows already have.
  auto sdfClear = [&]() {
    if (!obstacle) return true;
    const std::vector<double>& d = obstacle->lastWaypointClearance();
    double fixed = 0.0, free_rows = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n_points; ++i) {
      if (i >= first && i <= last) free_rows = std::min(free_rows, d[i]);
      else fixed = std::min(fixed, d[i]);
    }
    return free_rows >= fixed - 1e-9;
  };
  // Feasibility of ws.xi: FCL over the whole path, unless disabled (SDF spheres then decide).
  auto feasible = [&]() {
    if (rule.violation(ws.xi) > 1e-6) return false;
    if (!options.verify_with_fcl) return !obstacle || obstacle->lastMinClearance() >= 0.0;
    const Clock::time_point c0 = Clock::now();
    const PathCheckReport report = checker.checkPath(ws.xi, options.collision_check_resolution);
    check_seconds += since(c0);
    result.collision_checks += report.checks;
    return report.collision_free;
  };

  for (int attempt = 0; attempt <= options.restarts && !have_feasible && !out_of_time; ++attempt) {
    ws.xi = init;
    if (attempt > 0 && options.perturbation > 0.0) {
      // Smooth random offset: Gaussian noise shaped by A^-1, scaled to `perturbation` rad.
      auto v = ws.violation.middleRows(first, n_free);
      for (int i = 0; i < n_free; ++i)
        for (int j = 0; j < dof; ++j) v(i, j) = normal(rng);
      metric.solveInPlace(v);
      const double peak = v.cwiseAbs().maxCoeff();
      if (peak > 0.0) ws.xi.middleRows(first, n_free) += (options.perturbation / peak) * v;
      enforceJointLimits(ws, metric, lower, upper, first, n_free, 0);
    }
    double u = evaluate(ws, true);
    converged = false;
    bool checked = false;  // whether the current iterate went through feasible()
    last_check = 0;
    for (int it = 0;; ++it) {
      // Check the current iterate with FCL: before the first feasible one whenever the free
      // rows' spheres clear the SDF (as far as the fixed endpoints allow: a pre-grasp goal may
      // touch its target) and at least every check_interval iterations; afterwards every
      // check_interval iterations.
      const bool due = it - last_check >= options.check_interval || (!have_feasible && sdfClear());
      if (due && u < best_cost) {
        last_check = it;
        checked = true;
        if (feasible()) {
          if (!have_feasible) result.time_to_first_feasible_s = since(t0);
          have_feasible = true;
          best_cost = u;
          ws.best = ws.xi;
          if (options.stop_when_feasible) break;
        }
      }
      if (converged || it >= options.max_iterations) break;
      if (since(t0) >= options.time_limit_s) {
        out_of_time = true;
        break;
      }
      StepContext context{ws.xi, ws.gradient, metric, options.eta, first, last};
      rule.step(context, ws.delta);
      ws.xi += ws.delta;
      enforceJointLimits(ws, metric, lower, upper, first, n_free, options.joint_limit_iterations);
      const double u_next = evaluate(ws, true);
      ++result.iterations;
      checked = false;
      converged = std::abs(u - u_next) <= options.relative_tolerance * std::abs(u);
      u = u_next;
    }
    // The final iterate is checked even if the schedule skipped it.
    if (!checked && u < best_cost && feasible()) {
      if (!have_feasible) result.time_to_first_feasible_s = since(t0);
      have_feasible = true;
      best_cost = u;
      ws.best = ws.xi;
    }
  }

  result.trajectory = have_feasible ? ws.best : ws.xi;
  result.collision_free = have_feasible;
  result.success = have_feasible;
  result.status = out_of_time ? PlanStatus::TimeLimit
                              : (converged ? PlanStatus::Converged : PlanStatus::IterationLimit);
  result.path_length = pathLength(result.trajectory);
  if (result.collision_checks > 0) result.us_per_check = 1e6 * check_seconds / result.collision_checks;
  result.constraint_violation = rule.violation(result.trajectory);
  for (Term& t : ws.terms) result.scores[t.cost->name()] = t.cost->value(result.trajectory);
  // Clearance: FCL signed distance at every waypoint (SDF body spheres without FCL).
  if (options.verify_with_fcl) {
    double clearance = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n_points; ++i)
      clearance = std::min(clearance, checker.distance(result.trajectory.row(i).transpose()).distance);
    result.min_clearance = clearance;
  } else {
    result.min_clearance = obstacle ? obstacle->lastMinClearance()
                                    : std::numeric_limits<double>::infinity();
  }
  std::string why = out_of_time ? "time limit reached"
                                : (converged ? "relative cost decrease below tolerance"
                                             : "iteration limit reached");
  result.message = why + (have_feasible ? "; returned the best collision-free iterate"
                                        : "; no collision-free iterate found");
  result.time_s = since(t0);
  return result;
}

}  // namespace legible
