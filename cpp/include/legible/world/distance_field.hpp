// DistanceField: a voxel signed distance field of a scene with trilinear interpolation of the
// value and its gradient. Immutable after construction; queries are thread-safe.
//
// Method. The field stores float samples at the nodes x_ijk = lo + (i, j, k) * resolution of a
// grid that covers the requested bounds (the upper corner is rounded up to a whole number of
// voxels; bounds() reports the grid's box).
//  - Boxes, spheres, cylinders and capsules: the exact analytic signed distance of each
//    primitive is evaluated at the nodes; the field is the minimum over objects. Outside all
//    objects this is the exact distance to the union; inside overlapping objects it is the
//    depth in the deepest single object (a lower bound on the union's depth). Blocks of 8^3
//    nodes skip the objects that their centre's distances prove cannot be the nearest
//    anywhere in the block (distances are 1-Lipschitz), which keeps the result exact.
//  - Meshes (closed triangle meshes): the nodes inside them are found by ray parity along z,
//    then an exact linear-time Euclidean distance transform (Felzenszwalb & Huttenlocher 2012,
//    separable 1-D lower-envelope passes) is run both ways, outside (distance to the nearest
//    occupied node) and inside (to the nearest free node); the signed value is
//    d_out - h/2 outside and -(d_in - h/2) inside, accurate to about one voxel.
// Queries. Inside the grid: trilinear interpolation of the samples, and the exact gradient of
// that interpolant (so value and gradient are consistent; the gradient jumps across cell
// faces). Outside the grid: f(c) + |p - c| with c the nearest point of the grid box, whose
// gradient points outward; the extension is continuous, 1-Lipschitz and positive wherever the
// obstacles lie inside the box (obstacles beyond the box are not represented). Queries do not
// allocate. The obstacle cost of CHOMP (Eq. 4.1) reads D(x) and its gradient from here.
// Lower bounds. Each block of kBoundBlock^3 cells also keeps the smallest sample on its nodes
// (faces included). A trilinear value is a convex combination of its cell's 8 corners and the
// outside term is >= 0, so that minimum bounds value(p) from below for every p whose (clamped)
// cell lies in the block: lowerBound() reads it with one lookup in a table ~8x smaller than
// the field, which lets the obstacle cost skip the exact query of spheres far from everything.
#pragma once

#include <algorithm>
#include <atomic>
#include <limits>
#include <vector>

#include "legible/world/scene.hpp"
#include "legible/core/types.hpp"

namespace legible {

/// Exact signed distance (negative inside) of a primitive at a point in the shape's own frame.
/// Throws InvalidArgument for meshes, which have no closed form.
double primitiveSignedDistance(const Shape& shape, const Eigen::Vector3d& point_local);

class DistanceField {
 public:
  /// Most grid nodes of one field: 2^27 floats, 512 MiB (a 0.01 m grid over a 5 m cube).
  static constexpr std::size_t kMaxNodes = std::size_t{1} << 27;

  /// Value stored where no obstacle is nearer (an empty scene gives this constant field).
  static constexpr double kFarDistance = 1.0e3;

  /// Samples the signed distance of `scene` over `bounds` at `resolution` metres.
  /// Throws InvalidArgument for a non-positive resolution, an empty/invalid/non-finite box
  /// (every side must be positive) or a grid of more than kMaxNodes nodes. When `cancel` is
  /// given and becomes true the build stops early with PlanningError (checked once per block
  /// of nodes and per mesh).
  DistanceField(const Scene& scene, const Eigen::AlignedBox3d& bounds, double resolution,
                const std::atomic<bool>* cancel = nullptr);

  /// Signed distance (metres, negative inside obstacles) at p; throws InvalidArgument for a
  /// non-finite p.
  double value(const Eigen::Vector3d& p) const;
  /// Signed distance at p and its gradient.
  double valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const;
  /// A lower bound on value(p) (see the file comment): exact arithmetic on the stored floats,
  /// so value(p) >= lowerBound(p) holds up to the rounding of the interpolation (~1e-16 m).
  /// -infinity for a non-finite p.
  double lowerBound(const Eigen::Vector3d& p) const {
    if (!p.allFinite()) return -std::numeric_limits<double>::infinity();
    const Eigen::Vector3d u = (p.cwiseMax(bounds_.min()).cwiseMin(bounds_.max()) - bounds_.min()) * inv_resolution_;
    std::size_t index = 0;
    for (int a = 0; a < 3; ++a) {
      const int cell = std::min(static_cast<int>(u[a]), size_[a] - 2);
      index = index * static_cast<std::size_t>(bound_size_[a]) + static_cast<std::size_t>(cell / kBoundBlock);
    }
    return block_min_[index];
  }
  /// Cells per side of the blocks behind lowerBound().
  static constexpr int kBoundBlock = 2;

  /// The grid's box: from the requested lower corner to the last node (>= the requested upper).
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  double resolution() const { return resolution_; }
  /// Number of nodes along x, y, z.
  Eigen::Vector3i gridSize() const { return size_; }
  /// The stored sample at node (i, j, k); indices are not checked.
  float sample(int i, int j, int k) const {
    return values_[static_cast<std::size_t>(i) * stride_x_ + static_cast<std::size_t>(j) * stride_y_ + k];
  }
  /// Seconds spent building the field.
  double buildSeconds() const { return build_seconds_; }
  /// The scene version the field was built from (compare with Scene::version()).
  std::uint64_t sceneVersion() const { return scene_version_; }

 private:
  void addPrimitives(const std::vector<const SceneObject*>& objects, const std::atomic<bool>* cancel);
  void addMeshes(const std::vector<const SceneObject*>& meshes, const std::atomic<bool>* cancel);
  double interpolate(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const;
  void buildBlockMinima();

  Eigen::AlignedBox3d bounds_;
  double resolution_ = 0.0;
  double inv_resolution_ = 0.0;
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  std::size_t stride_x_ = 0, stride_y_ = 0;
  std::vector<float> values_;
  Eigen::Vector3i bound_size_ = Eigen::Vector3i::Zero();  ///< blocks along x, y, z
  std::vector<float> block_min_;                          ///< per block, x-major like values_
  double build_seconds_ = 0.0;
  std::uint64_t scene_version_ = 0;
};

}  // namespace legible
