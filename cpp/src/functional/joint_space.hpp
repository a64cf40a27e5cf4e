// JointSpace (internal to the functional planner): the OMPL state space of a robot's joints and
// conversions between OMPL states and configuration vectors.
#pragma once

#include <cstdint>
#include <vector>

#include <ompl/base/StateSpace.h>

#include "legible/robot/robot_model.hpp"

namespace legible::functional {

/// OMPL state space built from the joint limits. Bounded joints only: one
/// RealVectorStateSpace. With continuous joints: a compound space, one subspace per joint in
/// joint order (SO(2) for continuous joints, a bounded real line otherwise).
/// Every state sampler the space allocates gets a local seed derived from `seed` and a
/// counter, so samplers created lazily during a solve are reproducible too.
class JointSpace {
 public:
  JointSpace(const RobotModel& robot, std::uint32_t seed);

  const ompl::base::StateSpacePtr& space() const { return space_; }
  int dof() const { return dof_; }
  bool hasContinuous() const { return compound_; }

  /// Writes q into an allocated state (continuous joints wrapped to [-pi, pi)).
  void toState(const Eigen::Ref<const Vector>& q, ompl::base::State* state) const;
  /// Reads a state into q (q must have dof() entries).
  void fromState(const ompl::base::State* state, Eigen::Ref<Vector> q) const;
  /// Shifts the continuous joints of q by multiples of 2 pi to lie within pi of `reference`,
  /// so that the straight segment reference -> q is the short way round.
  void unwrapNear(const Eigen::Ref<const Vector>& reference, Eigen::Ref<Vector> q) const;

 private:
  int dof_ = 0;
  bool compound_ = false;
  std::vector<bool> continuous_;
  ompl::base::StateSpacePtr space_;
};

}  // namespace legible::functional
