// Random inputs shared by several GoogleTest suites.
#pragma once

#include <cmath>
#include <random>

#include "legible/robot/robot_model.hpp"
#include "legible/core/types.hpp"

namespace legible::test {

/// Central differences (value(xi + h e_ij) - value(xi - h e_ij)) / 2h of a scalar function of a
/// trajectory, entry by entry.
template <typename Value>
Trajectory centralDifferences(const Trajectory& xi, Value value, double h = 1e-6) {
  Trajectory fd(xi.rows(), xi.cols());
  for (int i = 0; i < xi.rows(); ++i)
    for (int j = 0; j < xi.cols(); ++j) {
      Trajectory p = xi, m = xi;
      p(i, j) += h;
      m(i, j) -= h;
      fd(i, j) = (value(p) - value(m)) / (2 * h);
    }
  return fd;
}

/// The pose at (x, y, z) without rotation.
inline Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() << x, y, z;
  return p;
}

/// A (rows, dof) trajectory of independent normal entries with standard deviation `scale`.
inline Trajectory randomTrajectory(int rows, int dof, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  Trajectory t(rows, dof);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < dof; ++j) t(i, j) = normal(rng);
  return t;
}

/// A (rows, dof) trajectory of independent entries uniform in [lo, hi).
inline Trajectory uniformTrajectory(int rows, int dof, std::mt19937& rng, double lo = -1.0, double hi = 1.0) {
  std::uniform_real_distribution<double> u(lo, hi);
  Trajectory t(rows, dof);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < dof; ++j) t(i, j) = u(rng);
  return t;
}

/// A configuration uniform within the joint limits ([-pi, pi] for continuous joints).
inline Vector randomConfiguration(const RobotModel& m, std::mt19937_64& rng) {
  Vector q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const double lo = std::isfinite(m.joints()[i].lower) ? m.joints()[i].lower : -M_PI;
    const double hi = std::isfinite(m.joints()[i].upper) ? m.joints()[i].upper : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

}  // namespace legible::test
