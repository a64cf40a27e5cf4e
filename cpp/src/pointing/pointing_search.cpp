#include "legible/pointing/pointing_search.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <algorithm>
#include <random>
#include <vector>

#include "legible/world/collision_checker.hpp"
#include "legible/robot/inverse_kinematics.hpp"

namespace legible {

std::string toString(PointingStatus status) {
  switch (status) {
    case PointingStatus::Converged: return "converged";
    case PointingStatus::EvaluationLimit: return "evaluation_limit";
    case PointingStatus::NoFeasibleStart: return "no_feasible_start";
    case PointingStatus::GoalNotHit: return "goal_not_hit";
  }
  return "unknown";
}

PointingObjective pointingObjectiveFromName(const std::string& name, const std::string& arg) {
  if (name == "predictable") return PointingObjective::Predictable;
  if (name == "legible") return PointingObjective::Legible;
  throw InvalidArgument(arg + " must be 'predictable' or 'legible', got '" + name + "'");
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Point {
  Vector q;
  double f = kInf;    // objective (minimised)
  double aim = kInf;  // 1 - cos(angle between pointer axis and direction to the goal centre)
  double ray_goal = 0.0;  // R_G at q (set by model evaluations)
};

// Lexicographic order: objective, then aim among ties (equal up to rounding).
bool better(const Point& a, const Point& b) {
  if (a.f == kInf) return false;
  if (b.f == kInf) return true;
  const double tol = 1e-12 * (1.0 + std::abs(b.f));
  if (a.f < b.f - tol) return true;
  if (a.f > b.f + tol) return false;
  return a.aim < b.aim - 1e-15;
}

// Compass search from x (already evaluated). `eval` fills f and aim of a point; `feasible` is
// asked only about points that would be accepted. Returns false when the budget ran out.
template <class Eval, class Feasible>
bool compassSearch(Point& x, const Vector& lo, const Vector& hi, double step, double min_step, int& budget,
                   Eval&& eval, Feasible&& feasible) {
  const int n = static_cast<int>(x.q.size());
  int last = 0;
  while (step >= min_step) {
    bool moved = false;
    for (int k = 0; k < 2 * n && !moved; ++k) {
      const int d = (last + k) % (2 * n);
      const int j = d / 2;
      const double h = (d % 2 == 0 ? 1.0 : -1.0) * step * (hi(j) - lo(j));
      Point y;
      y.q = x.q;
      y.q(j) = std::min(hi(j), std::max(lo(j), x.q(j) + h));
      if (y.q(j) == x.q(j)) continue;
      if (budget <= 0) return false;
      --budget;
      eval(y);
      if (better(y, x) && feasible(y.q)) {
        x = std::move(y);
        last = d;
        moved = true;
      }
    }
    if (!moved) step *= 0.5;
  }
  return true;
}

}  // namespace

PointingResult optimizePointing(const PointingModel& model, int goal, PointingObjective objective,
                                const PointingSearchOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  model.checkGoal(goal);
  if (o.samples < 0 || o.samples > 100000)
    throw InvalidArgument("samples must be in [0, 100000], got " + std::to_string(o.samples));
  if (o.approach_samples < 0 || o.approach_samples > 100000)
    throw InvalidArgument("approach_samples must be in [0, 100000], got " + std::to_string(o.approach_samples));
  if (o.restarts < 0) throw InvalidArgument("restarts must be >= 0, got " + std::to_string(o.restarts));
  if (o.max_evaluations < 1)
    throw InvalidArgument("max_evaluations must be >= 1, got " + std::to_string(o.max_evaluations));
  if (o.max_aim_evaluations < 0)
    throw InvalidArgument("max_aim_evaluations must be >= 0, got " + std::to_string(o.max_aim_evaluations));
  if (!(o.initial_step > 0.0 && o.initial_step <= 1.0))
    throw InvalidArgument("initial_step must be in (0, 1], got " + std::to_string(o.initial_step));
  if (!(o.min_step > 0.0 && o.min_step <= o.initial_step))
    throw InvalidArgument("min_step must be in (0, initial_step], got " + std::to_string(o.min_step));

  const RobotModel& robot = model.robot();
  for (std::size_t k = 0; k < o.initial.size(); ++k)
    robot.checkConfiguration(o.initial[k], "initial[" + std::to_string(k) + "]", false);
  KinematicsData data(robot);
  CollisionChecker checker(model.robotPtr(), model.scenePtr());
  const Eigen::Vector3d target = model.rayScene().center(model.candidateObject(goal));
  const Vector& lo = model.lower();
  const Vector& hi = model.upper();
  PointingResult res;

  auto aimOf = [&](const PointerFrame& p) {
    const Eigen::Vector3d d = target - p.origin;
    const double len = d.norm();
    return len > 1e-12 ? 1.0 - p.axis().dot(d) / len : 0.0;
  };
  auto evalAim = [&](Point& y) {
    y.aim = aimOf(model.pointer(data, y.q, goal));
    y.f = y.aim;
  };
  auto evalModel = [&](Point& y) {
    ++res.evaluations;
    const PointerFrame p = model.pointer(data, y.q, goal);
    const PointingEvaluation e = model.combine(model.rayValues(p), model.proximity(y.q));
    y.f = objective == PointingObjective::Predictable ? e.cost(goal) : -e.log_probability(goal);
    y.aim = aimOf(p);
    y.ray_goal = e.ray_value(goal);
  };
  auto feasible = [&](const Vector& q) {
    if (model.options().standoff > 0.0 && model.standoffMargin(model.pointer(data, q, goal)) < 0.0) return false;
    ++res.collision_checks;
    return !checker.inCollision(q);
  };
  auto always = [](const Vector&) { return true; };

  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Screen: S, the uniform samples and the approach samples, each aimed at the goal (forward
  // kinematics only), collision-checked and scored by the model once.
  std::vector<Point> screened;
  bool s_feasible = false;
  // Approach samples put the robot's first tip at a random point around the goal, between
  // touching distance and the distance of the pointer at S (position-only IK, seeded).
  const double rho = model.rayScene().boundingRadius(model.candidateObject(goal));
  const double d_start = (model.pointer(data, model.start(), goal).origin - target).norm();
  std::normal_distribution<double> normal;
  const int n_samples = 1 + o.samples + o.approach_samples;
  std::vector<Point> given;
  for (const Vector& q0 : o.initial) {
    Point x;
    x.q = q0.cwiseMax(lo).cwiseMin(hi);
    ++res.starts;
    if (!feasible(x.q)) continue;
    ++res.feasible_starts;
    evalModel(x);
    given.push_back(std::move(x));
  }
  for (int s = 0; s < n_samples; ++s) {
    Point x;
    if (s == 0) {
      x.q = model.start();
    } else if (s <= o.samples) {
      x.q.resize(robot.dof());
      for (int j = 0; j < robot.dof(); ++j) x.q(j) = lo(j) + unit(rng) * (hi(j) - lo(j));
    } else {
      Eigen::Vector3d u(normal(rng), normal(rng), normal(rng));
      u /= std::max(u.norm(), 1e-12);
      const double d = 1.2 * rho + unit(rng) * std::max(d_start - 1.2 * rho, rho);
      IkOptions ik;
      ik.position_only = true;
      ik.max_restarts = 0;
      ik.max_iterations = 60;
      ik.seed = rng();
      ik.position_tolerance = 0.1 * rho;
      x.q = solveIk(robot, Pose(Eigen::Translation3d(target + d * u)), ik).q;
    }
    ++res.starts;
    int aim_budget = o.max_aim_evaluations;
    evalAim(x);
    compassSearch(x, lo, hi, o.initial_step, o.min_step, aim_budget, evalAim, always);
    if (!feasible(x.q)) continue;
    ++res.feasible_starts;
    if (s == 0) s_feasible = true;
    evalModel(x);
    screened.push_back(std::move(x));
  }
  // Refine: the aimed S (when it was feasible), the best `restarts` other samples by the
  // objective and the best `restarts` by R_G. The second ranking matters for predictable
  // pointing: the proximity term ranks samples near S first, while the deeper minima of C_G
  // lie near the goal where R_G is large.
  std::vector<Point> refine = given;
  auto others = screened.begin();
  if (s_feasible) refine.push_back(*others++);
  std::vector<Point> by_objective(others, screened.end());
  std::vector<int> order(by_objective.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return better(by_objective[a], by_objective[b]); });
  std::vector<int> by_ray = order;
  std::stable_sort(by_ray.begin(), by_ray.end(),
                   [&](int a, int b) { return by_objective[a].ray_goal > by_objective[b].ray_goal; });
  std::vector<bool> taken(order.size(), false);
  const int k_max = std::min(o.restarts, static_cast<int>(order.size()));
  for (const std::vector<int>* ranking : {&order, &by_ray})
    for (int k = 0; k < k_max; ++k)
      if (!taken[(*ranking)[k]]) {
        taken[(*ranking)[k]] = true;
        refine.push_back(by_objective[(*ranking)[k]]);
      }
  Point best;
  bool budget_hit = false;
  int budget_left = o.max_evaluations;
  for (std::size_t s = 0; s < refine.size(); ++s) {
    Point x = refine[s];
    // The budget left is shared evenly among the refinements still to come.
    int share = budget_left / static_cast<int>(refine.size() - s);
    const int share0 = share;
    if (!compassSearch(x, lo, hi, o.initial_step, o.min_step, share, evalModel, feasible)) budget_hit = true;
    budget_left -= share0 - share;
    if (better(x, best)) best = x;
  }

  if (best.f == kInf) {
    res.q = model.start();
    res.evaluation = model.evaluate(data, res.q, goal);
    res.status = PointingStatus::NoFeasibleStart;
    res.message = "none of the " + std::to_string(res.starts) +
                  " starts aimed at the goal was feasible (collision-free, standoff kept); nothing was optimised";
  } else {
    res.q = best.q;
    res.evaluation = model.evaluate(data, res.q, goal);
    if (!(res.evaluation.ray_value(goal) > 0.0)) {
      res.status = PointingStatus::GoalNotHit;
      res.message = "the best collision-free configuration found has R_G = 0: no ray reaches the goal first";
    } else {
      res.status = budget_hit ? PointingStatus::EvaluationLimit : PointingStatus::Converged;
      res.success = true;
      res.message = budget_hit ? "evaluation budget spent; best point so far returned"
                               : "every start's step fell below min_step";
    }
  }
  res.objective = objective == PointingObjective::Predictable ? res.evaluation.cost(goal)
                                                               : std::exp(res.evaluation.log_probability(goal));
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace legible
