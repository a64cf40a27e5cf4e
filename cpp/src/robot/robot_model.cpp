// RobotModel queries, forward kinematics and geometric Jacobians over the precomputed LinkInfo
// (joint origins and axes); the URDF side lives in urdf_loader.cpp.
#include "legible/robot/robot_model.hpp"

#include <cmath>
#include <sstream>

#include "legible/core/errors.hpp"

namespace legible {

Vector RobotModel::lowerLimits() const {
  Vector v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].lower;
  return v;
}

Vector RobotModel::upperLimits() const {
  Vector v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].upper;
  return v;
}

int RobotModel::linkIndex(const std::string& name) const {
  for (int i = 0; i < numLinks(); ++i)
    if (links_[i].name == name) return i;
  std::ostringstream msg;
  msg << "unknown link '" << name << "'; known links:";
  const int shown = std::min(numLinks(), 12);
  for (int i = 0; i < shown; ++i) msg << (i ? ", " : " ") << links_[i].name;
  if (shown < numLinks()) msg << ", ... (" << numLinks() << " in all)";
  throw ModelError(msg.str());
}

bool RobotModel::selfCollisionDisabled(int a, int b) const {
  if (a < 0 || b < 0 || a >= numLinks() || b >= numLinks())
    throw InvalidArgument("link indices must lie in [0, " + std::to_string(numLinks()) + "), got " +
                          std::to_string(a) + " and " + std::to_string(b));
  return self_collision_disabled_[a][b];
}

const std::vector<int>& RobotModel::supportLinks(int link) const {
  if (link < 0 || link >= numLinks())
    throw InvalidArgument("link index must lie in [0, " + std::to_string(numLinks()) + "), got " +
                          std::to_string(link));
  return support_[link];
}

std::vector<std::string> RobotModel::linkNames() const {
  std::vector<std::string> names;
  for (const auto& l : links_) names.push_back(l.name);
  return names;
}

std::vector<std::string> RobotModel::jointNames() const {
  std::vector<std::string> names;
  for (const auto& j : joints_) names.push_back(j.name);
  return names;
}

void RobotModel::checkConfiguration(const Vector& q, const std::string& arg, bool check_limits) const {
  requireVector(q, dof(), arg);
  if (!check_limits) return;
  constexpr double tol = 1e-9;
  for (int i = 0; i < dof(); ++i) {
    if (q[i] < joints_[i].lower - tol || q[i] > joints_[i].upper + tol) {
      std::ostringstream msg;
      msg << arg << "[" << i << "] = " << q[i] << " is outside the limits [" << joints_[i].lower
          << ", " << joints_[i].upper << "] of joint '" << joints_[i].name << "'";
      throw InvalidArgument(msg.str());
    }
  }
}

KinematicsData::KinematicsData(const RobotModel& model)
    : link_poses(model.numLinks(), Pose::Identity()) {}

void forwardKinematics(const RobotModel& model, KinematicsData& data,
                       const Eigen::Ref<const Vector>& q) {
  requireVector(q, model.dof(), "q");
  const auto& links = model.links();
  if (static_cast<int>(data.link_poses.size()) != model.numLinks())
    throw InvalidArgument("KinematicsData was made for another model (" +
                          std::to_string(data.link_poses.size()) + " links, expected " +
                          std::to_string(model.numLinks()) + ")");
  data.link_poses[0] = Pose::Identity();
  for (int i = 1; i < model.numLinks(); ++i) {
    const LinkInfo& l = links[i];
    Pose& T = data.link_poses[i];
    T = data.link_poses[l.parent] * l.origin;
    if (l.joint < 0) continue;
    const double v = q[l.joint];
    if (l.joint_type == JointType::Prismatic) {
      T.translation() += T.linear() * (l.axis * v);
    } else if (l.axis == Eigen::Vector3d::UnitZ()) {
      // Most joints turn about their frame's z axis: R Rz(v) mixes only R's first two columns.
      const double c = std::cos(v), s = std::sin(v);
      auto R = T.linear();
      const Eigen::Vector3d x = R.col(0), y = R.col(1);
      R.col(0) = c * x + s * y;
      R.col(1) = c * y - s * x;
    } else {
      T.linear() = T.linear() * Eigen::AngleAxisd(v, l.axis).toRotationMatrix();
    }
  }
}

namespace {
void requireLink(const RobotModel& model, int link) {
  if (link < 0 || link >= model.numLinks())
    throw InvalidArgument("link index must lie in [0, " + std::to_string(model.numLinks()) +
                          "), got " + std::to_string(link));
}
void requireCols(Eigen::Index cols, int dof) {
  if (cols != dof)
    throw InvalidArgument("jacobian must have dof = " + std::to_string(dof) + " columns, got " +
                          std::to_string(cols));
}
}  // namespace

void pointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   const Eigen::Vector3d& point_world,
                   Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> jacobian) {
  requireLink(model, link);
  requireCols(jacobian.cols(), model.dof());
  jacobian.setZero();
  for (int a : model.supportLinks(link)) {
    const LinkInfo& l = model.links()[a];
    const Pose& T = data.link_poses[a];
    const Eigen::Vector3d axis = T.linear() * l.axis;
    if (l.joint_type == JointType::Prismatic)
      jacobian.col(l.joint) = axis;
    else
      jacobian.col(l.joint) = axis.cross(point_world - T.translation());
  }
}

void frameJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian) {
  requireLink(model, link);
  requireCols(jacobian.cols(), model.dof());
  jacobian.setZero();
  const Eigen::Vector3d p = data.link_poses[link].translation();
  for (int a : model.supportLinks(link)) {
    const LinkInfo& l = model.links()[a];
    const Pose& T = data.link_poses[a];
    const Eigen::Vector3d axis = T.linear() * l.axis;
    if (l.joint_type == JointType::Prismatic) {
      jacobian.col(l.joint).head<3>() = axis;
    } else {
      jacobian.col(l.joint).head<3>() = axis.cross(p - T.translation());
      jacobian.col(l.joint).tail<3>() = axis;
    }
  }
}

}  // namespace legible
