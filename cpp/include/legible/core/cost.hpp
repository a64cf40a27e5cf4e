// Cost: one term of a trajectory objective. New terms (obstacles, legibility, deception,
// adaptation priors) are new classes. A Cost may keep scratch buffers sized on first use, so
// one instance serves one solve at a time.
#pragma once

#include <memory>
#include <string>

#include "legible/core/types.hpp"

namespace legible {

class Cost {
 public:
  virtual ~Cost() = default;
  /// Short name used in Result::cost_history ("smoothness", "obstacle", "legibility", ...).
  virtual std::string name() const = 0;
  /// Value for a whole trajectory (N, dof), endpoints included.
  virtual double value(const Trajectory& trajectory) = 0;
  /// Value, and its gradient with respect to every waypoint written into `gradient`
  /// (same shape as the trajectory; the solver ignores rows that are not free).
  virtual double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient) = 0;
};

using CostPtr = std::shared_ptr<Cost>;

}  // namespace legible
