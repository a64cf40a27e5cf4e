// TeleopController: assistive teleoperation by policy blending (thesis §8.4), one control tick
// at a time at a fixed rate. The user's input U is a target configuration (as the skeleton
// tracking interface of §8.4.3 gives an arm configuration). At every tick, from the robot's
// current configuration Q:
//
//   1. prediction: P(G | xi_{S->U}) from the GoalPredictor (the user's ongoing input
//      trajectory, from the input at reset to U, at time fraction t = min(elapsed / horizon,
//      max_time_fraction)); the predicted goal G* is the most probable one;
//   2. robot policy: the next step of the predictable trajectory to G* from Q. The thesis's
//      study uses the policy that minimises length in configuration space, the straight line
//      from Q to G*'s goal configuration; its step is p = G*_q - Q clipped to the speed limit;
//   3. user step: u = U - Q clipped to the same speed limit (max-norm per joint, rad per tick);
//   4. confidence c (distance-based from the tip to G*'s position, or P(G*)) and alpha(c);
//   5. blended step (1 - alpha) u + alpha p (a convex blend of two steps within the speed
//      limit stays within it), clipped to the joint limits, and the segment Q -> Q + step
//      checked with the CollisionChecker; a colliding step is not taken (the tick reports
//      blocked) and the robot holds Q.
//
// Clipping preserves the direction of u and p, so the theorem of §8.4.2 carries over: unless
// the policy opposes the user adversarially, some input moves the robot (joint limits and
// obstacles are the only other ways to stand still). No allocation per tick; the controller
// owns its scratch (FK, predictor, collision checker), so use one controller per thread.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "legible/world/collision_checker.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"
#include "legible/teleop/arbitration.hpp"
#include "legible/teleop/goal_predictor.hpp"

namespace legible::teleop {

enum class ConfidenceKind {
  Distance,     ///< c = max(0, 1 - d / D), d the tip's distance to the predicted goal position
  Probability,  ///< c = P(G*)
};

struct TeleopOptions {
  double rate_hz = 100.0;            ///< control rate; one tick lasts 1 / rate_hz seconds
  double max_joint_speed = 1.0;      ///< rad/s per joint (max-norm); the step limit is speed / rate
  ConfidenceKind confidence = ConfidenceKind::Distance;
  double confidence_distance = 0.3;  ///< D (m) of the distance-based confidence
  double horizon = 4.0;              ///< s: the duration the observer assumes for a reach
  double max_time_fraction = 0.95;   ///< cap of t = elapsed / horizon (Eq. 3.18 needs t < 1)
  double collision_resolution = 0.01;  ///< rad: segment check resolution of each step
};

/// Throws InvalidArgument naming the first bad field.
void validate(const TeleopOptions& options);

/// What one tick did.
struct TickReport {
  Vector q;              ///< the configuration after the tick
  Vector u;              ///< user step (clipped U - Q)
  Vector p;              ///< robot policy step toward the predicted goal
  Vector step;           ///< the step taken (zero when blocked)
  Vector probabilities;  ///< P(G | xi_{S->U})
  int predicted_goal = -1;
  double confidence = 0.0;
  double alpha = 0.0;
  double time = 0.0;     ///< s since reset, at the end of the tick
  bool blocked = false;  ///< the blended step collided, so the robot held its configuration
};

class TeleopController {
 public:
  /// `goal_configurations` (n_goals, dof): where the robot policy leads for each goal.
  /// `goal_positions` (n_goals, 3): the goals' workspace positions for the distance-based
  /// confidence; empty = the tip's position at each goal configuration. `scene` may be null
  /// (no collision checks). Throws InvalidArgument for null pieces, shape mismatches between
  /// the goals, the predictor and the robot, goal configurations outside the joint limits,
  /// and bad options.
  TeleopController(RobotModelPtr robot, ScenePtr scene, const RowMatrix& goal_configurations,
                   GoalPredictorPtr predictor, ArbitrationPtr arbitration, TeleopOptions options = {},
                   const RowMatrix& goal_positions = RowMatrix());

  /// Starts a new episode at `start` (inside the joint limits, collision-free; InvalidArgument
  /// otherwise). The prediction's start S is `user_start` when given, else `start`.
  void reset(const Eigen::Ref<const Vector>& start, const std::optional<Vector>& user_start = std::nullopt);
  /// One control tick for user input U (dof finite entries; InvalidArgument otherwise).
  /// Throws PlanningError if reset() was never called.
  const TickReport& tick(const Eigen::Ref<const Vector>& user_input);

  const Vector& configuration() const { return q_; }
  double time() const { return time_; }
  double stepLimit() const { return step_limit_; }
  int numGoals() const { return static_cast<int>(goal_q_.rows()); }
  const RowMatrix& goalConfigurations() const { return goal_q_; }
  const RowMatrix& goalPositions() const { return goal_x_; }
  /// Tip position at q (for distances to goal positions).
  Eigen::Vector3d tipPosition(const Eigen::Ref<const Vector>& q);
  const TeleopOptions& options() const { return options_; }
  const GoalPredictor& predictor() const { return *predictor_; }
  const Arbitration& arbitration() const { return *arbitration_; }
  const RobotModel& robot() const { return *robot_; }

 private:
  void clipStep(Eigen::Ref<Vector> v) const;
  RobotModelPtr robot_;
  ScenePtr scene_;
  std::optional<CollisionChecker> checker_;
  RowMatrix goal_q_, goal_x_;
  GoalPredictorPtr predictor_;
  ArbitrationPtr arbitration_;
  TeleopOptions options_;
  KinematicsData data_;
  Vector lower_, upper_;
  Vector q_, start_;
  double time_ = 0.0;
  double step_limit_ = 0.0;
  bool started_ = false;
  TickReport report_;
};

/// The log of a fixed-rate run.
struct LoopLog {
  RowMatrix q;                    ///< (ticks + 1, dof): the configuration before the first and after every tick
  RowMatrix inputs;               ///< (ticks, dof): U per tick
  Vector alpha, confidence;       ///< per tick
  std::vector<int> predicted_goal;
  std::vector<bool> blocked;
  Vector compute_us;              ///< per tick: time spent in tick() (microseconds)
  int overruns = 0;               ///< ticks whose computation exceeded the period (realtime runs)
  int ticks = 0;                  ///< ticks run (fewer than asked when `stop` returned true)
};

/// Runs the controller for up to `ticks` ticks (>= 1): each tick asks `input(report of the
/// previous tick, or nullptr first)` for U and calls tick(U); stops early when `stop(report)`
/// returns true. With `realtime` it sleeps until each next period on a steady clock (a fixed
/// rate of options().rate_hz); otherwise it runs as fast as it can (simulation). The
/// controller must have been reset.
LoopLog runFixedRate(TeleopController& controller, const std::function<Vector(const TickReport*)>& input,
                     int ticks, bool realtime = false,
                     const std::function<bool(const TickReport&)>& stop = nullptr);

}  // namespace legible::teleop
