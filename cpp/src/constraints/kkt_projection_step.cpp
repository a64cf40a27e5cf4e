#include "legible/constraints/kkt_projection_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "correction_backtracking.hpp"
#include "legible/norms/metric.hpp"

namespace legible {

struct KktProjectionStep::Workspace : StepWorkspace {
  ConstraintScratch constraints;
  ProjectionReport report;
  FreeRows free;

  // Banded metric, per joint: bands[j](k, i) = (w_j A)(i + k, i).
  int bandwidth = 0;
  std::vector<RowMatrix> bands;

  std::vector<int> offsets;
  Vector b;
  std::vector<ConstraintKind> kind;
  std::vector<char> active;
  std::vector<Triplet> triplets;
  SparseMatrix B;
  Eigen::SparseMatrix<double> kkt;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  std::vector<int> active_rows;
  std::vector<int> pattern_outer, pattern_inner;  ///< KKT pattern of the last analysis
  Vector gradient, rhs, solution, residual, correction, delta_vars, lambda_all;
  double eps = 0.0;          ///< (2,2)-block regularisation of the last factorisation
  Vector offset_rhs, offset_solution;  ///< the KKT solve with g = 0: the offset correction alone
  Trajectory corrected;      ///< xi moved by a fraction of the offset correction
  RowMatrix trial_step;  ///< unconstrained step over the free rows
  Trajectory trial;      ///< xi + trial_step (Constraint::evaluateTowards)
};

KktProjectionStep::KktProjectionStep(std::vector<ConstraintPtr> constraints,
                                     ProjectionOptions options)
    : constraints_(std::move(constraints)), options_(options) {
  for (std::size_t c = 0; c < constraints_.size(); ++c)
    if (!constraints_[c])
      throw InvalidArgument("constraints[" + std::to_string(c) + "] is null");
  if (!(options_.regularization > 0.0) || options_.refinement_steps < 0 ||
      options_.max_active_set_passes < 1 || !(options_.feasibility_tolerance > 0.0))
    throw InvalidArgument(
        "projection options: need regularization > 0, refinement_steps >= 0, "
        "max_active_set_passes >= 1, feasibility_tolerance > 0");
}

std::unique_ptr<StepWorkspace> KktProjectionStep::makeWorkspace() const {
  auto w = std::make_unique<Workspace>();
  w->constraints = ConstraintScratch(constraints_);
  return w;
}

const ProjectionReport& KktProjectionStep::lastReport(const StepWorkspace& workspace) const {
  return workspaceAs<Workspace>(workspace, "KktProjectionStep").report;
}

const Vector& KktProjectionStep::multipliers(const StepWorkspace& workspace) const {
  return workspaceAs<Workspace>(workspace, "KktProjectionStep").lambda_all;
}

// A per joint: w_j times the metric's bands (read every step: O(n * bandwidth), negligible
// next to the factorisation, and safe when the caller swaps metrics).
void KktProjectionStep::extractBands(Workspace& w, const Metric& metric, int n, int dof) const {
  const RowMatrix& bands = metric.bands();
  const Vector& weights = metric.jointWeights();
  if (bands.cols() != n)
    throw InvalidArgument("metric bands have " + std::to_string(bands.cols()) + " columns, expected " +
                          std::to_string(n));
  if (weights.size() != 0 && weights.size() != dof)
    throw InvalidArgument("metric has " + std::to_string(weights.size()) +
                          " joint weights but the trajectory has " + std::to_string(dof) + " joints");
  w.bandwidth = static_cast<int>(bands.rows()) - 1;
  w.bands.resize(dof);
  for (int j = 0; j < dof; ++j) w.bands[j] = bands * (weights.size() ? weights[j] : 1.0);
}

void KktProjectionStep::evaluateAll(Workspace& w, const Trajectory& trajectory, const Trajectory& trial,
                                    const FreeRows& free) const {
  w.offsets.assign(constraints_.size() + 1, 0);
  for (std::size_t c = 0; c < constraints_.size(); ++c) {
    constraints_[c]->evaluateTowards(trajectory, trial, free, w.constraints.blocks[c], *w.constraints.workspaces[c]);
    const ConstraintBlock& block = w.constraints.blocks[c];
    if (static_cast<Eigen::Index>(block.kind.size()) != block.value.size())
      throw InvalidArgument("constraint '" + constraints_[c]->name() +
                            "' returned mismatched value and kind sizes");
    if (!block.value.allFinite())
      throw InvalidArgument("constraint '" + constraints_[c]->name() +
                            "' is NaN or inf at the current trajectory");
    w.offsets[c + 1] = w.offsets[c] + static_cast<int>(block.value.size());
  }
  const int m = w.offsets.back();
  w.b.resize(m);
  w.kind.resize(m);
  w.triplets.clear();
  for (std::size_t c = 0; c < constraints_.size(); ++c) {
    const ConstraintBlock& block = w.constraints.blocks[c];
    const int k = static_cast<int>(block.value.size());
    w.b.segment(w.offsets[c], k) = block.value;
    std::copy(block.kind.begin(), block.kind.end(), w.kind.begin() + w.offsets[c]);
    for (const Triplet& t : block.jacobian) {
      if (t.row() < 0 || t.row() >= k || t.col() < 0 || t.col() >= free.variables())
        throw InvalidArgument("constraint '" + constraints_[c]->name() +
                              "' wrote a Jacobian entry outside its (rows, free variables)");
      w.triplets.emplace_back(t.row() + w.offsets[c], t.col(), t.value());
    }
  }
  w.B.resize(m, free.variables());
  w.B.setFromTriplets(w.triplets.begin(), w.triplets.end());
}

// Solves the factorised KKT system for `rhs` into `solution`, refined against the
// unregularised system (w.kkt + eps on the (2,2) block); false if the factorisation failed or
// the solution is not finite.
bool KktProjectionStep::solveFactorised(Workspace& w, const Vector& rhs, Vector& solution) const {
  const int m = static_cast<int>(w.active_rows.size());
  solution.setZero(rhs.size());
  if (w.ldlt.info() != Eigen::Success) return false;
  solution = w.ldlt.solve(rhs);
  double last = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < options_.refinement_steps; ++pass) {
    w.residual = rhs - w.kkt * solution;
    w.residual.tail(m) -= w.eps * solution.tail(m);
    const double norm = w.residual.lpNorm<Eigen::Infinity>();
    if (!(norm < 0.5 * last) || norm == 0.0) break;
    last = norm;
    w.correction = w.ldlt.solve(w.residual);
    if (!w.correction.allFinite()) break;
    solution += w.correction;
  }
  return solution.allFinite();
}

