#include "legible/chomp/chomp_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Cholesky>

#include "legible/world/collision_checker.hpp"
#include "legible/chomp/distance_field_cache.hpp"
#include "legible/chomp/natural_gradient_step.hpp"
#include "legible/chomp/obstacle_cost.hpp"
#include "legible/chomp/smoothness_cost.hpp"
#include "legible/core/status_decision.hpp"

namespace legible {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Adds the wall time of its scope to one field of ChompTimings, and counts the scope in
/// another; does nothing without timings.
class ScopeTimer {
 public:
  ScopeTimer(ChompTimings* timings, double ChompTimings::*seconds, int ChompTimings::*count = nullptr)
      : timings_(timings), seconds_(seconds), start_(timings ? Clock::now() : Clock::time_point{}) {
    if (timings_ && count) ++(timings_->*count);
  }
  ~ScopeTimer() {
    if (timings_) timings_->*seconds_ += since(start_);
  }
  ScopeTimer(const ScopeTimer&) = delete;
  ScopeTimer& operator=(const ScopeTimer&) = delete;

 private:
  ChompTimings* timings_;
  double ChompTimings::*seconds_;
  Clock::time_point start_;
};

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

/// Moves the free rows back inside the joint limits. Each round smooths the violation through
/// A^-1 and scales it so that the worst violated entry lands on its limit (as in CHOMP); the
/// last round clamps whatever small violation remains.
void enforceJointLimits(Trajectory& xi, Trajectory& violation, const Metric& metric, const Vector& lower,
                        const Vector& upper, int first, int n, int rounds) {
  auto free = xi.middleRows(first, n);
  auto v = violation.middleRows(first, n);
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

/// A number in a status message, with 3 significant digits at any scale (std::to_string's
/// fixed 6 decimals print small residuals as 0.000000).
std::string shortNumber(double x) {
  std::ostringstream os;
  os << std::setprecision(3) << x;
  return os.str();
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
  require(o.goal_dwell >= 0.0 && std::isfinite(o.goal_dwell), "goal_dwell must be >= 0 and finite (metres)");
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
                                                            double resolution, const std::atomic<bool>* cancel) {
  require(padding >= 0.0 && std::isfinite(padding), "padding must be >= 0 (metres)");
  Eigen::AlignedBox3d box = scene.bounds();
  if (box.isEmpty()) box = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(padding + 2.0 * resolution);
  return std::make_shared<const DistanceField>(
      scene, Eigen::AlignedBox3d(box.min() - pad, box.max() + pad), resolution, cancel);
}

namespace {

/// One solve, in the three stages of the file comment of chomp_solver.hpp: prepare (checks,
/// collision checker, SDF, terms, buffers), iterate (restart attempts of safeguarded or fixed
/// natural-gradient steps), finalise (the status decision and the reported diagnostics).
class ChompRun {
 public:
  ChompRun(const ChompProblem& problem, const ChompOptions& options)
      : problem_(problem), options_(options), t0_(problem.start_time.value_or(Clock::now())) {}

  /// Validates and sets up; returns a result when there is nothing to iterate (start or goal
  /// in collision, no time left after building the SDF).
  std::optional<Result> prepare();
  void iterate();
  Result finalise();

 private:
  struct Term {
    CostPtr cost;
    double weight;
    std::vector<double>* history;
    std::unique_ptr<CostWorkspace> workspace;  ///< this solve's scratch of the cost
    double trial_value = 0.0;  ///< value at the last evaluated trajectory
  };

  double evaluate(const Trajectory& xi, Trajectory& gradient);
  void record(double total);
  bool outOfTime() const { return since(t0_) >= options_.time_limit_s; }
  bool sdfClear() const;
  bool feasible(const Trajectory& xi, bool measure_first = false);
  double residualOf(double eta_k);
  double nextEta(double eta_k, int trials, double u_before, double u_after, double slope, double v_before) const;
  double propose(double eta_k, double& slope, bool with_residual);
  void correct(double eta_k, double& slope);
  bool notify(int attempt, double u, double r, double eta_used, int trials);
  void perturb();
  void keepIfFeasible(double u, bool last_check = false);
  void defer(double u);
  void flushDeferred(bool last_check = false);
  void runAttempt(int attempt);
  Result early(PlanStatus status, const std::string& message);

  const ChompProblem& problem_;
  const ChompOptions& options_;
  const Clock::time_point t0_;
  Result result_;
  // Problem layout (prepare).
  int dof_ = 0, n_points_ = 0, first_ = 1, last_ = 0, n_free_ = 0;
  Vector lower_, upper_;
  std::optional<Metric> metric_;
  std::unique_ptr<CollisionChecker> checker_;
  std::shared_ptr<ObstacleCost> obstacle_;
  CostWorkspace* obstacle_workspace_ = nullptr;  // the obstacle term's, for its clearances
  std::vector<Term> terms_;
  std::vector<double>* total_history_ = nullptr;
  NaturalGradientStep default_rule_;
  const StepRule* rule_ = nullptr;
  std::unique_ptr<StepWorkspace> rule_workspace_;  // this solve's state of the (shared) rule
  bool safeguarded_ = true;
  // Buffers, allocated once.
  Trajectory xi_, gradient_, trial_, trial_gradient_, term_gradient_, delta_, violation_, best_, a_delta_;
  Trajectory zero_gradient_, correction_, candidate_;
  RowMatrix dense_a_;  // A, formed once and only if some joint limit ever holds
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  // Iteration state (iterate), read by finalise.
  bool have_feasible_ = false, converged_ = false, out_of_time_ = false, stalled_ = false, stopped_ = false;
  bool best_is_current_ = false;  // best_ is the current iterate xi_
  bool checked_ = false;          // whether the current iterate went through feasible() (or waits in deferred_)
  // Deferred checks (ChompOptions::defer_checks): iterates the schedule chose after the first
  // feasible one, oldest first, with their U; deferred_current_ says the newest is xi_.
  std::vector<Trajectory> deferred_;
  std::vector<double> deferred_cost_;
  bool deferred_current_ = false;
  double best_cost_ = std::numeric_limits<double>::infinity();
  double residual_ = -1.0, tolerance_ = -1.0, check_seconds_ = 0.0;
  // The FCL clearance of the trajectory the attempt's last check examined (feasible with
  // measure_first), kept for finalise when that trajectory is the one returned.
  std::optional<PathDistanceReport> clearance_;
  Trajectory measured_;

  static constexpr double kViolationTolerance = kConstraintTolerance;  // feasibility threshold of feasible()
  static constexpr double kArmijo = 1e-4;
  // Step-length adaptation (nextEta): on a quadratic U along the step, rho = 1 - t / (2 t*)
  // for a step t against the best one t*, so rho >= 3/4 is a step of at most t*/2 and
  // rho < 1/4 one of more than 1.5 t*, which the next iteration would likely have to undo.
  static constexpr double kEtaFactor = 1.5;
  static constexpr double kLengthenRatio = 0.75;
  static constexpr double kShortenRatio = 0.25;
  static constexpr int kCorrections = 3;
  static constexpr std::size_t kMaxDeferred = 16;  // deferred iterates held before a flush
};

Result ChompRun::early(PlanStatus status, const std::string& message) {
  Result r;
  r.trajectory = problem_.initial;
  r.status = status;
  r.message = message;
  r.time_s = since(t0_);
  return r;
}

std::optional<Result> ChompRun::prepare() {
  validate(options_);
  require(problem_.robot != nullptr, "robot must not be null");
  const RobotModel& robot = *problem_.robot;
  dof_ = robot.dof();
  const Trajectory& init = problem_.initial;
  n_points_ = static_cast<int>(init.rows());
  require(n_points_ >= 3, "initial trajectory must have at least 3 rows (waypoints), got " +
                              std::to_string(n_points_));
  require(init.cols() == dof_, "initial trajectory must have " + std::to_string(dof_) +
                                   " columns (robot dof), got " + std::to_string(init.cols()));
  requireFinite(init, "initial trajectory");
  robot.checkConfiguration(init.row(0).transpose(), "start", true);
  if (!problem_.free_goal) robot.checkConfiguration(init.row(n_points_ - 1).transpose(), "goal", true);
  lower_ = robot.lowerLimits();
  upper_ = robot.upperLimits();
  for (int i = 0; i < n_points_; ++i)
    for (int j = 0; j < dof_; ++j)
      require(init(i, j) >= lower_[j] - 1e-9 && init(i, j) <= upper_[j] + 1e-9,
              "initial trajectory row " + std::to_string(i) + " joint " + std::to_string(j) +
                  " lies outside the joint limits");
  first_ = 1;
  last_ = problem_.free_goal ? n_points_ - 1 : n_points_ - 2;
  n_free_ = last_ - first_ + 1;
  metric_ = problem_.metric ? *problem_.metric : Metric::velocity(n_free_, problem_.free_goal);
  const Metric& metric = *metric_;
  require(metric.size() == n_free_, "metric must be " + std::to_string(n_free_) + " x " +
                                        std::to_string(n_free_) + " (free waypoints), got size " +
                                        std::to_string(metric.size()));
  if (metric.jointWeights().size() > 0)
    require(metric.jointWeights().size() == dof_, "metric joint weights must have " + std::to_string(dof_) +
                                                      " entries (robot dof), got " +
                                                      std::to_string(metric.jointWeights().size()));
  for (const auto& [cost, weight] : problem_.extra_costs)
    require(cost != nullptr && std::isfinite(weight), "extra_costs must hold non-null costs with finite weights");

  // Feasibility is judged by FCL on the scene (an empty one when none is given: self-collision).
  const ScenePtr scene = problem_.scene ? problem_.scene : std::make_shared<const Scene>();
  checker_ = std::make_unique<CollisionChecker>(problem_.robot, scene);
  if (options_.verify_with_fcl) {
    if (checker_->inCollision(init.row(0).transpose()))
      return early(PlanStatus::StartInCollision, "the start configuration is in collision");
    if (!problem_.free_goal && checker_->inCollision(init.row(n_points_ - 1).transpose()))
      return early(PlanStatus::GoalInCollision, "the goal configuration is in collision");
  }

  // Objective terms. The SDF comes from the shared cache within the time budget.
  CostPtr prior = problem_.prior;
  if (!prior) {
    prior = metric.hasDifferencing() && metric.trajectoryLength() == n_points_
                ? std::make_shared<SmoothnessCost>(metric)
                : std::make_shared<SmoothnessCost>(Metric::velocity(n_free_, problem_.free_goal));
  }
  if (!scene->empty() && options_.obstacle_weight > 0.0) {
    std::shared_ptr<const DistanceField> sdf = problem_.sdf;
    if (!sdf) {
      const auto deadline = t0_ + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(std::min(options_.time_limit_s, 1e9)));
      sdf = sharedDistanceFieldCache().get(*scene, fieldPadding(options_), options_.sdf_resolution, deadline);
      if (!sdf)
        return early(PlanStatus::TimeLimit,
                     "time limit reached while building the scene's signed distance field (resolution " +
                         std::to_string(options_.sdf_resolution) +
                         " m); the field is still built and cached for the next call");
    }
    obstacle_ = std::make_shared<ObstacleCost>(problem_.robot, sdf, options_.epsilon,
                                               problem_.free_goal ? options_.goal_dwell : 0.0);
  }
  // 64-bit, and capped: max_iterations may be 2^31 - 1.
  const std::size_t reserve = static_cast<std::size_t>(std::min<std::int64_t>(
      4096, (static_cast<std::int64_t>(options_.max_iterations) + 1) * (options_.restarts + 1) + 1));
  auto add_term = [&](CostPtr cost, double weight) {
    auto& h = result_.cost_history[cost->name()];
    h.reserve(reserve);
    terms_.push_back({cost, weight, &h, cost->makeWorkspace()});
  };
  add_term(prior, 1.0);
  if (obstacle_) {
    add_term(obstacle_, options_.obstacle_weight);
    obstacle_workspace_ = terms_.back().workspace.get();
  }
  for (const auto& [cost, weight] : problem_.extra_costs) add_term(cost, weight);
  total_history_ = &result_.cost_history["total"];
  total_history_->reserve(reserve);

  gradient_.setZero(n_points_, dof_);
  trial_gradient_.setZero(n_points_, dof_);
  term_gradient_.setZero(n_points_, dof_);
  delta_.setZero(n_points_, dof_);
  violation_.setZero(n_points_, dof_);
  a_delta_.setZero(n_free_, dof_);
  best_ = init;
  rule_ = problem_.step_rule ? problem_.step_rule.get() : &default_rule_;
  rule_workspace_ = rule_->makeWorkspace();
  safeguarded_ = options_.step_control == StepControl::Safeguarded;
  rng_.seed(options_.seed);
  return std::nullopt;
}

/// U at `xi` and dU/dxi into `gradient`; each term's value is kept in Term::trial_value.
double ChompRun::evaluate(const Trajectory& xi, Trajectory& gradient) {
  ScopeTimer timer(options_.timings, &ChompTimings::evaluations_s, &ChompTimings::evaluations);
  gradient.setZero();
  double total = 0.0;
  for (Term& t : terms_) {
    const double v = t.cost->valueAndGradient(xi, term_gradient_, *t.workspace);
    gradient += t.weight * term_gradient_;
    total += t.weight * v;
    t.trial_value = v;
  }
  return total;
}

/// Appends the values of the last evaluation to the histories.
void ChompRun::record(double total) {
  for (Term& t : terms_) t.history->push_back(t.trial_value);
  total_history_->push_back(total);
}

// Whether the body spheres of the free rows clear the SDF, allowing the penetration the fixed
// rows already have (as of the last evaluation, which is always that of xi_ here).
bool ChompRun::sdfClear() const {
  if (!obstacle_) return true;
  const std::vector<double>& d = ObstacleCost::workspace(*obstacle_workspace_).waypoint_clearance;
  double fixed = 0.0, free_rows = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_points_; ++i) {
    if (i >= first_ && i <= last_) free_rows = std::min(free_rows, d[i]);
    else fixed = std::min(fixed, d[i]);
  }
  return free_rows >= fixed - 1e-9;
}

// Feasibility of xi (xi_ when FCL is off): FCL over the whole path, unless disabled (the SDF
// spheres of the last evaluation then decide). With measure_first, the path's FCL clearance
// (which finalise reports for the returned trajectory) is measured first: checkPath then
// skips the pairs its bounds prove apart (CollisionChecker::checkPath), with the same report.
// The attempt's last check does this, since its trajectory is usually the one returned.
bool ChompRun::feasible(const Trajectory& xi, bool measure_first) {
  if (rule_->violation(xi, *rule_workspace_) > kViolationTolerance) return false;
  if (!options_.verify_with_fcl)
    return !obstacle_ || ObstacleCost::workspace(*obstacle_workspace_).last_min_clearance >= 0.0;
  ScopeTimer timer(options_.timings, &ChompTimings::checks_s, &ChompTimings::path_checks);
  if (measure_first) {
    clearance_ = checker_->pathDistance(xi);
    measured_ = xi;
  }
  const Clock::time_point c0 = Clock::now();
  const PathCheckReport report = checker_->checkPath(xi, options_.collision_check_resolution);
  check_seconds_ += since(c0);
  result_.collision_checks += report.checks;
  return report.collision_free;
}

// Stationarity residual of the rule's raw step d at eta_k (delta_): with the effective gradient
// g_e = -eta_k A d (g itself for the plain step; g + multiplier terms for projecting rules),
// r^2 = sum_j g_ej,F^T (w_j A_FF)^-1 g_ej,F over the waypoints F of joint j that are not held at
// a joint limit by g_e (at the lower limit with g_e > 0, or the upper with g_e < 0). Without held
// entries this is eta_k ||d||_A.
double ChompRun::residualOf(double eta_k) {
  const Metric& metric = *metric_;
  const auto d = delta_.middleRows(first_, n_free_);
  metric.multiply(d, a_delta_);
  const auto x = xi_.middleRows(first_, n_free_);
  double r2 = 0.0;
  std::vector<int> keep;
  for (int j = 0; j < dof_; ++j) {
    keep.clear();
    bool held = false;
    for (int i = 0; i < n_free_; ++i) {
      const double ge = -eta_k * a_delta_(i, j);
      const bool h = (x(i, j) <= lower_[j] && ge > 0.0) || (x(i, j) >= upper_[j] && ge < 0.0);
      held = held || h;
      if (!h) keep.push_back(i);
    }
    if (!held) {
      r2 += eta_k * eta_k * d.col(j).dot(a_delta_.col(j));
      continue;
    }
    if (keep.empty()) continue;
    if (dense_a_.size() == 0) dense_a_ = metric.dense();
    const double w = metric.jointWeights().size() > 0 ? metric.jointWeights()[j] : 1.0;
    const int m = static_cast<int>(keep.size());
    Eigen::MatrixXd aff(m, m);
    Eigen::VectorXd ge(m);
    for (int a = 0; a < m; ++a) {
      ge[a] = -eta_k * a_delta_(keep[a], j);
      for (int b = 0; b < m; ++b) aff(a, b) = w * dense_a_(keep[a], keep[b]);
    }
    r2 += ge.dot(aff.llt().solve(ge));
  }
  return std::sqrt(std::max(r2, 0.0));
}

// eta for the next iteration of the safeguarded step, after a step accepted at eta_k (file
// comment of chomp_solver.hpp, "Step control"): from the ratio rho of U's actual decrease to
// the linear prediction -g . d when the step was judged on U at its first trial; otherwise
// eta_k shrinks by 1.5 after a first-trial success and stays after backtracking.
double ChompRun::nextEta(double eta_k, int trials, double u_before, double u_after, double slope,
                         double v_before) const {
  if (trials > 0) return eta_k;
  const bool judged_on_u = v_before <= kViolationTolerance && slope < 0.0;
  if (!judged_on_u) return std::max(options_.eta, eta_k / kEtaFactor);
  const double rho = (u_before - u_after) / -slope;
  if (rho >= kLengthenRatio) return std::max(options_.eta, eta_k / kEtaFactor);
  if (rho < kShortenRatio) return eta_k * kEtaFactor;
  return eta_k;
}

// The trial xi + delta(eta_k) with the joint limits enforced, in trial_ (and the step taken in
// delta_); returns the stationarity residual and the slope g . (trial - xi).
double ChompRun::propose(double eta_k, double& slope, bool with_residual) {
  ScopeTimer timer(options_.timings, &ChompTimings::steps_s, &ChompTimings::steps);
  StepContext context{xi_, gradient_, *metric_, eta_k, first_, last_};
  const double r_rule = with_residual ? rule_->stationarity(context, *rule_workspace_) : -1.0;
  rule_->step(context, delta_, *rule_workspace_);
  const double r = !with_residual ? -1.0 : (r_rule >= 0.0 ? r_rule : residualOf(eta_k));
  trial_ = xi_ + delta_;
  enforceJointLimits(trial_, violation_, *metric_, lower_, upper_, first_, n_free_, options_.joint_limit_iterations);
  delta_.middleRows(first_, n_free_) = trial_.middleRows(first_, n_free_) - xi_.middleRows(first_, n_free_);
  slope = delta_.middleRows(first_, n_free_).cwiseProduct(gradient_.middleRows(first_, n_free_)).sum();
  return r;
}

// Second-order correction (safeguarded step only): a trial that leaves the constraint manifold
// by more than the feasibility threshold (the linearisation error of Eq. 4.16 grows with the
// square of the step) is moved back by the rule's step with a zero gradient, i.e. the minimum-
// A-norm move onto the constraints linearised at the trial, at most kCorrections times while the
// violation keeps falling. The filter then judges the corrected trial, so a full step is not
// rejected only because of curvature (the Maratos effect). Updates trial_, delta_ and the slope;
// unconstrained rules (violation 0) never get here.
void ChompRun::correct(double eta_k, double& slope) {
  ScopeTimer timer(options_.timings, &ChompTimings::steps_s);
  double v_trial = rule_->violation(trial_, *rule_workspace_);
  if (!safeguarded_ || !(v_trial > kViolationTolerance)) return;
  if (zero_gradient_.rows() != n_points_) {
    zero_gradient_.setZero(n_points_, dof_);
    correction_.setZero(n_points_, dof_);
  }
  bool moved = false;
  for (int pass = 0; pass < kCorrections && v_trial > kViolationTolerance; ++pass) {
    StepContext context{trial_, zero_gradient_, *metric_, eta_k, first_, last_};
    rule_->step(context, correction_, *rule_workspace_);
    candidate_ = trial_ + correction_;
    enforceJointLimits(candidate_, violation_, *metric_, lower_, upper_, first_, n_free_,
                       options_.joint_limit_iterations);
    const double v_corrected = rule_->violation(candidate_, *rule_workspace_);
    if (!(v_corrected < v_trial)) break;
    trial_.swap(candidate_);
    v_trial = v_corrected;
    moved = true;
  }
  if (!moved) return;
  delta_.middleRows(first_, n_free_) = trial_.middleRows(first_, n_free_) - xi_.middleRows(first_, n_free_);
  slope = delta_.middleRows(first_, n_free_).cwiseProduct(gradient_.middleRows(first_, n_free_)).sum();
}

// The per-iteration observer: the values of the last evaluation are those of xi_ here.
bool ChompRun::notify(int attempt, double u, double r, double eta_used, int trials) {
  IterationInfo info;
  info.iteration = result_.iterations;
  info.attempt = attempt;
  info.cost = u;
  for (const Term& t : terms_) info.terms[t.cost->name()] = t.trial_value;
  info.stationarity = r;
  info.eta = eta_used;
  info.rejected_trials = trials;
  return options_.on_iteration(info);
}

// A restart's start: the initial trajectory plus Gaussian noise shaped by A^-1, scaled to
// `perturbation` rad at its peak.
void ChompRun::perturb() {
  auto v = violation_.middleRows(first_, n_free_);
  for (int i = 0; i < n_free_; ++i)
    for (int j = 0; j < dof_; ++j) v(i, j) = normal_(rng_);
  metric_->solveInPlace(v);
  const double peak = v.cwiseAbs().maxCoeff();
  if (peak > 0.0) xi_.middleRows(first_, n_free_) += (options_.perturbation / peak) * v;
  enforceJointLimits(xi_, violation_, *metric_, lower_, upper_, first_, n_free_, 0);
}

// Keeps xi_ (objective u) as the best iterate if it beats the best so far and is feasible.
void ChompRun::keepIfFeasible(double u, bool last_check) {
  checked_ = true;
  if (!(u < best_cost_) || !feasible(xi_, last_check)) return;
  if (!have_feasible_) result_.time_to_first_feasible_s = since(t0_);
  have_feasible_ = true;
  best_cost_ = u;
  best_ = xi_;
  best_is_current_ = true;
}

// Deferred checking. While U strictly decreases, the check schedule does not depend on the
// checks' outcomes (every due iterate has u < best_cost_), and the best feasible iterate is the
// newest feasible one checked. So the due iterates can wait and be checked newest first at the
// end (or when kMaxDeferred wait): the first feasible one is what checking at once would have
// kept, and when the final iterate is feasible (the usual case) it is the only check. defer()
// queues xi_; flushDeferred() checks the queue and empties it.
void ChompRun::defer(double u) {
  checked_ = true;
  if (!(u < best_cost_)) return;
  deferred_.push_back(xi_);
  deferred_cost_.push_back(u);
  deferred_current_ = true;
  if (deferred_.size() >= kMaxDeferred) flushDeferred();
}

void ChompRun::flushDeferred(bool last_check) {
  for (std::size_t k = deferred_.size(); k-- > 0;) {
    if (!feasible(deferred_[k], last_check && k + 1 == deferred_.size())) continue;
    best_cost_ = deferred_cost_[k];
    best_.swap(deferred_[k]);
    best_is_current_ = deferred_current_ && k + 1 == deferred_.size();
    break;
  }
  deferred_.clear();
  deferred_cost_.clear();
  deferred_current_ = false;
}

void ChompRun::runAttempt(int attempt) {
  xi_ = problem_.initial;
  if (attempt > 0 && options_.perturbation > 0.0) perturb();
  double u = evaluate(xi_, gradient_);
  record(u);
  double v_now = rule_->violation(xi_, *rule_workspace_);
  double eta_k = options_.eta;
  double initial_residual = -1.0;
  converged_ = stalled_ = false;
  checked_ = false;
  int last_check = 0;
  // Deferral needs U to fall strictly between iterates: the safeguarded plain step (no
  // constraints, so the filter is Armijo on U), with FCL as the verdict, and nobody waiting
  // for the first feasible iterate. The first step that does not lower U ends it.
  bool deferring = options_.defer_checks && safeguarded_ && rule_ == &default_rule_ &&
                   options_.verify_with_fcl && !options_.stop_when_feasible;
  for (int it = 0;; ++it) {
    // Check the current iterate with FCL: before the first feasible one whenever the free rows'
    // spheres clear the SDF (as far as the fixed endpoints allow: a pre-grasp goal may touch its
    // target) and at least every check_interval iterations; afterwards every check_interval
    // iterations.
    const bool due = it - last_check >= options_.check_interval || (!have_feasible_ && sdfClear());
    if (due && u < best_cost_) {
      last_check = it;
      if (deferring && have_feasible_) defer(u);
      else keepIfFeasible(u);
      if (have_feasible_ && best_is_current_ && options_.stop_when_feasible) break;
    }
    double slope = 0.0;
    residual_ = propose(eta_k, slope, true);
    if (initial_residual < 0.0) initial_residual = residual_;
    tolerance_ = std::max(options_.absolute_tolerance, options_.relative_tolerance * initial_residual);
    converged_ = residual_ <= tolerance_ && v_now <= kViolationTolerance;
    if (converged_ || it >= options_.max_iterations) break;
    if (outOfTime()) {
      out_of_time_ = true;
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
      u_trial = evaluate(trial_, trial_gradient_);
      if (!safeguarded_) {
        accepted = true;
        break;
      }
      const double v_trial = rule_->violation(trial_, *rule_workspace_);
      if (std::isfinite(u_trial)) {
        accepted = v_trial <= kViolationTolerance
                       ? (v_now > kViolationTolerance || u_trial <= u + kArmijo * std::min(0.0, slope))
                       : v_trial <= (1.0 - kArmijo) * v_now;
      }
      if (accepted || trial + 1 >= options_.max_backtracks || outOfTime()) break;
      ++result_.rejected_steps;
      eta_k *= 2.0;
    }
    if (!accepted) {
      ++result_.rejected_steps;
      (outOfTime() ? out_of_time_ : stalled_) = true;
      evaluate(xi_, gradient_);  // the obstacle term's clearances refer to xi_ again
      break;
    }
    const double u_before = u, v_before = v_now;
    xi_.swap(trial_);
    gradient_.swap(trial_gradient_);
    record(u_trial);
    ++result_.iterations;
    checked_ = false;
    best_is_current_ = false;
    deferred_current_ = false;
    if (deferring && !(u_trial < u)) {
      flushDeferred();
      deferring = false;
    }
    u = u_trial;
    v_now = rule_->violation(xi_, *rule_workspace_);
    const double eta_used = eta_k;
    if (safeguarded_) eta_k = nextEta(eta_k, trials, u_before, u, slope, v_before);
    if (options_.on_iteration && !notify(attempt, u, residual_, eta_used, trials)) {
      stopped_ = true;
      break;
    }
  }
  // The final iterate is checked even if the schedule skipped it.
  if (!checked_) {
    if (deferring && have_feasible_) defer(u);
    else keepIfFeasible(u, true);
  }
  flushDeferred(true);
}

void ChompRun::iterate() {
  for (int attempt = 0; attempt <= options_.restarts && !have_feasible_ && !out_of_time_ && !stopped_; ++attempt)
    runAttempt(attempt);
}

Result ChompRun::finalise() {
  // A stationary iterate that collides or violates the constraints is not a converged result,
  // whether an earlier feasible iterate comes back or none was ever found: CHOMP is stuck at
  // an infeasible local minimum of U.
  const bool stationary_but_infeasible = converged_ && !(have_feasible_ && best_is_current_);
  if (stationary_but_infeasible) {
    converged_ = false;
    stalled_ = true;
  }
  Result& result = result_;
  result.trajectory = have_feasible_ ? best_ : xi_;
  result.collision_free = have_feasible_;
  result.stationarity = residual_;
  result.stationarity_tolerance = tolerance_;
  result.path_length = pathLength(result.trajectory);
  if (result.collision_checks > 0) result.us_per_check = 1e6 * check_seconds_ / result.collision_checks;
  result.constraint_violation = rule_->violation(result.trajectory, *rule_workspace_);
  // Without FCL the SDF clearance below is reported: evaluate it exactly at any distance.
  if (obstacle_ && !options_.verify_with_fcl)
    workspaceAs<ObstacleCost::Workspace>(*obstacle_workspace_, "ObstacleCost").exact_clearance = true;
  for (Term& t : terms_) result.scores[t.cost->name()] = t.cost->value(result.trajectory, *t.workspace);
  // The part of "obstacle" that the goal dwell added (0 for Eq. 4.2 as printed).
  if (obstacle_ && obstacle_->goalDwell() > 0.0)
    result.scores["obstacle_goal_dwell"] = ObstacleCost::workspace(*obstacle_workspace_).last_goal_dwell_cost;
  // Clearance: the minimum of FCL's signed distance over the waypoints, by branch and bound
  // on covering-sphere bounds (the same value as one query per waypoint; SDF body spheres
  // without FCL).
  if (options_.verify_with_fcl) {
    const bool measured = clearance_ && measured_.rows() == result.trajectory.rows() &&
                          (measured_.array() == result.trajectory.array()).all();
    result.min_clearance = (measured ? *clearance_ : checker_->pathDistance(result.trajectory)).closest.distance;
  } else {
    result.min_clearance = obstacle_ ? ObstacleCost::workspace(*obstacle_workspace_).last_min_clearance
                                     : std::numeric_limits<double>::infinity();
  }
  const std::string why =
      stopped_       ? "stopped by the iteration observer after iteration " + std::to_string(result.iterations)
      : out_of_time_ ? "time limit reached"
      : stationary_but_infeasible
          ? "stalled: the stationary iterate (||A^-1 grad U||_A = " + shortNumber(residual_) +
                ") is not collision-free or violates the constraints"
      : stalled_   ? "stalled: no step of size 1/eta_k down to 2^-" + std::to_string(options_.max_backtracks) +
                       " of the last lowered the merit function"
      : converged_ ? "stationary: ||A^-1 grad U||_A = " + shortNumber(residual_) + " <= " +
                       shortNumber(tolerance_)
                   : "iteration limit reached (||A^-1 grad U||_A = " + shortNumber(residual_) + " > " +
                       shortNumber(tolerance_) + ")";
  // The status decision shared with the OMPL planner (status_decision.hpp): constraints still
  // violated at the returned trajectory are never success, whatever stopped the iteration (a
  // start in collision has returned in prepare).
  RunOutcome outcome;
  outcome.kind = PlannerKind::Optimisation;
  outcome.stopped = stopped_;
  outcome.out_of_time = out_of_time_;
  outcome.stalled = stalled_;
  outcome.finished = converged_;
  outcome.collision_free = have_feasible_;
  outcome.constraint_violation = result.constraint_violation;
  outcome.reason = why;
  outcome.returned = have_feasible_ ? "returned the best collision-free iterate" : "no collision-free iterate found";
  applyStatus(outcome, result);
  result.time_s = since(t0_);
  return std::move(result);
}

}  // namespace

Result solveChomp(const ChompProblem& problem, const ChompOptions& options) {
  ChompRun run(problem, options);
  {
    ScopeTimer timer(options.timings, &ChompTimings::prepare_s);
    if (std::optional<Result> early = run.prepare()) return std::move(*early);
  }
  run.iterate();
  ScopeTimer timer(options.timings, &ChompTimings::finalise_s);
  return run.finalise();
}

}  // namespace legible
