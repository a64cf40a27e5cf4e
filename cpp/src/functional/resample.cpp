#include "resample.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "legible/functional/ompl_planner.hpp"

namespace legible {

Trajectory resampleUniform(const Trajectory& path, int n) {
  if (n < 2) throw InvalidArgument("n_waypoints must be >= 2, got " + std::to_string(n));
  if (n > kMaxWaypoints)
    throw InvalidArgument("n_waypoints must be at most " + std::to_string(kMaxWaypoints) + ", got " +
                          std::to_string(n));
  if (path.rows() < 1) throw InvalidArgument("path must have at least one row");
  requireFinite(path, "path");
  const Eigen::Index m = path.rows();
  std::vector<double> cumulative(m, 0.0);
  for (Eigen::Index k = 1; k < m; ++k)
    cumulative[k] = cumulative[k - 1] + (path.row(k) - path.row(k - 1)).norm();
  const double total = cumulative.back();
  if (!std::isfinite(total)) throw InvalidArgument("path is too long: its length overflows a double");
  Trajectory out(n, path.cols());
  Eigen::Index segment = 0;
  for (int i = 0; i < n; ++i) {
    if (total <= 0.0 || m == 1) {
      out.row(i) = path.row(0);
      continue;
    }
    const double s = total * static_cast<double>(i) / (n - 1);
    while (segment + 2 < m && cumulative[segment + 1] < s) ++segment;
    const double len = cumulative[segment + 1] - cumulative[segment];
    const double t = len > 0.0 ? std::clamp((s - cumulative[segment]) / len, 0.0, 1.0) : 0.0;
    out.row(i) = (1.0 - t) * path.row(segment) + t * path.row(segment + 1);
  }
  // Exact endpoints, free of rounding in the cumulative sums.
  out.row(0) = path.row(0);
  out.row(n - 1) = path.row(m - 1);
  return out;
}

namespace functional {

Trajectory resampleKeepingVertices(const Trajectory& path, int n) {
  const Eigen::Index m = path.rows();
  if (m < 2 || n < m) return resampleUniform(path, n);
  const int segments = static_cast<int>(m - 1);
  std::vector<double> lengths(segments);
  for (int k = 0; k < segments; ++k) lengths[k] = (path.row(k + 1) - path.row(k)).norm();
  const double total = std::accumulate(lengths.begin(), lengths.end(), 0.0);
  // One sub-interval per segment, the rest by largest remainder of the length share.
  const int spare = (n - 1) - segments;
  std::vector<int> parts(segments, 1);
  std::vector<std::pair<double, int>> remainders;
  int given = 0;
  for (int k = 0; k < segments; ++k) {
    const double share = total > 0.0 ? spare * lengths[k] / total : 0.0;
    const int whole = static_cast<int>(std::floor(share));
    parts[k] += whole;
    given += whole;
    remainders.emplace_back(share - whole, k);
  }
  std::sort(remainders.begin(), remainders.end(),
            [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  for (int r = 0; given < spare; ++r, ++given) parts[remainders[r % segments].second] += 1;
  Trajectory out(n, path.cols());
  int row = 0;
  for (int k = 0; k < segments; ++k) {
    for (int p = 0; p < parts[k]; ++p) {
      const double t = static_cast<double>(p) / parts[k];
      out.row(row++) = (1.0 - t) * path.row(k) + t * path.row(k + 1);
    }
  }
  out.row(row) = path.row(m - 1);
  return out;
}

}  // namespace functional
}  // namespace legible
