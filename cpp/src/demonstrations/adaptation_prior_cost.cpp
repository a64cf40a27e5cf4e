#include "legible/demonstrations/adaptation_prior_cost.hpp"

#include <utility>

namespace legible {

AdaptationPriorCost::AdaptationPriorCost(TrajectoryNorm norm, Trajectory demonstration,
                                         std::string name)
    : norm_(std::move(norm)), demonstration_(std::move(demonstration)), name_(std::move(name)) {
  norm_.requireTrajectory(demonstration_, "demonstration");
}

double AdaptationPriorCost::value(const Trajectory& trajectory) {
  return norm_.halfSquaredDistanceGradient(trajectory, demonstration_, gradient_scratch_,
                                           difference_, product_);
}

double AdaptationPriorCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient) {
  return norm_.halfSquaredDistanceGradient(trajectory, demonstration_, gradient, difference_,
                                           product_);
}

Metric AdaptationPriorCost::stepMetric() const {
  if (norm_.isGeneral()) return Metric::velocity(norm_.waypoints() - 2);
  return Metric::fromBands(norm_.freeBlockBands());
}

}  // namespace legible
