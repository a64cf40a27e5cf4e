#include "legible/demonstrations/obstacle_adaptation.hpp"

#include <memory>
#include <string>

#include "legible/core/errors.hpp"
#include "legible/demonstrations/adaptation_prior_cost.hpp"
#include "legible/demonstrations/hilbert_adaptation.hpp"
#include "legible/robot/robot_model.hpp"

namespace legible {

Result adaptWithObstacles(const RobotModelPtr& robot, const ScenePtr& scene, const Trajectory& demo,
                          const Vector& start, const Vector& goal, const TrajectoryNorm& norm,
                          const ChompOptions& options) {
  if (!robot) throw InvalidArgument("robot must not be None");
  if (demo.cols() != robot->dof())
    throw InvalidArgument("demo must have " + std::to_string(robot->dof()) +
                          " columns (the robot's dof), got " + std::to_string(demo.cols()));
  ChompProblem problem;
  problem.robot = robot;
  problem.scene = scene;
  problem.initial = adapt(demo, start, goal, norm);
  auto prior = std::make_shared<AdaptationPriorCost>(norm, demo);
  problem.metric = prior->stepMetric();
  problem.prior = prior;
  return solveChomp(problem, options);
}

}  // namespace legible
