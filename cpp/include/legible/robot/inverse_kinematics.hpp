// Inverse kinematics of one tip of a RobotModel: damped least squares (Levenberg-Marquardt with
// adaptive damping) on the geometric Jacobian, clamped to the joint limits, with seeded random
// restarts. The goal configurations of the planners come from here.
#pragma once

#include <cstdint>
#include <optional>

#include "legible/robot/robot_model.hpp"

namespace legible {

/// Options of solveIk.
struct IkOptions {
  int tip = 0;                        ///< index into RobotModel::tips()
  bool position_only = false;         ///< ignore the target orientation
  /// Caps that bound one call (a WAM attempt takes ~0.1 ms; 1e4 restarts x 1e4 iterations would
  /// already be minutes).
  static constexpr int kMaxRestarts = 10000;
  static constexpr int kMaxIterations = 10000;
  int max_restarts = 20;              ///< random restarts after the first attempt
  std::uint64_t seed = 0;             ///< seeds the std::mt19937_64 of the restarts
  double position_tolerance = 1e-5;   ///< metres
  double orientation_tolerance = 1e-4;  ///< radians (angle of the residual rotation)
  int max_iterations = 150;           ///< per attempt
  /// Wall-time budget (s) of the whole call, checked at every iteration; 0: none (the restart
  /// and iteration caps bound it). The best configuration so far comes back when it runs out.
  double time_limit = 0.0;
  /// First attempt starts here (clamped to the limits); otherwise at the middle of the limits.
  std::optional<Vector> initial_guess;
};

/// Outcome of solveIk: the best configuration found (the first that met the tolerances, or the
/// one with the smallest error), its errors and the iterations spent over all attempts.
struct IkResult {
  bool success = false;
  Vector q;
  double position_error = 0.0;     ///< |p_target - p(q)| in metres
  double orientation_error = 0.0;  ///< angle of R_target R(q)^T in radians (0 if position_only)
  int iterations = 0;
  int attempts = 0;
  bool time_limit_reached = false;  ///< stopped by IkOptions::time_limit before success
};

/// Solves for a configuration within the joint limits whose tip pose matches `target` (world
/// frame, i.e. the model's base frame). Deterministic for a given seed. Throws InvalidArgument
/// for a non-finite target, a tip index out of range, non-positive tolerances or iterations, a
/// negative restart count or time limit, or an initial guess of the wrong length. Failure to reach the
/// tolerances is reported by success = false, not by an exception.
IkResult solveIk(const RobotModel& model, const Pose& target, const IkOptions& options = {});

}  // namespace legible
