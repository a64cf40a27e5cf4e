#include "legible/constraints/path_constraints.hpp"

#include <optional>

#include "tip_frame.hpp"

namespace legible {

namespace {

Eigen::Vector3d unit(const Eigen::Vector3d& v, const std::string& arg) {
  requireFinite(v, arg);
  const double n = v.norm();
  if (!(n > 1e-12)) throw InvalidArgument(arg + " must be a non-zero 3-vector");
  return v / n;
}

// Orthonormal e1, e2 spanning the plane orthogonal to the unit vector u.
void orthogonalBasis(const Eigen::Vector3d& u, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d helper =
      std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = u.cross(helper).normalized();
  e2 = u.cross(e1);
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

Pose translation(const Eigen::Vector3d& offset) {
  requireFinite(offset, "tip_offset");
  Pose pose = Pose::Identity();
  pose.translation() = offset;
  return pose;
}

}  // namespace

struct PathConstraint::Frames {
  detail::TipFrame tip;
  std::optional<detail::TipFrame> other;
  Eigen::Matrix<double, 3, Eigen::Dynamic> point;  ///< scratch of a point Jacobian
  explicit Frames(const PathConstraint& c) : tip(*c.tip_) {
    if (c.other_) other.emplace(*c.other_);
  }
};

struct PathConstraint::Workspace : ConstraintWorkspace {
  Frames frames;
  Vector q, value;
  RowMatrix jacobian;
  explicit Workspace(const PathConstraint& c) : frames(c) {}
};

PathConstraint::PathConstraint(std::shared_ptr<detail::TipFrame> tip,
                               std::shared_ptr<detail::TipFrame> other)
    : tip_(std::move(tip)), other_(std::move(other)) {}

std::unique_ptr<ConstraintWorkspace> PathConstraint::makeWorkspace() const {
  return std::make_unique<Workspace>(*this);
}

void PathConstraint::evaluateConfiguration(const Eigen::Ref<const Vector>& q,
                                           Eigen::Ref<Vector> value, RowMatrix* jacobian,
                                           ConstraintWorkspace& workspace) const {
  evaluateIn(workspaceAs<Workspace>(workspace, "PathConstraint").frames, q, value, jacobian);
}

void PathConstraint::evaluateConfiguration(const Eigen::Ref<const Vector>& q,
                                           Eigen::Ref<Vector> value, RowMatrix* jacobian) const {
  Frames frames(*this);
  evaluateIn(frames, q, value, jacobian);
}

const RobotModel* PathConstraint::robotModel() const { return &tip_->robot(); }

int PathConstraint::size(const FreeRows& free) const {
  tip_->checkDof(free.dof, name());
  return free.count() * rowsPerWaypoint();
}

void PathConstraint::evaluate(const Trajectory& trajectory, const FreeRows& free,
                              ConstraintBlock& out, ConstraintWorkspace& workspace) const {
  const int k = size(free);
  const int r = rowsPerWaypoint();
  out.value.resize(k);
  out.kind.assign(k, ConstraintKind::Equality);
  out.clear();
  auto& w = workspaceAs<Workspace>(workspace, "PathConstraint");
  Vector& q = w.q;
  Vector& value = w.value;
  RowMatrix& jacobian = w.jacobian;
  value.resize(r);
  jacobian.resize(r, free.dof);
  for (int i = free.first; i <= free.last; ++i) {
    q = trajectory.row(i).transpose();
    evaluateIn(w.frames, q, value, &jacobian);
    const int row0 = (i - free.first) * r;
    out.value.segment(row0, r) = value;
    for (int a = 0; a < r; ++a)
      for (int j = 0; j < free.dof; ++j)
        if (jacobian(a, j) != 0.0) out.jacobian.emplace_back(row0 + a, free.column(i, j), jacobian(a, j));
  }
}

OrientationConstraint::OrientationConstraint(RobotModelPtr robot, const Eigen::Vector3d& tip_axis,
                                             const Eigen::Vector3d& world_axis,
                                             const std::string& link)
    : PathConstraint(std::make_shared<detail::TipFrame>(std::move(robot), link, Pose::Identity())),
      tip_axis_(unit(tip_axis, "tip_axis")),
      world_axis_(unit(world_axis, "world_axis")) {
  orthogonalBasis(world_axis_, e1_, e2_);
}

void OrientationConstraint::evaluateIn(Frames& frames, const Eigen::Ref<const Vector>& q,
                                       Eigen::Ref<Vector> value, RowMatrix* jacobian) const {
  detail::TipFrame& tip = frames.tip;
  if (jacobian) tip.update(q); else tip.updatePose(q);
  const Eigen::Vector3d a = tip.pose().linear() * tip_axis_;
  value[0] = e1_.dot(a);
  value[1] = e2_.dot(a);
  if (!jacobian) return;
  // d(e . a) = e . (w x a) = (a x e) . w
  const auto angular = tip.jacobian().bottomRows<3>();
  jacobian->row(0) = a.cross(e1_).transpose() * angular;
  jacobian->row(1) = a.cross(e2_).transpose() * angular;
}

PlaneConstraint::PlaneConstraint(RobotModelPtr robot, const Eigen::Vector3d& point,
                                 const Eigen::Vector3d& normal, const std::string& link,
                                 const Eigen::Vector3d& tip_offset)
    : PathConstraint(std::make_shared<detail::TipFrame>(std::move(robot), link, translation(tip_offset))),
      point_(point),
      normal_(unit(normal, "normal")) {
  requireFinite(point_, "point");
}

void PlaneConstraint::evaluateIn(Frames& frames, const Eigen::Ref<const Vector>& q,
                                 Eigen::Ref<Vector> value, RowMatrix* jacobian) const {
  detail::TipFrame& tip = frames.tip;
  if (jacobian) tip.update(q); else tip.updatePose(q);
  value[0] = normal_.dot(tip.pose().translation() - point_);
  if (jacobian) jacobian->row(0) = normal_.transpose() * tip.jacobian().topRows<3>();
}

LineConstraint::LineConstraint(RobotModelPtr robot, const Eigen::Vector3d& point,
                               const Eigen::Vector3d& direction, const std::string& link,
                               const Eigen::Vector3d& tip_offset)
    : PathConstraint(std::make_shared<detail::TipFrame>(std::move(robot), link, translation(tip_offset))),
      point_(point) {
  requireFinite(point_, "point");
  orthogonalBasis(unit(direction, "direction"), e1_, e2_);
}

void LineConstraint::evaluateIn(Frames& frames, const Eigen::Ref<const Vector>& q,
                                Eigen::Ref<Vector> value, RowMatrix* jacobian) const {
  detail::TipFrame& tip = frames.tip;
  if (jacobian) tip.update(q); else tip.updatePose(q);
  const Eigen::Vector3d d = tip.pose().translation() - point_;
  value[0] = e1_.dot(d);
  value[1] = e2_.dot(d);
  if (!jacobian) return;
  jacobian->row(0) = e1_.transpose() * tip.jacobian().topRows<3>();
  jacobian->row(1) = e2_.transpose() * tip.jacobian().topRows<3>();
}

RelativeTransformConstraint::RelativeTransformConstraint(RobotModelPtr robot,
                                                         const std::string& link_a,
                                                         const std::string& link_b,
                                                         const Pose& relative)
    : PathConstraint(std::make_shared<detail::TipFrame>(robot, link_a, Pose::Identity()),
                     std::make_shared<detail::TipFrame>(robot, link_b, Pose::Identity())),
      relative_(relative) {
  if (tip_->link() == other_->link())
    throw InvalidArgument("relative transform: link_a and link_b must differ, both are '" +
                          link_a + "'");
  if (!relative_.matrix().allFinite()) throw InvalidArgument("relative contains NaN or inf");
}

Pose RelativeTransformConstraint::relativeAt(const RobotModelPtr& robot, const std::string& link_a,
                                             const std::string& link_b, const Vector& q) {
  if (!robot) throw InvalidArgument("robot must not be None/null");
  robot->checkConfiguration(q, "q", false);
  KinematicsData data(*robot);
  forwardKinematics(*robot, data, q);
  return data.link_poses[robot->linkIndex(link_a)].inverse() *
         data.link_poses[robot->linkIndex(link_b)];
}

void RelativeTransformConstraint::evaluateIn(Frames& frames, const Eigen::Ref<const Vector>& q,
                                             Eigen::Ref<Vector> value, RowMatrix* jacobian) const {
  detail::TipFrame& tip = frames.tip;
  detail::TipFrame& other = *frames.other;
  if (jacobian) {
    tip.update(q);
    other.update(q);
  } else {
    tip.updatePose(q);
    other.updatePose(q);
  }
  const Pose desired = tip.pose() * relative_;  // where link_b should be
  const Eigen::Vector3d target = desired.translation();
  value.head<3>() = other.pose().translation() - target;
  const Eigen::Matrix3d r = desired.linear(), s = other.pose().linear();
  Eigen::Vector3d rot = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) rot += 0.5 * r.col(k).cross(s.col(k));
  value.tail<3>() = rot;
  if (!jacobian) return;
  // Position: d(p_b) - d(target), target a point fixed to link_a.
  tip.pointJacobianAt(target, frames.point);
  jacobian->topRows(3) = other.jacobian().topRows<3>() - frames.point;
  // Rotation: d(r x s) = [s]x [r]x w_a - [r]x [s]x w_b, summed over the axes.
  Eigen::Matrix3d ma = Eigen::Matrix3d::Zero(), mb = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    ma += 0.5 * skew(s.col(k)) * skew(r.col(k));
    mb -= 0.5 * skew(r.col(k)) * skew(s.col(k));
  }
  jacobian->bottomRows(3) = ma * tip.jacobian().bottomRows<3>() + mb * other.jacobian().bottomRows<3>();
}

}  // namespace legible
