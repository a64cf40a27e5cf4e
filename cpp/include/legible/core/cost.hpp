// Cost: one term of a trajectory objective. New terms (obstacles, legibility, deception,
// adaptation priors) are new classes.
//
// Terms are stateless, as Pinocchio splits Model and Data: a Cost holds only what defines it
// (an observer, a metric, an SDF), and everything an evaluation writes (kinematics, scratch
// matrices, the obstacle term's last clearances) lives in a CostWorkspace the cost creates
// with makeWorkspace(). One cost object can then serve several concurrent solves, each with its
// own workspace; a solver creates the workspaces once per solve, never per iteration. The one-
// argument value / valueAndGradient create a temporary workspace (convenient, not for loops).
#pragma once

#include <memory>
#include <string>

#include "legible/core/types.hpp"

namespace legible {

/// The scratch of one Cost for one solve (subclassed by each cost that needs any).
class CostWorkspace {
 public:
  virtual ~CostWorkspace() = default;
};

class Cost {
 public:
  virtual ~Cost() = default;
  /// Short name used in Result::cost_history ("smoothness", "obstacle", "legibility", ...).
  virtual std::string name() const = 0;
  /// A fresh workspace for evaluations of this cost (default: an empty one).
  virtual std::unique_ptr<CostWorkspace> makeWorkspace() const { return std::make_unique<CostWorkspace>(); }
  /// Value for a whole trajectory (N, dof), endpoints included. `workspace` must come from
  /// this cost's makeWorkspace().
  virtual double value(const Trajectory& trajectory, CostWorkspace& workspace) const = 0;
  /// Value, and its gradient with respect to every waypoint written into `gradient`
  /// (same shape as the trajectory; the solver ignores rows that are not free).
  virtual double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                                  CostWorkspace& workspace) const = 0;

  /// The same with a temporary workspace.
  double value(const Trajectory& trajectory) const { return value(trajectory, *makeWorkspace()); }
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient) const {
    return valueAndGradient(trajectory, gradient, *makeWorkspace());
  }
};

using CostPtr = std::shared_ptr<Cost>;

/// `workspace` as the workspace type `W` of a cost; throws InvalidArgument when it came from
/// another cost's makeWorkspace().
template <typename W>
W& workspaceAs(CostWorkspace& workspace, const char* cost) {
  auto* w = dynamic_cast<W*>(&workspace);
  if (!w) throw InvalidArgument(std::string("the workspace passed to ") + cost + " was not made by it");
  return *w;
}

}  // namespace legible
