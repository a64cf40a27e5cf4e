#include "legible/demonstrations/adaptation_prior_cost.hpp"

#include <utility>

namespace legible {

AdaptationPriorCost::AdaptationPriorCost(TrajectoryNorm norm, Trajectory demonstration, std::string name)
    : NormCost(std::move(norm), std::move(demonstration), std::move(name)) {}

Metric AdaptationPriorCost::stepMetric() const {
  if (norm().isGeneral()) return Metric::velocity(norm().waypoints() - 2);
  return norm().metric();
}

}  // namespace legible
