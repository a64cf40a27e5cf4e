// GoalPredictor: what the robot believes the teleoperator wants (thesis §8.4). The robot watches
// the user's ongoing input trajectory, from the start S to the current input U at time
// fraction t, and answers P(G | xi_{S->U}) for each candidate goal. Three predictors:
//
// - ObserverGoalPredictor: the legibility formalism's own inference (Eq. 3.18) run on the
//   user instead of the robot (§8.4: "we use the same algorithm to enable the robot to infer
//   the user's goal"). It is a thin adapter over an existing legible::Observer: it observes
//   S and U with the observer's ObservationModel and combines the observer's own value
//   function V_G(y, t) and prior as Eq. 3.18 does,
//       log P(G | xi_{S->U}) = log P(G) + V_G(S, 0) - V_G(U, t) - logsumexp_H(...).
//   For the observer's quadratic C the snippet's cost cancels in the normalisation, so only
//   S and the current point matter, not the path between them; the result equals
//   Observer::goalProbabilities at the waypoint that sits at U and t (tested).
//   Occluders are ignored: the robot always sees the input it is given.
// - AmnesicGoalPredictor: the thesis's baseline of §8.4.3, which always picks the goal whose
//   workspace position is closest to the tip at U (ties share the mass).
// - KnownGoalPredictor: the robot is told the goal (the study's "right" conditions).
//
// Predictors keep per-call scratch buffers (FK frames), so one predictor serves one thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "legible/observer/observer.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/core/types.hpp"

namespace legible::teleop {

class GoalPredictor {
 public:
  virtual ~GoalPredictor() = default;
  virtual std::string name() const = 0;
  virtual int numGoals() const = 0;
  /// Entries of a configuration the predictor reads.
  virtual int configurationDim() const = 0;
  /// P(G | xi_{S->U}) into `probabilities` (numGoals() entries, summing to 1). `t` in [0, 1)
  /// is the fraction of the observer's assumed duration that has elapsed. start and current
  /// have configurationDim() finite entries (checked by the caller, TeleopController).
  virtual void predict(const Eigen::Ref<const Vector>& start, const Eigen::Ref<const Vector>& current,
                       double t, Eigen::Ref<Vector> probabilities) = 0;
};

using GoalPredictorPtr = std::shared_ptr<GoalPredictor>;

/// Eq. 3.18 through an existing Observer (configuration, end-effector or camera space).
class ObserverGoalPredictor : public GoalPredictor {
 public:
  /// Throws InvalidArgument for a null observer.
  explicit ObserverGoalPredictor(ObserverPtr observer);
  std::string name() const override { return "observer"; }
  int numGoals() const override { return observer_->numGoals(); }
  int configurationDim() const override { return observer_->configurationDim(); }
  /// Throws InvalidArgument unless 0 <= t < 1.
  void predict(const Eigen::Ref<const Vector>& start, const Eigen::Ref<const Vector>& current, double t,
               Eigen::Ref<Vector> probabilities) override;
  const Observer& observer() const { return *observer_; }

 private:
  ObserverPtr observer_;
  std::unique_ptr<ObservationScratch> scratch_;
  Vector y_start_, y_, world_, log_prior_;
};

/// Closest goal to the tip in workspace distance (the amnesic prediction of §8.4.3).
class AmnesicGoalPredictor : public GoalPredictor {
 public:
  /// `goal_positions`: (n_goals, 3) world positions; `tip`: link index (-1 = the first tip).
  /// Throws InvalidArgument for a null robot, no goals, a wrong shape or a bad link.
  AmnesicGoalPredictor(RobotModelPtr robot, const RowMatrix& goal_positions, int tip = -1);
  std::string name() const override { return "amnesic"; }
  int numGoals() const override { return static_cast<int>(goals_.rows()); }
  int configurationDim() const override { return robot_->dof(); }
  void predict(const Eigen::Ref<const Vector>& start, const Eigen::Ref<const Vector>& current, double t,
               Eigen::Ref<Vector> probabilities) override;

 private:
  RobotModelPtr robot_;
  RowMatrix goals_;
  int tip_;
  KinematicsData data_;
};

/// The robot knows the goal: all mass on `goal`.
class KnownGoalPredictor : public GoalPredictor {
 public:
  /// Throws InvalidArgument unless n_goals >= 1, 0 <= goal < n_goals and dof >= 1.
  KnownGoalPredictor(int n_goals, int goal, int dof);
  std::string name() const override { return "known"; }
  int numGoals() const override { return n_goals_; }
  int configurationDim() const override { return dof_; }
  void predict(const Eigen::Ref<const Vector>& start, const Eigen::Ref<const Vector>& current, double t,
               Eigen::Ref<Vector> probabilities) override;

 private:
  int n_goals_, goal_, dof_;
};

}  // namespace legible::teleop
