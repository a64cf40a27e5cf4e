#include "tip_frame.hpp"

namespace legible::detail {

namespace {
RobotModelPtr requireRobot(RobotModelPtr robot) {
  if (!robot) throw InvalidArgument("robot must not be None/null");
  return robot;
}
}  // namespace

TipFrame::TipFrame(RobotModelPtr robot, const std::string& link, const Pose& offset)
    : robot_(requireRobot(std::move(robot))), offset_(offset), data_(*robot_) {
  if (link.empty()) {
    if (robot_->tips().empty()) throw ModelError("robot '" + robot_->name() + "' has no tip link");
    link_ = robot_->tips().front();
  } else {
    link_ = robot_->linkIndex(link);
  }
  if (!offset_.matrix().allFinite()) throw InvalidArgument("tip offset contains NaN or inf");
  const int dof = robot_->dof();
  frame_.resize(6, dof);
  jacobian_.resize(6, dof);
  point_.resize(3, dof);
}

const std::string& TipFrame::linkName() const { return robot_->links()[link_].name; }

void TipFrame::checkDof(int dof, const std::string& constraint) const {
  if (dof != robot_->dof())
    throw InvalidArgument(constraint + " constraint is for robot '" + robot_->name() + "' with " +
                          std::to_string(robot_->dof()) + " dof; trajectory has " +
                          std::to_string(dof) + " columns");
}

void TipFrame::updatePose(const Eigen::Ref<const Vector>& q) {
  forwardKinematics(*robot_, data_, q);
  pose_ = data_.link_poses[link_] * offset_;
}

void TipFrame::update(const Eigen::Ref<const Vector>& q) {
  updatePose(q);
  frameJacobian(*robot_, data_, link_, frame_);
  pointJacobian(*robot_, data_, link_, pose_.translation(), point_);
  jacobian_.topRows<3>() = point_;
  jacobian_.bottomRows<3>() = frame_.bottomRows<3>();
}

void TipFrame::pointJacobianAt(const Eigen::Vector3d& point_world,
                               Eigen::Matrix<double, 3, Eigen::Dynamic>& out) const {
  out.resize(3, robot_->dof());
  pointJacobian(*robot_, data_, link_, point_world, out);
}

}  // namespace legible::detail
