#include "legible/functional/ompl_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include "legible/core/status_decision.hpp"
#include "legible/world/sphere_collision.hpp"
#include "joint_space.hpp"
#include "resample.hpp"
#include "validity.hpp"

namespace legible {
namespace ob = ompl::base;
namespace og = ompl::geometric;
using functional::CheckerValidity;
using functional::CheckStats;
using functional::JointSpace;

namespace {

/// Finest motion-check step (rad): finer steps would make every motion need more checks than
/// CollisionChecker::kMaxPathChecks (a 2 pi motion at 1e-6 rad is 6.3e6 checks).
constexpr double kMinJointResolution = 1e-6;

/// Share of the time budget an anytime planner may spend before path simplification.
constexpr double kAnytimePlanningShare = 0.8;

/// RRT-Connect's default step: this share of the state space's maximum extent (OMPL's own
/// default is 0.2 of it). See FunctionalOptions::range for the measurements behind it.
constexpr double kRrtConnectRangeShare = 0.075;

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Median wall time of `repeats` calls of f.
template <typename F>
double medianSeconds(int repeats, F&& f) {
  std::vector<double> times(static_cast<std::size_t>(repeats));
  for (double& t : times) {
    const auto t0 = Clock::now();
    f();
    t = secondsSince(t0);
  }
  std::nth_element(times.begin(), times.begin() + repeats / 2, times.end());
  return times[static_cast<std::size_t>(repeats / 2)];
}

// ompl::RNG::setSeed acts on a process-wide seed generator: hold this lock from setSeed until
// every OMPL object that draws a seed at construction (planners, simplifier) exists.
std::mutex& seedMutex() {
  static std::mutex m;
  return m;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// KPIECE's grid: the first (up to) three joints, cells of a twentieth of their range (of
/// 2 pi for continuous joints). A compound space (continuous joints) has no default projection
/// in OMPL, and this one does not depend on OMPL's random linear projection.
class LeadingJointsProjection : public ob::ProjectionEvaluator {
 public:
  LeadingJointsProjection(const JointSpace& joints, const RobotModel& robot)
      : ob::ProjectionEvaluator(joints.space()), joints_(joints), q_(joints.dof()),
        dim_(std::min(3, joints.dof())) {
    for (int j = 0; j < dim_; ++j) {
      const JointInfo& joint = robot.joints()[j];
      const double range = std::isfinite(joint.upper - joint.lower) ? joint.upper - joint.lower : 2.0 * M_PI;
      sizes_.push_back(std::max(range / 20.0, 1e-3));
    }
  }
  unsigned int getDimension() const override { return static_cast<unsigned int>(dim_); }
  void defaultCellSizes() override { cellSizes_ = sizes_; }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    joints_.fromState(state, q_);  // KPIECE projects from its planning thread only
    projection = q_.head(dim_);
  }

 private:
  const JointSpace& joints_;
  mutable Vector q_;
  int dim_;
  std::vector<double> sizes_;
};

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si,
                           const FunctionalOptions& o, const JointSpace& joints,
                           const RobotModel& robot) {
  if ((name == "informed_rrt_star" || name == "bit_star") && joints.hasContinuous())
    throw InvalidArgument("planner '" + name + "' samples an informed set that OMPL defines for "
                          "bounded joints only; robot '" + robot.name() + "' has continuous joints");
  if (name == "informed_rrt_star") {
    auto p = std::make_shared<og::InformedRRTstar>(si);
    if (o.range > 0) p->setRange(o.range);
    p->setGoalBias(o.goal_bias);
    return p;
  }
  if (name == "bit_star") return std::make_shared<og::BITstar>(si);
  if (name == "kpiece" || name == "bkpiece") {
    auto projection = std::make_shared<LeadingJointsProjection>(joints, robot);
    if (name == "kpiece") {
      auto p = std::make_shared<og::KPIECE1>(si);
      if (o.range > 0) p->setRange(o.range);
      p->setGoalBias(o.goal_bias);
      p->setProjectionEvaluator(projection);
      return p;
    }
    auto p = std::make_shared<og::BKPIECE1>(si);
    if (o.range > 0) p->setRange(o.range);
    p->setProjectionEvaluator(projection);
    return p;
  }
  if (name == "rrt_connect") {
    auto p = std::make_shared<og::RRTConnect>(si);
    p->setRange(o.range > 0 ? o.range : kRrtConnectRangeShare * si->getMaximumExtent());
    return p;
  }
  if (name == "rrt") {
    auto p = std::make_shared<og::RRT>(si);
    if (o.range > 0) p->setRange(o.range);
    p->setGoalBias(o.goal_bias);
    return p;
  }
  if (name == "rrt_star") {
    auto p = std::make_shared<og::RRTstar>(si);
    if (o.range > 0) p->setRange(o.range);
    p->setGoalBias(o.goal_bias);
    return p;
  }
  if (name == "prm") return std::make_shared<og::PRM>(si);
  if (name == "prm_star") return std::make_shared<og::PRMstar>(si);
  if (name == "lazy_prm_star") return std::make_shared<og::LazyPRMstar>(si);
  throw InvalidArgument("planner must be one of " + joinNames(OmplPlanner::plannerNames()) +
                        "; got '" + name + "'");
}

void validateOptions(const FunctionalOptions& o) {
  const auto names = OmplPlanner::plannerNames();
  if (std::find(names.begin(), names.end(), o.planner) == names.end())
    throw InvalidArgument("planner must be one of " + joinNames(names) + "; got '" + o.planner + "'");
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0))
      throw InvalidArgument(std::string(name) + " must be a positive finite number, got " +
                            std::to_string(v));
  };
  auto nonNegative = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0))
      throw InvalidArgument(std::string(name) + " must be >= 0 and finite (0 derives it), got " +
                            std::to_string(v));
  };
  parseCheckerChoice(o.collision_checker, "collision_checker");
  positive(o.time_limit, "time_limit");
  positive(o.workspace_resolution, "workspace_resolution");
  positive(o.goal_tolerance, "goal_tolerance");
  nonNegative(o.resolution, "resolution");
  nonNegative(o.sweep_step, "sweep_step");
  if (o.motion_check != "auto" && o.motion_check != "swept" && o.motion_check != "sampled")
    throw InvalidArgument("motion_check must be one of auto, swept, sampled; got '" + o.motion_check + "'");
  nonNegative(o.verify_resolution, "verify_resolution");
  nonNegative(o.range, "range");
  if (!(o.goal_bias >= 0.0 && o.goal_bias <= 1.0))
    throw InvalidArgument("goal_bias must be in [0, 1], got " + std::to_string(o.goal_bias));
  if (o.n_waypoints < 2 || o.n_waypoints > kMaxWaypoints)
    throw InvalidArgument("n_waypoints must lie in [2, " + std::to_string(kMaxWaypoints) + "], got " +
                          std::to_string(o.n_waypoints));
}

