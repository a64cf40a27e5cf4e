#include "legible/observer/region_planning.hpp"

#include "legible/chomp/trajectory_init.hpp"
#include "legible/constraints/constrained_chomp.hpp"
#include "legible/constraints/cost_bound_constraint.hpp"
#include "legible/constraints/goal_set.hpp"
#include "legible/observer/observer_planning.hpp"
#include "legible/observer/predictability.hpp"

namespace legible {

namespace {
struct RegionConstraintWorkspace : ConstraintWorkspace {
  std::unique_ptr<ObservationScratch> scratch;
  Vector y, world, value;
  RowMatrix dy, dh;
  std::vector<ConstraintKind> kind;
};
}  // namespace

RegionConstraint::RegionConstraint(RegionObserverPtr observer, int region_index)
    : observer_(std::move(observer)), region_(region_index) {
  if (!observer_) throw InvalidArgument("region observer must not be null");
  observer_->checkRegionIndex(region_index);
}

std::unique_ptr<ConstraintWorkspace> RegionConstraint::makeWorkspace() const {
  auto w = std::make_unique<RegionConstraintWorkspace>();
  w->scratch = observer_->base().model().makeScratch();
  return w;
}

int RegionConstraint::size(const FreeRows& free) const {
  requireFreeGoal(free, name());
  if (free.dof != observer_->base().configurationDim())
    throw InvalidArgument("goal_region(observer) acts on " + std::to_string(observer_->base().configurationDim()) +
                          "-dimensional configurations, the trajectory has " + std::to_string(free.dof));
  Vector v;
  std::vector<ConstraintKind> k;
  RowMatrix j;
  observer_->region(region_).membership(observer_->region(region_).centre(), observer_->base().weights(), v, k, j);
  return static_cast<int>(v.size());
}

void RegionConstraint::evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                                ConstraintWorkspace& workspace) const {
  size(free);
  auto& w = workspaceAs<RegionConstraintWorkspace>(workspace, "RegionConstraint");
  const ObservationModel& model = observer_->base().model();
  const int n = free.rows;
  w.y.resize(model.observedDim());
  w.world.resize(model.worldDim());
  w.dy.resize(model.observedDim(), model.configurationDim());
  const Vector q = trajectory.row(n - 1).transpose();
  model.observe(q, *w.scratch, w.y, w.world, &w.dy);
  if (model.isIdentity()) w.dy.setIdentity(model.observedDim(), model.configurationDim());
  observer_->region(region_).membership(w.y, observer_->base().weights(), w.value, w.kind, w.dh);
  out.value = w.value;
  out.kind = w.kind;
  out.clear();
  const RowMatrix b = w.dh * w.dy;
  for (Eigen::Index r = 0; r < b.rows(); ++r)
    for (int j = 0; j < free.dof; ++j)
      if (b(r, j) != 0.0) out.jacobian.emplace_back(static_cast<int>(r), free.column(n - 1, j), b(r, j));
}

ChompOptions RegionPlanOptions::defaultOptimizer() { return ObserverPlanOptions::defaultObserverOptimizer(); }
ChompOptions RegionPlanOptions::defaultPredictable() { return ObserverPlanOptions::defaultPredictableOptions(); }

