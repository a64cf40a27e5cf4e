#include "legible/chomp/chomp_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <Eigen/Cholesky>

#include "legible/world/collision_checker.hpp"
#include "legible/chomp/natural_gradient_step.hpp"
#include "legible/chomp/obstacle_cost.hpp"
#include "legible/chomp/smoothness_cost.hpp"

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
  double trial_value = 0.0;  ///< value at the last evaluated trajectory
};

/// Everything mutable during a solve, allocated once.
struct Workspace {
  Trajectory xi, gradient, trial, trial_gradient, term_gradient, delta, violation, best, a_delta;
  std::vector<Term> terms;
  std::vector<double>* total_history = nullptr;
};

/// U at `xi` and dU/dxi into `gradient`; each term's value is kept in Term::trial_value.
double evaluate(Workspace& ws, const Trajectory& xi, Trajectory& gradient) {
  gradient.setZero();
  double total = 0.0;
  for (Term& t : ws.terms) {
    const double v = t.cost->valueAndGradient(xi, ws.term_gradient);
    gradient += t.weight * ws.term_gradient;
    total += t.weight * v;
    t.trial_value = v;
  }
  return total;
}

/// Appends the values of the last evaluation to the histories.
void record(Workspace& ws, double total) {
  for (Term& t : ws.terms) t.history->push_back(t.trial_value);
  ws.total_history->push_back(total);
}

