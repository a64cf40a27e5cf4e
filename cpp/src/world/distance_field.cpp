#include "legible/world/distance_field.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "distance_transform.hpp"

namespace legible {
namespace {

// Signed distance of each primitive in its own frame; inlined into the grid loops.
struct SphereSdf {
  double r;
  double operator()(const Eigen::Vector3d& p) const { return p.norm() - r; }
};
struct BoxSdf {
  Eigen::Vector3d half;
  double operator()(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = p.cwiseAbs() - half;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  }
};
struct CylinderSdf {
  double r, half_length;
  double operator()(const Eigen::Vector3d& p) const {
    const double dr = std::sqrt(p.x() * p.x() + p.y() * p.y()) - r;
    const double dz = std::abs(p.z()) - half_length;
    const double ox = std::max(dr, 0.0), oz = std::max(dz, 0.0);
    return std::sqrt(ox * ox + oz * oz) + std::min(std::max(dr, dz), 0.0);
  }
};
struct CapsuleSdf {
  double r, half_length;
  double operator()(const Eigen::Vector3d& p) const {
    const double z = p.z() - std::clamp(p.z(), -half_length, half_length);
    return std::sqrt(p.x() * p.x() + p.y() * p.y() + z * z) - r;
  }
};

}  // namespace

double primitiveSignedDistance(const Shape& shape, const Eigen::Vector3d& p) {
  switch (shape.type) {
    case ShapeType::Sphere: return SphereSdf{shape.radius}(p);
    case ShapeType::Box: return BoxSdf{0.5 * shape.size}(p);
    case ShapeType::Cylinder: return CylinderSdf{shape.radius, 0.5 * shape.length}(p);
    case ShapeType::Capsule: return CapsuleSdf{shape.radius, 0.5 * shape.length}(p);
    case ShapeType::Mesh: break;
  }
  throw InvalidArgument("primitiveSignedDistance: meshes have no analytic signed distance");
}

DistanceField::DistanceField(const Scene& scene, const Eigen::AlignedBox3d& bounds,
                             double resolution, const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    std::ostringstream os;
    os << "resolution must be positive and finite, got " << resolution;
    throw InvalidArgument(os.str());
  }
  if (!bounds.min().allFinite() || !bounds.max().allFinite() ||
      !(bounds.max().array() > bounds.min().array()).all())
    throw InvalidArgument("bounds must be finite with lower < upper on every axis");
  const Eigen::Vector3d extent = bounds.max() - bounds.min();
  double nodes = 1.0;
  for (int a = 0; a < 3; ++a) {
    // Round up so the grid covers the requested box (1e-9 absorbs representation error).
    size_[a] = static_cast<int>(std::min(std::ceil(extent[a] / resolution - 1e-9), 2.0e9)) + 1;
    nodes *= size_[a];
  }
  if (nodes > static_cast<double>(kMaxNodes)) {
    std::ostringstream os;
    os << "bounds / resolution give " << nodes << " grid nodes, more than the limit of "
       << kMaxNodes << " (" << (kMaxNodes * sizeof(float) >> 20) << " MiB); use a coarser resolution";
    throw InvalidArgument(os.str());
  }
  resolution_ = resolution;
  inv_resolution_ = 1.0 / resolution;
  bounds_ = Eigen::AlignedBox3d(bounds.min(),
                                bounds.min() + (size_.cast<double>().array() - 1.0).matrix() * resolution);
  stride_y_ = static_cast<std::size_t>(size_[2]);
  stride_x_ = static_cast<std::size_t>(size_[1]) * size_[2];
  values_.assign(static_cast<std::size_t>(nodes), static_cast<float>(kFarDistance));
  scene_version_ = scene.version();

