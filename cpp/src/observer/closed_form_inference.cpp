#include "legible/observer/closed_form_inference.hpp"

#include "legible/observer/observer.hpp"

#include <cmath>

namespace legible {

std::shared_ptr<const GoalInference> ClosedFormInference::clone() const {
  return std::make_shared<ClosedFormInference>();
}

void ClosedFormInference::check(const Observer& observer) const {
  if (observer.potential())
    throw InvalidArgument("inference 'closed_form' assumes the quadratic C (Eq. 3.18) and would ignore the "
                          "obstacles; use inference='laplace' or 'soft_value_iteration' with obstacles");
}

void ClosedFormInference::infer(const Observer& obs, ObserverWorkspace& ws, bool) const {
  const int n = static_cast<int>(ws.y.rows());
  const int k = obs.numGoals();
  const RowMatrix& goals = obs.goals();
  const Vector& weights = obs.weights();
  // a_G = log P(G) + V_G(S, 0): the goal-dependent part that does not move with the waypoint.
  Vector a(k);
  for (int g = 0; g < k; ++g)
    a(g) = obs.logPrior()(g) + 0.5 * ((goals.row(g) - ws.y.row(0)).array().square() * weights.transpose().array()).sum();
  // All waypoints at once (vectorised): s(i, g) = a_G - d2(i, g) / (2 (1 - t_i)) of Eq. 3.18.
  for (int i = 1; i < n - 1; ++i) {
    const double half_inv_remaining = 0.5 * (n - 1) / static_cast<double>(n - 1 - i);
    ws.log_p.row(i) = a.transpose() - half_inv_remaining * ws.d2.row(i);
    // Finite d2 near 1e308 divided by the remaining time overflows to -inf for every goal
    // (then inf - inf = NaN). Rescaled, s = h (a / h - d2) with h = 1 / (2 (1 - t)): shift
    // a / h - d2 by its maximum before multiplying, so the best goal scores 0 and the others
    // h times a non-positive finite number (-inf at worst: P = 0, the correct limit).
    if (!std::isfinite(ws.log_p.row(i).maxCoeff()) || ws.log_p.row(i).hasNaN()) {
      const Eigen::RowVectorXd r = a.transpose() / half_inv_remaining - ws.d2.row(i);
      ws.log_p.row(i) = half_inv_remaining * (r.array() - r.maxCoeff()).matrix();
    }
  }
  normalizeBelief(obs, a, ws);
}

void ClosedFormInference::backpropagate(const Observer& obs, ObserverWorkspace& ws) const {
  const int n = static_cast<int>(ws.y.rows());
  const int k = obs.numGoals();
  const RowMatrix& goals = obs.goals();
  const Vector& weights = obs.weights();
  for (int i = 1; i < n - 1; ++i) {
    if (ws.source[i] != i) continue;
    const double remaining = 1.0 - static_cast<double>(i) / (n - 1);
    for (int g = 0; g < k; ++g) {
      const double c = ws.ds(i, g);
      if (c == 0.0) continue;
      // s_G = a_G(S) - ||G - y||^2_W / (2 (1 - t)): ds/dy = W (G - y) / (1 - t), da/dS = -W (G - S).
      ws.dy.row(i) += (c / remaining) * ((goals.row(g) - ws.y.row(i)).array() * weights.transpose().array()).matrix();
      ws.dy.row(0) -= c * ((goals.row(g) - ws.y.row(0)).array() * weights.transpose().array()).matrix();
    }
  }
}

}  // namespace legible