namespace {

void checkRegionPlan(const RobotModelPtr& robot, const Vector& start, const Vector& goal,
                     const RegionObserverPtr& observer, int region_index, const RegionPlanOptions& options) {
  if (!robot) throw InvalidArgument("robot must not be null");
  if (!observer) throw InvalidArgument("region observer must not be null");
  requireVector(start, robot->dof(), "start");
  requireVector(goal, robot->dof(), "goal");
  if (observer->base().configurationDim() != robot->dof())
    throw InvalidArgument("observer watches " + std::to_string(observer->base().configurationDim()) +
                          "-dimensional configurations but the robot has dof " + std::to_string(robot->dof()));
  observer->checkRegionIndex(region_index);
  if (options.n_waypoints < 3)
    throw InvalidArgument("n_waypoints must be >= 3, got " + std::to_string(options.n_waypoints));
  if (options.trust_region && (!(*options.trust_region >= 0.0) || !std::isfinite(*options.trust_region)))
    throw InvalidArgument("trust_region (beta) must be a finite number >= 0");
  validate(options.predictable);
  validate(options.optimizer);
}

void scoreRegion(const RegionObserver& observer, int region_index, double threshold, Result& r) {
  const RowMatrix p = observer.goalProbabilities(r.trajectory);
  const Vector f = observer.base().weighting().normalized(static_cast<int>(p.rows()));
  r.scores["region_legibility"] = f.dot(p.col(region_index));
  r.scores["cost"] = observer.base().cost(r.trajectory);
  double t_conf = -1.0;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    if (p(i, region_index) > threshold) { t_conf = static_cast<double>(i) / (p.rows() - 1); break; }
  r.scores["confident_time"] = t_conf;
}

}  // namespace

Result planPredictableRegion(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                             RegionObserverPtr observer, int region_index, const RegionPlanOptions& options) {
  checkRegionPlan(robot, start, goal, observer, region_index, options);
  ChompProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.free_goal = true;
  problem.prior = std::make_shared<PredictabilityCost>(observer->basePtr());
  problem.initial = straightLine(start, goal, options.n_waypoints);
  std::vector<ConstraintPtr> constraints{std::make_shared<RegionConstraint>(observer, region_index)};
  Result r = solveConstrainedChomp(problem, constraints, /*joint_limits=*/true, Projection::Kkt, options.predictable);
  scoreRegion(*observer, region_index, options.confidence, r);
  return r;
}

Result planLegibleRegion(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                         RegionObserverPtr observer, int region_index, const RegionPlanOptions& options) {
  checkRegionPlan(robot, start, goal, observer, region_index, options);
  Result pred = planPredictableRegion(robot, scene, start, goal, observer, region_index, options);
  const double c_pred = pred.scores["cost"];
  const double leg_pred = pred.scores["region_legibility"];
  if (!pred.success) {
    pred.message = "the predictable trajectory into the region failed (" + toString(pred.status) + "): " + pred.message;
    return pred;
  }
  if (options.trust_region && *options.trust_region < c_pred * (1.0 - 1e-12)) {
    pred.status = PlanStatus::TrustRegionInfeasible;
    pred.success = false;
    pred.message = "trust region beta = " + std::to_string(*options.trust_region) +
                   " is below the predictable trajectory's cost C = " + std::to_string(c_pred) +
                   "; returned the predictable trajectory";
    pred.scores["predictable_cost"] = c_pred;
    pred.scores["predictable_legibility"] = leg_pred;
    return pred;
  }
  auto c_cost = std::make_shared<PredictabilityCost>(observer->basePtr());
  ChompProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.free_goal = true;
  problem.prior = std::make_shared<RegionLegibilityCost>(observer, region_index);
  problem.extra_costs.push_back({c_cost, 0.0});  // weight 0: records C per iteration
  problem.initial = pred.trajectory;
  std::vector<ConstraintPtr> constraints{std::make_shared<RegionConstraint>(observer, region_index)};
  if (options.trust_region) {
    auto bound_cost = std::make_shared<PredictabilityCost>(observer->basePtr());
    constraints.push_back(*options.trust_region > 0.0
                              ? std::make_shared<CostBoundConstraint>(bound_cost, *options.trust_region, true)
                              : std::make_shared<CostBoundConstraint>(bound_cost, 0.0));
  }
  Result r = solveConstrainedChomp(problem, constraints, /*joint_limits=*/true, Projection::Kkt, options.optimizer);
  r.time_s += pred.time_s;
  scoreRegion(*observer, region_index, options.confidence, r);
  r.scores["predictable_cost"] = c_pred;
  r.scores["predictable_legibility"] = leg_pred;
  return r;
}

}  // namespace legible