  std::vector<const SceneObject*> primitives, meshes;
  for (const auto& object : scene.objects())
    (object.shape.type == ShapeType::Mesh ? meshes : primitives).push_back(&object);
  if (!primitives.empty()) addPrimitives(primitives, cancel);
  if (!meshes.empty()) addMeshes(meshes, cancel);
  buildBlockMinima();
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

namespace {

void stopIfCancelled(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw PlanningError("distance field build cancelled");
}

/// Min-combines the signed distance of one primitive into the nodes [i0, i1) x [j0, j1) x
/// [k0, k1), stepping the local point along z instead of transforming every node.
template <typename Sdf>
void fillBlock(const Sdf& sdf, const Pose& inverse, const int (&first)[3], const int (&last)[3],
               const Eigen::Vector3d& lo, double h, const Eigen::Vector3i& n, float* values) {
  const Eigen::Vector3d step = inverse.linear().col(2) * h;
  for (int i = first[0]; i < last[0]; ++i)
    for (int j = first[1]; j < last[1]; ++j) {
      float* row = values + (static_cast<std::size_t>(i) * n[1] + j) * n[2];
      Eigen::Vector3d p = inverse * Eigen::Vector3d(lo.x() + i * h, lo.y() + j * h, lo.z() + first[2] * h);
      for (int k = first[2]; k < last[2]; ++k, p += step) {
        const float d = static_cast<float>(sdf(p));
        if (d < row[k]) row[k] = d;
      }
    }
}

/// A primitive ready for evaluation in world coordinates.
struct Primitive {
  ShapeType type;
  Pose inverse;
  double radius, half_length;
  Eigen::Vector3d half_size;

  double at(const Eigen::Vector3d& world) const {
    const Eigen::Vector3d p = inverse * world;
    switch (type) {
      case ShapeType::Sphere: return SphereSdf{radius}(p);
      case ShapeType::Box: return BoxSdf{half_size}(p);
      case ShapeType::Cylinder: return CylinderSdf{radius, half_length}(p);
      case ShapeType::Capsule: return CapsuleSdf{radius, half_length}(p);
      case ShapeType::Mesh: break;
    }
    return DistanceField::kFarDistance;
  }

  void fill(const int (&first)[3], const int (&last)[3], const Eigen::Vector3d& lo, double h,
            const Eigen::Vector3i& n, float* values) const {
    switch (type) {
      case ShapeType::Sphere: fillBlock(SphereSdf{radius}, inverse, first, last, lo, h, n, values); break;
      case ShapeType::Box: fillBlock(BoxSdf{half_size}, inverse, first, last, lo, h, n, values); break;
      case ShapeType::Cylinder:
        fillBlock(CylinderSdf{radius, half_length}, inverse, first, last, lo, h, n, values);
        break;
      case ShapeType::Capsule:
        fillBlock(CapsuleSdf{radius, half_length}, inverse, first, last, lo, h, n, values);
        break;
      case ShapeType::Mesh: break;
    }
  }
};

}  // namespace

void DistanceField::addPrimitives(const std::vector<const SceneObject*>& objects,
                                  const std::atomic<bool>* cancel) {
  std::vector<Primitive> primitives;
  for (const SceneObject* o : objects)
    primitives.push_back({o->shape.type, o->pose.inverse(), o->shape.radius, 0.5 * o->shape.length,
                          0.5 * o->shape.size});
  // Blocks of kBlock^3 nodes. Signed distances are 1-Lipschitz, so within a block of
  // half-diagonal rho an object whose distance at the block centre exceeds the best
  // centre distance by more than 2 rho is nowhere the nearest: only the others are sampled.
  constexpr int kBlock = 8;
  const Eigen::Vector3d lo = bounds_.min();
  std::vector<double> centre_distance(primitives.size());
  for (int bi = 0; bi < size_[0]; bi += kBlock)
    for (int bj = 0; bj < size_[1]; bj += kBlock) {
      stopIfCancelled(cancel);
      for (int bk = 0; bk < size_[2]; bk += kBlock) {
        const int first[3] = {bi, bj, bk};
        const int last[3] = {std::min(bi + kBlock, size_[0]), std::min(bj + kBlock, size_[1]),
                             std::min(bk + kBlock, size_[2])};
        const Eigen::Vector3d centre =
            lo + 0.5 * resolution_ * Eigen::Vector3d(first[0] + last[0] - 1, first[1] + last[1] - 1, first[2] + last[2] - 1);
        const double rho = 0.5 * resolution_ *
                           Eigen::Vector3d(last[0] - 1 - first[0], last[1] - 1 - first[1], last[2] - 1 - first[2]).norm();
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t o = 0; o < primitives.size(); ++o) {
          centre_distance[o] = primitives[o].at(centre);
          best = std::min(best, centre_distance[o]);
        }
        const double cutoff = best + 2.0 * rho + 1e-9;
        for (std::size_t o = 0; o < primitives.size(); ++o)
          if (centre_distance[o] <= cutoff) primitives[o].fill(first, last, lo, resolution_, size_, values_.data());
      }
    }
}

