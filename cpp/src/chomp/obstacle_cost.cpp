#include "legible/chomp/obstacle_cost.hpp"

#include <chrono>
#include <limits>
#include <utility>

namespace legible {
namespace {

using Clock = std::chrono::steady_clock;

/// How far (m) a sphere's SDF lower bound must clear the band before its exact query is
/// skipped: far above the rounding of the trilinear interpolation (~1e-16 m).
constexpr double kBoundMargin = 1e-9;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// Norm of v and its unit direction; zero-length segments contribute no direction.
double normAndDirection(const Eigen::Vector3d& v, Eigen::Vector3d& unit) {
  const double n = v.norm();
  if (n > 0.0) unit = v / n; else unit.setZero();
  return n;
}

}  // namespace

ObstacleCost::ObstacleCost(RobotModelPtr robot, std::shared_ptr<const DistanceField> sdf,
                           double epsilon, double goal_dwell)
    : robot_(std::move(robot)), sdf_(std::move(sdf)), epsilon_(epsilon), goal_dwell_(goal_dwell) {
  if (!robot_) throw InvalidArgument("robot must not be null");
  if (!sdf_) throw InvalidArgument("sdf must not be null");
  if (!(epsilon > 0.0) || !std::isfinite(epsilon))
    throw InvalidArgument("epsilon must be positive and finite (metres), got " + std::to_string(epsilon));
  if (!(goal_dwell >= 0.0) || !std::isfinite(goal_dwell))
    throw InvalidArgument("goal_dwell must be >= 0 and finite (metres), got " + std::to_string(goal_dwell));
  spheres_ = robot_->bodySpheres();
  if (spheres_.empty()) throw InvalidArgument("robot '" + robot_->name() + "' has no body spheres");
  for (const BodySphere& b : spheres_)
    if (b.link < 0 || b.link >= robot_->numLinks())
      throw ModelError("robot '" + robot_->name() + "' has a body sphere on a link index out of range");
}

std::unique_ptr<CostWorkspace> ObstacleCost::makeWorkspace() const {
  auto w = std::make_unique<Workspace>();
  w->link_force.assign(robot_->numLinks(), Eigen::Vector3d::Zero());
  w->link_moment.assign(robot_->numLinks(), Eigen::Vector3d::Zero());
  return w;
}

const ObstacleCost::Workspace& ObstacleCost::workspace(const CostWorkspace& workspace) {
  const auto* w = dynamic_cast<const Workspace*>(&workspace);
  if (!w) throw InvalidArgument("the workspace passed to ObstacleCost was not made by it");
  return *w;
}

double ObstacleCost::workspaceCost(double d, double* slope) const {
  if (d < 0.0) {
    *slope = -1.0;
    return -d + 0.5 * epsilon_;
  }
  if (d <= epsilon_) {
    *slope = (d - epsilon_) / epsilon_;
    return 0.5 * (d - epsilon_) * (d - epsilon_) / epsilon_;
  }
  *slope = 0.0;
  return 0.0;
}

double ObstacleCost::evaluate(const Trajectory& xi, bool with_gradient, Workspace& w) const {
  const int n = static_cast<int>(xi.rows());
  const int s = static_cast<int>(spheres_.size());
  if (xi.cols() != robot_->dof())
    throw InvalidArgument("trajectory must have " + std::to_string(robot_->dof()) +
                          " columns (robot dof), got " + std::to_string(xi.cols()));
  if (n < 2) throw InvalidArgument("trajectory must have at least 2 rows, got " + std::to_string(n));
  requireFinite(xi, "trajectory");
  if (static_cast<int>(w.kinematics.size()) != n) w.kinematics.assign(n, KinematicsData(*robot_));
  const std::size_t total = static_cast<std::size_t>(n) * s;
  if (w.centers.size() != total) {
    w.centers.resize(total);
    w.cost_grad.resize(total);
    w.force.resize(total);
    w.cost.resize(total);
  }
  w.waypoint_clearance.assign(n, std::numeric_limits<double>::infinity());
  w.active.clear();
  w.touched.assign(n, 0);
  Clock::time_point t0 = profiling_ ? Clock::now() : Clock::time_point{};
  for (int i = 0; i < n; ++i) {
    forwardKinematics(*robot_, w.kinematics[i], xi.row(i).transpose());
    for (int u = 0; u < s; ++u)
      w.centers[i * s + u] = w.kinematics[i].link_poses[spheres_[u].link] * spheres_[u].center;
  }
  Clock::time_point t1 = profiling_ ? Clock::now() : Clock::time_point{};
  double min_clearance = std::numeric_limits<double>::infinity();
  // Nested loops rather than k / s and k % s: integer division per sphere was a visible cost.
  for (int i = 0; i < n; ++i) {
    double at_waypoint = std::numeric_limits<double>::infinity();
    for (int u = 0; u < s; ++u) {
      const std::size_t k = static_cast<std::size_t>(i) * s + u;
      // A sphere whose lower bound already clears the band has cost and slope exactly 0: its
      // exact query is skipped, and the bound stands in for its clearance (header).
      const double bound = sdf_->lowerBound(w.centers[k]) - spheres_[u].radius;
      if (!w.exact_clearance && bound > epsilon_ + kBoundMargin) {
        at_waypoint = std::min(at_waypoint, bound);
        continue;
      }
      const double d = sdf_->valueAndGradient(w.centers[k], w.cost_grad[k]) - spheres_[u].radius;
      at_waypoint = std::min(at_waypoint, d);
      double slope = 0.0;
      w.cost[k] = workspaceCost(d, &slope);
      w.cost_grad[k] *= slope;
      // Only active spheres (cost or slope nonzero) reach the sums below, in the order of k.
      if (w.cost[k] > 0.0 || w.cost_grad[k].squaredNorm() > 0.0) {
        w.active.push_back(k);
        for (int r = std::max(i - 1, 0); r <= std::min(i + 1, n - 1); ++r) w.touched[r] = 1;
      }
    }
    w.waypoint_clearance[i] = at_waypoint;
    min_clearance = std::min(min_clearance, at_waypoint);
  }
  Clock::time_point t2 = profiling_ ? Clock::now() : Clock::time_point{};
  w.last_min_clearance = min_clearance;

  double total_cost = 0.0;
  w.last_goal_dwell_cost = 0.0;
  // Forces are written, and later read, only on the waypoints next to an active sphere.
  if (with_gradient)
    for (int i = 0; i < n; ++i)
      if (w.touched[i])
        for (int u = 0; u < s; ++u) w.force[static_cast<std::size_t>(i) * s + u].setZero();
  Eigen::Vector3d unit;
  for (const std::size_t k : w.active) {
    const int i = static_cast<int>(k / s), u = static_cast<int>(k % s);
    const int lo = std::max(i - 1, 0), hi = std::min(i + 1, n - 1);
    const double c = w.cost[k];
    const double len = 0.5 * normAndDirection(w.centers[hi * s + u] - w.centers[lo * s + u], unit) +
                       (i == n - 1 ? goal_dwell_ : 0.0);
    total_cost += c * len;
    if (i == n - 1) w.last_goal_dwell_cost += c * goal_dwell_;
    if (!with_gradient) continue;
    w.force[k] += len * w.cost_grad[k];
    w.force[hi * s + u] += 0.5 * c * unit;
    w.force[lo * s + u] -= 0.5 * c * unit;
  }
  if (profiling_) {
    w.timings.kinematics_s += seconds(t0, t1);
    w.timings.distance_s += seconds(t1, t2);
  }
  return total_cost;
}

double ObstacleCost::value(const Trajectory& trajectory, CostWorkspace& workspace) const {
  return evaluate(trajectory, false, workspaceAs<Workspace>(workspace, "ObstacleCost"));
}

double ObstacleCost::valueAndGradient(const Trajectory& xi, Trajectory& gradient, CostWorkspace& workspace) const {
  Workspace& w = workspaceAs<Workspace>(workspace, "ObstacleCost");
  const double u_obs = evaluate(xi, true, w);
  Clock::time_point t0 = profiling_ ? Clock::now() : Clock::time_point{};
  const int n = static_cast<int>(xi.rows());
  const int s = static_cast<int>(spheres_.size());
  gradient.resize(n, xi.cols());
  gradient.setZero();
  const std::vector<LinkInfo>& links = robot_->links();
  const int n_links = static_cast<int>(links.size());
  for (int i = 0; i < n; ++i) {
    // J^T f summed over the spheres, without forming J: per link the force F and its moment M
    // about the world origin, summed over each subtree (parents precede children); a revolute
    // joint with world axis w at o then gets w . (M - o x F), a prismatic one w . F.
    if (!w.touched[i]) continue;  // no force on this waypoint
    bool any = false;
    for (int a = 0; a < n_links; ++a) {
      w.link_force[a].setZero();
      w.link_moment[a].setZero();
    }
    for (int u = 0; u < s; ++u) {
      const std::size_t k = static_cast<std::size_t>(i) * s + u;
      const Eigen::Vector3d& f = w.force[k];
      if (f.squaredNorm() == 0.0) continue;
      any = true;
      w.link_force[spheres_[u].link] += f;
      w.link_moment[spheres_[u].link] += w.centers[k].cross(f);
    }
    if (!any) continue;
    const std::vector<Pose>& poses = w.kinematics[i].link_poses;
    for (int a = n_links - 1; a >= 1; --a) {
      const LinkInfo& l = links[a];
      if (l.joint >= 0) {
        const Eigen::Vector3d axis = poses[a].linear() * l.axis;
        gradient(i, l.joint) += l.joint_type == JointType::Prismatic
                                    ? axis.dot(w.link_force[a])
                                    : axis.dot(w.link_moment[a] - poses[a].translation().cross(w.link_force[a]));
      }
      if (l.parent >= 0) {
        w.link_force[l.parent] += w.link_force[a];
        w.link_moment[l.parent] += w.link_moment[a];
      }
    }
  }
  if (profiling_) {
    w.timings.kinematics_s += seconds(t0, Clock::now());
    ++w.timings.calls;
  }
  return u_obs;
}

}  // namespace legible
