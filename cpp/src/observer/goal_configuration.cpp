#include "legible/observer/goal_configuration.hpp"

#include <algorithm>
#include <cmath>

#include "legible/robot/inverse_kinematics.hpp"

namespace legible {

Vector goalConfiguration(const Observer& observer, int goal_index, const Vector& start, std::uint64_t seed) {
  observer.checkGoalIndex(goal_index);
  const Vector goal = observer.userGoals().row(goal_index).transpose();
  if (observer.model().isIdentity()) return goal;
  const auto* ws = dynamic_cast<const WorkspaceObservation*>(&observer.model());
  if (!ws) throw InvalidArgument("goal configuration: the observer's space '" + observer.model().space() +
                                 "' has no inverse kinematics");
  const RobotModel& robot = ws->robot();
  if (start.size() != 0) {
    requireVector(start, robot.dof(), "start");
  }
  const auto& tips = robot.tips();
  const auto tip = std::find(tips.begin(), tips.end(), ws->link());
  if (tip == tips.end())
    throw InvalidArgument("goal configuration: the observed link is not a tip of the robot (IK solves for tips)");
  if (ws->point().norm() != 0.0)
    throw InvalidArgument("goal configuration: the observed point is off the link origin (IK targets the origin)");
  IkOptions options;
  options.position_only = !ws->observesOrientation();
  options.seed = seed;
  options.tip = static_cast<int>(tip - tips.begin());
  if (start.size() != 0) options.initial_guess = start;
  Pose target = Pose::Identity();
  target.translation() = goal.head<3>();
  IkResult ik;
  if (ws->observesOrientation()) {
    // The goal fixes where the link axis points, not the roll about it: full-pose IK for rolls
    // k * 45 degrees about the goal's axis, the first that solves wins.
    const Eigen::Vector3d direction = goal.segment<3>(3).normalized();
    const Eigen::Matrix3d align = Eigen::Quaterniond::FromTwoVectors(ws->axis(), direction).toRotationMatrix();
    for (int k = 0; k < 8 && !ik.success; ++k) {
      target.linear() = Eigen::AngleAxisd(k * M_PI / 4.0, direction).toRotationMatrix() * align;
      ik = solveIk(robot, target, options);
    }
  } else {
    ik = solveIk(robot, target, options);
  }
  if (!ik.success)
    throw PlanningError("no IK solution reaches goal position (" + std::to_string(goal(0)) + ", " +
                        std::to_string(goal(1)) + ", " + std::to_string(goal(2)) + ")" +
                        (ws->observesOrientation() ? " with the goal's axis direction" : "") + " (error " +
                        std::to_string(ik.position_error) + " m, " + std::to_string(ik.orientation_error) + " rad)");
  Vector q = ik.q;
  const auto& extra = ws->extraJoints();
  if (extra.empty()) return q;
  const Eigen::Index first_extra = ws->observesOrientation() ? 6 : 3;
  for (std::size_t k = 0; k < extra.size(); ++k) q(extra[k]) = goal(first_extra + static_cast<Eigen::Index>(k));
  KinematicsData data(robot);
  forwardKinematics(robot, data, q);
  const double moved = (data.link_poses[ws->link()].translation() - goal.head<3>()).norm();
  if (moved > 10.0 * options.position_tolerance)
    throw PlanningError("goal configuration: setting the extra joints to the goal's values moves the observed "
                        "point " + std::to_string(moved) + " m off the goal position");
  return q;
}

}  // namespace legible
