// Policy blending and arbitration (thesis §8.4, §8.4.2). At every instant the robot has the
// user's input U and its prediction P of what the user wants, and moves to
//     (1 - alpha) U + alpha P,      alpha = alpha(c) in [0, 1],
// with c the robot's confidence in its prediction. In velocities (u = U - Q, p = P - Q from the
// current configuration Q) the step is (1 - alpha) u + alpha p: blend() below.
//
// Confidence (§8.4.2): distance-based, c = max(0, 1 - d / D) with d the distance to the
// predicted goal and D the distance beyond which c is 0; or probability-based, c = P(G*) of
// the predicted goal.
//
// Arbitration functions (Fig. 8.22). Timid: alpha grows with c up to a plateau it never
// exceeds (the robot never takes full charge). Aggressive: alpha is 0 until c passes a
// threshold, then rises steeply to its (higher) maximum. Both are non-adversarial in the sense
// of the theorem of §8.4.2 as long as the robot policy does not oppose the user. Users may
// supply any other function (FunctionArbitration); its values are checked at every call.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "legible/core/types.hpp"

namespace legible::teleop {

/// c = max(0, 1 - d / D) (§8.4.2). Throws InvalidArgument unless d >= 0 and D > 0 (finite).
double distanceConfidence(double distance, double max_distance);

/// (1 - alpha) u + alpha p. Throws InvalidArgument for sizes that differ or alpha outside [0, 1].
Vector blend(const Eigen::Ref<const Vector>& u, const Eigen::Ref<const Vector>& p, double alpha);

class Arbitration {
 public:
  virtual ~Arbitration() = default;
  virtual std::string name() const = 0;
  /// alpha(c) in [0, 1] for a confidence c in [0, 1] (InvalidArgument otherwise).
  virtual double alpha(double confidence) const = 0;
};

using ArbitrationPtr = std::shared_ptr<const Arbitration>;

/// Timid (Fig. 8.22): alpha = plateau * min(1, c / saturation). Never more than `plateau`.
class TimidArbitration : public Arbitration {
 public:
  /// Throws InvalidArgument unless 0 <= plateau < 1 and 0 < saturation <= 1.
  explicit TimidArbitration(double plateau = 0.5, double saturation = 0.6);
  std::string name() const override { return "timid"; }
  double alpha(double confidence) const override;
  double plateau() const { return plateau_; }
  double saturation() const { return saturation_; }

 private:
  double plateau_, saturation_;
};

/// Aggressive (Fig. 8.22): alpha = maximum * clamp((c - threshold) / ramp, 0, 1): nothing
/// below the threshold, full charge `ramp` above it.
class AggressiveArbitration : public Arbitration {
 public:
  /// Throws InvalidArgument unless 0 <= threshold < 1, ramp > 0 and 0 < maximum <= 1.
  explicit AggressiveArbitration(double threshold = 0.3, double ramp = 0.1, double maximum = 1.0);
  std::string name() const override { return "aggressive"; }
  double alpha(double confidence) const override;
  double threshold() const { return threshold_; }
  double ramp() const { return ramp_; }
  double maximum() const { return maximum_; }

 private:
  double threshold_, ramp_, maximum_;
};

/// alpha(c) = value for every c (the constant blends of potential-field methods, Table 8.1).
class ConstantArbitration : public Arbitration {
 public:
  /// Throws InvalidArgument unless 0 <= value <= 1.
  explicit ConstantArbitration(double value);
  std::string name() const override { return "constant"; }
  double alpha(double confidence) const override;

 private:
  double value_;
};

/// A user-supplied alpha(c); a value outside [0, 1] or NaN throws InvalidArgument naming it.
class FunctionArbitration : public Arbitration {
 public:
  /// Throws InvalidArgument for an empty function.
  FunctionArbitration(std::function<double(double)> function, std::string name = "custom");
  std::string name() const override { return name_; }
  double alpha(double confidence) const override;

 private:
  std::function<double(double)> function_;
  std::string name_;
};

}  // namespace legible::teleop
