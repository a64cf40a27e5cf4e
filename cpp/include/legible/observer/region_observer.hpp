// RegionObserver: goal inference over goal regions (thesis Ch. 9 open problem; Eq. 3.18 with
// each candidate goal a region, see region_goal.hpp). It watches the robot as a base Observer
// does (same observed space, weights W, occluders, time weighting, cost C; the base observer's
// own goals are not used) and scores each region R at waypoint i (t_i = i/(N-1), tau = 1 - t_i)
//   s_R(i) = log P(R) + log M_R(y_i, S, tau_i),   log P(R | xi_{0..i}) = s_R - logsumexp_H s_H.
// At t = 0 the belief is the prior; at t = 1 it is the limit tau -> 0 as in observer.hpp: all
// mass to the regions nearest y_{N-1} in ||.||_W (their closest points tie within 1e-12), shared
// by log P(R) + V_{g*}(S, 0), g* the closest point (for a point region this is the discrete
// observer's rule, so a region collapsed to a point gives Observer's results back). Occluded
// waypoints keep the belief of the last visible one.
// Gradient: ds_R / dy_i = W (m_R - y_i) / tau_i and ds_R / dS = -W (m_R - S), m_R the tilted
// mean of region_goal.hpp, then through the observation Jacobian; the t = 1 row is piecewise
// constant (zero gradient), as for the discrete observer.
#pragma once

#include <vector>

#include "legible/core/cost.hpp"
#include "legible/observer/observer.hpp"
#include "legible/observer/region_goal.hpp"

namespace legible {

/// Per-call buffers of RegionObserver::infer.
struct RegionWorkspace {
  ObserverWorkspace base;        ///< observations, Jacobians and visibility from the base observer
  RowMatrix log_p;               ///< (N, n_regions)
  RowMatrix p;                   ///< (N, n_regions)
  std::vector<RowMatrix> mean;   ///< per region: (N, observedDim) tilted means m_R(i)
  RowMatrix ds;                  ///< (N, n_regions) adjoint of the scores
  RowMatrix dy;                  ///< (N, observedDim) adjoint of the observations
};

class RegionObserver {
 public:
  /// `regions` live in the base observer's observed space; `prior` one positive entry per
  /// region (empty: uniform). Throws InvalidArgument for a null base, no regions, a null
  /// region, a region of the wrong dimension or not usable with W, a bad prior.
  RegionObserver(std::vector<ObserverRegionPtr> regions, ObserverPtr base, Vector prior = {});

  int numRegions() const { return static_cast<int>(regions_.size()); }
  const ObserverRegion& region(int r) const { return *regions_.at(r); }
  const std::vector<ObserverRegionPtr>& regions() const { return regions_; }
  const Observer& base() const { return *base_; }
  ObserverPtr basePtr() const { return base_; }
  const Vector& prior() const { return prior_; }
  /// Throws InvalidArgument naming `arg` unless 0 <= index < numRegions().
  void checkRegionIndex(int index, const std::string& arg = "region_index") const;

  /// Fills ws.log_p, ws.p (and the tilted means when `with_gradients`).
  void infer(const Trajectory& trajectory, RegionWorkspace& ws, bool with_gradients) const;
  /// dF/dxi from dF/dlog P (N, n_regions), ws as left by infer(..., true).
  void backpropagate(const Trajectory& trajectory, RegionWorkspace& ws, const RowMatrix& dlogp,
                     Trajectory& gradient) const;
  RowMatrix goalProbabilities(const Trajectory& trajectory) const;
  RowMatrix logGoalProbabilities(const Trajectory& trajectory) const;

 private:
  std::vector<ObserverRegionPtr> regions_;
  ObserverPtr base_;
  Vector prior_, log_prior_;
};

using RegionObserverPtr = std::shared_ptr<const RegionObserver>;

/// LEGIBILITY over regions (Eq. 3.19 with G_R a region): sum_i f_i P(R | xi_{0..i}).
double regionLegibility(const RegionObserver& observer, const Trajectory& trajectory, int region_index,
                        const TimeWeighting& weighting);

/// -LEGIBILITY over regions as a Cost (the planner minimises it), with its exact gradient.
class RegionLegibilityCost : public Cost {
 public:
  /// The weighting defaults to the base observer's. Throws InvalidArgument for a null observer
  /// or an index out of range.
  RegionLegibilityCost(RegionObserverPtr observer, int region_index);
  RegionLegibilityCost(RegionObserverPtr observer, int region_index, TimeWeighting weighting);
  std::string name() const override { return "region_legibility"; }
  using Cost::value;
  using Cost::valueAndGradient;
  std::unique_ptr<CostWorkspace> makeWorkspace() const override;
  double value(const Trajectory& trajectory, CostWorkspace& workspace) const override;
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                          CostWorkspace& workspace) const override;

 private:
  RegionObserverPtr observer_;
  int region_;
  TimeWeighting weighting_;
};

}  // namespace legible
