#include "legible/teleop/arbitration.hpp"

#include <algorithm>
#include <cmath>

namespace legible::teleop {
namespace {

void checkConfidence(double c) {
  if (!(c >= 0.0 && c <= 1.0)) throw InvalidArgument("confidence must be in [0, 1], got " + std::to_string(c));
}

}  // namespace

double distanceConfidence(double distance, double max_distance) {
  if (!(distance >= 0.0) || !std::isfinite(distance))
    throw InvalidArgument("distance must be finite and >= 0, got " + std::to_string(distance));
  if (!(max_distance > 0.0) || !std::isfinite(max_distance))
    throw InvalidArgument("max_distance must be finite and > 0, got " + std::to_string(max_distance));
  return std::max(0.0, 1.0 - distance / max_distance);
}

Vector blend(const Eigen::Ref<const Vector>& u, const Eigen::Ref<const Vector>& p, double alpha) {
  if (u.size() != p.size())
    throw InvalidArgument("u and p must have the same size, got " + std::to_string(u.size()) + " and " +
                          std::to_string(p.size()));
  if (!(alpha >= 0.0 && alpha <= 1.0)) throw InvalidArgument("alpha must be in [0, 1], got " + std::to_string(alpha));
  return (1.0 - alpha) * u + alpha * p;
}

TimidArbitration::TimidArbitration(double plateau, double saturation) : plateau_(plateau), saturation_(saturation) {
  if (!(plateau >= 0.0 && plateau < 1.0)) throw InvalidArgument("plateau must be in [0, 1), got " + std::to_string(plateau));
  if (!(saturation > 0.0 && saturation <= 1.0))
    throw InvalidArgument("saturation must be in (0, 1], got " + std::to_string(saturation));
}

double TimidArbitration::alpha(double c) const {
  checkConfidence(c);
  return plateau_ * std::min(1.0, c / saturation_);
}

AggressiveArbitration::AggressiveArbitration(double threshold, double ramp, double maximum)
    : threshold_(threshold), ramp_(ramp), maximum_(maximum) {
  if (!(threshold >= 0.0 && threshold < 1.0))
    throw InvalidArgument("threshold must be in [0, 1), got " + std::to_string(threshold));
  if (!(ramp > 0.0) || !std::isfinite(ramp)) throw InvalidArgument("ramp must be > 0, got " + std::to_string(ramp));
  if (!(maximum > 0.0 && maximum <= 1.0)) throw InvalidArgument("maximum must be in (0, 1], got " + std::to_string(maximum));
}

double AggressiveArbitration::alpha(double c) const {
  checkConfidence(c);
  return maximum_ * std::clamp((c - threshold_) / ramp_, 0.0, 1.0);
}

ConstantArbitration::ConstantArbitration(double value) : value_(value) {
  if (!(value >= 0.0 && value <= 1.0)) throw InvalidArgument("value must be in [0, 1], got " + std::to_string(value));
}

double ConstantArbitration::alpha(double c) const {
  checkConfidence(c);
  return value_;
}

FunctionArbitration::FunctionArbitration(std::function<double(double)> function, std::string name)
    : function_(std::move(function)), name_(std::move(name)) {
  if (!function_) throw InvalidArgument("arbitration function must not be empty");
}

double FunctionArbitration::alpha(double c) const {
  checkConfidence(c);
  const double a = function_(c);
  if (!(a >= 0.0 && a <= 1.0))
    throw InvalidArgument("arbitration '" + name_ + "' returned alpha = " + std::to_string(a) + " for c = " +
                          std::to_string(c) + "; alpha must be in [0, 1]");
  return a;
}

}  // namespace legible::teleop
