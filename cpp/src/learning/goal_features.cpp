#include "legible/learning/goal_features.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "legible/chomp/chomp_solver.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/world/distance_field.hpp"
#include "legible/core/errors.hpp"

namespace legible::learning {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Padding of the SDF around the scene (m): wide enough that elbows above a table stay inside
// the grid, where D is exact; beyond it D is the grid's outward extension (an upper bound).
constexpr double kFieldPadding = 0.3;

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

void validate(const GoalFeatureOptions& o) {
  require(o.n_waypoints >= 2, "n_waypoints must be >= 2");
  require(o.target_waypoints >= 1 && o.target_waypoints <= o.n_waypoints,
          "target_waypoints must be in [1, n_waypoints]");
  require(o.epsilon > 0.0 && std::isfinite(o.epsilon), "epsilon must be positive (metres)");
  require(o.sdf_resolution > 0.0 && std::isfinite(o.sdf_resolution),
          "sdf_resolution must be positive (metres)");
  require(o.radius_steps >= 0, "radius_steps must be >= 0");
  require(o.radius_step >= 0.0 && std::isfinite(o.radius_step), "radius_step must be >= 0");
  require(o.free_axis >= -1 && o.free_axis <= 5, "free_axis must be -1 or a region axis 0..5");
}

/// Eq. 4.1: the workspace cost of a sphere with clearance d.
double workspaceCost(double d, double eps) {
  if (d < 0.0) return -d + 0.5 * eps;
  if (d <= eps) return 0.5 * (d - eps) * (d - eps) / eps;
  return 0.0;
}

/// Sum of Eq. 4.1 over the body spheres at the configuration of the last forwardKinematics.
double bodyCost(const RobotModel& robot, const KinematicsData& data, const DistanceField& sdf,
                double eps) {
  double sum = 0.0;
  for (const BodySphere& s : robot.bodySpheres()) {
    const Eigen::Vector3d x = data.link_poses[s.link] * s.center;
    sum += workspaceCost(sdf.value(x) - s.radius, eps);
  }
  return sum;
}

int elbowLink(const RobotModel& robot, const std::string& name) {
  if (!name.empty()) return robot.linkIndex(name);
  const int joint = robot.dof() / 2;
  for (int l = 0; l < robot.numLinks(); ++l)
    if (robot.links()[l].joint == joint) return l;
  throw ModelError("no link is moved by joint " + std::to_string(joint) + "; pass elbow_link");
}

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

/// Number of consecutive neighbours of `goal` (steps of `step` along `axis`, direction `side`)
/// with a collision-free IK solution in `region`, at most `steps`.
int freeNeighbours(const RobotModelPtr& robot, const GoalRegion& region, int axis, double step,
                   int steps, int side, const Vector& goal, const std::string& tip_link,
                   CollisionChecker& checker) {
  GoalRegionConstraint at_goal(robot, region, tip_link);
  const double d0 = region.displacement(at_goal.tipPose(goal))[axis];
  const bool circular = region.freeRotation(axis);
  Vector seed = goal;
  for (int k = 1; k <= steps; ++k) {
    double v = d0 + side * k * step;
    if (circular) {
      v = wrapAngle(v);
    } else if (v < region.bounds(axis, 0) || v > region.bounds(axis, 1)) {
      return k - 1;  // the neighbour lies outside the region
    }
    GoalRegion pinned = region;
    pinned.bounds(axis, 0) = pinned.bounds(axis, 1) = v;
    GoalRegionConstraint c(robot, pinned, tip_link);
    const std::optional<Vector> q = solveGoalRegionIk(c, seed);
    if (!q || checker.inCollision(*q)) return k - 1;
    seed = *q;
  }
  return steps;
}

}  // namespace

