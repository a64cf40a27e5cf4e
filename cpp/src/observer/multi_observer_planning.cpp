#include "legible/observer/multi_observer_planning.hpp"

#include "legible/constraints/constrained_chomp.hpp"
#include "legible/constraints/cost_bound_constraint.hpp"
#include "legible/observer/observer_planning.hpp"
#include "legible/observer/predictability.hpp"

namespace legible {

ChompOptions MultiObserverPlanOptions::defaultOptimizer() { return ObserverPlanOptions::defaultObserverOptimizer(); }
ChompOptions MultiObserverPlanOptions::defaultPredictable() { return ObserverPlanOptions::defaultPredictableOptions(); }

namespace {
void scoreMulti(MultiObserverLegibilityCost& objective, const std::vector<int>& goals, double threshold,
                const std::string& prefix, Result& r) {
  const Vector l = objective.legibilities(r.trajectory);
  for (int o = 0; o < objective.numObservers(); ++o) {
    const std::string k = std::to_string(o);
    r.scores[prefix + "legibility_" + k] = l(o);
    if (!prefix.empty()) continue;
    r.scores["cost_" + k] = objective.observers()[o]->cost(r.trajectory);
    r.scores["confident_time_" + k] = firstConfidentTime(*objective.observers()[o], r.trajectory, goals[o], threshold);
  }
  r.scores[prefix + "min_legibility"] = l.minCoeff();
  r.scores[prefix + "combined"] = objective.combine(l, nullptr);
}
}  // namespace

Result planLegibleMulti(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                        const std::vector<ObserverPtr>& observers, const std::vector<int>& goal_indices,
                        const MultiObserverPlanOptions& options) {
  if (!robot) throw InvalidArgument("robot must not be null");
  requireVector(start, robot->dof(), "start");
  requireVector(goal, robot->dof(), "goal");
  if (options.n_waypoints < 3) throw InvalidArgument("n_waypoints must be >= 3, got " + std::to_string(options.n_waypoints));
  if (options.trust_ratio && (!(*options.trust_ratio >= 1.0) || !std::isfinite(*options.trust_ratio)))
    throw InvalidArgument("trust_ratio must be a finite number >= 1, got " + std::to_string(*options.trust_ratio));
  auto objective = std::make_shared<MultiObserverLegibilityCost>(observers, goal_indices, options.mode,
                                                                 options.weights, options.temperature);
  if (observers[0]->configurationDim() != robot->dof())
    throw InvalidArgument("observers watch " + std::to_string(observers[0]->configurationDim()) +
                          "-dimensional configurations but the robot has dof " + std::to_string(robot->dof()));
  validate(options.predictable);
  validate(options.optimizer);

  ObserverPlanOptions popts;
  popts.n_waypoints = options.n_waypoints;
  popts.predictable = options.predictable;
  Result pred = planPredictable(robot, scene, start, goal, popts, nullptr);
  if (!pred.success) {
    pred.message = "the predictable trajectory failed (" + toString(pred.status) + "): " + pred.message;
    scoreMulti(*objective, goal_indices, options.confidence, "", pred);
    return pred;
  }
  ChompProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.prior = objective;
  problem.initial = pred.trajectory;
  std::vector<ConstraintPtr> constraints;
  if (options.trust_ratio) {
    for (std::size_t o = 0; o < observers.size(); ++o) {
      auto c = std::make_shared<PredictabilityCost>(observers[o]);
      const double bound = *options.trust_ratio * c->value(pred.trajectory);
      problem.extra_costs.push_back({c, 0.0});  // weight 0: records C_k per iteration
      auto bounded = std::make_shared<PredictabilityCost>(observers[o]);
      constraints.push_back(bound > 0.0 ? std::make_shared<CostBoundConstraint>(bounded, bound, true)
                                        : std::make_shared<CostBoundConstraint>(bounded, 0.0));
    }
  }
  Result r = constraints.empty()
                 ? solveChomp(problem, options.optimizer)
                 : solveConstrainedChomp(problem, constraints, /*joint_limits=*/true, Projection::Kkt, options.optimizer);
  r.time_s += pred.time_s;
  scoreMulti(*objective, goal_indices, options.confidence, "", r);
  Result tmp;
  tmp.trajectory = pred.trajectory;
  scoreMulti(*objective, goal_indices, options.confidence, "predictable_", tmp);
  for (const auto& [k, v] : tmp.scores) r.scores[k] = v;
  return r;
}

}  // namespace legible
