#include "legible/observer/observer_planning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "legible/chomp/plan.hpp"
#include "legible/constraints/cost_bound_constraint.hpp"
#include "legible/observer/legibility_cost.hpp"
#include "legible/observer/predictability.hpp"
#include "legible/chomp/trajectory_init.hpp"

namespace legible {
namespace {

using Clock = std::chrono::steady_clock;

void checkCommon(const RobotModelPtr& robot, const Vector& start, const Vector& goal,
                 const ObserverPlanOptions& options) {
  if (!robot) throw InvalidArgument("robot must not be null");
  requireVector(start, robot->dof(), "start");
  requireVector(goal, robot->dof(), "goal");
  if (options.n_waypoints < 3)
    throw InvalidArgument("n_waypoints must be >= 3, got " + std::to_string(options.n_waypoints));
  if (options.multi_start < 0)
    throw InvalidArgument("multi_start must be >= 0, got " + std::to_string(options.multi_start));
  if (!(options.perturbation >= 0.0) || !std::isfinite(options.perturbation))
    throw InvalidArgument("perturbation must be >= 0");
  if (options.trust_region && (!(*options.trust_region >= 0.0) || !std::isfinite(*options.trust_region)))
    throw InvalidArgument("trust_region (beta) must be a finite number >= 0, got " +
                          std::to_string(*options.trust_region));
  if (options.initial.size() != 0 &&
      (options.initial.rows() < 3 || options.initial.cols() != robot->dof()))
    throw InvalidArgument("initial must have shape (N >= 3, " + std::to_string(robot->dof()) + ")");
}

Result solvePredictable(const RobotModelPtr& robot, const ScenePtr& scene, const Vector& start,
                        const Vector& goal, const ChompOptions& settings, const ObserverPlanOptions& options,
                        const ObserverPtr& observer, std::optional<Clock::time_point> start_time) {
  TrajectoryProblem problem;
  if (observer) {
    if (observer->configurationDim() != robot->dof())
      throw InvalidArgument("observer watches " + std::to_string(observer->configurationDim()) +
                            "-dimensional configurations but the robot has dof " + std::to_string(robot->dof()));
    problem.prior = std::make_shared<PredictabilityCost>(observer);  // Eq. 3.10: argmin C
  }
  problem.robot = robot;
  problem.scene = scene;
  problem.sdf = options.sdf;
  problem.start = start;
  problem.goal = goal;
  problem.n_waypoints = options.n_waypoints;
  problem.start_time = start_time;
  return plan(problem, settings);
}

// The predictable trajectory inside the whole call's budget (the optimizer's time_limit_s,
// counted from t0), or the caller's `initial`.
Trajectory predictableTrajectory(const RobotModelPtr& robot, const ScenePtr& scene, const Vector& start,
                                 const Vector& goal, const ObserverPlanOptions& options,
                                 const ObserverPtr& observer, Clock::time_point t0, Result* out) {
  if (options.initial.size() != 0) {
    requireFinite(options.initial, "initial");
    const Eigen::Index n = options.initial.rows();
    const double tol = 1e-9 * (1.0 + std::max(start.cwiseAbs().maxCoeff(), goal.cwiseAbs().maxCoeff()));
    if ((options.initial.row(0).transpose() - start).cwiseAbs().maxCoeff() > tol)
      throw InvalidArgument("initial must start at start (its first row differs)");
    if ((options.initial.row(n - 1).transpose() - goal).cwiseAbs().maxCoeff() > tol)
      throw InvalidArgument("initial must end at the goal configuration (its last row differs)");
    return options.initial;
  }
  ChompOptions settings = options.predictable;
  settings.time_limit_s = std::min(settings.time_limit_s, options.optimizer.time_limit_s);
  Result r = solvePredictable(robot, scene, start, goal, settings, options, observer, t0);
  if (out) *out = r;
  return r.trajectory;
}

// Runs CHOMP on `objective` from the predictable trajectory (and perturbed copies of it),
// keeping the feasible result of lowest objective.
Result optimizeFromPredictable(const RobotModelPtr& robot, const ScenePtr& scene, const Vector& start,
                               const Vector& goal, const ObserverPtr& observer, int goal_index,
                               CostPtr objective, ObserverPlanOptions options) {
  if (!observer) throw InvalidArgument("observer must not be null");
  if (observer->configurationDim() != robot->dof())
    throw InvalidArgument("observer watches " + std::to_string(observer->configurationDim()) +
                          "-dimensional configurations but the robot has dof " + std::to_string(robot->dof()));
  observer->checkGoalIndex(goal_index);
  if (!observer->inference().hasGradient())  // refuse before the predictable solve, not after it
    throw InvalidArgument("the observer's inference '" + observer->inference().name() +
                          "' has no gradient; legible and deceptive planning need inference='closed_form' or 'laplace'");
  // One budget for the whole call: the predictable solve and every start count against the
  // optimizer's time_limit_s from here.
  const Clock::time_point t0 = Clock::now();
  Result predictable;
  const Trajectory init = predictableTrajectory(robot, scene, start, goal, options, observer, t0, &predictable);
  auto c_cost = std::make_shared<PredictabilityCost>(observer);
  const double c_pred = c_cost->value(init);

  if (options.trust_region && *options.trust_region < c_pred * (1.0 - 1e-12)) {
    Result r = predictable;
    r.trajectory = init;
    r.status = PlanStatus::TrustRegionInfeasible;
    r.success = false;
    r.message = "trust region beta = " + std::to_string(*options.trust_region) +
                " is below the predictable trajectory's cost C = " + std::to_string(c_pred) +
                "; returned the predictable trajectory";
    scoreTrajectory(*observer, goal_index, options.confidence, r);
    return r;
  }

  TrajectoryProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.sdf = options.sdf;
  problem.start = start;
  problem.goal = goal;
  problem.prior = objective;  // U_prior = the observer functional (Eq. 6.11)
  problem.costs.push_back({c_cost, 0.0});  // weight 0: records C per iteration
  problem.constraints = options.constraints;
  // The trust region C <= beta (Eq. 6.12) is one more constraint; alone it gets the trust-region
  // step, with others the KKT projection (plan.hpp).
  if (options.trust_region)
    problem.constraints.push_back(
        *options.trust_region > 0.0
            ? std::make_shared<CostBoundConstraint>(std::make_shared<PredictabilityCost>(observer), *options.trust_region,
                                                    /*relative=*/true)
            : std::make_shared<CostBoundConstraint>(std::make_shared<PredictabilityCost>(observer), 0.0));
  problem.trust_region_anchor = init;
  problem.start_time = t0;

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal;
  const int n = static_cast<int>(init.rows());
  const double scale = (goal - start).norm() * options.perturbation;
  Result best;
  bool have = false;
  double best_u = std::numeric_limits<double>::infinity();
  int starts = 0;
  bool out_of_time = false;
  for (int attempt = 0; attempt <= options.multi_start; ++attempt) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    out_of_time = attempt > 0 && elapsed >= options.optimizer.time_limit_s;
    if (out_of_time) break;
    ++starts;
    problem.initial = init;
    if (attempt > 0 && scale > 0.0) {
      // Smooth offset: a random combination of the first sine modes, zero at both ends.
      Vector a(robot->dof()), b(robot->dof());
      for (int j = 0; j < robot->dof(); ++j) { a(j) = normal(rng); b(j) = normal(rng); }
      const double peak = std::max(a.cwiseAbs().maxCoeff(), 1e-12);
      for (int i = 1; i + 1 < n; ++i) {
        const double s = static_cast<double>(i) / (n - 1);
        problem.initial.row(i) += (scale / peak) * (std::sin(M_PI * s) * a + 0.5 * std::sin(2 * M_PI * s) * b).transpose();
      }
      problem.initial = problem.initial.cwiseMax(robot->lowerLimits().transpose().replicate(n, 1))
                            .cwiseMin(robot->upperLimits().transpose().replicate(n, 1));
    }
    Result r = plan(problem, options.optimizer);
    const double u = objective->value(r.trajectory);
    const bool ok = r.success && r.constraint_violation <= 1e-6;
    const bool stopped = r.status == PlanStatus::Stopped;  // the iteration observer said stop
    if (!have || (ok && (!best.success || u < best_u)) || (!best.success && !ok && u < best_u)) {
      best = std::move(r);
      best_u = u;
      have = true;
    }
    if (stopped) break;
  }
  best.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (out_of_time)
    best.message += "; the time limit left " + std::to_string(options.multi_start + 1 - starts) + " of " +
                    std::to_string(options.multi_start + 1) + " starts unrun";
  best.cost_history["predictable_iterations"] = {static_cast<double>(predictable.iterations)};
  scoreTrajectory(*observer, goal_index, options.confidence, best);
  best.scores["predictable_cost"] = c_pred;
  return best;
}

}  // namespace