int goalRegionFreeAxis(const GoalRegion& region, int free_axis) {
  require(free_axis >= -1 && free_axis <= 5, "free_axis must be -1 or a region axis 0..5");
  if (free_axis >= 0) {
    require(region.bounds(free_axis, 1) > region.bounds(free_axis, 0),
            "free_axis " + std::to_string(free_axis) + " does not move in the region (zero span)");
    return free_axis;
  }
  for (int a : {5, 4, 3})
    if (region.freeRotation(a)) return a;
  int best = -1;
  double span = 0.0;
  for (int a = 0; a < 6; ++a) {
    const double s = region.bounds(a, 1) - region.bounds(a, 0);
    if (std::isfinite(s) && s > span) best = a, span = s;
  }
  require(best >= 0, "the goal region has no bounded axis with a positive span to spread goals along");
  return best;
}

RowMatrix goalFeatures(const RobotModelPtr& robot, const ScenePtr& scene, const Vector& start,
                       const RowMatrix& goals, const GoalRegion& region, const std::string& target,
                       const GoalFeatureOptions& options) {
  require(robot != nullptr, "robot must not be null");
  require(scene != nullptr, "scene must not be null");
  validate(options);
  robot->checkConfiguration(start, "start", false);
  require(goals.rows() >= 1, "goals must not be empty (one goal configuration per row)");
  require(goals.cols() == robot->dof(),
          "goals must have " + std::to_string(robot->dof()) + " columns, got " + std::to_string(goals.cols()));
  require(goals.allFinite(), "goals must be finite (they contain NaN or inf)");
  region.validate();
  require(!region.empty(), "the goal region is empty");
  const int axis = goalRegionFreeAxis(region, options.free_axis);
  const double span = region.freeRotation(axis) ? 2 * kPi : region.bounds(axis, 1) - region.bounds(axis, 0);
  const double step = options.radius_step > 0.0
                          ? options.radius_step
                          : (options.radius_steps > 0 ? span / (2.0 * options.radius_steps) : 0.0);
  const int elbow = elbowLink(*robot, options.elbow_link);

  auto target_scene = std::make_shared<Scene>();
  const SceneObject& object = scene->object(target);
  target_scene->add(object.shape, object.pose, object.name);
  CollisionCheckerOptions target_only;
  target_only.self_collision = false;
  CollisionChecker target_checker(robot, target_scene, target_only);
  CollisionChecker checker(robot, scene);
  const auto sdf = makeSceneDistanceField(*scene, std::max(2.0 * options.epsilon, kFieldPadding),
                                          options.sdf_resolution);
  KinematicsData data(*robot);

  const int n = options.n_waypoints, m = options.target_waypoints;
  RowMatrix out(goals.rows(), static_cast<int>(kNumGoalFeatures));
  for (Eigen::Index g = 0; g < goals.rows(); ++g) {
    const Vector goal = goals.row(g).transpose();
    out(g, kStartGoalDistance) = (goal - start).norm();

    forwardKinematics(*robot, data, goal);
    out(g, kGoalObstacleCost) = bodyCost(*robot, data, *sdf, options.epsilon);
    out(g, kElbowRoom) = std::max(0.0, sdf->value(data.link_poses[elbow].translation()));

    double line = 0.0;
    int hits = 0;
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / (n - 1);
      const Vector q = (1.0 - t) * start + t * goal;
      forwardKinematics(*robot, data, q);
      const double w = (i == 0 || i == n - 1) ? 0.5 : 1.0;
      line += w * bodyCost(*robot, data, *sdf, options.epsilon);
      if (i >= n - m && target_checker.inCollision(q)) ++hits;
    }
    out(g, kLineObstacleCost) = line / (n - 1);
    out(g, kTargetCollision) = static_cast<double>(hits) / m;

    int radius = 0;
    if (options.radius_steps > 0) {
      const int left = freeNeighbours(robot, region, axis, step, options.radius_steps, -1, goal,
                                      options.tip_link, checker);
      const int right = left == 0 ? 0
                                  : freeNeighbours(robot, region, axis, step, options.radius_steps,
                                                   +1, goal, options.tip_link, checker);
      radius = std::min(left, right);
    }
    out(g, kGoalRadius) = radius;
  }
  return out;
}

}  // namespace legible::learning
