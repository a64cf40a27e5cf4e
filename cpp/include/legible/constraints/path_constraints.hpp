// Path constraints: kinematic constraints imposed on every free waypoint (thesis §4.2.1,
// §4.2.5): keep a tip axis along a world axis (carry a glass upright, Fig. 4.13: 2 rows per
// waypoint), keep a tip point on a plane (1 row) or a line (2 rows), and keep a fixed relative
// transform between two links of one robot tree (bimanual box: 6 rows). Jacobians are
// analytic, from the robot's geometric Jacobians; each row of B touches only its own waypoint,
// so B is block-diagonal in time.
#pragma once

#include <memory>
#include <string>

#include "legible/constraints/constraint.hpp"
#include "legible/robot/robot_model.hpp"

namespace legible {

namespace detail {
class TipFrame;
}

/// A constraint with `rowsPerWaypoint()` rows at every free waypoint. A new one is two
/// methods: rowsPerWaypoint() and evaluateIn() (h and its rows at one configuration, given the
/// kinematics scratch `Frames`); the workspace, the loop over waypoints and the Jacobian layout
/// are shared here. Evaluation keeps no state in the constraint (the frames live in the
/// workspace), so threads may share one constraint.
class PathConstraint : public Constraint {
 public:
  int size(const FreeRows& free) const override;
  /// Holds copies of the tip frames (the kinematics scratch).
  std::unique_ptr<ConstraintWorkspace> makeWorkspace() const override;
  using Constraint::evaluate;
  void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                ConstraintWorkspace& workspace) const override;
  const RobotModel* robotModel() const override;
  virtual int rowsPerWaypoint() const = 0;
  /// h at one configuration (rowsPerWaypoint() values) and, if `jacobian`, its rows (r x dof),
  /// with a workspace from makeWorkspace(), or a temporary one.
  void evaluateConfiguration(const Eigen::Ref<const Vector>& q, Eigen::Ref<Vector> value,
                             RowMatrix* jacobian, ConstraintWorkspace& workspace) const;
  void evaluateConfiguration(const Eigen::Ref<const Vector>& q, Eigen::Ref<Vector> value,
                             RowMatrix* jacobian) const;

 protected:
  /// The kinematics scratch of one workspace: copies of the tip frame and, for two-link
  /// constraints, the other.
  struct Frames;
  struct Workspace;
  PathConstraint(std::shared_ptr<detail::TipFrame> tip,
                 std::shared_ptr<detail::TipFrame> other = nullptr);
  virtual void evaluateIn(Frames& frames, const Eigen::Ref<const Vector>& q,
                          Eigen::Ref<Vector> value, RowMatrix* jacobian) const = 0;
  std::shared_ptr<const detail::TipFrame> tip_;    ///< read-only template of Frames::tip
  std::shared_ptr<const detail::TipFrame> other_;  ///< null unless a second link is involved
};

/// Keeps R_tip * tip_axis parallel to world_axis: h = [e1 . a, e2 . a] with e1, e2 an
/// orthonormal basis of the plane orthogonal to world_axis (2 rows per waypoint). The
/// antiparallel orientation also satisfies h = 0; start from an upright configuration.
class OrientationConstraint : public PathConstraint {
 public:
  /// Axes need not be unit length but must be non-zero. `link` empty = the robot's first tip.
  OrientationConstraint(RobotModelPtr robot, const Eigen::Vector3d& tip_axis,
                        const Eigen::Vector3d& world_axis, const std::string& link = "");
  std::string name() const override { return "orientation"; }
  int rowsPerWaypoint() const override { return 2; }

  const Eigen::Vector3d& tipAxis() const { return tip_axis_; }
  const Eigen::Vector3d& worldAxis() const { return world_axis_; }

 protected:
  void evaluateIn(Frames& frames, const Eigen::Ref<const Vector>& q, Eigen::Ref<Vector> value,
                  RowMatrix* jacobian) const override;

 private:
  Eigen::Vector3d tip_axis_, world_axis_, e1_, e2_;
};

/// Keeps the tip point (link origin moved by `tip_offset`, in the link frame) on the plane
/// n . (p - point) = 0 (1 row per waypoint).
class PlaneConstraint : public PathConstraint {
 public:
  PlaneConstraint(RobotModelPtr robot, const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                  const std::string& link = "",
                  const Eigen::Vector3d& tip_offset = Eigen::Vector3d::Zero());
  std::string name() const override { return "plane"; }
  int rowsPerWaypoint() const override { return 1; }

 protected:
  void evaluateIn(Frames& frames, const Eigen::Ref<const Vector>& q, Eigen::Ref<Vector> value,
                  RowMatrix* jacobian) const override;

 private:
  Eigen::Vector3d point_, normal_;
};

/// Keeps the tip point on the line through `point` along `direction` (2 rows per waypoint).
class LineConstraint : public PathConstraint {
 public:
  LineConstraint(RobotModelPtr robot, const Eigen::Vector3d& point,
                 const Eigen::Vector3d& direction, const std::string& link = "",
                 const Eigen::Vector3d& tip_offset = Eigen::Vector3d::Zero());
  std::string name() const override { return "line"; }
  int rowsPerWaypoint() const override { return 2; }

 protected:
  void evaluateIn(Frames& frames, const Eigen::Ref<const Vector>& q, Eigen::Ref<Vector> value,
                  RowMatrix* jacobian) const override;

 private:
  Eigen::Vector3d point_, e1_, e2_;
};

/// Keeps the pose of link_b in the frame of link_a equal to `relative` (both links of one
/// robot tree, e.g. two hands holding a box): 3 position rows (world frame) and 3 rotation
/// rows 1/2 sum_k r_k x s_k (r_k: desired axes of b, s_k: actual axes), zero at the goal.
class RelativeTransformConstraint : public PathConstraint {
 public:
  /// Throws ModelError for unknown links and InvalidArgument if link_a == link_b.
  RelativeTransformConstraint(RobotModelPtr robot, const std::string& link_a,
                              const std::string& link_b, const Pose& relative);
  /// The relative transform of link_b in link_a at configuration q.
  static Pose relativeAt(const RobotModelPtr& robot, const std::string& link_a,
                         const std::string& link_b, const Vector& q);
  std::string name() const override { return "relative_transform"; }
  int rowsPerWaypoint() const override { return 6; }

 protected:
  void evaluateIn(Frames& frames, const Eigen::Ref<const Vector>& q, Eigen::Ref<Vector> value,
                  RowMatrix* jacobian) const override;

 private:
  Pose relative_;
};

}  // namespace legible
