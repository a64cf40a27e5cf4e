#include "legible/demonstrations/adaptation_prior_cost.hpp"

#include <utility>

namespace legible {
namespace {

struct AdaptationWorkspace : CostWorkspace {
  Trajectory gradient;
  RowMatrix difference, product;
};

}  // namespace

std::unique_ptr<CostWorkspace> AdaptationPriorCost::makeWorkspace() const {
  return std::make_unique<AdaptationWorkspace>();
}

AdaptationPriorCost::AdaptationPriorCost(TrajectoryNorm norm, Trajectory demonstration,
                                         std::string name)
    : norm_(std::move(norm)), demonstration_(std::move(demonstration)), name_(std::move(name)) {
  norm_.requireTrajectory(demonstration_, "demonstration");
}

double AdaptationPriorCost::value(const Trajectory& trajectory, CostWorkspace& workspace) const {
  auto& w = workspaceAs<AdaptationWorkspace>(workspace, "AdaptationPriorCost");
  return norm_.halfSquaredDistanceGradient(trajectory, demonstration_, w.gradient, w.difference, w.product);
}

double AdaptationPriorCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                                             CostWorkspace& workspace) const {
  auto& w = workspaceAs<AdaptationWorkspace>(workspace, "AdaptationPriorCost");
  return norm_.halfSquaredDistanceGradient(trajectory, demonstration_, gradient, w.difference, w.product);
}

Metric AdaptationPriorCost::stepMetric() const {
  if (norm_.isGeneral()) return Metric::velocity(norm_.waypoints() - 2);
  return norm_.metric();
}

}  // namespace legible
