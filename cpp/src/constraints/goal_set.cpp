#include "legible/constraints/goal_set.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "correction_backtracking.hpp"
#include "legible/norms/metric.hpp"

namespace legible {

namespace {
struct ConfigurationGoalWorkspace : ConstraintWorkspace {
  Vector q, value;
  RowMatrix jacobian;
};
}  // namespace

struct GoalSetStep::Workspace : StepWorkspace {
  ConstraintScratch constraints;
  double residual = 0.0;
  Vector smoothing;  ///< a_i / a_n: last column of A^-1, normalised to 1 at the goal
  Trajectory trial;  ///< xi_i plus the unconstrained step (for Constraint::evaluateTowards)
  Trajectory corrected;  ///< xi_i with the endpoint moved by a fraction of the offset correction
  double correction_scale = 1.0;  ///< the fraction taken in the last step
};

ConfigurationGoalConstraint::ConfigurationGoalConstraint(Function f, int k, int dof,
                                                         ConstraintKind kind, std::string name)
    : f_(std::move(f)), k_(k), dof_(dof), kind_(kind), name_(std::move(name)) {
  if (!f_) throw InvalidArgument(name_ + ": the goal function is empty");
  if (k_ < 1 || dof_ < 1)
    throw InvalidArgument(name_ + ": need k >= 1 rows and dof >= 1, got k=" + std::to_string(k_) +
                          ", dof=" + std::to_string(dof_));
}

std::shared_ptr<ConfigurationGoalConstraint> ConfigurationGoalConstraint::linear(
    const RowMatrix& G, const Vector& c) {
  if (G.rows() != c.size() || G.rows() < 1 || G.cols() < 1)
    throw InvalidArgument("linear goal set: G must be (k, dof) with k = len(c) >= 1, got (" +
                          std::to_string(G.rows()) + ", " + std::to_string(G.cols()) + ") and " +
                          std::to_string(c.size()));
  requireFinite(G, "G");
  requireFinite(c, "c");
  return std::make_shared<ConfigurationGoalConstraint>(
      [G, c](const Vector& q, Vector& value, RowMatrix& jacobian) {
        value = G * q - c;
        jacobian = G;
      },
      static_cast<int>(G.rows()), static_cast<int>(G.cols()), ConstraintKind::Equality,
      "linear_goal");
}

void requireFreeGoal(const FreeRows& free, const std::string& constraint_name) {
  if (!free.goalFree())
    throw InvalidArgument(constraint_name +
                          " constrains the goal, so the last waypoint must be free (free_goal / "
                          "a goal set); free rows end at " + std::to_string(free.last) + " of " +
                          std::to_string(free.rows));
}

int ConfigurationGoalConstraint::size(const FreeRows& free) const {
  if (free.dof != dof_)
    throw InvalidArgument(name_ + " is for " + std::to_string(dof_) +
                          " joints; trajectory has " + std::to_string(free.dof) + " columns");
  requireFreeGoal(free, name_);
  return k_;
}

std::unique_ptr<ConstraintWorkspace> ConfigurationGoalConstraint::makeWorkspace() const {
  return std::make_unique<ConfigurationGoalWorkspace>();
}

void ConfigurationGoalConstraint::evaluate(const Trajectory& trajectory, const FreeRows& free,
                                           ConstraintBlock& out, ConstraintWorkspace& workspace) const {
  size(free);
  auto& w = workspaceAs<ConfigurationGoalWorkspace>(workspace, name_.c_str());
  w.q = trajectory.row(free.last).transpose();
  f_(w.q, w.value, w.jacobian);
  if (w.value.size() != k_ || w.jacobian.rows() != k_ || w.jacobian.cols() != dof_)
    throw InvalidArgument(name_ + ": the goal function must return " + std::to_string(k_) +
                          " values and a (" + std::to_string(k_) + ", " + std::to_string(dof_) +
                          ") Jacobian");
  out.value = w.value;
  out.kind.assign(k_, kind_);
  out.clear();
  for (int r = 0; r < k_; ++r)
    for (int j = 0; j < dof_; ++j)
      if (w.jacobian(r, j) != 0.0) out.jacobian.emplace_back(r, free.column(free.last, j), w.jacobian(r, j));
}

GoalSetStep::GoalSetStep(std::vector<ConstraintPtr> goal_constraints, double regularization)
    : constraints_(std::move(goal_constraints)), regularization_(regularization) {
  for (std::size_t c = 0; c < constraints_.size(); ++c)
    if (!constraints_[c]) throw InvalidArgument("goal_constraints[" + std::to_string(c) + "] is null");
  if (!(regularization_ > 0.0)) throw InvalidArgument("regularization must be positive");
}

std::unique_ptr<StepWorkspace> GoalSetStep::makeWorkspace() const {
  auto w = std::make_unique<Workspace>();
  w->constraints = ConstraintScratch(constraints_);
  return w;
}

double GoalSetStep::lastLinearisedResidual(const StepWorkspace& workspace) const {
  return workspaceAs<Workspace>(workspace, "GoalSetStep").residual;
}

double GoalSetStep::lastCorrectionScale(const StepWorkspace& workspace) const {
  return workspaceAs<Workspace>(workspace, "GoalSetStep").correction_scale;
}

void GoalSetStep::step(const StepContext& context, Trajectory& delta, StepWorkspace& workspace) const {
  Workspace& w = workspaceAs<Workspace>(workspace, "GoalSetStep");
  FreeRows free;
  free.rows = static_cast<int>(context.trajectory.rows());
  free.dof = static_cast<int>(context.trajectory.cols());
  free.first = context.first_free;
  free.last = context.last_free;
  free.check();
  requireFreeGoal(free, "goal_set step");
  checkTrajectoryLayout(context.trajectory, free, "trajectory");
  const int n = free.count(), dof = free.dof;
  if (context.metric.size() != n)
    throw InvalidArgument("metric has size " + std::to_string(context.metric.size()) +
                          " but there are " + std::to_string(n) + " free waypoints");
  if (!(context.eta > 0.0)) throw InvalidArgument("eta must be positive");

  // Unconstrained step of Eq. 4.12: -1/eta A^-1 g over the free rows.
  RowMatrix step = -context.gradient.middleRows(free.first, n) / context.eta;
  requireFinite(step, "gradient");
  context.metric.solveInPlace(step);

  // Last column of A^-1 (per joint it is a / w_j; the ratio a_i / a_n is joint-independent).
  RowMatrix unit = RowMatrix::Zero(n, dof);
  unit.row(n - 1).setOnes();
  context.metric.solveInPlace(unit);
  w.smoothing = unit.col(0) / unit(n - 1, 0);
  Vector weights = Vector::Ones(dof);
  if (context.metric.jointWeights().size() == dof) weights = context.metric.jointWeights();

  // Endpoint system: rows of B~ (k x dof) and b, linearised at xi_i; finite goal sets pick
  // their member from the trial xi_i + step (the projection of the trial endpoint).
  const bool needs_trial = std::any_of(constraints_.begin(), constraints_.end(),
                                       [](const ConstraintPtr& c) { return c->usesTrial(); });
  if (needs_trial) {
    w.trial = context.trajectory;
    w.trial.middleRows(free.first, n) += step;
  }
  const Trajectory& trial = needs_trial ? w.trial : context.trajectory;
  int k = 0;
  for (std::size_t c = 0; c < constraints_.size(); ++c) {
    constraints_[c]->evaluateTowards(context.trajectory, trial, free, w.constraints.blocks[c], *w.constraints.workspaces[c]);
    k += static_cast<int>(w.constraints.blocks[c].value.size());
  }
  RowMatrix Bt = RowMatrix::Zero(k, dof);
  Vector b(k);
  std::vector<ConstraintKind> kind(k);
  int offset = 0;
  for (std::size_t c = 0; c < constraints_.size(); ++c) {
    const ConstraintBlock& block = w.constraints.blocks[c];
    const int kc = static_cast<int>(block.value.size());
    for (const Triplet& t : block.jacobian) {
      const int j = t.col() - free.column(free.last, 0);
      if (j < 0 || j >= dof)
        throw InvalidArgument("constraint '" + constraints_[c]->name() +
                              "' acts on waypoints other than the goal; use KktProjectionStep");
      Bt(offset + t.row(), j) += t.value();
    }
    b.segment(offset, kc) = block.value;
    std::copy(block.kind.begin(), block.kind.end(), kind.begin() + offset);
    offset += kc;
  }
  requireFinite(b, "goal constraint value");

  // Euclidean (W^-1-weighted) endpoint projection of the unconstrained end configuration,
  // with an active set over inequality rows: dq = -D B~^T (B~ D B~^T)^-1 (B~ u + b).
  const Vector u = step.row(n - 1).transpose();
  const Vector D = weights.cwiseInverse();
  std::vector<char> active(k, 0);
  for (int r = 0; r < k; ++r) active[r] = kind[r] == ConstraintKind::Equality || b[r] >= 0.0;
  Vector dq = Vector::Zero(dof);
  std::vector<int> rows;
  RowMatrix Ba;
  Vector ba;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  for (int pass = 0; pass < 4 * k + 4; ++pass) {
    rows.clear();
    for (int r = 0; r < k; ++r)
      if (active[r]) rows.push_back(r);
    const int m = static_cast<int>(rows.size());
    Vector mu = Vector::Zero(m);
    dq.setZero();
    if (m > 0) {
      Ba.resize(m, dof);
      ba.resize(m);
      for (int a = 0; a < m; ++a) Ba.row(a) = Bt.row(rows[a]), ba[a] = b[rows[a]];
      Eigen::MatrixXd S = Ba * D.asDiagonal() * Ba.transpose();
      const double scale = std::max(S.diagonal().maxCoeff(), 1e-300);
      S.diagonal().array() += regularization_ * scale;
      ldlt.compute(S);
      mu = ldlt.solve(Ba * u + ba);
      dq = -(D.asDiagonal() * (Ba.transpose() * mu));
    }
    const Vector lin = Bt * (u + dq) + b;
    bool added = false;
    for (int r = 0; r < k; ++r)
      if (!active[r] && lin[r] > 1e-12) active[r] = 1, added = true;
    if (added) continue;
    int drop = -1;
    double most_negative = -1e-14;
    for (int a = 0; a < m; ++a)
      if (kind[rows[a]] == ConstraintKind::Inequality && mu[a] < most_negative)
        most_negative = mu[a], drop = rows[a];
    if (drop < 0) break;
    active[drop] = 0;
  }
  if (!dq.allFinite()) dq.setZero();

  // The offset part of dq, -D B~^T S^-1 b over the active rows, shortened when the full
  // Gauss-Newton correction would leave the endpoint further off a nonlinear goal set
  // (correction_backtracking.hpp). The trial endpoint moves by the correction alone: the
  // gradient part is the solver's to shorten.
  w.correction_scale = 1.0;
  double current = 0.0;
  for (int r = 0; r < k; ++r)
    current = std::max(current, kind[r] == ConstraintKind::Equality ? std::abs(b[r]) : std::max(b[r], 0.0));
  if (!rows.empty() && current > detail::kCorrectionCheckThreshold) {
    const Vector correction = -(D.asDiagonal() * (Ba.transpose() * ldlt.solve(ba)));
    if (correction.allFinite()) {
      w.corrected = context.trajectory;
      w.correction_scale = detail::correctionScale(current, [&](double s) {
        w.corrected.row(free.last) = context.trajectory.row(free.last) + s * correction.transpose();
        double worst = 0.0;
        for (std::size_t c = 0; c < constraints_.size(); ++c) {
          constraints_[c]->evaluateTowards(w.corrected, trial, free, w.constraints.blocks[c],
                                           *w.constraints.workspaces[c]);
          worst = std::max(worst, constraintViolation(w.constraints.blocks[c]));
        }
        return worst;
      });
      dq -= (1.0 - w.correction_scale) * correction;
    }
  }
  const Vector lin = Bt * (u + dq) + b;
  w.residual = 0.0;
  for (int r = 0; r < k; ++r)
    w.residual = std::max(w.residual, kind[r] == ConstraintKind::Equality || active[r]
                                        ? std::abs(lin[r])
                                        : std::max(lin[r], 0.0));

  // Smooth the endpoint correction back linearly (the 1/beta A_1^T term of Eq. 4.19).
  delta.setZero(free.rows, dof);
  for (int i = 0; i < n; ++i)
    delta.row(free.first + i) = step.row(i) + w.smoothing[i] * dq.transpose();
}

double GoalSetStep::violation(const Trajectory& trajectory, StepWorkspace& workspace) const {
  return worstViolation(constraints_, trajectory, FreeRows::of(trajectory, true),
                        workspaceAs<Workspace>(workspace, "GoalSetStep").constraints);
}

}  // namespace legible
