// ObstacleCost: CHOMP's obstacle functional (Eqs. 4.1-4.2) over every body sphere of a robot.
//
// Workspace cost (Eq. 4.1) of a sphere of radius r centred at x, with D the scene's signed
// distance field and d = D(x) - r its clearance:
//   c = -d + eps/2 (d < 0),  (d - eps)^2 / (2 eps) (0 <= d <= eps),  0 (d > eps).
// Discrete arc-length integral (Eq. 4.2): with x_i the sphere centre at waypoint i,
//   U_obs = sum_spheres sum_i c(x_i) s_i,   s_i = |x_{i+1} - x_{i-1}| / 2
// (one-sided at the two ends), i.e. c times the workspace arc length each waypoint stands for,
// which makes U_obs invariant to re-timing as in the thesis. With a free goal (Goal Set CHOMP,
// pose goals) the robot comes to rest at the last waypoint, but s_{N-1} = |x_{N-1} - x_{N-2}| / 2
// weighs that configuration least of all, and not at all once the last segment shrinks: the
// end slid into collision along its goal set on 28 of 128 hard-suite problems. A dwell length
// l (m) adds c(x_{N-1}) l per sphere, counting the rest at the goal like l metres of motion
// there; with a fixed goal it is a constant and stays 0. The gradient is the exact
// derivative of this sum: per waypoint J^T (s_i grad c + sum of c_k ds_k/dx_i). The second part
// is the discrete form of Eq. 4.3's velocity-orthogonal projection and curvature term (its
// tangential parts cancel between neighbours), so it converges to Eq. 4.3 as N grows while
// matching finite differences of U_obs exactly at any N.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "legible/core/cost.hpp"
#include "legible/world/distance_field.hpp"
#include "legible/robot/robot_model.hpp"

namespace legible {

/// Wall time spent inside ObstacleCost since the last reset (filled only when profiling).
struct ObstacleCostTimings {
  double kinematics_s = 0.0;  ///< forward kinematics and sphere Jacobians
  double distance_s = 0.0;    ///< signed distance field queries
  std::int64_t calls = 0;     ///< valueAndGradient calls
};

class ObstacleCost : public Cost {
 public:
  /// `epsilon` (m, > 0) is the clearance band of Eq. 4.1. `sdf` must not be null.
  /// `goal_dwell` (m, >= 0): the dwell length l of the last waypoint (file comment).
  ObstacleCost(RobotModelPtr robot, std::shared_ptr<const DistanceField> sdf, double epsilon,
               double goal_dwell = 0.0);

  /// What one evaluation writes: kinematics, per (waypoint, sphere) centre, cost, cost
  /// gradient and force, per link the force and moment about the world origin accumulated
  /// over its subtree, and the clearances and timings the solver and benchmarks read.
  struct Workspace : CostWorkspace {
    std::vector<KinematicsData> kinematics;
    std::vector<Eigen::Vector3d> centers, cost_grad, force;
    std::vector<double> cost;
    std::vector<Eigen::Vector3d> link_force, link_moment;
    /// Indices k = i * spheres + u of the spheres with a nonzero cost or slope, ascending, and
    /// per waypoint whether it or a neighbour holds one (only those carry forces).
    std::vector<std::size_t> active;
    std::vector<char> touched;
    /// Smallest sphere clearance d = D(x) - r per waypoint of the last evaluation (m): exact
    /// where it is <= epsilon; above the band it may be a lower bound (still > epsilon), since
    /// spheres whose DistanceField::lowerBound clears the band are not looked up exactly (their
    /// cost and gradient are exactly 0 either way). Exact everywhere with exact_clearance.
    std::vector<double> waypoint_clearance;
    /// Smallest sphere clearance over the trajectory of the last evaluation (m), in the same
    /// sense (so its sign, and whether it is <= epsilon, are always exact).
    double last_min_clearance = 0.0;
    /// The goal-dwell part of the last evaluation's U_obs, c(x_{N-1}) l summed over spheres.
    double last_goal_dwell_cost = 0.0;
    /// Look every sphere up exactly, so the clearances above are exact at any distance.
    bool exact_clearance = false;
    ObstacleCostTimings timings;  ///< filled only when the cost is profiling
  };

  std::string name() const override { return "obstacle"; }
  using Cost::value;
  using Cost::valueAndGradient;
  std::unique_ptr<CostWorkspace> makeWorkspace() const override;
  double value(const Trajectory& trajectory, CostWorkspace& workspace) const override;
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                          CostWorkspace& workspace) const override;
  /// `workspace` (made by makeWorkspace) as this cost's Workspace, to read its clearances.
  static const Workspace& workspace(const CostWorkspace& workspace);

  double epsilon() const { return epsilon_; }
  double goalDwell() const { return goal_dwell_; }
  const RobotModel& robot() const { return *robot_; }

  /// Record timings in the workspace (set before solves start).
  void setProfiling(bool on) { profiling_ = on; }

 private:
  /// Evaluates positions, costs and SDF gradients at every waypoint; returns U_obs.
  double evaluate(const Trajectory& trajectory, bool with_gradient, Workspace& w) const;
  double workspaceCost(double clearance, double* slope) const;

  RobotModelPtr robot_;
  std::shared_ptr<const DistanceField> sdf_;
  double epsilon_;
  double goal_dwell_;
  std::vector<BodySphere> spheres_;
  bool profiling_ = false;
};

}  // namespace legible