/// Path states -> rows, continuous joints unwrapped along the path; row 0 is `start` exactly.
Trajectory pathToRows(const og::PathGeometric& path, const JointSpace& space, const Vector& start) {
  const auto n = static_cast<Eigen::Index>(path.getStateCount());
  Trajectory rows(n, space.dof());
  Vector q(space.dof());
  Vector previous = start;
  for (Eigen::Index i = 0; i < n; ++i) {
    space.fromState(path.getState(static_cast<std::size_t>(i)), q);
    if (i == 0) q = start;
    space.unwrapNear(previous, q);
    rows.row(i) = q.transpose();
    previous = q;
  }
  return rows;
}

Vector computeLeverArms(const RobotModel& robot) {
  Vector arms = Vector::Zero(robot.dof());
  const auto& links = robot.links();
  std::vector<double> extent(links.size(), 0.0);
  for (const auto& s : robot.bodySpheres())
    if (s.link >= 0) extent[s.link] = std::max(extent[s.link], s.center.norm() + s.radius);
  // Walk up from every link m: a joint at link k's frame carries m's geometry at a distance of
  // at most (offsets from k down to m) + extent of m.
  for (std::size_t m = 0; m < links.size(); ++m) {
    double down = 0.0;
    for (int k = static_cast<int>(m); k >= 0; k = links[k].parent) {
      const LinkInfo& link = links[k];
      if (link.joint >= 0) {
        if (link.joint_type == JointType::Prismatic) {
          arms[link.joint] = 1.0;
          const JointInfo& joint = robot.joints()[link.joint];
          const double travel = std::max(std::abs(joint.lower), std::abs(joint.upper));
          if (std::isfinite(travel)) down += travel;
        } else {
          arms[link.joint] = std::max(arms[link.joint], down + extent[m]);
        }
      }
      down += link.origin.translation().norm();
    }
  }
  return arms;
}