// One KKT solve over the rows flagged in w.active: fills w.delta_vars and the multipliers.
void KktProjectionStep::solveActive(Workspace& w, double eta, int n_vars) const {
  const int dof = w.free.dof;
  const int n = w.free.count();
  w.active_rows.clear();
  for (int r = 0; r < static_cast<int>(w.active.size()); ++r)
    if (w.active[r]) w.active_rows.push_back(r);
  const int m = static_cast<int>(w.active_rows.size());
  const int size = n_vars + m;

  // Scale of the regularisation: |B|^2 / lambda_max(eta A) (Gershgorin bound).
  double h_max = 0.0;
  for (int j = 0; j < dof; ++j)
    for (int i = 0; i < n; ++i) {
      double row = std::abs(w.bands[j](0, i));
      for (int k = 1; k <= w.bandwidth; ++k) {
        if (i + k < n) row += std::abs(w.bands[j](k, i));
        if (i - k >= 0) row += std::abs(w.bands[j](k, i - k));
      }
      h_max = std::max(h_max, eta * row);
    }
  double b_max = 0.0;
  for (int r : w.active_rows) b_max = std::max(b_max, w.B.row(r).squaredNorm());
  const double eps = options_.regularization * std::max(b_max, 1e-300) / std::max(h_max, 1e-300);

  std::vector<Triplet>& t = w.triplets;
  t.clear();
  for (int j = 0; j < dof; ++j)
    for (int i = 0; i < n; ++i)
      for (int k = 0; k <= w.bandwidth && i + k < n; ++k) {
        const double v = eta * w.bands[j](k, i);
        const int a = (i + k) * dof + j, c = i * dof + j;
        t.emplace_back(a, c, v);
        if (k > 0) t.emplace_back(c, a, v);
      }
  for (int a = 0; a < m; ++a) {
    const int row = n_vars + a;
    for (SparseMatrix::InnerIterator it(w.B, w.active_rows[a]); it; ++it) {
      t.emplace_back(row, static_cast<int>(it.col()), it.value());
      t.emplace_back(static_cast<int>(it.col()), row, it.value());
    }
    t.emplace_back(row, row, -eps);
  }
  w.kkt.resize(size, size);
  w.kkt.setFromTriplets(t.begin(), t.end());
  w.kkt.makeCompressed();

  const bool same_pattern =
      static_cast<int>(w.pattern_outer.size()) == size + 1 &&
      std::equal(w.pattern_outer.begin(), w.pattern_outer.end(), w.kkt.outerIndexPtr()) &&
      static_cast<Eigen::Index>(w.pattern_inner.size()) == w.kkt.nonZeros() &&
      std::equal(w.pattern_inner.begin(), w.pattern_inner.end(), w.kkt.innerIndexPtr());
  if (!same_pattern) {
    w.ldlt.analyzePattern(w.kkt);
    w.pattern_outer.assign(w.kkt.outerIndexPtr(), w.kkt.outerIndexPtr() + size + 1);
    w.pattern_inner.assign(w.kkt.innerIndexPtr(), w.kkt.innerIndexPtr() + w.kkt.nonZeros());
  }
  w.ldlt.factorize(w.kkt);

  w.rhs.resize(size);
  w.rhs.head(n_vars) = -w.gradient;
  for (int a = 0; a < m; ++a) w.rhs[n_vars + a] = -w.b[w.active_rows[a]];
  w.eps = eps;
  if (!solveFactorised(w, w.rhs, w.solution)) {
    // Factorisation failed: fall back to the unconstrained natural-gradient step.
    w.solution.setZero(size);
    w.report.feasible = false;
  }
  w.delta_vars = w.solution.head(n_vars);
}

