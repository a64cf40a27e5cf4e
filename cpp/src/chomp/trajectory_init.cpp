#include "legible/chomp/trajectory_init.hpp"

namespace legible {

Trajectory straightLine(const Vector& start, const Vector& goal, int n_waypoints) {
  if (n_waypoints < 2)
    throw InvalidArgument("n_waypoints must be >= 2, got " + std::to_string(n_waypoints));
  requireFinite(start, "start");
  requireVector(goal, start.size(), "goal");
  Trajectory xi(n_waypoints, start.size());
  for (int i = 0; i < n_waypoints; ++i) {
    const double t = static_cast<double>(i) / (n_waypoints - 1);
    xi.row(i) = ((1.0 - t) * start + t * goal).transpose();
  }
  return xi;
}

}  // namespace legible
