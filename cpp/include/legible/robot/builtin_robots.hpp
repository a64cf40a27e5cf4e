// Built-in robots. Each is generated as URDF text and parsed like any user robot, so they share
// one code path with RobotModel::fromUrdfString.
#pragma once

#include <string>
#include <vector>

#include "legible/robot/robot_model.hpp"

namespace legible::robots {

/// URDF text of a point robot: prismatic joints x, y (and z) from link "base" to link "point",
/// limits [-bound, bound], one collision sphere of `radius` on "point". Configuration =
/// position. Throws InvalidArgument unless dim is 2 or 3 and radius, bound are positive.
std::string pointRobotUrdf(int dim, double radius = 0.05, double bound = 10.0);
/// The point robot of pointRobotUrdf (base "base", tip "point").
RobotModelPtr pointRobot(int dim, double radius = 0.05, double bound = 10.0);

/// URDF text of a planar arm: revolute joints about z with limits [-pi, pi], link i a cylinder
/// of `link_radius` along its x axis of length link_lengths[i], links "base", "link1".."linkN"
/// and the tip "tip" at the end of the last link. Throws InvalidArgument for no links,
/// non-positive or non-finite lengths or radius.
std::string planarArmUrdf(const std::vector<double>& link_lengths, double link_radius = 0.03);
/// The planar arm of planarArmUrdf (base "base", tip "tip").
RobotModelPtr planarArm(const std::vector<double>& link_lengths, double link_radius = 0.03);

/// The project's Barrett WAM (python/legible/data/wam7.urdf, embedded at build time): base
/// "wam_base", links "wam_link1".."wam_link7", tip "wam_hand" (0.13 m past the flange).
RobotModelPtr wam7();
/// The WAM URDF text.
std::string wam7Urdf();

}  // namespace legible::robots
