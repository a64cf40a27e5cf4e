// JointLimitConstraint: joint limits as hard inequality constraints on every free waypoint,
// projected together with the other constraints (thesis §4.2.4-4.2.5: joint limits handled
// separately can oppose the goal-set projection). Two rows per free waypoint and joint:
// q - upper <= 0 and lower - q <= 0; joints with infinite limits contribute rows that are
// never active (value -inf is avoided: they are omitted).
#pragma once

#include <vector>

#include "legible/constraints/constraint.hpp"

namespace legible {

class JointLimitConstraint : public Constraint {
 public:
  /// Throws InvalidArgument unless lower and upper have the same size and lower <= upper.
  JointLimitConstraint(Vector lower, Vector upper);

  std::string name() const override { return "joint_limits"; }
  int size(const FreeRows& free) const override;
  using Constraint::evaluate;
  void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                ConstraintWorkspace& workspace) const override;

  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }

 private:
  void checkDof(const FreeRows& free) const;
  Vector lower_, upper_;
  std::vector<int> bounded_lower_, bounded_upper_;  ///< joints with a finite limit
};

}  // namespace legible