/// FunctionalOptions::direct_first: the straight motion from `start` to the nearest goal (in
/// the state space's distance) whose motion the validator accepts becomes the problem's
/// solution. False when every straight motion is blocked.
bool addDirectMotion(const ob::SpaceInformationPtr& si_ptr, const JointSpace& space,
                     ob::ProblemDefinition& pdef, const Vector& start, const std::vector<Vector>& goals) {
  const ob::SpaceInformation& si = *si_ptr;
  auto path = std::make_shared<og::PathGeometric>(si_ptr);
  ob::State* from = si.allocState();
  space.toState(start, from);
  std::vector<std::pair<double, ob::State*>> ordered;
  for (const Vector& g : goals) {
    ob::State* to = si.allocState();
    space.toState(g, to);
    ordered.emplace_back(si.distance(from, to), to);
  }
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  bool found = false;
  for (const auto& [distance, to] : ordered) {
    if (found || !si.checkMotion(from, to)) continue;
    path->append(from);
    path->append(to);
    found = true;
  }
  for (auto& entry : ordered) si.freeState(entry.second);
  si.freeState(from);
  if (found) pdef.addSolutionPath(path, false, 0.0, "direct motion");
  return found;
}

}  // namespace

OmplPlanner::OmplPlanner(RobotModelPtr robot, ScenePtr scene)
    : robot_(std::move(robot)), scene_(std::move(scene)) {
  if (!robot_) throw InvalidArgument("robot must not be None");
  if (!scene_) throw InvalidArgument("scene must not be None");
  lever_arms_ = computeLeverArms(*robot_);
}

std::vector<std::string> OmplPlanner::plannerNames() {
  // InformedRRT*, BIT* and KPIECE crashed in round 1: the module exported its Eigen template
  // instantiations and libompl bound to them. The module now exports PyInit__core only
  // (hidden visibility plus a version script, CMakeLists.txt).
  return {"rrt_connect", "rrt_star", "rrt", "prm", "prm_star", "lazy_prm_star",
          "informed_rrt_star", "bit_star", "kpiece", "bkpiece"};
}

double OmplPlanner::jointResolution(double workspace_step) const {
  if (!(std::isfinite(workspace_step) && workspace_step > 0.0))
    throw InvalidArgument("workspace_resolution must be a positive finite number, got " +
                          std::to_string(workspace_step));
  const double sum = lever_arms_.sum();
  // A robot whose joints carry no geometry (lever arms 0): fall back to the step itself.
  return sum > 0.0 ? workspace_step / sum : workspace_step;
}

Result OmplPlanner::plan(const Vector& start, const Vector& goal,
                         const FunctionalOptions& options) const {
  robot_->checkConfiguration(goal, "goal", true);
  return planToAny(start, RowMatrix(goal.transpose()), options);
}

