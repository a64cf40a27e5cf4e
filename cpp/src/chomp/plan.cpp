#include "legible/chomp/plan.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

#include "legible/chomp/goal_region_choice.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "legible/constraints/constrained_chomp.hpp"
#include "legible/constraints/cost_bound_constraint.hpp"
#include "legible/constraints/discrete_goal_set.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/constraints/path_constraints.hpp"
#include "legible/observer/trust_region_step.hpp"

namespace legible {
namespace {

using Clock = std::chrono::steady_clock;

/// A result of the prepare stage: nothing was iterated.
Result unplanned(PlanStatus status, const std::string& message, Trajectory trajectory, Clock::time_point t0,
                 double violation = 0.0) {
  Result r;
  r.trajectory = std::move(trajectory);
  r.status = status;
  r.message = message;
  r.constraint_violation = violation;
  r.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

std::vector<ConstraintPtr> allConstraints(const TrajectoryProblem& p) {
  std::vector<ConstraintPtr> all = p.goal_set;
  all.insert(all.end(), p.constraints.begin(), p.constraints.end());
  return all;
}

const GoalRegionConstraint* emptyRegion(const std::vector<ConstraintPtr>& constraints) {
  for (const ConstraintPtr& c : constraints)
    if (const auto* region = dynamic_cast<const GoalRegionConstraint*>(c.get()); region && region->region().empty())
      return region;
  return nullptr;
}

/// The straight-line initial trajectory's goal (the file comment of plan.hpp); nullopt with
/// `why` set when the goal set cannot be reached.
std::optional<Vector> initialGoal(const TrajectoryProblem& p, std::string& why) {
  if (p.goal) return p.goal;
  if (p.goal_set.empty()) throw InvalidArgument("goal is required (a configuration, or a goal_set)");
  for (const ConstraintPtr& c : p.goal_set)
    if (const auto* set = dynamic_cast<const DiscreteGoalSet*>(c.get()))
      return Vector(set->goals().row(set->nearest(p.start)).transpose());
  for (const ConstraintPtr& c : p.goal_set)
    if (const auto* region = dynamic_cast<const GoalRegionConstraint*>(c.get())) {
      std::optional<Vector> q = chooseGoalRegionConfiguration(*region, p.scene, p.start);
      if (!q)
        why = "no collision-free IK solution puts the tip in the goal region (IK from the start and " +
              std::to_string(kGoalRegionIkAttempts) + " seeded restarts)";
      return q;
    }
  throw InvalidArgument(
      "goal is required unless goal_set contains a GoalRegion (its IK gives the initial goal) or goal configurations");
}

/// The first path constraint violated at a fixed endpoint of `initial` or at a member of a
/// finite goal set, as a message (empty when none), with its violation.
std::string infeasibleEndpoint(const TrajectoryProblem& p, const Trajectory& initial, bool free_goal,
                               double& violation) {
  const std::vector<ConstraintPtr> all = allConstraints(p);
  for (const ConstraintPtr& c : all) {
    auto* path = dynamic_cast<PathConstraint*>(c.get());
    if (!path) continue;
    Vector value(path->rowsPerWaypoint());
    for (const ConstraintPtr& g : all) {
      const auto* set = dynamic_cast<const DiscreteGoalSet*>(g.get());
      if (!set) continue;
      for (int m = 0; m < set->count(); ++m) {
        path->evaluateConfiguration(set->goals().row(m).transpose(), value, nullptr);
        if (value.lpNorm<Eigen::Infinity>() > 1e-6) {
          violation = value.lpNorm<Eigen::Infinity>();
          std::ostringstream os;
          os << "goal_set[" << m << "] violates constraint '" << c->name() << "' by " << violation;
          return os.str();
        }
      }
    }
    for (int row : {0, static_cast<int>(initial.rows()) - 1}) {
      if (row > 0 && free_goal) continue;
      path->evaluateConfiguration(initial.row(row).transpose(), value, nullptr);
      if (value.lpNorm<Eigen::Infinity>() > 1e-6) {
        violation = value.lpNorm<Eigen::Infinity>();
        std::ostringstream os;
        os << "the " << (row == 0 ? "start" : "goal") << " violates constraint '" << c->name() << "' by "
           << violation;
        return os.str();
      }
    }
  }
  return {};
}

}  // namespace

Projection projectionFromString(const std::string& name) {
  if (name == "kkt") return Projection::Kkt;
  if (name == "goal_set") return Projection::GoalSet;
  throw InvalidArgument("projection must be 'kkt' or 'goal_set', got '" + name + "'");
}

std::string toString(Projection projection) { return projection == Projection::GoalSet ? "goal_set" : "kkt"; }

StepRulePtr chooseStepRule(const TrajectoryProblem& p, const Trajectory& initial) {
  if (!p.robot) throw InvalidArgument("robot must not be null");
  const bool free_goal = !p.goal_set.empty();
  if (!free_goal && p.projection == Projection::GoalSet)
    throw InvalidArgument("projection='goal_set' (Eq. 4.19) needs a goal set");
  if (!free_goal && p.constraints.empty()) return nullptr;
  if (!free_goal && p.constraints.size() == 1) {
    const auto* bound = dynamic_cast<const CostBoundConstraint*>(p.constraints[0].get());
    if (bound && (bound->relative() || bound->bound() == 0.0))
      return std::make_shared<TrustRegionStep>(bound->cost(), bound->bound(),
                                               p.trust_region_anchor.size() > 0 ? p.trust_region_anchor : initial);
  }
  return makeProjectionRule(*p.robot, allConstraints(p), free_goal, p.joint_limits, p.projection);
}

Result plan(const TrajectoryProblem& p, const ChompOptions& options) {
  const Clock::time_point t0 = p.start_time.value_or(Clock::now());
  // prepare: validation.
  if (!p.robot) throw InvalidArgument("robot must not be null");
  validate(options);
  const RobotModel& robot = *p.robot;
  const int dof = robot.dof();
  const bool free_goal = !p.goal_set.empty();
  for (std::size_t c = 0; c < p.goal_set.size(); ++c)
    if (!p.goal_set[c]) throw InvalidArgument("goal_set[" + std::to_string(c) + "] is None");
  for (std::size_t c = 0; c < p.constraints.size(); ++c)
    if (!p.constraints[c]) throw InvalidArgument("constraints[" + std::to_string(c) + "] is None");
  for (const auto& [cost, weight] : p.costs)
    if (!cost || !std::isfinite(weight)) throw InvalidArgument("costs must hold non-null costs with finite weights");
  if ((p.metric ? 1 : 0) + (p.norm ? 1 : 0) + (p.joint_weights.size() > 0 ? 1 : 0) > 1)
    throw InvalidArgument("give at most one of metric (a Metric), metric norm (a TrajectoryNorm) and "
                          "metric joint_weights, not several");
  // The norm's block over the free rows, decided here once: its N must be the problem's.
  std::optional<Metric> norm_metric;
  if (p.norm) {
    const int n_points = p.initial.size() > 0 ? static_cast<int>(p.initial.rows()) : p.n_waypoints;
    if (p.norm->waypoints() != n_points)
      throw InvalidArgument("metric (a TrajectoryNorm) must be built for the problem's " +
                            std::to_string(n_points) + " waypoints, got one for " +
                            std::to_string(p.norm->waypoints()));
    try {
      norm_metric = p.norm->metric(free_goal);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(std::string("metric (a TrajectoryNorm): ") + e.what());
    }
  }
  if (p.joint_weights.size() > 0) {
    requireVector(p.joint_weights, dof, "metric joint_weights (C_W, Eq. 5.20)");
    if ((p.joint_weights.array() <= 0.0).any())
      throw InvalidArgument("metric joint_weights (C_W, Eq. 5.20) must be positive");
  }
  if (p.start.size() > 0) requireVector(p.start, dof, "start");
  if (p.goal) requireVector(*p.goal, dof, "goal");

  // prepare: the initial trajectory and the initial goal.
  Trajectory initial;
  if (p.initial.size() > 0) {
    if (p.initial.rows() < 3 || p.initial.cols() != dof)
      throw InvalidArgument("initial must have shape (N >= 3, " + std::to_string(dof) + "), got (" +
                            std::to_string(p.initial.rows()) + ", " + std::to_string(p.initial.cols()) + ")");
    requireFinite(p.initial, "initial");
    // Endpoints within rounding (|a - b| <= 1e-8 + 1e-5 |b|) of start / goal are snapped onto them.
    auto close = [](const auto& a, const Vector& b) {
      return ((a.transpose() - b).array().abs() <= 1e-8 + 1e-5 * b.array().abs()).all();
    };
    initial = p.initial;
    const Eigen::Index last = initial.rows() - 1;
    if (p.start.size() > 0) {
      if (!close(initial.row(0), p.start)) throw InvalidArgument("initial must start at start (its first row differs)");
      initial.row(0) = p.start.transpose();
    }
    if (!free_goal && p.goal) {
      if (!close(initial.row(last), *p.goal)) throw InvalidArgument("initial must end at goal (its last row differs)");
      initial.row(last) = p.goal->transpose();
    }
    if (const GoalRegionConstraint* region = emptyRegion(p.goal_set); region)
      return unplanned(PlanStatus::GoalUnreachable, "the goal region is empty", initial, t0);
  } else {
    if (p.start.size() == 0) throw InvalidArgument("start is required (or an initial trajectory)");
    if (p.n_waypoints < 3) throw InvalidArgument("n_waypoints must be >= 3, got " + std::to_string(p.n_waypoints));
    Trajectory at_start(p.n_waypoints, dof);
    at_start.rowwise() = p.start.transpose();
    if (emptyRegion(p.goal_set)) return unplanned(PlanStatus::GoalUnreachable, "the goal region is empty", at_start, t0);
    std::string why;
    const std::optional<Vector> goal = initialGoal(p, why);
    if (!goal) return unplanned(PlanStatus::GoalUnreachable, why, at_start, t0);
    initial = straightLine(p.start, *goal, p.n_waypoints);
  }

  // prepare: the step rule, and constraints that cannot act or cannot hold.
  const StepRulePtr rule = chooseStepRule(p, initial);
  const std::vector<ConstraintPtr> all = allConstraints(p);
  if (!all.empty()) {
    const FreeRows free = FreeRows::of(initial, free_goal);
    int equalities = 0;
    for (const ConstraintPtr& c : all) {
      ConstraintBlock block;
      c->evaluate(initial, free, block);
      for (ConstraintKind k : block.kind) equalities += k == ConstraintKind::Equality;
    }
    if (equalities > free.variables())
      throw InvalidArgument("constraints have " + std::to_string(equalities) +
                            " equality rows but the trajectory has only " + std::to_string(free.variables()) +
                            " free variables");
    double violation = 0.0;
    const std::string why = infeasibleEndpoint(p, initial, free_goal, violation);
    if (!why.empty()) return unplanned(PlanStatus::ConstraintsInfeasible, why, initial, t0, violation);
  }

  // iterate and finalise.
  ChompProblem chomp;
  chomp.robot = p.robot;
  chomp.scene = p.scene;
  chomp.sdf = p.sdf;
  chomp.initial = std::move(initial);
  chomp.free_goal = free_goal;
  const int n_free = static_cast<int>(chomp.initial.rows()) - (free_goal ? 1 : 2);
  if (p.metric) chomp.metric = p.metric;
  else if (norm_metric) chomp.metric = std::move(norm_metric);
  else if (p.joint_weights.size() > 0) chomp.metric = Metric::velocity(n_free, free_goal).withJointWeights(p.joint_weights);
  chomp.prior = p.prior;
  chomp.extra_costs = p.costs;
  chomp.step_rule = rule;
  chomp.start_time = t0;
  return solveChomp(chomp, options);
}

}  // namespace legible
