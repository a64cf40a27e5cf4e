// TipFrame (internal): a frame rigidly attached to a robot link, with its world pose and its
// 6 x dof geometric Jacobian (linear velocity of the frame origin, then angular velocity).
// Holds the kinematics scratch, so one instance serves one evaluation at a time: constraints
// keep a read-only template and copy it into each workspace (constraint.hpp).
#pragma once

#include <string>

#include "legible/robot/robot_model.hpp"

namespace legible::detail {

class TipFrame {
 public:
  /// `link` empty means the robot's first tip. Throws ModelError for unknown links.
  TipFrame(RobotModelPtr robot, const std::string& link, const Pose& offset);

  /// Runs FK at q and fills pose() and jacobian().
  void update(const Eigen::Ref<const Vector>& q);
  /// Runs FK at q and fills only pose().
  void updatePose(const Eigen::Ref<const Vector>& q);
  const Pose& pose() const { return pose_; }
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian() const { return jacobian_; }
  /// The 3 x dof Jacobian of another point rigidly attached to the link (world coordinates),
  /// at the configuration of the last update().
  void pointJacobianAt(const Eigen::Vector3d& point_world,
                       Eigen::Matrix<double, 3, Eigen::Dynamic>& out) const;

  const RobotModel& robot() const { return *robot_; }
  const RobotModelPtr& robotPtr() const { return robot_; }
  int link() const { return link_; }
  const std::string& linkName() const;
  /// Throws InvalidArgument naming `constraint` unless the trajectory has the robot's dof.
  void checkDof(int dof, const std::string& constraint) const;

 private:
  RobotModelPtr robot_;
  int link_ = -1;
  Pose offset_;
  KinematicsData data_;
  Pose pose_ = Pose::Identity();
  Eigen::Matrix<double, 6, Eigen::Dynamic> frame_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> point_;
};

}  // namespace legible::detail
