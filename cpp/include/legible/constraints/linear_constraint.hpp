// LinearConstraint: h(xi) = G x - c over the free variables x (column order of FreeRows), for
// constraints that are linear in configuration space: fixing a joint, coupling two joints,
// a via-configuration, or hyperplanes of a configuration-space goal set.
#pragma once

#include "legible/constraints/constraint.hpp"

namespace legible {

class LinearConstraint : public Constraint {
 public:
  /// G (k x n_vars) and c (k); `kind` applies to every row. The constraint only accepts
  /// layouts with exactly G.cols() free variables.
  LinearConstraint(SparseMatrix G, Vector c, ConstraintKind kind = ConstraintKind::Equality,
                   std::string name = "linear");

  std::string name() const override { return name_; }
  int size(const FreeRows& free) const override;
  /// Holds the free variables x.
  std::unique_ptr<ConstraintWorkspace> makeWorkspace() const override;
  using Constraint::evaluate;
  void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                ConstraintWorkspace& workspace) const override;

 private:
  SparseMatrix G_;
  Vector c_;
  ConstraintKind kind_;
  std::string name_;
};

}  // namespace legible
