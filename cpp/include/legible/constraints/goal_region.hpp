// GoalRegion: a workspace goal set for a robot tip (thesis §4.2.3-4.2.4), in the style of Task
// Space Regions: a region frame `pose` (world), bounds on the displacement of a frame w in that
// frame (x, y, z, roll, pitch, yaw; roll-pitch-yaw as R = Rz(yaw) Ry(pitch) Rx(roll)), and an
// `offset` of the tip relative to w, so that the tip goal set is { pose * D * offset : D within
// bounds }. Examples: the circle of grasps around a bottle (free yaw about the bottle axis, the
// offset places the hand at the grasp radius), a rectangular prism over a recycling bin
// (position bounds, orientation free), a hand-off region.
//
// GoalRegionConstraint turns a region into rows on the last waypoint: equal bounds give an
// equality row, other finite bounds inequality rows (upper: d - hi <= 0, lower: lo - d <= 0),
// and rotation bounds spanning 2 pi give none (the axis is free). Angles: each bound must lie
// in [-pi, pi]; the region must avoid pitch = +-pi/2 (the roll-pitch-yaw singularity).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "legible/constraints/constraint.hpp"
#include "legible/robot/robot_model.hpp"

namespace legible {

namespace detail {
class TipFrame;
}

using RegionBounds = Eigen::Matrix<double, 6, 2>;

struct GoalRegion {
  Pose pose = Pose::Identity();    ///< region frame in the world
  RegionBounds bounds = RegionBounds::Zero();  ///< rows x y z roll pitch yaw; columns lo, hi
  Pose offset = Pose::Identity();  ///< tip relative to the frame w

  /// Throws InvalidArgument for non-finite poses, NaN bounds, or angle bounds outside
  /// [-pi, pi] (infinite bounds are allowed: unbounded axes).
  void validate() const;
  /// True if some lower bound exceeds its upper bound (the region contains no pose).
  bool empty() const;
  /// Displacement (x, y, z, roll, pitch, yaw) of w = tip * offset^-1 in the region frame.
  Eigen::Matrix<double, 6, 1> displacement(const Pose& tip) const;
  /// Largest bound violation of a tip pose (0 inside; metres and radians mixed).
  double distance(const Pose& tip) const;
  bool contains(const Pose& tip, double tolerance = 1e-6) const;
  /// A tip pose inside the region at fractions u in [0, 1]^6 of each bounded axis (0.5 is the
  /// centre; unbounded axes use 0, free rotations map u to [-pi, pi)).
  Pose sample(const Eigen::Matrix<double, 6, 1>& u) const;
  /// True if axis a (3..5) spans the whole circle, to within kFullCircleSlack (a rounded pi).
  bool freeRotation(int axis) const;
  /// Rotation spans within this of 2 pi (rad) count as the whole circle.
  static constexpr double kFullCircleSlack = 1e-4;
};

/// Rows of a GoalRegion on the last waypoint (needs a free goal).
class GoalRegionConstraint : public Constraint {
 public:
  /// `link` empty = the robot's first tip; `tip_offset` is the tip frame in the link frame.
  /// Throws ModelError for unknown links and InvalidArgument for an invalid region.
  GoalRegionConstraint(RobotModelPtr robot, GoalRegion region, const std::string& link = "",
                       const Pose& tip_offset = Pose::Identity());

  std::string name() const override { return "goal_region"; }
  int size(const FreeRows& free) const override;
  /// Holds the tip frame's kinematics and the rows at the last waypoint.
  std::unique_ptr<ConstraintWorkspace> makeWorkspace() const override;
  using Constraint::evaluate;
  void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                ConstraintWorkspace& workspace) const override;
  const RobotModel* robotModel() const override;
  /// The robot the region constrains (shared).
  const RobotModelPtr& robot() const;

  /// Rows at one configuration: value (k), kinds, and the k x dof Jacobian if requested;
  /// `workspace` from makeWorkspace().
  void evaluateConfiguration(const Eigen::Ref<const Vector>& q, Vector& value,
                             std::vector<ConstraintKind>& kind, RowMatrix* jacobian,
                             ConstraintWorkspace& workspace) const;
  const GoalRegion& region() const { return region_; }
  /// Tip pose at q (link pose times tip offset).
  Pose tipPose(const Eigen::Ref<const Vector>& q) const;
  int rows() const { return static_cast<int>(rows_.size()); }

 private:
  struct Row {
    int axis;      // 0..5
    double bound;  // lo or hi
    double sign;   // +1: d - hi <= 0 (or equality d - lo = 0); -1: lo - d <= 0
    ConstraintKind kind;
  };
  std::shared_ptr<const detail::TipFrame> tip_;  ///< read-only template of the workspace's frame
  GoalRegion region_;
  std::vector<Row> rows_;
};

/// A configuration whose tip lies in the region, found by damped least squares on the bound
/// violations from `seed`, kept within joint limits; std::nullopt if none is found within
/// `max_iterations` (the region may be unreachable). Deterministic.
std::optional<Vector> solveGoalRegionIk(const GoalRegionConstraint& constraint, const Vector& seed,
                                        int max_iterations = 200, double tolerance = 1e-8);

}  // namespace legible