void DistanceField::addMeshes(const std::vector<const SceneObject*>& meshes, const std::atomic<bool>* cancel) {
  const int nx = size_[0], ny = size_[1], nz = size_[2];
  const Eigen::Vector3d lo = bounds_.min();
  const double h = resolution_;
  // Ray parity along +z through every (i, j) column: record crossings, then fill between
  // pairs. A tiny irrational offset keeps rays off the edges and vertices of grid-aligned meshes.
  const double ox = 1.234567e-7 * h, oy = 2.718281e-7 * h;
  std::vector<std::pair<int, double>> crossings;  // (column, z)
  for (const SceneObject* object : meshes) {
    stopIfCancelled(cancel);
    const Mesh& mesh = *object->shape.mesh;
    std::vector<Eigen::Vector3d> w(mesh.vertices.size());
    for (std::size_t v = 0; v < w.size(); ++v) w[v] = object->pose * mesh.vertices[v];
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d &a = w[t[0]], &b = w[t[1]], &c = w[t[2]];
      const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      if (std::abs(area) < 1e-300) continue;  // vertical triangle: no crossing in z
      const double xmin = std::min({a.x(), b.x(), c.x()}), xmax = std::max({a.x(), b.x(), c.x()});
      const double ymin = std::min({a.y(), b.y(), c.y()}), ymax = std::max({a.y(), b.y(), c.y()});
      const int i0 = std::max(0, static_cast<int>(std::ceil((xmin - lo.x() - ox) / h)));
      const int i1 = std::min(nx - 1, static_cast<int>(std::floor((xmax - lo.x() - ox) / h)));
      const int j0 = std::max(0, static_cast<int>(std::ceil((ymin - lo.y() - oy) / h)));
      const int j1 = std::min(ny - 1, static_cast<int>(std::floor((ymax - lo.y() - oy) / h)));
      for (int i = i0; i <= i1; ++i) {
        const double x = lo.x() + i * h + ox;
        for (int j = j0; j <= j1; ++j) {
          const double y = lo.y() + j * h + oy;
          // Barycentric coordinates of (x, y) in the projected triangle.
          const double l1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / area;
          const double l2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / area;
          const double l0 = 1.0 - l1 - l2;
          if (l0 < 0.0 || l1 < 0.0 || l2 < 0.0) continue;
          crossings.emplace_back(i * ny + j, l0 * a.z() + l1 * b.z() + l2 * c.z());
        }
      }
    }
  }
  std::sort(crossings.begin(), crossings.end());
  std::vector<double> outside(values_.size(), detail::kNoFeature);
  std::vector<double> inside(values_.size(), 0.0);  // free nodes are the inside's features
  std::size_t occupied = 0;
  for (std::size_t c = 0; c + 1 < crossings.size();) {
    const int column = crossings[c].first;
    std::size_t end = c;
    while (end < crossings.size() && crossings[end].first == column) ++end;
    for (std::size_t e = c; e + 1 < end; e += 2) {
      const int k0 = std::max(0, static_cast<int>(std::ceil((crossings[e].second - lo.z()) / h)));
      const int k1 = std::min(nz - 1, static_cast<int>(std::floor((crossings[e + 1].second - lo.z()) / h)));
      for (int k = k0; k <= k1; ++k) {
        const std::size_t idx = static_cast<std::size_t>(column) * nz + k;
        outside[idx] = 0.0;
        inside[idx] = detail::kNoFeature;
        ++occupied;
      }
    }
    c = end;
  }
  if (occupied == 0) return;  // the meshes miss every node: nothing to add at this resolution
  detail::squaredDistanceTransform(outside, size_);
  detail::squaredDistanceTransform(inside, size_);
  for (std::size_t idx = 0; idx < values_.size(); ++idx) {
    const double d = outside[idx] > 0.0 ? (std::sqrt(outside[idx]) - 0.5) * h
                                        : -(std::sqrt(inside[idx]) - 0.5) * h;
    if (d < values_[idx]) values_[idx] = static_cast<float>(d);
  }
}

