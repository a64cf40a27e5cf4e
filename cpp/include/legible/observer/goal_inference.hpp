// GoalInference: how an Observer turns what it has seen into P(G | xi_{S->Q}) (thesis §3.3).
// Every inference computes, for each visible interior waypoint i and goal G, an unnormalised
// log-score
//     s_G(i) = a_G - v_G(y_i, t_i),      a_G = log P(G) + v_G(S, 0),
// with v_G(y, t) = -log of the path integral of exp(-C') over the completions from y at t_i to
// G (Eq. 3.13: the snippet's cost is the same for every goal and cancels), and normalises it
// in log space. The implementations differ in v_G:
//   closed_form            v_G = V_G = ||G - y||_W^2 / (2 (1 - t)) for the quadratic C, whose
//                          Laplace approximation is exact (Eq. 3.18); analytic gradient.
//   laplace                v_G = V'_G + 1/2 log|H_G| for a general C' = C + U (Eq. 3.17, the
//                          Laplace approximation of Eq. 3.16); analytic gradient.
//   soft_value_iteration   v_G = -log Z_G from soft-max value iteration on a grid, the exact
//                          Eq. 3.13 in a 2-D observed space; no gradient.
// What is shared lives here: the normalisation, the t = 1 limit (all mass on the goals nearest
// y_{N-1} in ||.||_W, weighted by a_G: every v_G grows like ||G - y||_W^2 / (2 (1 - t)) there),
// occlusion (an occluded waypoint keeps the belief of the last visible one, §8.1; exact for
// the quadratic C, an approximation for C' = C + U), and the adjoint of the normalisation.
// An inference is immutable once built except for caches it guards itself; the Observer keeps
// its own clone, so one inference object may configure several observers.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "legible/core/types.hpp"

namespace legible {

class Observer;
struct ObserverWorkspace;

class GoalInference {
 public:
  virtual ~GoalInference() = default;
  /// "closed_form", "laplace" or "soft_value_iteration".
  virtual std::string name() const = 0;
  /// True when backpropagate() is implemented (the planners need it).
  virtual bool hasGradient() const = 0;
  /// A fresh copy with empty caches, owned by one Observer.
  virtual std::shared_ptr<const GoalInference> clone() const = 0;
  /// Throws InvalidArgument naming `inference` if this inference cannot serve `observer`
  /// (called once by the Observer's constructor).
  virtual void check(const Observer& observer) const;
  /// Fills ws.log_p and ws.p from the observed points ws.y, ws.d2 = ||G - y_i||_W^2 and the
  /// visibility ws.source (all set by the Observer).
  virtual void infer(const Observer& observer, ObserverWorkspace& ws, bool with_gradient) const = 0;
  /// Adds d F / d y into ws.dy (zeroed by the caller) given ws.ds, the adjoint of the
  /// unnormalised log-scores s (N, n_goals; row 0 carries nothing, the a_G dependence on the
  /// start is the implementation's to add). Only called when hasGradient().
  virtual void backpropagate(const Observer& observer, ObserverWorkspace& ws) const;
};

using GoalInferencePtr = std::shared_ptr<const GoalInference>;

/// Options of makeGoalInference; each applies to one inference (unset = its default).
struct GoalInferenceOptions {
  std::optional<int> max_iterations;  ///< laplace: Newton iterations per completion
  std::optional<double> tolerance;    ///< laplace: Newton decrement tolerance
  std::optional<Vector> lower;        ///< soft_value_iteration: grid corner (required)
  std::optional<Vector> upper;        ///< soft_value_iteration: grid corner (required)
  std::optional<double> resolution;   ///< soft_value_iteration: node spacing (default 0.02)
};

/// The inference named `name` ("closed_form", "laplace", "soft_value_iteration") with
/// `options`. Throws InvalidArgument naming `inference` for other names and naming
/// `inference_options` for an option the inference does not take, a missing grid corner, or a
/// value its constructor rejects.
GoalInferencePtr makeGoalInference(const std::string& name, const GoalInferenceOptions& options = {});

/// The shared normalisation. On entry ws.log_p rows 1 .. N-2 hold the scores s_G(i) of the
/// visible waypoints (rows of occluded ones are ignored); `a` holds a_G. Sets row 0 to the
/// prior, normalises rows 1 .. N-2 (logsumexp), takes the t = 1 limit in row N-1 from
/// ws.d2.row(N-1), copies occluded rows from their source, and fills ws.p. Throws
/// InvalidArgument if `a` or ws.d2 is not finite (the value function overflows).
void normalizeBelief(const Observer& observer, const Vector& a, ObserverWorkspace& ws);

/// ws.ds = adjoint of the unnormalised scores for dF/dlog P = `dlogp` (softmax Jacobian,
/// accumulated on each waypoint's source; zero for the start and the t = 1 limit).
void scoreAdjoint(const RowMatrix& dlogp, ObserverWorkspace& ws);

}  // namespace legible
