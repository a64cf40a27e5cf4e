#include "legible/observer/legibility_cost.hpp"

namespace legible {

LegibilityCost::LegibilityCost(ObserverPtr observer, int goal_index)
    : LegibilityCost(observer, goal_index, observer ? observer->weighting() : TimeWeighting{}) {}

LegibilityCost::LegibilityCost(ObserverPtr observer, int goal_index, TimeWeighting weighting)
    : observer_(std::move(observer)), goal_(goal_index), weighting_(std::move(weighting)) {
  if (!observer_) throw InvalidArgument("observer must not be null");
  observer_->checkGoalIndex(goal_index);
}

double LegibilityCost::value(const Trajectory& trajectory) {
  observer_->infer(trajectory, ws_, false);
  const Vector f = weighting_.normalized(static_cast<int>(trajectory.rows()));
  return -f.dot(ws_.p.col(goal_));
}

double LegibilityCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient) {
  observer_->infer(trajectory, ws_, true);
  const Vector f = weighting_.normalized(static_cast<int>(trajectory.rows()));
  // d(-sum_i f_i P_iR) / d log P_iG = -f_i P_iR [G == R]
  dlogp_.setZero(trajectory.rows(), observer_->numGoals());
  dlogp_.col(goal_) = -(f.array() * ws_.p.col(goal_).array()).matrix();
  observer_->backpropagate(trajectory, ws_, dlogp_, gradient);
  return -f.dot(ws_.p.col(goal_));
}

}  // namespace legible
