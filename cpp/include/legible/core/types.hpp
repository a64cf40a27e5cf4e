// Shared numeric types. Trajectories are row-major (N, dof) so that they map onto C-contiguous
// numpy arrays without copies; time t_i = i / (N - 1) on [0, 1].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>

#include "legible/core/errors.hpp"

namespace legible {

using Vector = Eigen::VectorXd;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// A trajectory: N waypoints (rows) of a dof-dimensional configuration, both endpoints included.
using Trajectory = RowMatrix;
using Pose = Eigen::Isometry3d;

/// Throws InvalidArgument naming `arg` unless every entry of `m` is finite.
template <typename Derived>
void requireFinite(const Eigen::MatrixBase<Derived>& m, const std::string& arg) {
  if (!m.allFinite()) throw InvalidArgument(arg + " contains NaN or inf");
}

/// Throws InvalidArgument naming `arg` unless `v` has `n` entries and all are finite.
template <typename Derived>
void requireVector(const Eigen::MatrixBase<Derived>& v, Eigen::Index n, const std::string& arg) {
  if (v.size() != n)
    throw InvalidArgument(arg + " must have " + std::to_string(n) + " entries, got " +
                          std::to_string(v.size()));
  requireFinite(v, arg);
}

}  // namespace legible
