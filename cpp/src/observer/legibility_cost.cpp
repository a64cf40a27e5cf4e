#include "legible/observer/legibility_cost.hpp"

namespace legible {

LegibilityCost::LegibilityCost(ObserverPtr observer, int goal_index)
    : LegibilityCost(observer, goal_index, observer ? observer->weighting() : TimeWeighting{}) {}

LegibilityCost::LegibilityCost(ObserverPtr observer, int goal_index, TimeWeighting weighting)
    : observer_(std::move(observer)), goal_(goal_index), weighting_(std::move(weighting)) {
  if (!observer_) throw InvalidArgument("observer must not be null");
  observer_->checkGoalIndex(goal_index);
}

namespace {

struct LegibilityWorkspace : CostWorkspace {
  ObserverWorkspace observer;
  RowMatrix dlogp;
};

}  // namespace

std::unique_ptr<CostWorkspace> LegibilityCost::makeWorkspace() const {
  return std::make_unique<LegibilityWorkspace>();
}

double LegibilityCost::value(const Trajectory& trajectory, CostWorkspace& workspace) const {
  ObserverWorkspace& ws = workspaceAs<LegibilityWorkspace>(workspace, "LegibilityCost").observer;
  observer_->infer(trajectory, ws, false);
  const Vector f = weighting_.normalized(static_cast<int>(trajectory.rows()));
  return -f.dot(ws.p.col(goal_));
}

double LegibilityCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                                        CostWorkspace& workspace) const {
  auto& w = workspaceAs<LegibilityWorkspace>(workspace, "LegibilityCost");
  ObserverWorkspace& ws = w.observer;
  RowMatrix& dlogp = w.dlogp;
  observer_->infer(trajectory, ws, true);
  const Vector f = weighting_.normalized(static_cast<int>(trajectory.rows()));
  // d(-sum_i f_i P_iR) / d log P_iG = -f_i P_iR [G == R]
  dlogp.setZero(trajectory.rows(), observer_->numGoals());
  dlogp.col(goal_) = -(f.array() * ws.p.col(goal_).array()).matrix();
  observer_->backpropagate(trajectory, ws, dlogp, gradient);
  return -f.dot(ws.p.col(goal_));
}

}  // namespace legible
