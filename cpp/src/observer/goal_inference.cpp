#include "legible/observer/goal_inference.hpp"

#include <cmath>
#include <limits>

#include "legible/observer/closed_form_inference.hpp"
#include "legible/observer/laplace_inference.hpp"
#include "legible/observer/observer.hpp"
#include "legible/observer/soft_value_iteration_inference.hpp"

namespace legible {

void GoalInference::check(const Observer&) const {}

void GoalInference::backpropagate(const Observer&, ObserverWorkspace&) const {
  throw InvalidArgument("the observer's inference '" + name() +
                        "' has no gradient; gradient-based planners need inference='closed_form' or 'laplace'");
}

GoalInferencePtr makeGoalInference(const std::string& name, const GoalInferenceOptions& o) {
  const bool laplace_opts = o.max_iterations || o.tolerance;
  const bool grid_opts = o.lower || o.upper || o.resolution;
  auto refuse = [&](const std::string& keys) {
    throw InvalidArgument("inference_options " + keys + " do not apply to inference '" + name + "'");
  };
  if (name == "closed_form") {
    if (laplace_opts) refuse("max_iterations/tolerance");
    if (grid_opts) refuse("lower/upper/resolution");
    return std::make_shared<ClosedFormInference>();
  }
  if (name == "laplace") {
    if (grid_opts) refuse("lower/upper/resolution");
    LaplaceOptions l;
    if (o.max_iterations) l.max_iterations = *o.max_iterations;
    if (o.tolerance) l.tolerance = *o.tolerance;
    return std::make_shared<LaplaceInference>(l);
  }
  if (name == "soft_value_iteration") {
    if (laplace_opts) refuse("max_iterations/tolerance");
    if (!o.lower || !o.upper)
      throw InvalidArgument("inference 'soft_value_iteration' needs inference_options lower and upper (the grid's "
                            "corners in the observed space)");
    requireVector(*o.lower, 2, "inference_options lower");
    requireVector(*o.upper, 2, "inference_options upper");
    Grid2D grid;
    grid.lower = *o.lower;
    grid.upper = *o.upper;
    if (o.resolution) grid.resolution = *o.resolution;
    return std::make_shared<SoftValueIterationInference>(grid);
  }
  throw InvalidArgument("inference must be 'closed_form', 'laplace' or 'soft_value_iteration', got '" + name + "'");
}

void normalizeBelief(const Observer& obs, const Vector& a, ObserverWorkspace& ws) {
  const int n = static_cast<int>(ws.y.rows());
  const int k = obs.numGoals();
  const double inf = std::numeric_limits<double>::infinity();
  // Finite inputs can still overflow ||G - y||_W^2 (coordinates near 1e154, huge weights);
  // inf - inf would then give NaN probabilities.
  if (!a.allFinite() || !ws.d2.allFinite())
    throw InvalidArgument("the observer's value function overflows: ||G - y||_W^2 is not finite for these "
                          "goals, weights and trajectory (rescale them)");
  // A score can still overflow where ||G - y||_W^2 is finite but near 1e308 and is divided by
  // the remaining time, or a completion's cost overflows: a visible row whose maximum is not
  // finite would give NaN below, so refuse it (single -inf entries are fine: P = 0 there).
  for (int i = 1; i + 1 < n; ++i) {
    if (ws.source[i] != i) continue;
    const double smax = ws.log_p.row(i).maxCoeff();
    if (!std::isfinite(smax) || ws.log_p.row(i).hasNaN())
      throw InvalidArgument("the observer's value function overflows at waypoint " + std::to_string(i) +
                            " for these goals, weights and trajectory (rescale goals and trajectory)");
  }
  // Row-wise logsumexp: after subtracting the row maximum the exponents are <= 0 and finite,
  // so the vectorised exp is safe; the rows with -inf entries (t = 1) are set below.
  if (n > 2) {
    auto s = ws.log_p.middleRows(1, n - 2);
    const Vector smax = s.rowwise().maxCoeff();
    s.colwise() -= smax;
    ws.p.middleRows(1, n - 2) = s.array().exp().matrix();
    const Vector sum = ws.p.middleRows(1, n - 2).rowwise().sum();
    ws.p.middleRows(1, n - 2).array().colwise() /= sum.array();
    s.colwise() -= sum.array().log().matrix();
  }
  ws.log_p.row(0) = obs.logPrior().transpose();
  ws.p.row(0) = obs.prior().transpose();
  {
    // Limit t -> 1: only the nearest goals keep mass, shared by their a_G.
    const Vector d2 = ws.d2.row(n - 1).transpose();
    const double dmin = d2.minCoeff();
    double amax = -inf;
    for (int g = 0; g < k; ++g)
      if (d2(g) - dmin <= 1e-12 * (1.0 + dmin)) amax = std::max(amax, a(g));
    double sum = 0.0;
    for (int g = 0; g < k; ++g)
      if (d2(g) - dmin <= 1e-12 * (1.0 + dmin)) sum += std::exp(a(g) - amax);
    for (int g = 0; g < k; ++g) {
      const bool kept = d2(g) - dmin <= 1e-12 * (1.0 + dmin);
      ws.log_p(n - 1, g) = kept ? a(g) - amax - std::log(sum) : -inf;
      ws.p(n - 1, g) = kept ? std::exp(ws.log_p(n - 1, g)) : 0.0;
    }
  }
  // Occluded waypoints keep the belief of the last visible one (sources precede them).
  for (int i = 1; i < n; ++i)
    if (ws.source[i] != i) {
      ws.log_p.row(i) = ws.log_p.row(ws.source[i]);
      ws.p.row(i) = ws.p.row(ws.source[i]);
    }
}

void scoreAdjoint(const RowMatrix& dlogp, ObserverWorkspace& ws) {
  const int n = static_cast<int>(ws.y.rows());
  ws.ds.setZero();
  for (int i = 0; i < n; ++i) {
    const int src = ws.source[i];
    if (src == 0 || src == n - 1) continue;  // prior and the t = 1 limit do not move locally
    const double total = dlogp.row(i).sum();
    ws.ds.row(src) += dlogp.row(i) - total * ws.p.row(src);
  }
}

}  // namespace legible
