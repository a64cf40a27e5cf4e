// Observer: the model of a person watching the robot (thesis §3.2-3.3, §8.1). It holds the
// candidate goals, a prior P(G), the cost C it assumes the robot minimises (Eq. 3.7 with
// per-dimension weights C_W, Eq. 5.20) in an observed space (configuration, end-effector,
// camera), and occluded regions; it answers P(G | xi_{S->xi(t)}) at every waypoint.
//
// Discretisation. A trajectory has N waypoints at t_i = i / (N - 1), dt = 1 / (N - 1); with
// y_i = T(xi_i) the observed points,
//     C[xi] = 1/2 sum_i ||y_{i+1} - y_i||_W^2 / dt,
// the Riemann sum of Eq. 3.7 (so C does not depend on N for a straight line). The optimal
// discrete path from y at waypoint i to G at waypoint N - 1 is the straight line in N - 1 - i
// equal steps, of cost
//     V_G(y, t_i) = ||G - y||_W^2 / (2 (1 - t_i)),
// the value function of Eq. 3.18 (tested against that straight line's C). The snippet cost
// C[xi_{S->Q}] is the same for every goal and cancels in the normalisation, so
//     log P(G | xi_{0..i}) = log P(G) + V_G(S, 0) - V_G(y_i, t_i) - logsumexp_H(...)   (3.18)
// At the last waypoint (t = 1) the remaining time is zero and V_G is 0 at G and +inf
// elsewhere; we take the limit t -> 1 of the expression above, which is finite: all mass goes
// to the goal nearest y_{N-1} in ||.||_W (ties share it as the limit does). Everything is
// computed in log space; exp is only taken of log-probabilities (<= 0).
//
// Occlusion (§8.1). A waypoint whose occlusion point (the configuration for a configuration
// observer, the tip's world position otherwise) lies inside an occluder box is not observed.
// For the quadratic C, integrating over the unseen waypoints leaves the belief where the last
// visible waypoint put it: P at an occluded waypoint equals P at the last visible one (the
// start is always visible). The visibility mask is held fixed when differentiating.
//
// Inference and cost. How log P is computed is a GoalInference (goal_inference.hpp): the closed
// form above (the default, Eq. 3.18), Laplace (Eq. 3.17) or soft value iteration (Eq. 3.13,
// 2-D, no gradient); infer() and backpropagate() dispatch to it, so every cost and planner
// built on the Observer uses the selected one. With a potential u (ObserverPotential, e.g.
// obstacles: the observer of Fig. 6.8 who expects the robot to keep clear of them) the
// observer's cost is C' = C + sum_{i=1}^{N-2} u(y_i) dt; cost() returns C', so the predictable
// trajectory argmin C' (Eq. 3.10) bends around the obstacles, and the inference must be one
// that accounts for u (laplace, soft_value_iteration).
#pragma once

#include <memory>
#include <vector>

#include "legible/observer/goal_inference.hpp"
#include "legible/observer/observation_model.hpp"
#include "legible/observer/observer_potential.hpp"
#include "legible/observer/time_weighting.hpp"
#include "legible/core/types.hpp"

namespace legible {

/// An axis-aligned box (lower, upper corners) in the observer's occlusion space.
struct Occluder {
  Vector lower;
  Vector upper;
  bool contains(const Eigen::Ref<const Vector>& p) const;
};

struct ObserverOptions {
  Vector prior;                    ///< P(G), one positive entry per goal; empty = uniform
  Vector weights;                  ///< C_W, one positive entry per observed dimension; empty = 1
  std::vector<Occluder> occluders;  ///< regions the observer cannot see
  TimeWeighting weighting;         ///< default f(t) for the legibility score
  GoalInferencePtr inference;      ///< how P(G | snippet) is computed; null = closed form (laplace with a potential)
  ObserverPotentialPtr potential;  ///< U of C' = C + U in the observed space; null = none
};

/// Per-solve buffers of the inference (allocated on first use, reused while N stays the same).
struct ObserverWorkspace {
  RowMatrix y;                      ///< (N, observedDim) observed points
  RowMatrix world;                  ///< (N, worldDim) occlusion points
  std::vector<RowMatrix> jacobian;  ///< per waypoint dy/dq (empty for configuration space)
  RowMatrix log_p;                  ///< (N, n_goals) log P(G | xi_{0..i})
  RowMatrix p;                      ///< (N, n_goals) P(G | xi_{0..i})
  std::vector<int> source;          ///< waypoint whose observation sets the belief at i
  RowMatrix d2;                     ///< (N, n_goals) ||G - y_i||_W^2
  RowMatrix ds;                     ///< (N, n_goals) adjoint of the unnormalised log-scores
  RowMatrix dy;                     ///< (N, observedDim) adjoint of the observed points
  Vector scores;                    ///< (n_goals) scratch
  RowMatrix score_gradient;         ///< (N, n_goals * observedDim) ds_G(i)/dy_i (laplace)
  RowMatrix start_gradient;         ///< (n_goals, observedDim) da_G/dS (laplace)
  std::unique_ptr<ObservationScratch> scratch;
  int rows = -1;
};

class Observer {
 public:
  /// `goals`: one goal per row, of model->goalDim() entries. Throws InvalidArgument naming
  /// the argument for: no goals, wrong dimension, NaN/inf, duplicate goals (identical up to
  /// 1e-12 of their scale), a prior or weights of the wrong length or not positive, occluders
  /// of the wrong dimension or with lower > upper, a potential of another dimension than the
  /// observed space, an inference that cannot serve this observer (GoalInference::check).
  Observer(const RowMatrix& goals, ObservationModelPtr model, ObserverOptions options = {});

