#include "legible/observer/time_weighting.hpp"

#include <cmath>

namespace legible {

TimeWeighting TimeWeighting::exponential(double rate) {
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw InvalidArgument("weighting rate must be a positive finite number, got " + std::to_string(rate));
  TimeWeighting w;
  w.kind = Kind::Exponential;
  w.rate = rate;
  return w;
}

TimeWeighting TimeWeighting::constant() {
  TimeWeighting w;
  w.kind = Kind::Constant;
  return w;
}

TimeWeighting TimeWeighting::custom(const Vector& values) {
  requireFinite(values, "weighting");
  if (values.size() < 2) throw InvalidArgument("weighting must have one entry per waypoint (>= 2)");
  if ((values.array() < 0.0).any()) throw InvalidArgument("weighting entries must be >= 0");
  if (values.sum() <= 0.0) throw InvalidArgument("weighting must not be all zero");
  TimeWeighting w;
  w.kind = Kind::Custom;
  w.values = values;
  return w;
}

TimeWeighting TimeWeighting::fromName(const std::string& name, double rate) {
  if (name == "linear") return linear();
  if (name == "exponential") return exponential(rate);
  if (name == "constant") return constant();
  throw InvalidArgument("weighting must be 'linear', 'exponential', 'constant' or an array of N "
                        "weights, got '" + name + "'");
}

Vector TimeWeighting::normalized(int n) const {
  if (n < 2) throw InvalidArgument("n_waypoints must be >= 2, got " + std::to_string(n));
  Vector f(n);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    switch (kind) {
      case Kind::Linear: f(i) = 1.0 - t; break;
      case Kind::Exponential: f(i) = std::exp(-rate * t); break;
      case Kind::Constant: f(i) = 1.0; break;
      case Kind::Custom: break;
    }
  }
  if (kind == Kind::Custom) {
    if (values.size() != n)
      throw InvalidArgument("weighting must have one entry per waypoint: expected " +
                            std::to_string(n) + ", got " + std::to_string(values.size()));
    f = values;
  }
  return f / f.sum();
}

std::string TimeWeighting::name() const {
  switch (kind) {
    case Kind::Linear: return "linear";
    case Kind::Exponential: return "exponential";
    case Kind::Constant: return "constant";
    case Kind::Custom: return "custom";
  }
  return "unknown";
}

}  // namespace legible
