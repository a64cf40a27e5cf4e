#include "legible/observer/observation_model.hpp"

#include <cmath>

namespace legible {
namespace {

struct WorkspaceScratch : ObservationScratch {
  explicit WorkspaceScratch(const RobotModel& robot)
      : kinematics(robot), jacobian(3, robot.dof()), axis_jacobian(3, robot.dof()) {}
  KinematicsData kinematics;
  Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian;
  Eigen::Matrix<double, 3, Eigen::Dynamic> axis_jacobian;  ///< of the point p(point + axis)
};

}  // namespace

PinholeCamera lookAtCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                           const Eigen::Vector3d& up, double focal_length) {
  requireFinite(eye, "eye");
  requireFinite(target, "target");
  requireFinite(up, "up");
  if (!(focal_length > 0.0) || !std::isfinite(focal_length))
    throw InvalidArgument("focal_length must be > 0, got " + std::to_string(focal_length));
  const Eigen::Vector3d z = target - eye;
  if (z.norm() < 1e-12) throw InvalidArgument("camera eye and target must differ");
  const Eigen::Vector3d zn = z.normalized();
  Eigen::Vector3d x = zn.cross(up);  // image x to the right when up is up
  if (x.norm() < 1e-9 * up.norm() || up.norm() < 1e-12)
    throw InvalidArgument("camera up must not be parallel to the viewing direction");
  x.normalize();
  const Eigen::Vector3d y = zn.cross(x);  // image y points down (-up)
  PinholeCamera cam;
  cam.pose.linear().col(0) = x;
  cam.pose.linear().col(1) = y;
  cam.pose.linear().col(2) = zn;
  cam.pose.translation() = eye;
  cam.focal_length = focal_length;
  return cam;
}

WorkspaceObservation::WorkspaceObservation(RobotModelPtr robot, int link, const Eigen::Vector3d& point,
                                           std::vector<int> extra_joints, double orientation_scale,
                                           const Eigen::Vector3d& axis)
    : robot_(std::move(robot)), point_(point), extra_joints_(std::move(extra_joints)) {
  if (!(orientation_scale >= 0.0) || !std::isfinite(orientation_scale))
    throw InvalidArgument("orientation_scale must be a finite number >= 0 (metres per unit of direction), got " +
                          std::to_string(orientation_scale));
  requireFinite(axis, "orientation_axis");
  if (orientation_scale > 0.0) {
    if (!(axis.norm() > 1e-12)) throw InvalidArgument("orientation_axis must be a non-zero vector");
    orientation_scale_ = orientation_scale;
    axis_ = axis.normalized();
  }
  if (!robot_) throw InvalidArgument("robot must not be null for an end-effector or camera observer");
  if (robot_->tips().empty() && link < 0) throw InvalidArgument("robot has no tip link");
  link_ = link < 0 ? robot_->tips().front() : link;
  if (link_ >= robot_->numLinks())
    throw InvalidArgument("link index must be in [0, " + std::to_string(robot_->numLinks()) + ")");
  requireFinite(point_, "point");
  for (int j : extra_joints_)
    if (j < 0 || j >= robot_->dof())
      throw InvalidArgument("extra_joints entries must be joint indices in [0, " +
                            std::to_string(robot_->dof()) + "), got " + std::to_string(j));
}

WorkspaceObservation::WorkspaceObservation(RobotModelPtr robot, const PinholeCamera& camera, int link,
                                           const Eigen::Vector3d& point, std::vector<int> extra_joints)
    : WorkspaceObservation(std::move(robot), link, point, std::move(extra_joints)) {
  if (!(camera.focal_length > 0.0) || !std::isfinite(camera.focal_length))
    throw InvalidArgument("camera focal_length must be > 0");
  requireFinite(camera.pose.matrix(), "camera pose");
  has_camera_ = true;
  camera_ = camera;
}

int WorkspaceObservation::configurationDim() const { return robot_->dof(); }

