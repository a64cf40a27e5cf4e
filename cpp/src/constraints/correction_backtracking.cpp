#include "correction_backtracking.hpp"

#include <cmath>
#include <string>

#include "legible/core/errors.hpp"

namespace legible::detail {

double correctionScale(double current, const std::function<double(double)>& violation_at) {
  if (!(current >= 0.0) || !std::isfinite(current))
    throw InvalidArgument("current violation must be finite and >= 0, got " + std::to_string(current));
  if (current <= kCorrectionCheckThreshold) return 1.0;
  double s = 1.0;
  for (int halving = 0; halving <= kCorrectionHalvings; ++halving, s *= 0.5)
    if (violation_at(s) <= (1.0 - 0.5 * s) * current) return s;
  return 1.0;
}

}  // namespace legible::detail
