#include "distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legible::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Scratch for one 1-D pass: parabola vertices, envelope boundaries, a copy of the input.
struct Envelope {
  explicit Envelope(int n) : v(n), z(n + 1), f(n) {}
  std::vector<int> v;
  std::vector<double> z;
  std::vector<double> f;
};

// One 1-D pass over n values at data[0], data[stride], ...: d(q) = min_p (q - p)^2 + f(p).
// Only finite parabolas enter the envelope, so "no feature" never mixes with real values.
void transform1d(double* data, int n, std::size_t stride, Envelope& env) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const double fq = data[q * stride];
    env.f[q] = fq;
    if (!std::isfinite(fq)) continue;
    double s = -kInf;
    while (k >= 0) {
      const int p = env.v[k];
      s = ((fq + double(q) * q) - (env.f[p] + double(p) * p)) / (2.0 * (q - p));
      if (s <= env.z[k]) {
        --k;
      } else {
        break;
      }
    }
    ++k;
    env.v[k] = q;
    env.z[k] = k == 0 ? -kInf : s;
    env.z[k + 1] = kInf;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) data[q * stride] = kInf;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (env.z[j + 1] < q) ++j;
    const double dq = q - env.v[j];
    data[q * stride] = dq * dq + env.f[env.v[j]];
  }
}

}  // namespace

void squaredDistanceTransform(std::vector<double>& grid, const Eigen::Vector3i& size) {
  const int nx = size[0], ny = size[1], nz = size[2];
  for (auto& g : grid) g = g == kNoFeature ? kInf : g;
  Envelope env(std::max({nx, ny, nz}));
  const std::size_t sy = nz, sx = std::size_t(ny) * nz;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) transform1d(grid.data() + i * sx + j * sy, nz, 1, env);
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k < nz; ++k) transform1d(grid.data() + i * sx + k, ny, sy, env);
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k) transform1d(grid.data() + j * sy + k, nx, sx, env);
}

}  // namespace legible::detail
