#include "legible/chomp/goal_region_choice.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "legible/world/collision_checker.hpp"
#include "numpy_compatible_rng.hpp"

namespace legible {

std::optional<Vector> chooseGoalRegionConfiguration(const GoalRegionConstraint& region, const ScenePtr& scene,
                                                    const Vector& start, std::uint64_t seed, int attempts) {
  const RobotModel& robot = *region.robot();
  if (start.size() > 0) robot.checkConfiguration(start, "start", false);
  if (attempts < 0) throw InvalidArgument("attempts must be >= 0, got " + std::to_string(attempts));
  constexpr double kPi = 3.14159265358979323846;
  const Vector lower = robot.lowerLimits(), upper = robot.upperLimits();
  const Vector low = lower.cwiseMax(-kPi).cwiseMin(kPi), high = upper.cwiseMax(-kPi).cwiseMin(kPi);
  std::vector<Vector> starts;
  if (start.size() > 0) starts.push_back(start);
  // numpy.random.default_rng(seed).uniform(low, high), attempts times: the draws of the
  // Python policy this replaces, so its choices stay the same.
  detail::NumpyCompatibleRng rng(seed);
  const Vector range = high - low;
  for (int a = 0; a < attempts; ++a) {
    Vector q(robot.dof());
    for (int j = 0; j < robot.dof(); ++j) q[j] = low[j] + range[j] * rng.uniform();
    starts.push_back(q);
  }
  CollisionChecker checker(region.robot(), scene ? scene : std::make_shared<const Scene>());
  std::optional<Vector> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Vector& s : starts) {
    const std::optional<Vector> q = solveGoalRegionIk(region, s.cwiseMax(lower).cwiseMin(upper));
    if (!q || checker.inCollision(*q)) continue;
    if (start.size() == 0) return q;
    const double d = (*q - start).norm();
    if (d < best_distance) best_distance = d, best = q;
  }
  return best;
}

}  // namespace legible