void DistanceField::buildBlockMinima() {
  // Block b along an axis covers cells [b B, (b + 1) B), i.e. nodes [b B, min(b B + B, n - 1)].
  // Slab by slab in x: the minima along z, then along y, then into every block holding the slab
  // (a slab on a block face belongs to two), so the scratch is two slabs, not a field.
  constexpr int B = kBoundBlock;
  const int nx = size_[0], ny = size_[1], nz = size_[2];
  for (int a = 0; a < 3; ++a) bound_size_[a] = (size_[a] - 2) / B + 1;
  const int bx = bound_size_[0], by = bound_size_[1], bz = bound_size_[2];
  const float inf = std::numeric_limits<float>::infinity();
  const std::size_t slab = static_cast<std::size_t>(by) * bz;
  block_min_.assign(static_cast<std::size_t>(bx) * slab, inf);
  std::vector<float> along_z(static_cast<std::size_t>(ny) * bz), along_y(slab);
  for (int i = 0; i < nx; ++i) {
    std::fill(along_z.begin(), along_z.end(), inf);
    std::fill(along_y.begin(), along_y.end(), inf);
    for (int j = 0; j < ny; ++j) {
      const float* row = values_.data() + (static_cast<std::size_t>(i) * ny + j) * nz;
      float* out = along_z.data() + static_cast<std::size_t>(j) * bz;
      for (int b = 0; b < bz; ++b)
        for (int k = b * B; k <= std::min(b * B + B, nz - 1); ++k) out[b] = std::min(out[b], row[k]);
    }
    for (int b = 0; b < by; ++b)
      for (int j = b * B; j <= std::min(b * B + B, ny - 1); ++j)
        for (int k = 0; k < bz; ++k)
          along_y[static_cast<std::size_t>(b) * bz + k] =
              std::min(along_y[static_cast<std::size_t>(b) * bz + k], along_z[static_cast<std::size_t>(j) * bz + k]);
    // Slab i lies in block i / B, and also in block i / B - 1 when it is that block's last face.
    for (int b = std::max(0, (i - 1) / B); b <= std::min(i / B, bx - 1); ++b) {
      if (i < b * B || i > std::min(b * B + B, nx - 1)) continue;
      float* out = block_min_.data() + static_cast<std::size_t>(b) * slab;
      for (std::size_t jk = 0; jk < slab; ++jk) out[jk] = std::min(out[jk], along_y[jk]);
    }
  }
}

double DistanceField::interpolate(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  // NaN would turn into an out-of-range cell index below.
  if (!p.allFinite()) throw InvalidArgument("distance field query point must be finite");
  // Clamp to the grid box; the remainder is added as a distance (see the header).
  const Eigen::Vector3d lo = bounds_.min(), hi = bounds_.max();
  const Eigen::Vector3d c = p.cwiseMax(lo).cwiseMin(hi);
  const Eigen::Vector3d u = (c - lo) * inv_resolution_;
  int idx[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const int i = std::min(static_cast<int>(u[a]), size_[a] - 2);
    idx[a] = i;
    t[a] = u[a] - i;
  }
  const float* v = values_.data() + idx[0] * stride_x_ + idx[1] * stride_y_ + idx[2];
  const std::size_t sx = stride_x_, sy = stride_y_;
  const double v000 = v[0], v001 = v[1], v010 = v[sy], v011 = v[sy + 1];
  const double v100 = v[sx], v101 = v[sx + 1], v110 = v[sx + sy], v111 = v[sx + sy + 1];
  const double tx = t[0], ty = t[1], tz = t[2];
  // Interpolate along z, then y, then x, keeping the partial derivatives.
  const double c00 = v000 + tz * (v001 - v000), c01 = v010 + tz * (v011 - v010);
  const double c10 = v100 + tz * (v101 - v100), c11 = v110 + tz * (v111 - v110);
  const double c0 = c00 + ty * (c01 - c00), c1 = c10 + ty * (c11 - c10);
  double value = c0 + tx * (c1 - c0);
  const Eigen::Vector3d out = p - c;
  const double outside = out.norm();
  if (gradient) {
    const double dz00 = v001 - v000, dz01 = v011 - v010, dz10 = v101 - v100, dz11 = v111 - v110;
    const double dz0 = dz00 + ty * (dz01 - dz00), dz1 = dz10 + ty * (dz11 - dz10);
    (*gradient)[0] = (c1 - c0) * inv_resolution_;
    (*gradient)[1] = ((c01 - c00) + tx * ((c11 - c10) - (c01 - c00))) * inv_resolution_;
    (*gradient)[2] = (dz0 + tx * (dz1 - dz0)) * inv_resolution_;
    if (outside > 0.0) {
      // Along clamped axes the interpolant is constant; the distance term supplies the slope.
      for (int a = 0; a < 3; ++a)
        if (out[a] != 0.0) (*gradient)[a] = out[a] / outside;
    }
  }
  return value + outside;
}

double DistanceField::value(const Eigen::Vector3d& p) const { return interpolate(p, nullptr); }

double DistanceField::valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const {
  return interpolate(p, &gradient);
}

}  // namespace legible
