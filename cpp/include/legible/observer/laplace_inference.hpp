// LaplaceInference: goal inference for a general observer cost C' = C + U (thesis Eq. 3.17),
//   C'[xi] = sum_i ||y_{i+1} - y_i||_W^2 / (2 dt) + sum over the interior waypoints of u(y_i) dt,
// with u the Observer's potential (an ObserverPotential, e.g. obstacles, Fig. 6.8; none = 0).
// For each visible waypoint y_i and goal G the optimal completion z* (the free waypoints from
// t_i to G at t = 1) is found by Newton's method from the straight line; the Hessian H of the
// completion's cost is block tridiagonal (d x d blocks), so every solve, log|H| and the
// diagonal blocks of H^-1 cost O(remaining waypoints * d^3). The path integral of Eq. 3.13 is
// replaced by its Laplace approximation (Eq. 3.16), log ∫ exp(-C') ≈ -C'[z*] - 1/2 log|H| + c:
//   v_G(y_i, t_i) = V'_G(y_i) + 1/2 log|H_G(y_i)|,  s_G(i) = log P(G) + v_G(S, 0) - v_G(y_i, t_i).
// For u = 0, H is the same for every goal and cancels, the straight line is optimal, and this is
// Eq. 3.18 (the closed form) up to rounding. The potential at the completion's end points is
// not counted: at y_i it belongs to the snippet (the same for every goal), at G to no one.
//
// Gradient (analytic). By the envelope theorem dV'_G/dy = W (y - z*_1) / dt: only the first
// step's term depends on y directly. The log-determinant moves with the optimum:
//   d(1/2 log|H|)/dy_c = 1/2 dt sum_j tr( (H^-1)_jj  D^3u(z*_j)[dz*_j/dy_c] ),
//   dz*/dy = H^-1 [W/dt; 0; ...]   (implicit differentiation of the optimality condition),
// with the third derivative from ObserverPotential::hessianDerivative; it is zero for u = 0.
// The local optimum found from the straight line is a function of y_i alone, so log P at a
// waypoint depends only on the start and that waypoint, as backpropagation assumes.
//
// Failure is typed: a Hessian that is not positive definite at the optimum (the potential is
// too sharp for Eq. 3.16) or a Newton solve that does not converge throws PlanningError.
#pragma once

#include <utility>

#include "legible/observer/goal_inference.hpp"

namespace legible {

struct LaplaceOptions {
  int max_iterations = 100;  ///< Newton iterations per completion (>= 1)
  double tolerance = 1e-12;  ///< stop when the Newton decrement^2 / 2 <= tolerance (1 + |C'|)
};

class LaplaceInference : public GoalInference {
 public:
  /// Throws InvalidArgument naming inference_options for max_iterations < 1 or a tolerance
  /// that is not a finite number > 0.
  explicit LaplaceInference(LaplaceOptions options = {});
  std::string name() const override { return "laplace"; }
  bool hasGradient() const override { return true; }
  std::shared_ptr<const GoalInference> clone() const override;
  void infer(const Observer& observer, ObserverWorkspace& ws, bool with_gradient) const override;
  void backpropagate(const Observer& observer, ObserverWorkspace& ws) const override;
  const LaplaceOptions& options() const { return options_; }

  /// v_G's two parts for an N-waypoint trajectory at waypoint i (0 <= i < N - 1) from the
  /// observed point y: {V'_G(y, t_i), 1/2 log|H|}; with `gradient` not null it receives
  /// d(V' + 1/2 log|H|)/dy.
  std::pair<double, double> completion(const Observer& observer, const Vector& y, int goal, int i, int n,
                                       Vector* gradient = nullptr) const;

 private:
  LaplaceOptions options_;
};

}  // namespace legible
