#include "legible/functional/goal_sampler.hpp"

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "legible/robot/inverse_kinematics.hpp"

namespace legible {

RowMatrix sampleGoalConfigurations(CollisionChecker& checker, const GoalRegion& region,
                                   const Vector& near, const GoalSamplingOptions& options) {
  const RobotModel& robot = checker.robot();
  region.validate();
  if (options.samples < 1)
    throw InvalidArgument("goal samples must be >= 1, got " + std::to_string(options.samples));
  if (options.samples > GoalSamplingOptions::kMaxSamples || options.attempts > GoalSamplingOptions::kMaxAttempts)
    throw InvalidArgument("goal samples / attempts must be at most " +
                          std::to_string(GoalSamplingOptions::kMaxSamples) + " / " +
                          std::to_string(GoalSamplingOptions::kMaxAttempts) + ", got " +
                          std::to_string(options.samples) + " / " + std::to_string(options.attempts));
  if (!(options.time_limit >= 0.0))
    throw InvalidArgument("goal sampling time_limit must be >= 0, got " + std::to_string(options.time_limit));
  if (options.attempts < options.samples)
    throw InvalidArgument("goal attempts must be >= samples (" + std::to_string(options.samples) +
                          "), got " + std::to_string(options.attempts));
  if (options.tip < 0 || options.tip >= static_cast<int>(robot.tips().size()))
    throw InvalidArgument("tip must be in [0, " + std::to_string(robot.tips().size()) + "), got " +
                          std::to_string(options.tip));
  robot.checkConfiguration(near, "start", true);
  std::vector<Vector> found;
  if (region.empty()) return RowMatrix(0, robot.dof());
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  KinematicsData data(robot);
  const int tip_link = robot.tips()[options.tip];
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto out_of_time = [&] { return options.time_limit > 0.0 && elapsed() >= options.time_limit; };
  for (int attempt = 0; attempt < options.attempts && static_cast<int>(found.size()) < options.samples &&
                        !out_of_time();
       ++attempt) {
    Eigen::Matrix<double, 6, 1> u;
    for (int a = 0; a < 6; ++a) u[a] = unit(rng);
    IkOptions ik;
    ik.tip = options.tip;
    ik.seed = rng();
    ik.initial_guess = near;
    if (options.time_limit > 0.0) ik.time_limit = std::max(1e-9, options.time_limit - elapsed());  // IK restarts too
    const IkResult solution = solveIk(robot, region.sample(u), ik);
    if (!solution.success) continue;
    forwardKinematics(robot, data, solution.q);
    if (!region.contains(data.link_poses[tip_link], 1e-4)) continue;
    if (checker.inCollision(solution.q)) continue;
    bool duplicate = false;
    for (const auto& q : found) duplicate = duplicate || (q - solution.q).norm() < 1e-6;
    if (!duplicate) found.push_back(solution.q);
  }
  RowMatrix goals(static_cast<Eigen::Index>(found.size()), robot.dof());
  for (std::size_t i = 0; i < found.size(); ++i) goals.row(static_cast<Eigen::Index>(i)) = found[i].transpose();
  return goals;
}

}  // namespace legible
