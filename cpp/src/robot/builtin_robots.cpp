#include "legible/robot/builtin_robots.hpp"

#include <cmath>
#include <sstream>

#include "legible/embedded_wam7_urdf.hpp"
#include "legible/core/errors.hpp"

namespace legible::robots {
namespace {

void requirePositive(double v, const std::string& what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw InvalidArgument(what + " must be positive and finite, got " + std::to_string(v));
}

std::ostringstream xmlStream() {
  std::ostringstream s;
  s.precision(17);
  return s;
}

}  // namespace

std::string pointRobotUrdf(int dim, double radius, double bound) {
  if (dim != 2 && dim != 3)
    throw InvalidArgument("point robot dim must be 2 or 3, got " + std::to_string(dim));
  requirePositive(radius, "point robot radius");
  requirePositive(bound, "point robot bound");
  const char* axes[] = {"x", "y", "z"};
  const char* vec[] = {"1 0 0", "0 1 0", "0 0 1"};
  auto s = xmlStream();
  s << "<?xml version=\"1.0\"?>\n<robot name=\"point" << dim << "d\">\n  <link name=\"base\"/>\n";
  std::string parent = "base";
  for (int i = 0; i < dim; ++i) {
    const std::string child = i + 1 == dim ? "point" : std::string("slider_") + axes[i];
    s << "  <joint name=\"" << axes[i] << "\" type=\"prismatic\">\n"
      << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n"
      << "    <axis xyz=\"" << vec[i] << "\"/>\n"
      << "    <limit lower=\"" << -bound << "\" upper=\"" << bound
      << "\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n";
    if (i + 1 < dim) s << "  <link name=\"" << child << "\"/>\n";
    parent = child;
  }
  s << "  <link name=\"point\">\n    <collision>\n      <geometry><sphere radius=\"" << radius
    << "\"/></geometry>\n    </collision>\n  </link>\n</robot>\n";
  return s.str();
}

RobotModelPtr pointRobot(int dim, double radius, double bound) {
  return std::make_shared<const RobotModel>(
      RobotModel::fromUrdfString(pointRobotUrdf(dim, radius, bound), "base", {"point"}));
}

std::string planarArmUrdf(const std::vector<double>& link_lengths, double link_radius) {
  if (link_lengths.empty()) throw InvalidArgument("planar arm link_lengths must not be empty");
  for (std::size_t i = 0; i < link_lengths.size(); ++i)
    requirePositive(link_lengths[i], "planar arm link_lengths[" + std::to_string(i) + "]");
  requirePositive(link_radius, "planar arm link_radius");
  auto s = xmlStream();
  const int n = static_cast<int>(link_lengths.size());
  s << "<?xml version=\"1.0\"?>\n<robot name=\"planar_arm" << n << "\">\n  <link name=\"base\"/>\n";
  std::string parent = "base";
  double offset = 0.0;  // where this joint sits along the parent's x axis
  for (int i = 0; i < n; ++i) {
    const std::string child = "link" + std::to_string(i + 1);
    const double L = link_lengths[i];
    s << "  <joint name=\"joint" << i + 1 << "\" type=\"revolute\">\n"
      << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n"
      << "    <origin xyz=\"" << offset << " 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>\n"
      << "    <limit lower=\"" << -M_PI << "\" upper=\"" << M_PI
      << "\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n"
      << "  <link name=\"" << child << "\">\n    <collision>\n"
      << "      <origin xyz=\"" << 0.5 * L << " 0 0\" rpy=\"0 " << M_PI / 2 << " 0\"/>\n"
      << "      <geometry><cylinder radius=\"" << link_radius << "\" length=\"" << L
      << "\"/></geometry>\n    </collision>\n  </link>\n";
    parent = child;
    offset = L;
  }
  s << "  <joint name=\"tip_joint\" type=\"fixed\">\n    <parent link=\"" << parent
    << "\"/>\n    <child link=\"tip\"/>\n    <origin xyz=\"" << offset
    << " 0 0\" rpy=\"0 0 0\"/>\n  </joint>\n  <link name=\"tip\"/>\n</robot>\n";
  return s.str();
}

RobotModelPtr planarArm(const std::vector<double>& link_lengths, double link_radius) {
  return std::make_shared<const RobotModel>(
      RobotModel::fromUrdfString(planarArmUrdf(link_lengths, link_radius), "base", {"tip"}));
}

std::string wam7Urdf() { return detail::kWam7Urdf; }

RobotModelPtr wam7() {
  if (std::string(detail::kWam7Urdf).empty())
    throw ModelError("the WAM URDF was not embedded: re-run CMake after python/legible/data/wam7.urdf exists");
  // The upper arm swings over the shoulder housing: on the real arm the two cannot meet, but
  // the primitive cylinders touch with the arm horizontal (joint 2 at +-pi/2), so the pair is off.
  RobotModelOptions options;
  options.disabled_collision_pairs = {{"wam_link1", "wam_link3"}};
  return std::make_shared<const RobotModel>(
      RobotModel::fromUrdfString(detail::kWam7Urdf, "wam_base", {"wam_hand"}, options));
}

}  // namespace legible::robots
