#include "legible/observer/soft_value_iteration_inference.hpp"

#include <cmath>

#include "legible/observer/observer.hpp"

namespace legible {

SoftValueIterationInference::SoftValueIterationInference(const Grid2D& grid) : grid_(grid) {
  if (!grid.lower.allFinite() || !grid.upper.allFinite())
    throw InvalidArgument("inference_options lower and upper must be finite");
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution))
    throw InvalidArgument("inference_options resolution must be a finite number > 0");
  if (!(grid.upper.array() > grid.lower.array()).all())
    throw InvalidArgument("inference_options upper must exceed lower in both dimensions");
  const Eigen::Array2d nodes = (grid.upper - grid.lower).array() / grid.resolution + 1.0;
  if ((nodes > kMaxNodesPerAxis).any())
    throw InvalidArgument("inference_options grid has more than " + std::to_string(kMaxNodesPerAxis) +
                          " nodes on an axis (coarsen resolution or shrink the grid)");
}

std::shared_ptr<const GoalInference> SoftValueIterationInference::clone() const {
  return std::make_shared<SoftValueIterationInference>(grid_);
}

void SoftValueIterationInference::check(const Observer& obs) const {
  if (obs.observedDim() != 2)
    throw InvalidArgument("inference 'soft_value_iteration' needs a 2-D observed space, this observer's has " +
                          std::to_string(obs.observedDim()) + " dimensions");
  for (int g = 0; g < obs.numGoals(); ++g) {
    const Eigen::Vector2d p = obs.goals().row(g).transpose();
    if (!((p - grid_.lower).array() >= grid_.resolution).all() || !((grid_.upper - p).array() >= grid_.resolution).all())
      throw InvalidArgument("inference_options grid must contain every goal with a margin of one cell; goal " +
                            std::to_string(g) + " is outside it");
  }
}

std::shared_ptr<const SoftValueIteration> SoftValueIterationInference::tables(const Observer& obs, int n) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = cache_.find(n);
  if (it != cache_.end()) return it->second;
  const int nx = static_cast<int>(std::lround((grid_.upper.x() - grid_.lower.x()) / grid_.resolution)) + 1;
  const int ny = static_cast<int>(std::lround((grid_.upper.y() - grid_.lower.y()) / grid_.resolution)) + 1;
  RowMatrix u;
  if (obs.potential()) {
    u.resize(nx, ny);
    Vector y(2);
    for (int a = 0; a < nx; ++a)
      for (int b = 0; b < ny; ++b) {
        y << grid_.lower.x() + a * grid_.resolution, grid_.lower.y() + b * grid_.resolution;
        u(a, b) = obs.potential()->value(y, nullptr, nullptr);
      }
  }
  auto t = std::make_shared<const SoftValueIteration>(obs.goals(), grid_, n, obs.weights(), u, obs.prior());
  cache_[n] = t;
  return t;
}

void SoftValueIterationInference::infer(const Observer& obs, ObserverWorkspace& ws, bool) const {
  const int n = static_cast<int>(ws.y.rows());
  const int k = obs.numGoals();
  if (n < 3) throw InvalidArgument("trajectory must have N >= 3 waypoints for inference 'soft_value_iteration'");
  const auto vi = tables(obs, n);
  Vector a(k);
  const Eigen::Vector2d s = ws.y.row(0).transpose();
  for (int g = 0; g < k; ++g) a(g) = obs.logPrior()(g) - vi->logPartition(g, s, 0);
  for (int i = 1; i < n - 1; ++i) {
    if (ws.source[i] != i) { ws.log_p.row(i).setZero(); continue; }
    const Eigen::Vector2d y = ws.y.row(i).transpose();
    for (int g = 0; g < k; ++g) ws.log_p(i, g) = a(g) + vi->logPartition(g, y, i);
  }
  normalizeBelief(obs, a, ws);
}

}  // namespace legible
