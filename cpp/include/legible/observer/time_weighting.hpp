// TimeWeighting: the f(t) of the legibility score (Eq. 3.19), which puts more weight on the
// early part of a trajectory. f(t) / ∫f plays the role of a discount factor (§3.3).
#pragma once

#include <string>

#include "legible/core/types.hpp"

namespace legible {

struct TimeWeighting {
  enum class Kind {
    Linear,       ///< f(t) = 1 - t (the default)
    Exponential,  ///< f(t) = exp(-rate * t)
    Constant,     ///< f(t) = 1
    Custom,       ///< f(t_i) = values(i), one entry per waypoint
  };
  Kind kind = Kind::Linear;
  double rate = 3.0;  ///< exponential discount rate (> 0)
  Vector values;      ///< custom weights (finite, >= 0, not all zero)

  static TimeWeighting linear() { return {}; }
  static TimeWeighting exponential(double rate);
  static TimeWeighting constant();
  static TimeWeighting custom(const Vector& values);
  /// "linear", "exponential", "constant"; throws InvalidArgument naming `weighting` otherwise.
  static TimeWeighting fromName(const std::string& name, double rate = 3.0);

  /// The weights f(t_i) / sum_j f(t_j) at t_i = i / (N - 1) (a Riemann sum of Eq. 3.19).
  /// Throws InvalidArgument if a custom weighting does not have N entries.
  Vector normalized(int n_waypoints) const;
  std::string name() const;
};

}  // namespace legible