void KktProjectionStep::step(const StepContext& context, Trajectory& delta, StepWorkspace& workspace) const {
  Workspace& w = workspaceAs<Workspace>(workspace, "KktProjectionStep");
  FreeRows free;
  free.rows = static_cast<int>(context.trajectory.rows());
  free.dof = static_cast<int>(context.trajectory.cols());
  free.first = context.first_free;
  free.last = context.last_free;
  free.check();
  checkTrajectoryLayout(context.trajectory, free, "trajectory");
  if (context.gradient.rows() != free.rows || context.gradient.cols() != free.dof)
    throw InvalidArgument("gradient must have the trajectory's shape");
  if (context.metric.size() != free.count())
    throw InvalidArgument("metric has size " + std::to_string(context.metric.size()) +
                          " but there are " + std::to_string(free.count()) + " free waypoints");
  if (!(context.eta > 0.0) || !std::isfinite(context.eta))
    throw InvalidArgument("eta must be positive and finite");
  const bool relayout = free.rows != w.free.rows || free.dof != w.free.dof ||
                        free.first != w.free.first || free.last != w.free.last;
  w.free = free;
  const int n_vars = free.variables();
  extractBands(w, context.metric, free.count(), free.dof);
  // Trial = xi + the unconstrained step -1/eta A^-1 g (Eq. 4.12), for constraints that pick
  // their target from where the step is heading (finite goal sets); others never see it.
  const bool needs_trial = std::any_of(constraints_.begin(), constraints_.end(),
                                       [](const ConstraintPtr& c) { return c->usesTrial(); });
  if (needs_trial) {
    if (!context.gradient.middleRows(free.first, free.count()).allFinite())
      throw InvalidArgument("gradient must be finite");
    w.trial_step = -context.gradient.middleRows(free.first, free.count()) / context.eta;
    context.metric.solveInPlace(w.trial_step);
    w.trial = context.trajectory;
    w.trial.middleRows(free.first, free.count()) += w.trial_step;
  }
  evaluateAll(w, context.trajectory, needs_trial ? w.trial : context.trajectory, free);
  const int m = static_cast<int>(w.b.size());

  int equalities = 0;
  for (ConstraintKind k : w.kind) equalities += k == ConstraintKind::Equality;
  if (equalities > n_vars)
    throw InvalidArgument("constraints have " + std::to_string(equalities) +
                          " equality rows but the trajectory has only " + std::to_string(n_vars) +
                          " free variables");

  w.gradient.resize(n_vars);
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j) w.gradient[free.column(i, j)] = context.gradient(i, j);
  requireFinite(w.gradient, "gradient");

  // Working set: equalities always; inequalities kept from the last iteration (warm start)
  // plus every row violated or at its bound now.
  if (relayout || static_cast<int>(w.active.size()) != m) w.active.assign(m, 0);
  for (int r = 0; r < m; ++r)
    if (w.kind[r] == ConstraintKind::Equality || w.b[r] >= -options_.active_tolerance) w.active[r] = 1;

  w.report = ProjectionReport{};
  w.report.rows = m;
  Vector lin;
  for (int pass = 0; pass < options_.max_active_set_passes; ++pass) {
    w.report.passes = pass + 1;
    solveActive(w, context.eta, n_vars);
    lin = w.B * w.delta_vars + w.b;
    bool added = false;
    for (int r = 0; r < m; ++r)
      if (!w.active[r] && lin[r] > options_.active_tolerance) w.active[r] = 1, added = true;
    if (added) continue;
    int drop = -1;
    double most_negative = -1e-12;
    const int n_active = static_cast<int>(w.active_rows.size());
    for (int a = 0; a < n_active; ++a) {
      const int r = w.active_rows[a];
      const double lambda = w.solution[n_vars + a];
      if (w.kind[r] == ConstraintKind::Inequality && lambda < most_negative)
        most_negative = lambda, drop = r;
    }
    if (drop < 0) break;
    w.active[drop] = 0;
    if (pass + 1 == options_.max_active_set_passes) solveActive(w, context.eta, n_vars);
  }

  // Far from nonlinear constraints, shorten the offset correction (the solve with g = 0, on
  // the final active set) until it reduces the violation (correction_backtracking.hpp).
  w.report.correction_scale = 1.0;
  double current = 0.0;
  for (int r = 0; r < m; ++r)
    current = std::max(current, w.kind[r] == ConstraintKind::Equality ? std::abs(w.b[r]) : std::max(w.b[r], 0.0));
  if (current > detail::kCorrectionCheckThreshold && std::isfinite(current) && w.report.feasible &&
      !w.active_rows.empty()) {
    const int n_rows = static_cast<int>(w.active_rows.size());
    w.offset_rhs.setZero(n_vars + n_rows);
    for (int a = 0; a < n_rows; ++a) w.offset_rhs[n_vars + a] = -w.b[w.active_rows[a]];
    if (solveFactorised(w, w.offset_rhs, w.offset_solution)) {
      w.corrected = context.trajectory;
      const Trajectory& trial = needs_trial ? w.trial : context.trajectory;
      w.report.correction_scale = detail::correctionScale(current, [&](double s) {
        for (int i = free.first; i <= free.last; ++i)
          for (int j = 0; j < free.dof; ++j)
            w.corrected(i, j) = context.trajectory(i, j) + s * w.offset_solution[free.column(i, j)];
        double worst = 0.0;
        for (std::size_t c = 0; c < constraints_.size(); ++c) {
          constraints_[c]->evaluateTowards(w.corrected, trial, free, w.constraints.blocks[c],
                                           *w.constraints.workspaces[c]);
          worst = std::max(worst, constraintViolation(w.constraints.blocks[c]));
        }
        return worst;
      });
      w.solution -= (1.0 - w.report.correction_scale) * w.offset_solution;
      w.delta_vars = w.solution.head(n_vars);
    }
  }

  w.lambda_all.setZero(m);
  const int n_active = static_cast<int>(w.active_rows.size());
  for (int a = 0; a < n_active; ++a) w.lambda_all[w.active_rows[a]] = w.solution[n_vars + a];
  lin = w.B * w.delta_vars + w.b;
  double residual = 0.0;
  for (int r = 0; r < m; ++r) {
    const double v = w.kind[r] == ConstraintKind::Equality || w.active[r] ? std::abs(lin[r])
                                                                        : std::max(lin[r], 0.0);
    residual = std::max(residual, v);
    w.report.active_inequalities += w.active[r] && w.kind[r] == ConstraintKind::Inequality;
  }
  w.report.active_rows = n_active;
  w.report.linearised_residual = residual;
  w.report.max_multiplier = n_active ? w.lambda_all.lpNorm<Eigen::Infinity>() : 0.0;
  // A shortened correction leaves (1 - s) b on the active rows by design.
  if (!(residual <= options_.feasibility_tolerance + (1.0 - w.report.correction_scale) * current))
    w.report.feasible = false;

  delta.setZero(free.rows, free.dof);
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j) delta(i, j) = w.delta_vars[free.column(i, j)];
}

double KktProjectionStep::violation(const Trajectory& trajectory, StepWorkspace& workspace) const {
  Workspace& w = workspaceAs<Workspace>(workspace, "KktProjectionStep");
  FreeRows free = w.free;
  if (free.rows != trajectory.rows() || free.dof != trajectory.cols())
    free = FreeRows::of(trajectory, options_.free_goal);
  return worstViolation(constraints_, trajectory, free, w.constraints);
}

}  // namespace legible
