#include "legible/norms/norm_cost.hpp"

#include <utility>

namespace legible {
namespace {

struct NormCostWorkspace : CostWorkspace {
  Trajectory gradient;
  RowMatrix difference, product;
};

}  // namespace

NormCost::NormCost(TrajectoryNorm norm, Trajectory reference, std::string name)
    : norm_(std::move(norm)), reference_(std::move(reference)), name_(std::move(name)) {
  norm_.requireTrajectory(reference_, "reference");
}

std::unique_ptr<CostWorkspace> NormCost::makeWorkspace() const { return std::make_unique<NormCostWorkspace>(); }

double NormCost::value(const Trajectory& trajectory, CostWorkspace& workspace) const {
  auto& w = workspaceAs<NormCostWorkspace>(workspace, "NormCost");
  return norm_.halfSquaredDistanceGradient(trajectory, reference_, w.gradient, w.difference, w.product);
}

double NormCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                                  CostWorkspace& workspace) const {
  auto& w = workspaceAs<NormCostWorkspace>(workspace, "NormCost");
  return norm_.halfSquaredDistanceGradient(trajectory, reference_, gradient, w.difference, w.product);
}

}  // namespace legible
