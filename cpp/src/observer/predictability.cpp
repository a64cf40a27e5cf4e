#include "legible/observer/predictability.hpp"

#include <cmath>

namespace legible {

PredictabilityCost::PredictabilityCost(ObserverPtr observer) : observer_(std::move(observer)) {
  if (!observer_) throw InvalidArgument("observer must not be null");
}

namespace {

struct PredictabilityWorkspace : CostWorkspace {
  ObserverWorkspace observer;
};

}  // namespace

std::unique_ptr<CostWorkspace> PredictabilityCost::makeWorkspace() const {
  return std::make_unique<PredictabilityWorkspace>();
}

double PredictabilityCost::value(const Trajectory& trajectory, CostWorkspace&) const {
  return observer_->cost(trajectory);
}

double PredictabilityCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                                            CostWorkspace& workspace) const {
  auto& w = workspaceAs<PredictabilityWorkspace>(workspace, "PredictabilityCost");
  return observer_->costAndGradient(trajectory, w.observer, gradient);
}

double logPredictability(const Observer& observer, const Trajectory& trajectory) {
  return -observer.cost(trajectory);
}

double predictability(const Observer& observer, const Trajectory& trajectory) {
  return std::exp(logPredictability(observer, trajectory));
}

}  // namespace legible
