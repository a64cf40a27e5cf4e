#include "legible/world/world_scenes.hpp"

#include <random>

namespace legible {

Scene tableClutterScene(int n_clutter, std::uint32_t seed) {
  if (n_clutter < 0)
    throw InvalidArgument("n_clutter must be non-negative, got " + std::to_string(n_clutter));
  constexpr double kTop = -0.25;
  Scene scene;
  Pose table = Pose::Identity();
  table.translation() = Eigen::Vector3d(0.75, 0.0, kTop - 0.025);
  scene.addBox({0.8, 1.2, 0.05}, table, "table");
  // mt19937 output is specified by the standard; the distributions are not, so map it here.
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (rng() / 4294967296.0); };
  for (int k = 0; k < n_clutter; ++k) {
    Pose pose = Pose::Identity();
    const double x = uniform(0.42, 1.08), y = uniform(-0.52, 0.52);
    const std::string name = "clutter_" + std::to_string(k);
    if (k % 2 == 0) {
      const Eigen::Vector3d size(uniform(0.05, 0.15), uniform(0.05, 0.15), uniform(0.08, 0.25));
      pose.linear() = Eigen::AngleAxisd(uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      pose.translation() = Eigen::Vector3d(x, y, kTop + 0.5 * size.z());
      scene.addBox(size, pose, name);
    } else {
      const double radius = uniform(0.03, 0.05), height = uniform(0.10, 0.30);
      pose.translation() = Eigen::Vector3d(x, y, kTop + 0.5 * height);
      scene.addCylinder(radius, height, pose, name);
    }
  }
  return scene;
}

}  // namespace legible