  int numGoals() const { return static_cast<int>(goals_.rows()); }
  int observedDim() const { return model_->observedDim(); }
  int configurationDim() const { return model_->configurationDim(); }
  /// Goals in the observed space (n_goals, observedDim).
  const RowMatrix& goals() const { return goals_; }
  /// Goals as given by the user.
  const RowMatrix& userGoals() const { return user_goals_; }
  const Vector& prior() const { return prior_; }
  const Vector& logPrior() const { return log_prior_; }
  const GoalInference& inference() const { return *inference_; }
  const ObserverPotentialPtr& potential() const { return potential_; }
  const Vector& weights() const { return weights_; }
  const std::vector<Occluder>& occluders() const { return occluders_; }
  const TimeWeighting& weighting() const { return weighting_; }
  const ObservationModel& model() const { return *model_; }
  ObservationModelPtr modelPtr() const { return model_; }

  /// Throws InvalidArgument naming `arg` unless `trajectory` is (N >= 2, configurationDim())
  /// and finite.
  void checkTrajectory(const Trajectory& trajectory, const std::string& arg = "trajectory") const;
  /// Throws InvalidArgument naming `arg` unless 0 <= index < numGoals().
  void checkGoalIndex(int index, const std::string& arg = "goal_index") const;

  /// Observes every waypoint (with Jacobians when asked) and fills ws.log_p, ws.p, ws.source
  /// with the selected inference.
  void infer(const Trajectory& trajectory, ObserverWorkspace& ws, bool with_jacobians) const;
  /// Back-propagates dF/dlog P (N, n_goals; ws as left by infer(..., true)) into dF/dxi.
  /// Uses that log P(G | xi_{0..i}) depends only on the start and waypoint source[i]. Throws
  /// InvalidArgument naming the inference when it has no gradient (soft_value_iteration).
  void backpropagate(const Trajectory& trajectory, ObserverWorkspace& ws, const RowMatrix& dlogp,
                     Trajectory& gradient) const;

  /// P(G | xi_{S->xi(t_i)}) for every waypoint: (N, n_goals), rows sum to 1.
  RowMatrix goalProbabilities(const Trajectory& trajectory) const;
  /// log P(G | xi_{S->xi(t_i)}), (N, n_goals).
  RowMatrix logGoalProbabilities(const Trajectory& trajectory) const;
  /// The observer's cost C[xi] (C'[xi] with a potential) in its observed space.
  double cost(const Trajectory& trajectory) const;
  /// C[xi] (C') and its gradient.
  double costAndGradient(const Trajectory& trajectory, ObserverWorkspace& ws, Trajectory& gradient) const;
  /// V_G(y, t) = ||G - y||_W^2 / (2 (1 - t)) for t in [0, 1) (observed-space y).
  double valueFunction(const Vector& y, int goal, double t) const;
  /// The observed points y_i = T(xi_i), (N, observedDim) (no inference).
  RowMatrix observedPoints(const Trajectory& trajectory) const;
  /// True for waypoints the observer sees (N entries).
  std::vector<bool> visibility(const Trajectory& trajectory) const;

 private:
  RowMatrix user_goals_;
  RowMatrix goals_;
  ObservationModelPtr model_;
  Vector prior_;
  Vector log_prior_;
  Vector weights_;
  std::vector<Occluder> occluders_;
  TimeWeighting weighting_;
  GoalInferencePtr inference_;
  ObserverPotentialPtr potential_;
};

using ObserverPtr = std::shared_ptr<const Observer>;

/// Legibility of Eq. 3.19: sum_i f_i P(G_R | xi_{0..i}) with f normalised (`weighting`).
double legibilityScore(const Observer& observer, const Trajectory& trajectory, int goal_index,
                       const TimeWeighting& weighting);
/// First time t_i at which P(G_R | xi_{0..i}) exceeds `threshold`, or -1 if never.
double firstConfidentTime(const Observer& observer, const Trajectory& trajectory, int goal_index,
                          double threshold = 0.8);

}  // namespace legible