ChompOptions ObserverPlanOptions::defaultObserverOptimizer() {
  ChompOptions o;
  o.eta = 1.0;
  o.max_iterations = 300;
  o.relative_tolerance = 1e-3;
  return o;
}

ChompOptions ObserverPlanOptions::defaultPredictableOptions() {
  ChompOptions o;
  o.eta = 1.0;
  return o;
}

Result planPredictable(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                       const ObserverPlanOptions& options, ObserverPtr observer) {
  checkCommon(robot, start, goal, options);
  return solvePredictable(robot, scene, start, goal, options.predictable, options, observer, std::nullopt);
}

Result planLegible(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                   ObserverPtr observer, int goal_index, const ObserverPlanOptions& options) {
  checkCommon(robot, start, goal, options);
  if (!observer) throw InvalidArgument("observer must not be null");
  observer->checkGoalIndex(goal_index);
  auto objective = std::make_shared<LegibilityCost>(observer, goal_index);
  return optimizeFromPredictable(robot, scene, start, goal, observer, goal_index, objective, options);
}

Result planDeceptive(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                     ObserverPtr observer, int goal_index, DeceptionStrategy strategy, int decoy_index,
                     const ObserverPlanOptions& options) {
  checkCommon(robot, start, goal, options);
  if (!observer) throw InvalidArgument("observer must not be null");
  observer->checkGoalIndex(goal_index);
  auto objective = std::make_shared<DeceptionCost>(observer, strategy, goal_index, decoy_index);
  Result r = optimizeFromPredictable(robot, scene, start, goal, observer, goal_index, objective, options);
  r.scores["deception"] = objective->value(r.trajectory);
  r.scores["decoy_index"] = objective->other();
  return r;
}

void scoreTrajectory(const Observer& observer, int goal_index, double threshold, Result& result) {
  const Trajectory& xi = result.trajectory;
  const RowMatrix p = observer.goalProbabilities(xi);
  const Vector f = observer.weighting().normalized(static_cast<int>(xi.rows()));
  const double c = observer.cost(xi);
  result.scores["legibility"] = f.dot(p.col(goal_index));
  result.scores["log_predictability"] = -c;
  result.scores["predictability"] = std::exp(-c);
  result.scores["cost"] = c;
  double smooth = 0.0;
  for (Eigen::Index i = 0; i + 1 < xi.rows(); ++i) smooth += (xi.row(i + 1) - xi.row(i)).squaredNorm();
  result.scores["smoothness"] = 0.5 * smooth * static_cast<double>(xi.rows() - 1);
  double t_conf = -1.0;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    if (p(i, goal_index) > threshold) { t_conf = static_cast<double>(i) / (p.rows() - 1); break; }
  result.scores["confident_time"] = t_conf;
  result.scores["mean_p_goal"] = p.col(goal_index).mean();
}

}  // namespace legible
