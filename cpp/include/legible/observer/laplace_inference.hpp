// LaplaceInference: goal inference for a general observer cost C' = C + U (thesis Eq. 3.17),
//   C'[xi] = sum_i ||y_{i+1} - y_i||_W^2 / (2 dt) + sum over the interior waypoints of u(y_i) dt,
// with u a smooth potential (e.g. an obstacle term, Fig. 6.8). For each waypoint and goal the
// optimal suffix xi*_{Q->G} is found by Newton's method (dense Hessian of the free suffix
// waypoints) and the path integral of Eq. 3.13 is replaced by its Laplace approximation
// (Eq. 3.16): log ∫exp(-C') ≈ -C'[xi*] - 1/2 log|H| + const, so
//   log P(G | xi_{S->Q}) = log P(G) - V_G(Q) - 1/2 log|H_{Q->G}| + V_G(S) + 1/2 log|H_{S->G}|
// (Eq. 3.17 with the determinants as Eq. 3.16 gives them). For u = 0 the Hessian is constant
// and this is Eq. 3.18 exactly. Meant for low-dimensional observed spaces and tests: it solves
// N * n_goals small optimisations per call. The potential u at the goal itself is not counted
// (as in SoftValueIteration, whose exact answer the test compares with).
#pragma once

#include <functional>

#include "legible/core/types.hpp"

namespace legible {

/// u(y), and its gradient and Hessian when the pointers are not null.
using Potential = std::function<double(const Vector& y, Vector* gradient, Eigen::MatrixXd* hessian)>;

class LaplaceInference {
 public:
  /// Throws InvalidArgument for no goals, NaN, weights/prior of the wrong length or not positive.
  LaplaceInference(const RowMatrix& goals, Potential potential, const Vector& weights = Vector(),
                   const Vector& prior = Vector());
  /// P(G | xi_{0..i}) for every waypoint (N, n_goals). Throws PlanningError if a suffix
  /// Hessian is not positive definite (the Laplace approximation does not exist there).
  RowMatrix goalProbabilities(const Trajectory& trajectory) const;
  /// Optimal suffix cost V_G(y, t_i) of an N-point trajectory and 1/2 log|H| at its optimum.
  std::pair<double, double> value(const Vector& y, int goal, int i, int n) const;

 private:
  RowMatrix goals_;
  Potential u_;
  Vector w_, log_prior_;
};

}  // namespace legible
