// SoftValueIterationInference: the exact goal inference of Eq. 3.13 for an Observer with a 2-D
// observed space (a planar point robot's configuration, a camera's image plane), on a grid.
// For every trajectory length N it builds (once, then cached) the SoftValueIteration tables
// log Z_G(y, t_k) of the Observer's C' = C + U (its weights C_W and potential, see
// soft_value_iteration.hpp), and scores s_G(i) = log P(G) + log Z_G(y_i, t_i) - log Z_G(S, 0).
// The normalisation, the t = 1 limit and occlusion are the shared ones (goal_inference.hpp).
// It has no gradient: the tables are interpolated bilinearly, so their derivative jumps from
// cell to cell; the planners refuse it (InvalidArgument naming `inference`).
// Costs: building the tables is O(N * n_goals * nx * ny * (nx + ny)); the grid's node counts
// are capped at kMaxNodesPerAxis so a call is bounded.
#pragma once

#include <map>
#include <memory>
#include <mutex>

#include "legible/observer/goal_inference.hpp"
#include "legible/observer/soft_value_iteration.hpp"

namespace legible {

class SoftValueIterationInference : public GoalInference {
 public:
  static constexpr int kMaxNodesPerAxis = 1001;
  /// Throws InvalidArgument naming inference_options for a resolution that is not > 0, upper
  /// not above lower, non-finite corners, or more than kMaxNodesPerAxis nodes on an axis.
  explicit SoftValueIterationInference(const Grid2D& grid);
  std::string name() const override { return "soft_value_iteration"; }
  bool hasGradient() const override { return false; }
  std::shared_ptr<const GoalInference> clone() const override;
  /// Needs a 2-D observed space and every goal inside the grid.
  void check(const Observer& observer) const override;
  void infer(const Observer& observer, ObserverWorkspace& ws, bool with_gradient) const override;
  const Grid2D& grid() const { return grid_; }

 private:
  std::shared_ptr<const SoftValueIteration> tables(const Observer& observer, int n) const;
  Grid2D grid_;
  mutable std::mutex mutex_;
  mutable std::map<int, std::shared_ptr<const SoftValueIteration>> cache_;
};

}  // namespace legible
