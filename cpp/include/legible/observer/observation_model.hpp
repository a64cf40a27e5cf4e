// ObservationModel: what an observer sees of a robot configuration (thesis §8.1). The observer's
// cost C, its goals and its inference all live in the observed space y = T(q): the
// configuration itself (the default of Ch. 3 and 6), the workspace position of the robot's tip
// through forward kinematics (how people watch an arm), or the tip's projection onto a camera's
// image plane (a viewpoint, §8.1: C(T(xi))). Extra joints (e.g. a hand aperture, Figs. 8.3-8.4)
// may be appended to the workspace observations. Models are immutable; per-call mutable state
// lives in an ObservationScratch made by the model.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "legible/robot/robot_model.hpp"
#include "legible/core/types.hpp"

namespace legible {

/// Mutable per-solve buffers of an observation model (FK frames, Jacobians).
struct ObservationScratch {
  virtual ~ObservationScratch() = default;
};

class ObservationModel {
 public:
  virtual ~ObservationModel() = default;
  /// "configuration", "end_effector" or "camera".
  virtual std::string space() const = 0;
  /// Number of configuration entries a waypoint must have.
  virtual int configurationDim() const = 0;
  /// Dimension of the observed vector y = T(q).
  virtual int observedDim() const = 0;
  /// Dimension of the point tested against occluders: the configuration itself for the
  /// configuration space, the tip's 3-D world position for the other spaces.
  virtual int worldDim() const = 0;
  /// Dimension of a goal as the user gives it (a camera observer takes 3-D world goals and
  /// projects them; the other spaces take goals in the observed space).
  virtual int goalDim() const { return observedDim(); }
  /// Maps a user goal to the observed space (identity except for the camera).
  virtual Vector goalToObserved(const Vector& goal) const { return goal; }
  /// Fresh scratch for observe(); allocate once per solve.
  virtual std::unique_ptr<ObservationScratch> makeScratch() const {
    return std::make_unique<ObservationScratch>();
  }
  /// Observed vector y and occlusion point of q; when `jacobian` is not null it receives
  /// dy/dq (observedDim x configurationDim). q has configurationDim() finite entries.
  virtual void observe(const Eigen::Ref<const Vector>& q, ObservationScratch& scratch,
                       Eigen::Ref<Vector> y, Eigen::Ref<Vector> world,
                       RowMatrix* jacobian) const = 0;
  /// True when y is the configuration itself (so the Jacobian is the identity).
  virtual bool isIdentity() const { return false; }
};

using ObservationModelPtr = std::shared_ptr<const ObservationModel>;

/// The configuration space of a `dof`-dimensional robot (T = identity).
class ConfigurationObservation : public ObservationModel {
 public:
  /// Throws InvalidArgument unless dof >= 1.
  explicit ConfigurationObservation(int dof);
  std::string space() const override { return "configuration"; }
  int configurationDim() const override { return dof_; }
  int observedDim() const override { return dof_; }
  int worldDim() const override { return dof_; }
  void observe(const Eigen::Ref<const Vector>& q, ObservationScratch& scratch,
               Eigen::Ref<Vector> y, Eigen::Ref<Vector> world,
               RowMatrix* jacobian) const override;
  bool isIdentity() const override { return true; }

 private:
  int dof_;
};

/// A pinhole camera: `pose` maps camera coordinates to world coordinates; the camera looks
/// along its +z axis and the image plane point is f * (x / z, y / z).
struct PinholeCamera {
  Pose pose = Pose::Identity();
  double focal_length = 1.0;
};

/// A camera looking from `eye` at `target` with `up` roughly upward in the image (-y image
/// axis); throws InvalidArgument if eye == target or up is parallel to the viewing direction.
PinholeCamera lookAtCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                           const Eigen::Vector3d& up, double focal_length);

/// Workspace observations of a robot: the world position of a point fixed to `link` (default
/// the first tip, at its origin), optionally projected through a camera, followed by the
/// values of `extra_joints` (indices into the configuration).
///
/// Orientation (end-effector observers only). People also see where the hand points. With
/// orientation_scale s > 0 the observation after the position is s R a, with R the link's
/// rotation and a a unit `axis` in the link frame (default z, the approach axis of most
/// grippers): y = (p, s R a, extra joints). R a is the difference of two points fixed to the
/// link, p(point + a) - p(point), so its Jacobian is the difference of their point Jacobians
/// (exact, no angular Jacobian needed). s converts a unit of direction into metres: two poses
/// whose axes differ by an angle theta are s * 2 sin(theta / 2) apart, so s = 0.1 makes a 90
/// degree turn of the hand weigh like 14 cm of travel. The roll about `axis` is not observed.
/// Goals then have 3 + 3 (+ extra) entries: a position and an axis direction (any non-zero
/// length; normalised).
class WorkspaceObservation : public ObservationModel {
 public:
  /// Throws InvalidArgument for a null robot, an unknown link index, extra joint indices
  /// outside [0, dof), a non-positive focal length, a negative or non-finite
  /// orientation_scale or a zero axis.
  WorkspaceObservation(RobotModelPtr robot, int link = -1,
                       const Eigen::Vector3d& point = Eigen::Vector3d::Zero(),
                       std::vector<int> extra_joints = {}, double orientation_scale = 0.0,
                       const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ());
  WorkspaceObservation(RobotModelPtr robot, const PinholeCamera& camera, int link = -1,
                       const Eigen::Vector3d& point = Eigen::Vector3d::Zero(),
                       std::vector<int> extra_joints = {});

  std::string space() const override { return has_camera_ ? "camera" : "end_effector"; }
  int configurationDim() const override;
  int observedDim() const override;
  int worldDim() const override { return 3; }
  int goalDim() const override;
  Vector goalToObserved(const Vector& goal) const override;
  std::unique_ptr<ObservationScratch> makeScratch() const override;
  void observe(const Eigen::Ref<const Vector>& q, ObservationScratch& scratch,
               Eigen::Ref<Vector> y, Eigen::Ref<Vector> world,
               RowMatrix* jacobian) const override;

  /// Image-plane projection of a world point and its 2x3 Jacobian (camera observers only).
  /// Throws InvalidArgument for a point at or behind the camera plane.
  Eigen::Vector2d project(const Eigen::Vector3d& p, Eigen::Matrix<double, 2, 3>* jacobian) const;
  const RobotModel& robot() const { return *robot_; }
  int link() const { return link_; }
  const Eigen::Vector3d& point() const { return point_; }
  const std::vector<int>& extraJoints() const { return extra_joints_; }
  bool hasCamera() const { return has_camera_; }
  const PinholeCamera& camera() const { return camera_; }
  /// True when the observation includes the scaled link axis s R a (orientation_scale > 0).
  bool observesOrientation() const { return orientation_scale_ > 0.0; }
  double orientationScale() const { return orientation_scale_; }
  /// The unit link-frame axis a whose world direction is observed.
  const Eigen::Vector3d& axis() const { return axis_; }

 private:
  int positionDim() const { return (has_camera_ ? 2 : 3) + (observesOrientation() ? 3 : 0); }

  RobotModelPtr robot_;
  int link_ = -1;
  Eigen::Vector3d point_ = Eigen::Vector3d::Zero();
  double orientation_scale_ = 0.0;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  std::vector<int> extra_joints_;
  bool has_camera_ = false;
  PinholeCamera camera_;
};

}  // namespace legible
