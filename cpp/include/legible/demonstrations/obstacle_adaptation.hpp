// Adaptation among obstacles (thesis §5.2.3). The obstacle-free adaptation (Eq. 5.1) can cross
// an obstacle; CHOMP then trades its prior ||xi - xi_D||_M^2 (AdaptationPriorCost) against
// alpha U_obs. The solve starts from the obstacle-free adaptation, which minimises the prior, so
// without obstacles in reach it returns that adaptation unchanged.
#pragma once

#include "legible/chomp/chomp_solver.hpp"
#include "legible/core/types.hpp"
#include "legible/norms/trajectory_norm.hpp"

namespace legible {

/// CHOMP on 1/2 ||xi - demo||_M^2 + alpha U_obs from adapt(demo, start, goal, norm), with the
/// prior's step metric (AdaptationPriorCost::stepMetric). `demo` is (N, dof) for the robot's
/// dof; `norm` has N waypoints. Throws InvalidArgument naming the argument on a null robot or
/// a demo of another width (adapt() checks the rest).
Result adaptWithObstacles(const RobotModelPtr& robot, const ScenePtr& scene, const Trajectory& demo,
                          const Vector& start, const Vector& goal, const TrajectoryNorm& norm,
                          const ChompOptions& options = {});

}  // namespace legible
