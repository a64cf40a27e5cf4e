// DistanceField: a voxel signed distance field of a scene with trilinear interpolation of the
// value and its gradient. Immutable after construction; queries are thread-safe.
#pragma once

#include <vector>

#include "legible/scene.hpp"
#include "legible/types.hpp"

namespace legible {

class DistanceField {
 public:
  /// Samples the signed distance of `scene` over `bounds` at `resolution` metres.
  /// Throws InvalidArgument for a non-positive resolution or an empty/invalid box.
  DistanceField(const Scene& scene, const Eigen::AlignedBox3d& bounds, double resolution);

  /// Signed distance (metres, negative inside obstacles) at p.
  double value(const Eigen::Vector3d& p) const;
  /// Signed distance at p and its gradient.
  double valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const;

  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  double resolution() const { return resolution_; }
  Eigen::Vector3i gridSize() const { return size_; }

 private:
  Eigen::AlignedBox3d bounds_;
  double resolution_ = 0.0;
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  std::vector<float> values_;
};

}  // namespace legible
