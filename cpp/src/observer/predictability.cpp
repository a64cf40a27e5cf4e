#include "legible/observer/predictability.hpp"

#include <cmath>

namespace legible {

PredictabilityCost::PredictabilityCost(ObserverPtr observer) : observer_(std::move(observer)) {
  if (!observer_) throw InvalidArgument("observer must not be null");
}

double PredictabilityCost::value(const Trajectory& trajectory) { return observer_->cost(trajectory); }

double PredictabilityCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient) {
  return observer_->costAndGradient(trajectory, ws_, gradient);
}

double logPredictability(const Observer& observer, const Trajectory& trajectory) {
  return -observer.cost(trajectory);
}

double predictability(const Observer& observer, const Trajectory& trajectory) {
  return std::exp(logPredictability(observer, trajectory));
}

}  // namespace legible