int WorkspaceObservation::observedDim() const { return positionDim() + static_cast<int>(extra_joints_.size()); }

int WorkspaceObservation::goalDim() const {
  return 3 + (observesOrientation() ? 3 : 0) + static_cast<int>(extra_joints_.size());
}

Vector WorkspaceObservation::goalToObserved(const Vector& goal) const {
  if (observesOrientation()) {
    Vector y = goal;
    const Eigen::Vector3d a = goal.segment<3>(3);
    if (!(a.norm() > 1e-12))
      throw InvalidArgument("goals: the axis direction of a goal (entries 3-5) must be non-zero");
    y.segment<3>(3) = orientation_scale_ * a.normalized();
    return y;
  }
  if (!has_camera_) return goal;
  Vector y(observedDim());
  y.head<2>() = project(goal.head<3>(), nullptr);
  y.tail(extra_joints_.size()) = goal.tail(extra_joints_.size());
  return y;
}

std::unique_ptr<ObservationScratch> WorkspaceObservation::makeScratch() const {
  return std::make_unique<WorkspaceScratch>(*robot_);
}

Eigen::Vector2d WorkspaceObservation::project(const Eigen::Vector3d& p,
                                              Eigen::Matrix<double, 2, 3>* jacobian) const {
  const Eigen::Matrix3d rt = camera_.pose.linear().transpose();
  const Eigen::Vector3d c = rt * (p - camera_.pose.translation());
  if (!(c.z() > 1e-9))
    throw InvalidArgument("a point observed by the camera lies at or behind its image plane (depth " +
                          std::to_string(c.z()) + " m); move the camera so it sees the workspace");
  const double f = camera_.focal_length;
  if (jacobian) {
    Eigen::Matrix<double, 2, 3> dc;
    dc << f / c.z(), 0.0, -f * c.x() / (c.z() * c.z()), 0.0, f / c.z(), -f * c.y() / (c.z() * c.z());
    *jacobian = dc * rt;
  }
  return {f * c.x() / c.z(), f * c.y() / c.z()};
}

void WorkspaceObservation::observe(const Eigen::Ref<const Vector>& q, ObservationScratch& scratch,
                                   Eigen::Ref<Vector> y, Eigen::Ref<Vector> world,
                                   RowMatrix* jacobian) const {
  auto& s = static_cast<WorkspaceScratch&>(scratch);
  forwardKinematics(*robot_, s.kinematics, q);
  const Eigen::Vector3d p = s.kinematics.link_poses[link_] * point_;
  world = p;
  const int k = static_cast<int>(extra_joints_.size());
  const int head = positionDim();
  if (jacobian) {
    pointJacobian(*robot_, s.kinematics, link_, p, s.jacobian);
    jacobian->setZero(observedDim(), robot_->dof());
  }
  if (has_camera_) {
    Eigen::Matrix<double, 2, 3> dp;
    y.head<2>() = project(p, jacobian ? &dp : nullptr);
    if (jacobian) jacobian->topRows(2) = dp * s.jacobian;
  } else {
    y.head<3>() = p;
    if (jacobian) jacobian->topRows(3) = s.jacobian;
  }
  if (observesOrientation()) {
    const Eigen::Vector3d tip_of_axis = s.kinematics.link_poses[link_] * (point_ + axis_);
    y.segment<3>(3) = orientation_scale_ * (tip_of_axis - p);
    if (jacobian) {
      pointJacobian(*robot_, s.kinematics, link_, tip_of_axis, s.axis_jacobian);
      jacobian->middleRows(3, 3) = orientation_scale_ * (s.axis_jacobian - s.jacobian);
    }
  }
  for (int e = 0; e < k; ++e) {
    y(head + e) = q(extra_joints_[e]);
    if (jacobian) (*jacobian)(head + e, extra_joints_[e]) = 1.0;
  }
}

}  // namespace legible
