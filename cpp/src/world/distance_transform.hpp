// Exact Euclidean distance transform of sampled functions (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", Theory of Computing 8, 2012): the 3-D transform
// is three separable 1-D lower-envelope-of-parabolas passes, linear in the number of nodes.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace legible::detail {

/// Marks "no feature here" in the input of squaredDistanceTransform.
constexpr double kNoFeature = -1.0;

/// In place: on input `grid` holds 0 at feature nodes and kNoFeature elsewhere; on output the
/// squared Euclidean distance (in node units) to the nearest feature node, or +inf when there
/// is none. Layout: index = (i * ny + j) * nz + k for size (nx, ny, nz).
void squaredDistanceTransform(std::vector<double>& grid, const Eigen::Vector3i& size);

}  // namespace legible::detail