/// Moves the free rows back inside the joint limits. Each round smooths the violation through
/// A^-1 and scales it so that the worst violated entry lands on its limit (as in CHOMP); the
/// last round clamps whatever small violation remains.
void enforceJointLimits(Trajectory& xi, Workspace& ws, const Metric& metric, const Vector& lower,
                        const Vector& upper, int first, int n, int rounds) {
  auto free = xi.middleRows(first, n);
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

std::string toString(StepControl control) {
  return control == StepControl::Fixed ? "fixed" : "safeguarded";
}

StepControl stepControlFromString(const std::string& name) {
  if (name == "safeguarded") return StepControl::Safeguarded;
  if (name == "fixed") return StepControl::Fixed;
  throw InvalidArgument("step_control must be 'safeguarded' or 'fixed', got '" + name + "'");
}

void validate(const ChompOptions& o) {
  require(o.max_iterations >= 0, "max_iterations must be >= 0");
  // 1/eta must be finite too: eta = 5e-324 would make every step infinite.
  require(o.eta > 0.0 && std::isfinite(o.eta) && std::isfinite(1.0 / o.eta),
          "eta must be positive and finite, with 1/eta finite");
  require(o.absolute_tolerance >= 0.0 && std::isfinite(o.absolute_tolerance),
          "absolute_tolerance must be >= 0 and finite");
  require(o.max_backtracks >= 1 && o.max_backtracks <= 1000, "max_backtracks must be in [1, 1000]");
  require(o.obstacle_weight >= 0.0 && std::isfinite(o.obstacle_weight),
          "obstacle_weight must be >= 0 and finite");
  require(o.epsilon > 0.0 && std::isfinite(o.epsilon), "epsilon must be positive (metres)");
  require(o.relative_tolerance >= 0.0 && std::isfinite(o.relative_tolerance),
          "relative_tolerance must be >= 0 and finite");
  require(o.time_limit_s > 0.0 && !std::isnan(o.time_limit_s), "time_limit_s must be positive (seconds)");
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
  const Clock::time_point t0 = problem.start_time.value_or(Clock::now());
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
  // 64-bit, and capped: max_iterations may be 2^31 - 1.
  const std::size_t reserve = static_cast<std::size_t>(std::min<std::int64_t>(
      4096, (static_cast<std::int64_t>(options.max_iterations) + 1) * (options.restarts + 1) + 1));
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
  ws.trial_gradient.setZero(n_points, dof);
  ws.term_gradient.setZero(n_points, dof);
  ws.delta.setZero(n_points, dof);
  ws.violation.setZero(n_points, dof);
  ws.a_delta.setZero(n_free, dof);
  ws.best = init;
  NaturalGradientStep default_rule;
  StepRule& rule = problem.step_rule ? *problem.step_rule : default_rule;
  const bool safeguarded = options.step_control == StepControl::Safeguarded;
  constexpr double kViolationTolerance = 1e-6;  // the feasibility threshold of feasible()
  constexpr double kArmijo = 1e-4;

  bool have_feasible = false;
  double best_cost = std::numeric_limits<double>::infinity();
  int last_check = 0;
  bool converged = false, out_of_time = false, stalled = false, stopped = false;
  bool best_is_current = false;  // ws.best is the current iterate ws.xi
  double residual = -1.0, tolerance = -1.0;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal;

  double check_seconds = 0.0;
  // Whether the body spheres of the free rows clear the SDF, allowing the penetration the
  // fixed rows already have (as of the last evaluation, which is always that of ws.xi here).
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
    if (rule.violation(ws.xi) > kViolationTolerance) return false;
    if (!options.verify_with_fcl) return !obstacle || obstacle->lastMinClearance() >= 0.0;
    const Clock::time_point c0 = Clock::now();
    const PathCheckReport report = checker.checkPath(ws.xi, options.collision_check_resolution);
    check_seconds += since(c0);
    result.collision_checks += report.checks;
    return report.collision_free;
  };
  // Stationarity residual of the rule's raw step d at eta_k (ws.delta): with the effective
  // gradient g_e = -eta_k A d (g itself for the plain step; g + multiplier terms for projecting
  // rules), r^2 = sum_j g_ej,F^T (w_j A_FF)^-1 g_ej,F over the waypoints F of joint j that are not
  // held at a joint limit by g_e (at the lower limit with g_e > 0, or the upper with g_e < 0).
  // Without held entries this is eta_k ||d||_A.
  RowMatrix dense_a;  // A, formed once and only if some joint limit ever holds
  auto residualOf = [&](double eta_k) {
    const auto d = ws.delta.middleRows(first, n_free);
    metric.multiply(d, ws.a_delta);
    const auto x = ws.xi.middleRows(first, n_free);
    double r2 = 0.0;
    for (int j = 0; j < dof; ++j) {
      std::vector<int> keep;
      bool held = false;
      for (int i = 0; i < n_free; ++i) {
        const double ge = -eta_k * ws.a_delta(i, j);
        const bool h = (x(i, j) <= lower[j] && ge > 0.0) || (x(i, j) >= upper[j] && ge < 0.0);
        held = held || h;
        if (!h) keep.push_back(i);
      }
      if (!held) {
        r2 += eta_k * eta_k * d.col(j).dot(ws.a_delta.col(j));
        continue;
      }
      if (keep.empty()) continue;
      if (dense_a.size() == 0) dense_a = metric.dense();
      const double w = metric.jointWeights().size() > 0 ? metric.jointWeights()[j] : 1.0;
      const int m = static_cast<int>(keep.size());
      Eigen::MatrixXd aff(m, m);
      Eigen::VectorXd ge(m);
      for (int a = 0; a < m; ++a) {
        ge[a] = -eta_k * ws.a_delta(keep[a], j);
        for (int b = 0; b < m; ++b) aff(a, b) = w * dense_a(keep[a], keep[b]);
      }
      r2 += ge.dot(aff.llt().solve(ge));
    }
    return std::sqrt(std::max(r2, 0.0));
  };
  // The trial xi + delta(eta_k) with the joint limits enforced, in ws.trial (and the step
  // taken in ws.delta); returns the stationarity residual and the slope g . (trial - xi).
  auto propose = [&](double eta_k, double& slope, bool with_residual) {
    StepContext context{ws.xi, ws.gradient, metric, eta_k, first, last};
    const double r_rule = with_residual ? rule.stationarity(context) : -1.0;
    rule.step(context, ws.delta);
    const double r = !with_residual ? -1.0 : (r_rule >= 0.0 ? r_rule : residualOf(eta_k));
    ws.trial = ws.xi + ws.delta;
    enforceJointLimits(ws.trial, ws, metric, lower, upper, first, n_free, options.joint_limit_iterations);
    ws.delta.middleRows(first, n_free) = ws.trial.middleRows(first, n_free) - ws.xi.middleRows(first, n_free);
    slope = ws.delta.middleRows(first, n_free).cwiseProduct(ws.gradient.middleRows(first, n_free)).sum();
    return r;
  };
  // Second-order correction (safeguarded step only): a trial that leaves the constraint
  // manifold by more than the feasibility threshold (the linearisation error of Eq. 4.16 grows
  // with the square of the step) is moved back by the rule's step with a zero gradient, i.e.
  // the minimum-A-norm move onto the constraints linearised at the trial, at most kCorrections
  // times while the violation keeps falling. The filter then judges the corrected trial, so a
  // full step is not rejected only because of curvature (the Maratos effect). Updates ws.trial,
  // ws.delta and the slope; unconstrained rules (violation 0) never get here.
  constexpr int kCorrections = 3;
  Trajectory zero_gradient, correction, candidate;  // sized on first use
  auto correct = [&](double eta_k, double& slope) {
    double v_trial = rule.violation(ws.trial);
    if (!safeguarded || !(v_trial > kViolationTolerance)) return;
    if (zero_gradient.rows() != n_points) {
      zero_gradient.setZero(n_points, dof);
      correction.setZero(n_points, dof);
    }
    bool moved = false;
    for (int pass = 0; pass < kCorrections && v_trial > kViolationTolerance; ++pass) {
      StepContext context{ws.trial, zero_gradient, metric, eta_k, first, last};
      rule.step(context, correction);
      candidate = ws.trial + correction;
      enforceJointLimits(candidate, ws, metric, lower, upper, first, n_free, options.joint_limit_iterations);
      const double v_corrected = rule.violation(candidate);
      if (!(v_corrected < v_trial)) break;
      ws.trial.swap(candidate);
      v_trial = v_corrected;
      moved = true;
    }
    if (!moved) return;
    ws.delta.middleRows(first, n_free) = ws.trial.middleRows(first, n_free) - ws.xi.middleRows(first, n_free);
    slope = ws.delta.middleRows(first, n_free).cwiseProduct(ws.gradient.middleRows(first, n_free)).sum();
  };

  // The per-iteration observer: the values of the last evaluation are those of ws.xi here.
  auto notify = [&](int attempt, double u, double r, double eta_used, int trials) {
    IterationInfo info;
    info.iteration = result.iterations;
    info.attempt = attempt;
    info.cost = u;
    for (const Term& t : ws.terms) info.terms[t.cost->name()] = t.trial_value;
    info.stationarity = r;
    info.eta = eta_used;
    info.rejected_trials = trials;
    return options.on_iteration(info);
  };

  for (int attempt = 0; attempt <= options.restarts && !have_feasible && !out_of_time && !stopped; ++attempt) {
    ws.xi = init;
    if (attempt > 0 && options.perturbation > 0.0) {
      // Smooth random offset: Gaussian noise shaped by A^-1, scaled to `perturbation` rad.
      auto v = ws.violation.middleRows(first, n_free);
      for (int i = 0; i < n_free; ++i)
        for (int j = 0; j < dof; ++j) v(i, j) = normal(rng);
      metric.solveInPlace(v);
      const double peak = v.cwiseAbs().maxCoeff();
      if (peak > 0.0) ws.xi.middleRows(first, n_free) += (options.perturbation / peak) * v;
      enforceJointLimits(ws.xi, ws, metric, lower, upper, first, n_free, 0);
    }
    double u = evaluate(ws, ws.xi, ws.gradient);
    record(ws, u);
    double v_now = rule.violation(ws.xi);
    double eta_k = options.eta;
    double initial_residual = -1.0;
    converged = stalled = false;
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
          best_is_current = true;
          if (options.stop_when_feasible) break;
        }
      }
      double slope = 0.0;
      residual = propose(eta_k, slope, true);
      if (initial_residual < 0.0) initial_residual = residual;
      tolerance = std::max(options.absolute_tolerance, options.relative_tolerance * initial_residual);
      converged = residual <= tolerance && v_now <= kViolationTolerance;
      if (converged || it >= options.max_iterations) break;
      if (since(t0) >= options.time_limit_s) {
        out_of_time = true;
        break;
      }
      // Trials at eta_k, 2 eta_k, 4 eta_k, ... until one passes the filter (file comment of
      // chomp_solver.hpp); the fixed step takes the first.
      double u_trial = 0.0;
      bool accepted = false;
      int trials = 0;
      for (int trial = 0;; ++trial, ++trials) {
        if (trial > 0) propose(eta_k, slope, false);
        correct(eta_k, slope);
        u_trial = evaluate(ws, ws.trial, ws.trial_gradient);
        if (!safeguarded) { accepted = true; break; }
        const double v_trial = rule.violation(ws.trial);
        if (std::isfinite(u_trial)) {
          accepted = v_trial <= kViolationTolerance
                         ? (v_now > kViolationTolerance || u_trial <= u + kArmijo * std::min(0.0, slope))
                         : v_trial <= (1.0 - kArmijo) * v_now;
        }
        if (accepted || trial + 1 >= options.max_backtracks || since(t0) >= options.time_limit_s) break;
        ++result.rejected_steps;
        eta_k *= 2.0;
      }
      if (!accepted) {
        ++result.rejected_steps;
        (since(t0) >= options.time_limit_s ? out_of_time : stalled) = true;
        evaluate(ws, ws.xi, ws.gradient);  // the obstacle term's clearances refer to ws.xi again
        break;
      }
      ws.xi.swap(ws.trial);
      ws.gradient.swap(ws.trial_gradient);
      record(ws, u_trial);
      ++result.iterations;
      checked = false;
      best_is_current = false;
      u = u_trial;
      v_now = rule.violation(ws.xi);
      // Lengthen the step again only after a first-trial success (no reject/accept cycling).
      const double eta_used = eta_k;
      if (safeguarded && trials == 0) eta_k = std::max(options.eta, eta_k / 1.5);
      if (options.on_iteration && !notify(attempt, u, residual, eta_used, trials)) {
        stopped = true;
        break;
      }
    }
    // The final iterate is checked even if the schedule skipped it.
    if (!checked && u < best_cost && feasible()) {
      if (!have_feasible) result.time_to_first_feasible_s = since(t0);
      have_feasible = true;
      best_cost = u;
      ws.best = ws.xi;
      best_is_current = true;
    }
  }
  // A stationary iterate that is not the one returned (it collides or violates the
  // constraints, and an earlier feasible iterate comes back) is not a converged result.
  const bool stationary_but_infeasible = converged && have_feasible && !best_is_current;
  if (stationary_but_infeasible) {
    converged = false;
    stalled = true;
  }

  result.trajectory = have_feasible ? ws.best : ws.xi;
  result.collision_free = have_feasible;
  result.success = have_feasible;
  result.status = stopped       ? PlanStatus::Stopped
                 : out_of_time ? PlanStatus::TimeLimit
                 : stalled    ? PlanStatus::Stalled
                 : converged  ? PlanStatus::Converged
                              : PlanStatus::IterationLimit;
  result.stationarity = residual;
  result.stationarity_tolerance = tolerance;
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
  const std::string why =
      stopped       ? "stopped by the iteration observer after iteration " + std::to_string(result.iterations)
      : out_of_time ? "time limit reached"
      : stationary_but_infeasible
          ? "stalled: the stationary iterate (||A^-1 grad U||_A = " + std::to_string(residual) +
                ") is not collision-free or violates the constraints"
      : stalled   ? "stalled: no step of size 1/eta_k down to 2^-" + std::to_string(options.max_backtracks) +
                      " of the last lowered the merit function"
      : converged ? "stationary: ||A^-1 grad U||_A = " + std::to_string(residual) + " <= " +
                      std::to_string(tolerance)
                  : "iteration limit reached (||A^-1 grad U||_A = " + std::to_string(residual) + " > " +
                      std::to_string(tolerance) + ")";
  result.message = why + (have_feasible ? "; returned the best collision-free iterate"
                                        : "; no collision-free iterate found");
  result.time_s = since(t0);
  return result;
}

}  // namespace legible