Result OmplPlanner::planToRegion(const Vector& start, const GoalRegion& region,
                                 const FunctionalOptions& options,
                                 const GoalSamplingOptions& sampling) const {
  const auto t0 = Clock::now();
  validateOptions(options);
  robot_->checkConfiguration(start, "start", true);
  CollisionChecker checker(robot_, scene_);
  // IK gets at most half of the budget (the rest is for planning).
  GoalSamplingOptions bounded = sampling;
  bounded.time_limit = sampling.time_limit > 0.0 ? std::min(sampling.time_limit, 0.5 * options.time_limit)
                                                 : 0.5 * options.time_limit;
  const RowMatrix goals = sampleGoalConfigurations(checker, region, start, bounded);
  if (goals.rows() == 0) {
    Result result;
    result.trajectory = Trajectory(0, robot_->dof());
    result.time_s = secondsSince(t0);
    if (result.time_s >= bounded.time_limit) {
      result.status = PlanStatus::NoSolution;
      result.message = "no collision-free IK solution in the goal region within the sampling budget of " +
                       std::to_string(bounded.time_limit) + " s (half the time limit)";
    } else {
      result.status = PlanStatus::GoalUnreachable;
      result.message = "no collision-free IK solution in the goal region after " +
                       std::to_string(sampling.attempts) + " sampled poses";
    }
    return result;
  }
  // The IK time counts against the budget.
  const double sampling_s = secondsSince(t0);
  FunctionalOptions rest = options;
  rest.time_limit = std::max(1e-3, options.time_limit - sampling_s);
  Result result = planToAny(start, goals, rest);
  result.time_s = secondsSince(t0);
  if (result.time_to_first_feasible_s >= 0) result.time_to_first_feasible_s += sampling_s;
  result.scores["goal_samples"] = static_cast<double>(goals.rows());
  return result;
}

