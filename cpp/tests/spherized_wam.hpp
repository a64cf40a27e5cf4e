// The WAM with its body spheres as its only collision geometry (a spherized URDF written from
// robots::wam7()'s spheres), shared by the sphere-checker and collision-model suites.
#pragma once

#include <regex>
#include <sstream>
#include <string>

#include "legible/robot/builtin_robots.hpp"

namespace legible::test {

inline RobotModelPtr spherizedWam() {
  const RobotModelPtr wam = robots::wam7();
  std::string xml = std::regex_replace(robots::wam7Urdf(), std::regex("<collision>[\\s\\S]*?</collision>"), "");
  for (const auto& link : wam->links()) {
    std::ostringstream spheres;
    spheres.precision(17);
    for (const auto& s : wam->bodySpheres()) {
      if (wam->links()[s.link].name != link.name) continue;
      spheres << "<collision><origin xyz=\"" << s.center.x() << " " << s.center.y() << " " << s.center.z()
              << "\"/><geometry><sphere radius=\"" << s.radius << "\"/></geometry></collision>";
    }
    const std::string open = "<link name=\"" + link.name + "\">";
    const auto at = xml.find(open);
    if (at != std::string::npos) xml.insert(at + open.size(), spheres.str());
  }
  RobotModelOptions options;
  options.disabled_collision_pairs = {{"wam_link1", "wam_link3"}};
  return std::make_shared<const RobotModel>(RobotModel::fromUrdfString(xml, "wam_base", {"wam_hand"}, options));
}

}  // namespace legible::test
