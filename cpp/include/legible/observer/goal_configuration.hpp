// goalConfiguration: where a planner ends for goal `goal_index` of an Observer, decided in one
// place. The observer's goals are what it watches; the planner needs a configuration:
//   configuration observer   the goal itself (it is a configuration);
//   end-effector / camera    a configuration whose observed link reaches the goal's 3-D world
//                            position (position-only IK, solveIk, first attempt from `start`,
//                            then seeded restarts), with the goal's extra-joint values (e.g. a
//                            hand aperture, Figs. 8.3-8.4) written into their joints; that must
//                            leave the observed point where IK put it.
// Orientation is not part of these observers' goals (a tip pose or goal region is a planner
// target: python/legible/goals.py solves 6-D IK for those).
#pragma once

#include <cstdint>

#include "legible/observer/observer.hpp"

namespace legible {

/// Throws InvalidArgument for an index out of range, a `start` of the wrong size or not finite,
/// an observed link that is not one of the robot's tips (IK solves for tips) or an observed
/// point off the link origin; PlanningError when IK does not reach the goal position (1e-5 m)
/// or the extra joints move the observed point.
Vector goalConfiguration(const Observer& observer, int goal_index, const Vector& start, std::uint64_t seed = 0);

}  // namespace legible
