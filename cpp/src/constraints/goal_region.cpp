#include "legible/constraints/goal_region.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "tip_frame.hpp"

namespace legible {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct GoalRegionWorkspace : ConstraintWorkspace {
  detail::TipFrame tip;
  Vector q, value;
  std::vector<ConstraintKind> kind;
  RowMatrix jacobian;
  explicit GoalRegionWorkspace(const detail::TipFrame& frame) : tip(frame) {}
};

Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

Eigen::Matrix3d fromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

void GoalRegion::validate() const {
  if (!pose.matrix().allFinite()) throw InvalidArgument("goal region pose contains NaN or inf");
  if (!offset.matrix().allFinite()) throw InvalidArgument("goal region offset contains NaN or inf");
  if (bounds.hasNaN()) throw InvalidArgument("goal region bounds (6, 2) contain NaN");
  for (int a = 3; a < 6; ++a)
    for (int c = 0; c < 2; ++c)
      if (std::isfinite(bounds(a, c)) && std::abs(bounds(a, c)) > kPi + 1e-9)
        throw InvalidArgument("goal region rotation bounds (rows 3..5) must lie in [-pi, pi]");
}

bool GoalRegion::empty() const {
  for (int a = 0; a < 6; ++a)
    if (bounds(a, 0) > bounds(a, 1)) return true;
  return false;
}

bool GoalRegion::freeRotation(int axis) const {
  // Bounds written with a rounded pi (+-3.14159 spans 2 pi - 5.3e-6) mean the whole circle; as
  // inequality rows they would leave a sliver around +-pi, where the wrapped angle jumps, that
  // IK and the projections cannot meet.
  return axis >= 3 && bounds(axis, 1) - bounds(axis, 0) >= 2 * kPi - kFullCircleSlack;
}

Eigen::Matrix<double, 6, 1> GoalRegion::displacement(const Pose& tip) const {
  const Pose w = pose.inverse() * tip * offset.inverse();
  Eigen::Matrix<double, 6, 1> d;
  d.head<3>() = w.translation();
  d.tail<3>() = rollPitchYaw(w.linear());
  return d;
}

double GoalRegion::distance(const Pose& tip) const {
  const auto d = displacement(tip);
  double worst = 0.0;
  for (int a = 0; a < 6; ++a) {
    if (freeRotation(a)) continue;
    worst = std::max({worst, d[a] - bounds(a, 1), bounds(a, 0) - d[a]});
  }
  return worst;
}

bool GoalRegion::contains(const Pose& tip, double tolerance) const {
  return !empty() && distance(tip) <= tolerance;
}

Pose GoalRegion::sample(const Eigen::Matrix<double, 6, 1>& u) const {
  Eigen::Matrix<double, 6, 1> d;
  for (int a = 0; a < 6; ++a) {
    const double lo = bounds(a, 0), hi = bounds(a, 1);
    if (freeRotation(a)) d[a] = -kPi + 2 * kPi * u[a];
    else if (std::isfinite(lo) && std::isfinite(hi)) d[a] = lo + (hi - lo) * u[a];
    else if (std::isfinite(lo)) d[a] = std::max(lo, 0.0);
    else if (std::isfinite(hi)) d[a] = std::min(hi, 0.0);
    else d[a] = 0.0;
  }
  Pose w = Pose::Identity();
  w.translation() = d.head<3>();
  w.linear() = fromRollPitchYaw(d[3], d[4], d[5]);
  return pose * w * offset;
}

GoalRegionConstraint::GoalRegionConstraint(RobotModelPtr robot, GoalRegion region,
                                           const std::string& link, const Pose& tip_offset)
    : region_(std::move(region)) {
  region_.validate();
  // The constrained frame w = link * tip_offset * region.offset^-1 is fixed to the link.
  tip_ = std::make_shared<detail::TipFrame>(std::move(robot), link,
                                            tip_offset * region_.offset.inverse());
  for (int a = 0; a < 6; ++a) {
    const double lo = region_.bounds(a, 0), hi = region_.bounds(a, 1);
    if (region_.freeRotation(a)) continue;
    if (lo == hi) {
      rows_.push_back({a, lo, 1.0, ConstraintKind::Equality});
      continue;
    }
    if (std::isfinite(hi)) rows_.push_back({a, hi, 1.0, ConstraintKind::Inequality});
    if (std::isfinite(lo)) rows_.push_back({a, lo, -1.0, ConstraintKind::Inequality});
  }
}

std::unique_ptr<ConstraintWorkspace> GoalRegionConstraint::makeWorkspace() const {
  return std::make_unique<GoalRegionWorkspace>(*tip_);
}

const RobotModel* GoalRegionConstraint::robotModel() const { return &tip_->robot(); }

const RobotModelPtr& GoalRegionConstraint::robot() const { return tip_->robotPtr(); }

int GoalRegionConstraint::size(const FreeRows& free) const {
  tip_->checkDof(free.dof, name());
  if (!free.goalFree())
    throw InvalidArgument("goal_region constrains the goal, so the last waypoint must be free "
                          "(a goal set)");
  return rows();
}

Pose GoalRegionConstraint::tipPose(const Eigen::Ref<const Vector>& q) const {
  detail::TipFrame tip(*tip_);
  tip.updatePose(q);
  return tip.pose() * region_.offset;
}

void GoalRegionConstraint::evaluateConfiguration(const Eigen::Ref<const Vector>& q, Vector& value,
                                                 std::vector<ConstraintKind>& kind,
                                                 RowMatrix* jacobian,
                                                 ConstraintWorkspace& workspace) const {
  detail::TipFrame& tip = workspaceAs<GoalRegionWorkspace>(workspace, "GoalRegionConstraint").tip;
  if (jacobian) tip.update(q); else tip.updatePose(q);
  const Pose w = region_.pose.inverse() * tip.pose();
  Eigen::Matrix<double, 6, 1> d;
  d.head<3>() = w.translation();
  const Eigen::Vector3d rpy = rollPitchYaw(w.linear());
  d.tail<3>() = rpy;
  const int k = rows();
  value.resize(k);
  kind.resize(k);
  for (int r = 0; r < k; ++r) {
    const Row& row = rows_[r];
    value[r] = row.sign * (d[row.axis] - row.bound);
    kind[r] = row.kind;
  }
  if (!jacobian) return;
  // d(position in region frame) = R0^T v; d(rpy) = E^-1 R0^T w, with E mapping rpy rates to
  // the angular velocity for R = Rz Ry Rx.
  const Eigen::Matrix3d r0t = region_.pose.linear().transpose();
  const double cp = std::cos(rpy[1]), sp = std::sin(rpy[1]);
  const double cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  Eigen::Matrix3d e;
  e << cy * cp, -sy, 0, sy * cp, cy, 0, -sp, 0, 1;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jd(6, tip.robot().dof());
  jd.topRows<3>() = r0t * tip.jacobian().topRows<3>();
  jd.bottomRows<3>() = e.inverse() * (r0t * tip.jacobian().bottomRows<3>());
  jacobian->resize(k, tip.robot().dof());
  for (int r = 0; r < k; ++r) jacobian->row(r) = rows_[r].sign * jd.row(rows_[r].axis);
}

void GoalRegionConstraint::evaluate(const Trajectory& trajectory, const FreeRows& free,
                                    ConstraintBlock& out, ConstraintWorkspace& workspace) const {
  size(free);
  auto& w = workspaceAs<GoalRegionWorkspace>(workspace, "GoalRegionConstraint");
  w.q = trajectory.row(free.last).transpose();
  evaluateConfiguration(w.q, w.value, w.kind, &w.jacobian, w);
  out.value = w.value;
  out.kind = w.kind;
  out.clear();
  for (int r = 0; r < rows(); ++r)
    for (int j = 0; j < free.dof; ++j)
      if (w.jacobian(r, j) != 0.0) out.jacobian.emplace_back(r, free.column(free.last, j), w.jacobian(r, j));
}

std::optional<Vector> solveGoalRegionIk(const GoalRegionConstraint& constraint, const Vector& seed,
                                        int max_iterations, double tolerance) {
  const RobotModel& robot = *constraint.robotModel();
  robot.checkConfiguration(seed, "seed", false);
  if (constraint.region().empty()) return std::nullopt;
  const Vector lower = robot.lowerLimits(), upper = robot.upperLimits();
  Vector q = seed.cwiseMax(lower).cwiseMin(upper);
  Vector value;
  std::vector<ConstraintKind> kind;
  RowMatrix jacobian;
  const std::unique_ptr<ConstraintWorkspace> workspace = constraint.makeWorkspace();
  for (int it = 0; it < max_iterations; ++it) {
    constraint.evaluateConfiguration(q, value, kind, &jacobian, *workspace);
    // Only violated rows (and equalities) pull; satisfied inequalities are left alone.
    Vector error = value;
    for (Eigen::Index r = 0; r < value.size(); ++r) {
      if (kind[r] == ConstraintKind::Inequality && value[r] <= 0.0) {
        error[r] = 0.0;
        jacobian.row(r).setZero();
      }
    }
    if (error.lpNorm<Eigen::Infinity>() <= tolerance) return q;
    const double damping = 1e-4 + error.squaredNorm();
    Eigen::MatrixXd jjt = jacobian * jacobian.transpose();
    jjt.diagonal().array() += damping;
    Vector step = -jacobian.transpose() * jjt.ldlt().solve(error);
    const double longest = step.lpNorm<Eigen::Infinity>();
    if (longest > 0.3) step *= 0.3 / longest;
    q = (q + step).cwiseMax(lower).cwiseMin(upper);
  }
  constraint.evaluateConfiguration(q, value, kind, nullptr, *workspace);
  double worst = 0.0;
  for (Eigen::Index r = 0; r < value.size(); ++r)
    worst = std::max(worst, kind[r] == ConstraintKind::Equality ? std::abs(value[r]) : value[r]);
  if (worst <= tolerance) return q;
  return std::nullopt;
}

}  // namespace legible
