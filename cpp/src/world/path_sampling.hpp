// Sampling a joint-space path for collision checks, shared by CollisionChecker (FCL) and
// SphereCollisionChecker, so that both visit the same configurations and refuse the same inputs.
//
// A segment from a to b is checked at k / steps for k = 0..steps, steps = ceil(span / resolution)
// with span the max-norm of b - a (so consecutive samples are at most `resolution` apart in every
// joint); the first sample of a segment is the last of the previous one. Counts are computed in
// double: an int cast of span / resolution overflows (to a negative or tiny count) for fine
// resolutions, which would skip checks silently. A path needing more than kMaxChecks samples is
// an input error, never a coarser check.
#pragma once

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <sstream>

#include "legible/world/collision_checker.hpp"
#include "legible/core/errors.hpp"
#include "legible/core/types.hpp"

namespace legible::world {

inline void checkResolution(double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    std::ostringstream os;
    os << "resolution must be positive and finite (radians), got " << resolution;
    throw InvalidArgument(os.str());
  }
}

/// Configurations (N, dof) for a batch check: the right width, finite.
inline void checkConfigurations(const Eigen::Ref<const RowMatrix>& configurations, int dof) {
  if (configurations.cols() != dof) {
    std::ostringstream os;
    os << "configurations must have " << dof << " columns (the robot's dof), got " << configurations.cols();
    throw InvalidArgument(os.str());
  }
  requireFinite(configurations, "configurations");
}

/// A trajectory (N >= 1, dof) for a path check: the right shape, finite.
inline void checkTrajectory(const Eigen::Ref<const RowMatrix>& trajectory, int dof) {
  if (trajectory.rows() < 1 || trajectory.cols() != dof) {
    std::ostringstream os;
    os << "trajectory must have shape (N >= 1, " << dof << "), got (" << trajectory.rows() << ", "
       << trajectory.cols() << ")";
    throw InvalidArgument(os.str());
  }
  requireFinite(trajectory, "trajectory");
}

inline double segmentSteps(double span, double resolution) {
  return std::max(1.0, std::ceil(span / resolution - 1e-12));
}

inline void checkStepBudget(double checks, double resolution) {
  if (checks > static_cast<double>(CollisionChecker::kMaxPathChecks)) {
    std::ostringstream os;
    os << "resolution " << resolution << " rad is too fine for this path: it needs " << checks
       << " collision checks, more than the limit of " << CollisionChecker::kMaxPathChecks
       << " per call (use a coarser resolution or split the path)";
    throw InvalidArgument(os.str());
  }
}

/// Samples the rows of `trajectory` (N >= 1, validated by the caller) and the segments between
/// them with collides(q), stopping at the first collision. `scratch` holds the sample.
template <typename Collides>
PathCheckReport samplePath(const Eigen::Ref<const RowMatrix>& trajectory, double resolution, Vector& scratch,
                           Collides&& collides) {
  checkResolution(resolution);
  PathCheckReport report;
  double total = 1.0;
  for (Eigen::Index i = 0; i + 1 < trajectory.rows(); ++i)
    total += segmentSteps((trajectory.row(i + 1) - trajectory.row(i)).cwiseAbs().maxCoeff(), resolution);
  checkStepBudget(total, resolution);
  if (trajectory.rows() == 1) {
    ++report.checks;
    scratch = trajectory.row(0).transpose();
    if (collides(scratch)) {
      report.collision_free = false;
      report.first_colliding_segment = 0;
      report.first_colliding_fraction = 0.0;
    }
    return report;
  }
  for (Eigen::Index i = 0; i + 1 < trajectory.rows(); ++i) {
    const auto a = trajectory.row(i).transpose();
    const auto b = trajectory.row(i + 1).transpose();
    const auto steps = static_cast<std::int64_t>(segmentSteps((b - a).cwiseAbs().maxCoeff(), resolution));
    for (std::int64_t k = i == 0 ? 0 : 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(steps);
      scratch = a + t * (b - a);
      ++report.checks;
      if (collides(scratch)) {
        report.collision_free = false;
        report.first_colliding_segment = static_cast<int>(i);
        report.first_colliding_fraction = t;
        return report;
      }
    }
  }
  return report;
}

/// One straight segment q0 -> q1 (validated by the caller), sampled as a two-row path.
template <typename Collides>
PathCheckReport sampleSegment(const Eigen::Ref<const Vector>& q0, const Eigen::Ref<const Vector>& q1,
                              double resolution, Vector& scratch, Collides&& collides) {
  RowMatrix path(2, q0.size());
  path.row(0) = q0.transpose();
  path.row(1) = q1.transpose();
  return samplePath(path, resolution, scratch, collides);
}

}  // namespace legible::world