Result OmplPlanner::planToAny(const Vector& start, const RowMatrix& goals,
                              const FunctionalOptions& options) const {
  const auto t0 = Clock::now();
  validateOptions(options);
  const int dof = robot_->dof();
  robot_->checkConfiguration(start, "start", true);
  if (goals.rows() < 1 || goals.cols() != dof)
    throw InvalidArgument("goals must have shape (k >= 1, " + std::to_string(dof) + "), got (" +
                          std::to_string(goals.rows()) + ", " + std::to_string(goals.cols()) + ")");
  for (Eigen::Index i = 0; i < goals.rows(); ++i)
    robot_->checkConfiguration(goals.row(i).transpose(), "goal " + std::to_string(i), true);

  Result result;
  result.status = PlanStatus::NoSolution;
  result.trajectory = Trajectory(0, dof);
  CollisionChecker checker(robot_, scene_);
  // The planner's checker (FunctionalOptions::collision_checker) and, for robots of other
  // shapes in mesh-free scenes, covering spheres as a pre-pass of the final verification.
  const CheckerChoice choice = parseCheckerChoice(options.collision_checker);
  const bool plan_with_spheres = useSphereChecker(choice, *robot_, *scene_);
  std::optional<SphereCollisionChecker> spheres;
  if (plan_with_spheres || (choice == CheckerChoice::Auto && SphereCollisionModel::supports(*scene_) &&
                            !robot_->collisionGeometry().empty()))
    spheres.emplace(robot_, scene_);
  const bool exact_spheres = spheres && spheres->kind() == SphereModelKind::Exact;
  // Continuous motion checks need the sphere checker.
  if (options.motion_check == "swept" && !plan_with_spheres)
    throw InvalidArgument(std::string("motion_check=\"swept\" needs the sphere checker (collision_checker ") +
                          "\"auto\" on a robot of spheres, or \"spheres\")");
  const bool swept = options.motion_check != "sampled" && plan_with_spheres;
  const double sweep_step = options.sweep_step > 0 ? options.sweep_step : kDefaultSweepStep;
  auto inCollision = [&](const Eigen::Ref<const Vector>& q) {
    return plan_with_spheres ? spheres->inCollision(q) : checker.inCollision(q);
  };
  // Which checkers ran is known before planning: every result reports it, early returns too.
  result.scores["sphere_checker"] = plan_with_spheres ? 1.0 : 0.0;
  result.scores["swept_motion_check"] = swept ? 1.0 : 0.0;
  result.scores["direct_motion"] = 0.0;
  auto finish = [&](PlanStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    result.time_s = secondsSince(t0);
    return result;
  };
  // Covering spheres may touch where the exact shapes do not: say so rather than blame the input.
  const std::string covering_note =
      plan_with_spheres && !exact_spheres ? " under the covering spheres (collision_checker='spheres')" : "";
  if (inCollision(start)) return finish(PlanStatus::StartInCollision, "start is in collision" + covering_note);
  // The cost of one check and of one distance query, for the verification estimate below: a
  // median of a few timings, as one timing on a loaded machine can be many times too slow.
  const double check_s = medianSeconds(5, [&] { inCollision(start); });
  const double distance_s = medianSeconds(3, [&] {
    if (exact_spheres) spheres->distance(start); else checker.distance(start);
  });

  std::vector<Vector> free_goals;
  for (Eigen::Index i = 0; i < goals.rows(); ++i) {
    Vector g = goals.row(i).transpose();
    if (!inCollision(g)) free_goals.push_back(g);
  }
  if (free_goals.empty())
    return finish(PlanStatus::GoalInCollision,
                  (goals.rows() == 1 ? "goal is in collision" : "every goal is in collision") + covering_note);
  checker.resetCounters();

  const double resolution =
      options.resolution > 0 ? options.resolution : jointResolution(options.workspace_resolution);
  const double verify_resolution =
      options.verify_resolution > 0 ? options.verify_resolution : 0.5 * resolution;
  if (!(verify_resolution >= kMinJointResolution))
    throw InvalidArgument("the motion-check step " + std::to_string(verify_resolution) +
                          " rad (from resolution / workspace_resolution) is below the minimum of " +
                          std::to_string(kMinJointResolution) + " rad");
  // After planning, the result is re-checked at verify_resolution and every waypoint is
  // measured; that must fit in the budget too. Estimated from one check and one distance
  // query: the waypoints plus the checks along a path 1.5 times the straight line. If that
  // alone exceeds the limit the call stops now; otherwise up to half the budget is reserved.
  double span = 0.0;
  for (const auto& g : free_goals) span = std::max(span, (g - start).lpNorm<Eigen::Infinity>());
  // A swept check: boxes shrink near obstacles; estimated as boxes of an eighth of sweep_step
  // at about three configurations' cost each.
  const double verify_checks =
      options.n_waypoints + (swept ? 24.0 * span / sweep_step : 1.5 * span / verify_resolution);
  const double verify_estimate =
      std::min(verify_checks * check_s + options.n_waypoints * distance_s, 0.5 * options.time_limit);
  if (verify_checks * check_s + options.n_waypoints * distance_s > options.time_limit)
    return finish(PlanStatus::TimeLimit,
                  "verifying the path (" + std::to_string(options.n_waypoints) +
                      " waypoints) takes about " +
                      std::to_string(verify_checks * check_s + options.n_waypoints * distance_s) +
                      " s, more than the time limit of " + std::to_string(options.time_limit) +
                      " s: use fewer waypoints, a coarser verify_resolution or more time");

  ompl::msg::setLogLevel(options.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_NONE);
  CheckStats stats;
  std::unique_lock<std::mutex> seed_lock(seedMutex());
  {
    // OMPL refuses seed 0 and complains (at LOG_ERROR) when reseeding after the first use;
    // reseeding is intended here, so keep that message out of the user's log.
    const auto level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(options.seed == std::numeric_limits<std::uint32_t>::max() ? 1u
                                                                                  : options.seed + 1u);
    ompl::msg::setLogLevel(level);
  }
  JointSpace space(*robot_, options.seed);
  auto si = std::make_shared<ob::SpaceInformation>(space.space());
  CheckerValidity validity(space, inCollision, stats);
  si->setStateValidityChecker(std::make_shared<functional::StateValidity>(si, validity));
  auto motion_validator =
      std::make_shared<functional::ResolutionMotionValidator>(si, validity, resolution);
  const double tolerance = SphereCollisionChecker::kSweepTolerance;
  if (swept) {
    SphereCollisionChecker& sc = *spheres;
    si->setMotionValidator(std::make_shared<functional::SweptMotionValidator>(
        si, validity, [&sc, sweep_step, tolerance](const Vector& q0, const Vector& q1, bool in_order,
                                                   std::int64_t& checks) {
          return sphereMotionAdvance(sc.model(), sc.data(), q0, q1, sweep_step, tolerance, in_order, checks);
        }));
  } else {
    si->setMotionValidator(motion_validator);
  }
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::State* state = si->allocState();
  space.toState(start, state);
  pdef->addStartState(state);
  if (free_goals.size() == 1) {
    space.toState(free_goals[0], state);
    pdef->setGoalState(state, options.goal_tolerance);
  } else {
    auto goal_states = std::make_shared<ob::GoalStates>(si);
    for (const auto& g : free_goals) {
      space.toState(g, state);
      goal_states->addState(state);
    }
    goal_states->setThreshold(options.goal_tolerance);
    pdef->setGoal(goal_states);
  }
  si->freeState(state);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  pdef->setOptimizationObjective(objective);
  double first_solution_s = -1.0;
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost) {
        if (first_solution_s < 0) first_solution_s = secondsSince(t0);
      });

  ob::PlannerPtr planner = makePlanner(options.planner, si, options, space, *robot_);
  planner->setProblemDefinition(pdef);
  try {
    planner->setup();
  } catch (const ompl::Exception& e) {
    throw PlanningError("OMPL could not set up planner '" + options.planner + "': " + e.what());
  }
  og::PathSimplifier simplifier(si, pdef->getGoal(), objective);
  seed_lock.unlock();

  // Planning and simplification stop 5 % early: OMPL's termination checks and the final
  // conversions take a few milliseconds.
  const double budget = 0.95 * options.time_limit - verify_estimate;
  // Anytime planners (RRT*, the PRMs) plan until their deadline; a fifth of the budget stays
  // for shortcutting, which validates at the fine re-check step, so their edges get re-checked.
  const bool anytime = options.planner != "rrt_connect" && options.planner != "rrt" &&
                       options.planner != "kpiece" && options.planner != "bkpiece";
  const double planning_budget = options.simplify && anytime ? kAnytimePlanningShare * budget : budget;
  const bool direct = options.direct_first && addDirectMotion(si, space, *pdef, start, free_goals);
  ob::PlannerStatus status(ob::PlannerStatus::EXACT_SOLUTION);
  if (!direct) {
    try {
      status = planner->solve(
          ob::timedPlannerTerminationCondition(std::max(0.0, planning_budget - secondsSince(t0))));
    } catch (const ompl::Exception& e) {
      throw PlanningError("OMPL planner '" + options.planner + "' failed: " + e.what());
    }
  }
  const bool solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (!solved) {
    result.collision_checks = stats.checks;
    result.us_per_check = stats.checks > 0 ? 1e6 * stats.seconds / stats.checks : 0.0;
    return finish(PlanStatus::NoSolution,
                  std::string("no exact solution within ") + std::to_string(options.time_limit) +
                      " s (OMPL status: " + status.asString() + ")");
  }
  if (first_solution_s < 0) first_solution_s = secondsSince(t0);

  auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  Trajectory raw = pathToRows(path, space, start);
  result.scores["raw_path_length"] = pathLength(raw);
  result.scores["raw_vertices"] = static_cast<double>(raw.rows());
  // Shortcuts graze obstacles; validating them at the re-verification step keeps the
  // penetration allowed between coarse checks out of the returned path.
  motion_validator->setResolution(verify_resolution);
  if (options.simplify) {
    const double remaining = budget - secondsSince(t0);
    if (remaining > 0)
      simplifier.simplify(path, ob::timedPlannerTerminationCondition(remaining), false);
  }
  Trajectory vertices = pathToRows(path, space, start);

  // Uniform resampling may cut a corner of the validated polyline; re-verify at a fine
  // resolution and fall back to a resampling that keeps every vertex. A path with more
  // vertices than waypoints (e.g. RRT* had no time left to simplify) first loses the vertices
  // that shortcutting can remove (outside the budget: needed to represent it in N rows).
  // The exact checker once per candidate trajectory (see the class docs): spheres when they
  // are the robot's model; else FCL, skipped when covering spheres already find the path free.
  auto verify = [&](const Trajectory& t) {
    if (swept) {
      PathCheckReport r = spheres->checkPathSwept(t, sweep_step, tolerance, SweepMethod::Advance);
      if (exact_spheres || r.collision_free) return r;
    } else if (spheres) {
      PathCheckReport r = spheres->checkPath(t, verify_resolution);
      if (exact_spheres || r.collision_free) return r;
    }
    return checker.checkPath(t, verify_resolution);
  };
  result.trajectory = resampleUniform(vertices, options.n_waypoints);
  PathCheckReport report = verify(result.trajectory);
  std::string how = "solved";
  if (!report.collision_free) {
    while (vertices.rows() > options.n_waypoints && simplifier.reduceVertices(path))
      vertices = pathToRows(path, space, start);
    if (vertices.rows() > options.n_waypoints) {
      simplifier.collapseCloseVertices(path);
      vertices = pathToRows(path, space, start);
    }
    if (vertices.rows() <= options.n_waypoints) {
      result.trajectory = functional::resampleKeepingVertices(vertices, options.n_waypoints);
      report = verify(result.trajectory);
      how = "solved (waypoints keep the path's vertices: uniform resampling cut a corner)";
    }
  }
  result.scores["simplified_path_length"] = pathLength(vertices);
  if (stats.invalid_samples > 0) result.scores["non_finite_samples"] = static_cast<double>(stats.invalid_samples);
  result.collision_checks = stats.checks;
  result.us_per_check = stats.checks > 0 ? 1e6 * stats.seconds / stats.checks : 0.0;
  result.collision_free = report.collision_free;
  result.min_clearance = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < result.trajectory.rows(); ++i) {
    const auto q = result.trajectory.row(i).transpose();
    result.min_clearance = std::min(
        result.min_clearance, exact_spheres ? spheres->distance(q).distance : checker.distance(q).distance);
  }
  result.scores["direct_motion"] = direct ? 1.0 : 0.0;
  result.time_to_first_feasible_s = first_solution_s;
  result.path_length = pathLength(result.trajectory);
  result.iterations = static_cast<int>(path.getStateCount());
  // The status decision shared with CHOMP (status_decision.hpp): an exact solution is Solved,
  // and success only if the returned (resampled) path is verified collision-free.
  RunOutcome outcome;
  outcome.kind = PlannerKind::Sampling;
  outcome.finished = true;
  outcome.collision_free = report.collision_free;
  outcome.reason = report.collision_free
                       ? how
                       : "solved, but the resampled path collides when re-checked " +
                             (swept ? std::string("continuously") : "at " + std::to_string(verify_resolution) + " rad") +
                             " (segment " + std::to_string(report.first_colliding_segment) + ")";
  applyStatus(outcome, result);
  result.time_s = secondsSince(t0);
  return result;
}

Result planFunctional(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                      const FunctionalOptions& options) {
  return OmplPlanner(std::move(robot), std::move(scene)).plan(start, goal, options);
}

Result planFunctional(RobotModelPtr robot, ScenePtr scene, const Vector& start,
                      const RowMatrix& goals, const FunctionalOptions& options) {
  return OmplPlanner(std::move(robot), std::move(scene)).planToAny(start, goals, options);
}

}  // namespace legible
