// SoftValueIteration: the exact goal inference of Eq. 3.13 in a 2-D observed space, by
// soft-max value iteration on a grid (thesis §3.3, [239]). For a cost
//   C'[xi] = sum_i ||y_{i+1} - y_i||_W^2 / (2 dt) + sum_i u(y_{i+1}) dt
// (Eq. 3.7 plus an optional potential u, e.g. an obstacle term, Fig. 6.8) it computes
//   Z_G(y, t_k) = sum over grid paths from y at waypoint k to G at waypoint N-1 of exp(-C'),
// the path integral of Eq. 3.13's numerator, backward in time with the separable Gaussian
// kernel of the quadratic term (two small matrix products per step). The goal is spread over
// its 4 surrounding grid nodes (bilinear weights); values between nodes are interpolated
// bilinearly in log space. Then, as the snippet cost is the same for every goal,
//   P(G | xi_{0..i}) ∝ P(G) Z_G(y_i, t_i) / Z_G(S, 0).
// For u = 0 this reproduces the analytic (Laplace-exact) Eq. 3.18 up to grid error: the test.
// These are the tables; SoftValueIterationInference (soft_value_iteration_inference.hpp) serves
// them to an Observer.
#pragma once

#include <vector>

#include "legible/core/types.hpp"

namespace legible {

struct Grid2D {
  Eigen::Vector2d lower = Eigen::Vector2d::Zero();
  Eigen::Vector2d upper = Eigen::Vector2d::Ones();
  double resolution = 0.02;  ///< node spacing (m, > 0)
};

class SoftValueIteration {
 public:
  /// `goals` (k, 2) inside the grid; `weights` C_W (2, positive); `n_waypoints` N >= 3 of the
  /// trajectories to be scored; `potential` empty or (nx, ny) values of u at the nodes
  /// (nx = round((upper.x - lower.x) / resolution) + 1). Throws InvalidArgument otherwise.
  SoftValueIteration(const RowMatrix& goals, const Grid2D& grid, int n_waypoints,
                     const Vector& weights = Vector(), const RowMatrix& potential = RowMatrix(),
                     const Vector& prior = Vector());
  /// P(G | xi_{0..i}) for every waypoint (N, k); the trajectory must have N rows inside the grid.
  RowMatrix goalProbabilities(const Trajectory& trajectory) const;
  /// log Z_G(y, t_k) (bilinear in log space).
  double logPartition(int goal, const Eigen::Vector2d& y, int k) const;
  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  Grid2D grid_;
  int n_, nx_, ny_;
  Vector log_prior_;
  std::vector<std::vector<RowMatrix>> log_z_;  ///< [goal][waypoint] (nx, ny)
};

}  // namespace legible
