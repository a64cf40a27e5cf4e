// Constraint: a trajectory-wide constraint H[xi] of thesis §4.2.1 (Eq. 4.13). It reports its
// value h(xi) in R^k and the sparse Jacobian B = dH/dxi over the free variables, so that the
// projection step (kkt_projection_step.hpp) can linearise it as B (xi - xi_i) + b (Eq. 4.15).
// Rows are equalities (h = 0) or inequalities (h <= 0, handled by an active set: the thesis's
// margin note to §4.2.1).
//
// Constraints are stateless, as costs are (cost.hpp): a Constraint holds only what defines it
// (a robot and a link, a region, bounds), and everything an evaluation writes (FK frames,
// Jacobians, a cost's scratch) lives in a ConstraintWorkspace the constraint creates with
// makeWorkspace(). One constraint object can then serve several concurrent solves, each with
// its own workspace, made once per solve. The forms without a workspace create a temporary one
// (convenient, not for loops).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "legible/core/types.hpp"

namespace legible {

class RobotModel;

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
using Triplet = Eigen::Triplet<double>;

/// The free variables of a trajectory: rows [first, last] of an (rows, dof) trajectory. Free
/// variable (i, j) (waypoint i, joint j) has column index (i - first) * dof + j in every
/// Jacobian, so B is block-sparse in time.
struct FreeRows {
  int rows = 0;   ///< N, waypoints of the whole trajectory
  int dof = 0;    ///< columns of the trajectory
  int first = 1;  ///< first free waypoint
  int last = 0;   ///< last free waypoint (N - 1 for goal sets, N - 2 otherwise)

  int count() const { return last >= first ? last - first + 1 : 0; }
  int variables() const { return count() * dof; }
  int column(int waypoint, int joint) const { return (waypoint - first) * dof + joint; }
  bool goalFree() const { return last == rows - 1; }
  /// Free rows of a trajectory with a fixed start and, unless `free_goal`, a fixed goal.
  static FreeRows of(const Trajectory& trajectory, bool free_goal);
  /// Throws InvalidArgument unless the range fits an (rows, dof) trajectory and is non-empty.
  void check() const;
};

/// Kind of one constraint row.
enum class ConstraintKind : unsigned char {
  Equality,    ///< h = 0
  Inequality,  ///< h <= 0
};

/// Value and Jacobian of one constraint at one trajectory. `clear()` keeps the capacity, so a
/// block reused every iteration does not allocate after the first one.
struct ConstraintBlock {
  Vector value;                      ///< h(xi), k entries
  std::vector<ConstraintKind> kind;  ///< k entries
  std::vector<Triplet> jacobian;     ///< (row in [0, k), free-variable column) entries of B

  void clear() { jacobian.clear(); }
};

/// The scratch of one Constraint for one solve (subclassed by each constraint that needs any).
class ConstraintWorkspace {
 public:
  virtual ~ConstraintWorkspace() = default;
};

class Constraint {
 public:
  virtual ~Constraint() = default;
  /// Short name used in messages ("upright", "goal_region", "joint_limits", ...).
  virtual std::string name() const = 0;
  /// Number of rows k for this trajectory layout. Throws InvalidArgument if the constraint
  /// cannot act on it (wrong dof for its robot, a goal constraint without a free goal).
  virtual int size(const FreeRows& free) const = 0;
  /// A fresh workspace for evaluations of this constraint (default: an empty one).
  virtual std::unique_ptr<ConstraintWorkspace> makeWorkspace() const {
    return std::make_unique<ConstraintWorkspace>();
  }
  /// Writes h(xi), the row kinds and the Jacobian triplets into `out` (value resized to k).
  /// `workspace` must come from this constraint's makeWorkspace().
  virtual void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out,
                        ConstraintWorkspace& workspace) const = 0;
  /// True if the constraint linearises about a target it picks from where the step is heading
  /// (a finite goal set); projection rules then compute the unconstrained step first.
  virtual bool usesTrial() const { return false; }
  /// Linearisation used inside a projection step: h and B at `trajectory`, where `trial` is
  /// `trajectory` plus the unconstrained natural-gradient step (Eq. 4.12). A constraint over a
  /// finite set linearises about the member nearest the trial (the Euclidean projection onto
  /// the set, Eq. 4.19); the default ignores `trial` and calls evaluate().
  virtual void evaluateTowards(const Trajectory& trajectory, const Trajectory& trial,
                               const FreeRows& free, ConstraintBlock& out,
                               ConstraintWorkspace& workspace) const {
    (void)trial;
    evaluate(trajectory, free, out, workspace);
  }
  /// The same with a temporary workspace.
  void evaluate(const Trajectory& trajectory, const FreeRows& free, ConstraintBlock& out) const {
    evaluate(trajectory, free, out, *makeWorkspace());
  }
  void evaluateTowards(const Trajectory& trajectory, const Trajectory& trial, const FreeRows& free,
                       ConstraintBlock& out) const {
    evaluateTowards(trajectory, trial, free, out, *makeWorkspace());
  }
  /// The robot a kinematic constraint was built for (nullptr for configuration-space ones),
  /// so planners can reject constraints meant for another robot.
  virtual const RobotModel* robotModel() const { return nullptr; }
};

using ConstraintPtr = std::shared_ptr<Constraint>;

/// `workspace` as the workspace type `W` of a constraint; throws InvalidArgument when it came
/// from another constraint's makeWorkspace().
template <typename W>
W& workspaceAs(ConstraintWorkspace& workspace, const char* constraint) {
  auto* w = dynamic_cast<W*>(&workspace);
  if (!w) throw InvalidArgument(std::string("the workspace passed to ") + constraint + " was not made by it");
  return *w;
}

/// The blocks and workspaces of a list of constraints, one of each per constraint, for one
/// solve (made once, reused every iteration).
struct ConstraintScratch {
  std::vector<ConstraintBlock> blocks;
  std::vector<std::unique_ptr<ConstraintWorkspace>> workspaces;

  ConstraintScratch() = default;
  explicit ConstraintScratch(const std::vector<ConstraintPtr>& constraints);
};

/// Sparse Jacobian B (k x free.variables()) of `constraint` at `trajectory`.
SparseMatrix constraintJacobian(const Constraint& constraint, const Trajectory& trajectory,
                                const FreeRows& free);

/// Largest violation: max |h| over equality rows and max(h, 0) over inequality rows.
double constraintViolation(const ConstraintBlock& block);

/// Largest violation over all `constraints` at `trajectory` (checked against `free`), each
/// evaluated into its entry of `scratch` (made from the same constraints).
double worstViolation(const std::vector<ConstraintPtr>& constraints,
                      const Trajectory& trajectory, const FreeRows& free,
                      ConstraintScratch& scratch);

/// Throws InvalidArgument naming `arg` unless the trajectory is a finite (free.rows, free.dof)
/// matrix.
void checkTrajectoryLayout(const Trajectory& trajectory, const FreeRows& free,
                           const std::string& arg);

}  // namespace legible
