#include "legible/constraints/kkt_projection_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "legible/norms/metric.hpp"

namespace legible {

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
  scratch_ = ConstraintScratch(constraints_);
}

// A per joint: w_j times the metric's bands (read every step: O(n * bandwidth), negligible
// next to the factorisation, and safe when the caller swaps metrics).
void KktProjectionStep::extractBands(const Metric& metric, int n, int dof) {
  const RowMatrix& bands = metric.bands();
  const Vector& weights = metric.jointWeights();
  if (bands.cols() != n)
    throw InvalidArgument("metric bands have " + std::to_string(bands.cols()) + " columns, expected " +
                          std::to_string(n));
  if (weights.size() != 0 && weights.size() != dof)
    throw InvalidArgument("metric has " + std::to_string(weights.size()) +
                          " joint weights but the trajectory has " + std::to_string(dof) + " joints");
  bandwidth_ = static_cast<int>(bands.rows()) - 1;
  bands_.resize(dof);
  for (int j = 0; j < dof; ++j) bands_[j] = bands * (weights.size() ? weights[j] : 1.0);
}

void KktProjectionStep::evaluateAll(const Trajectory& trajectory, const Trajectory& trial,
                                    const FreeRows& free) {
  offsets_.assign(constraints_.size() + 1, 0);
  for (std::size_t c = 0; c < constraints_.size(); ++c) {
    constraints_[c]->evaluateTowards(trajectory, trial, free, scratch_.blocks[c], *scratch_.workspaces[c]);
    const ConstraintBlock& block = scratch_.blocks[c];
    if (static_cast<Eigen::Index>(block.kind.size()) != block.value.size())
      throw InvalidArgument("constraint '" + constraints_[c]->name() +
                            "' returned mismatched value and kind sizes");
    if (!block.value.allFinite())
      throw InvalidArgument("constraint '" + constraints_[c]->name() +
                            "' is NaN or inf at the current trajectory");
    offsets_[c + 1] = offsets_[c] + static_cast<int>(block.value.size());
  }
  const int m = offsets_.back();
  b_.resize(m);
  kind_.resize(m);
  triplets_.clear();
  for (std::size_t c = 0; c < constraints_.size(); ++c) {
    const ConstraintBlock& block = scratch_.blocks[c];
    const int k = static_cast<int>(block.value.size());
    b_.segment(offsets_[c], k) = block.value;
    std::copy(block.kind.begin(), block.kind.end(), kind_.begin() + offsets_[c]);
    for (const Triplet& t : block.jacobian) {
      if (t.row() < 0 || t.row() >= k || t.col() < 0 || t.col() >= free.variables())
        throw InvalidArgument("constraint '" + constraints_[c]->name() +
                              "' wrote a Jacobian entry outside its (rows, free variables)");
      triplets_.emplace_back(t.row() + offsets_[c], t.col(), t.value());
    }
  }
  B_.resize(m, free.variables());
  B_.setFromTriplets(triplets_.begin(), triplets_.end());
}

// One KKT solve over the rows flagged in active_: fills delta_vars_ and the multipliers.
void KktProjectionStep::solveActive(double eta, int n_vars) {
  const int dof = free_.dof;
  const int n = free_.count();
  active_rows_.clear();
  for (int r = 0; r < static_cast<int>(active_.size()); ++r)
    if (active_[r]) active_rows_.push_back(r);
  const int m = static_cast<int>(active_rows_.size());
  const int size = n_vars + m;

  // Scale of the regularisation: |B|^2 / lambda_max(eta A) (Gershgorin bound).
  double h_max = 0.0;
  for (int j = 0; j < dof; ++j)
    for (int i = 0; i < n; ++i) {
      double row = std::abs(bands_[j](0, i));
      for (int k = 1; k <= bandwidth_; ++k) {
        if (i + k < n) row += std::abs(bands_[j](k, i));
        if (i - k >= 0) row += std::abs(bands_[j](k, i - k));
      }
      h_max = std::max(h_max, eta * row);
    }
  double b_max = 0.0;
  for (int r : active_rows_) b_max = std::max(b_max, B_.row(r).squaredNorm());
  const double eps = options_.regularization * std::max(b_max, 1e-300) / std::max(h_max, 1e-300);

  std::vector<Triplet>& t = triplets_;
  t.clear();
  for (int j = 0; j < dof; ++j)
    for (int i = 0; i < n; ++i)
      for (int k = 0; k <= bandwidth_ && i + k < n; ++k) {
        const double v = eta * bands_[j](k, i);
        const int a = (i + k) * dof + j, c = i * dof + j;
        t.emplace_back(a, c, v);
        if (k > 0) t.emplace_back(c, a, v);
      }
  for (int a = 0; a < m; ++a) {
    const int row = n_vars + a;
    for (SparseMatrix::InnerIterator it(B_, active_rows_[a]); it; ++it) {
      t.emplace_back(row, static_cast<int>(it.col()), it.value());
      t.emplace_back(static_cast<int>(it.col()), row, it.value());
    }
    t.emplace_back(row, row, -eps);
  }
  kkt_.resize(size, size);
  kkt_.setFromTriplets(t.begin(), t.end());
  kkt_.makeCompressed();

  const bool same_pattern =
      static_cast<int>(pattern_outer_.size()) == size + 1 &&
      std::equal(pattern_outer_.begin(), pattern_outer_.end(), kkt_.outerIndexPtr()) &&
      static_cast<Eigen::Index>(pattern_inner_.size()) == kkt_.nonZeros() &&
      std::equal(pattern_inner_.begin(), pattern_inner_.end(), kkt_.innerIndexPtr());
  if (!same_pattern) {
    ldlt_.analyzePattern(kkt_);
    pattern_outer_.assign(kkt_.outerIndexPtr(), kkt_.outerIndexPtr() + size + 1);
    pattern_inner_.assign(kkt_.innerIndexPtr(), kkt_.innerIndexPtr() + kkt_.nonZeros());
  }
  ldlt_.factorize(kkt_);

  rhs_.resize(size);
  rhs_.head(n_vars) = -gradient_;
  for (int a = 0; a < m; ++a) rhs_[n_vars + a] = -b_[active_rows_[a]];
  solution_.setZero(size);
  if (ldlt_.info() == Eigen::Success) {
    solution_ = ldlt_.solve(rhs_);
    // Refine against the unregularised system (kkt_ + eps on the (2,2) block).
    double last = std::numeric_limits<double>::infinity();
    for (int pass = 0; pass < options_.refinement_steps; ++pass) {
      residual_ = rhs_ - kkt_ * solution_;
      residual_.tail(m) -= eps * solution_.tail(m);
      const double norm = residual_.lpNorm<Eigen::Infinity>();
      if (!(norm < 0.5 * last) || norm == 0.0) break;
      last = norm;
      correction_ = ldlt_.solve(residual_);
      if (!correction_.allFinite()) break;
      solution_ += correction_;
    }
  }
  if (!solution_.allFinite() || ldlt_.info() != Eigen::Success) {
    // Factorisation failed: fall back to the unconstrained natural-gradient step.
    solution_.setZero(size);
    report_.feasible = false;
  }
  delta_vars_ = solution_.head(n_vars);
}

void KktProjectionStep::step(const StepContext& context, Trajectory& delta) {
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
  const bool relayout = free.rows != free_.rows || free.dof != free_.dof ||
                        free.first != free_.first || free.last != free_.last;
  free_ = free;
  const int n_vars = free.variables();
  extractBands(context.metric, free.count(), free.dof);
  // Trial = xi + the unconstrained step -1/eta A^-1 g (Eq. 4.12), for constraints that pick
  // their target from where the step is heading (finite goal sets); others never see it.
  const bool needs_trial = std::any_of(constraints_.begin(), constraints_.end(),
                                       [](const ConstraintPtr& c) { return c->usesTrial(); });
  if (needs_trial) {
    if (!context.gradient.middleRows(free.first, free.count()).allFinite())
      throw InvalidArgument("gradient must be finite");
    trial_step_ = -context.gradient.middleRows(free.first, free.count()) / context.eta;
    context.metric.solveInPlace(trial_step_);
    trial_ = context.trajectory;
    trial_.middleRows(free.first, free.count()) += trial_step_;
  }
  evaluateAll(context.trajectory, needs_trial ? trial_ : context.trajectory, free);
  const int m = static_cast<int>(b_.size());

  int equalities = 0;
  for (ConstraintKind k : kind_) equalities += k == ConstraintKind::Equality;
  if (equalities > n_vars)
    throw InvalidArgument("constraints have " + std::to_string(equalities) +
                          " equality rows but the trajectory has only " + std::to_string(n_vars) +
                          " free variables");

  gradient_.resize(n_vars);
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j) gradient_[free.column(i, j)] = context.gradient(i, j);
  requireFinite(gradient_, "gradient");

  // Working set: equalities always; inequalities kept from the last iteration (warm start)
  // plus every row violated or at its bound now.
  if (relayout || static_cast<int>(active_.size()) != m) active_.assign(m, 0);
  for (int r = 0; r < m; ++r)
    if (kind_[r] == ConstraintKind::Equality || b_[r] >= -options_.active_tolerance) active_[r] = 1;

  report_ = ProjectionReport{};
  report_.rows = m;
  Vector lin;
  for (int pass = 0; pass < options_.max_active_set_passes; ++pass) {
    report_.passes = pass + 1;
    solveActive(context.eta, n_vars);
    lin = B_ * delta_vars_ + b_;
    bool added = false;
    for (int r = 0; r < m; ++r)
      if (!active_[r] && lin[r] > options_.active_tolerance) active_[r] = 1, added = true;
    if (added) continue;
    int drop = -1;
    double most_negative = -1e-12;
    const int n_active = static_cast<int>(active_rows_.size());
    for (int a = 0; a < n_active; ++a) {
      const int r = active_rows_[a];
      const double lambda = solution_[n_vars + a];
      if (kind_[r] == ConstraintKind::Inequality && lambda < most_negative)
        most_negative = lambda, drop = r;
    }
    if (drop < 0) break;
    active_[drop] = 0;
    if (pass + 1 == options_.max_active_set_passes) solveActive(context.eta, n_vars);
  }

  lambda_all_.setZero(m);
  const int n_active = static_cast<int>(active_rows_.size());
  for (int a = 0; a < n_active; ++a) lambda_all_[active_rows_[a]] = solution_[n_vars + a];
  lin = B_ * delta_vars_ + b_;
  double residual = 0.0;
  for (int r = 0; r < m; ++r) {
    const double v = kind_[r] == ConstraintKind::Equality || active_[r] ? std::abs(lin[r])
                                                                        : std::max(lin[r], 0.0);
    residual = std::max(residual, v);
    report_.active_inequalities += active_[r] && kind_[r] == ConstraintKind::Inequality;
  }
  report_.active_rows = n_active;
  report_.linearised_residual = residual;
  report_.max_multiplier = n_active ? lambda_all_.lpNorm<Eigen::Infinity>() : 0.0;
  if (!(residual <= options_.feasibility_tolerance)) report_.feasible = false;

  delta.setZero(free.rows, free.dof);
  for (int i = free.first; i <= free.last; ++i)
    for (int j = 0; j < free.dof; ++j) delta(i, j) = delta_vars_[free.column(i, j)];
}

double KktProjectionStep::violation(const Trajectory& trajectory) const {
  FreeRows free = free_;
  if (free.rows != trajectory.rows() || free.dof != trajectory.cols())
    free = FreeRows::of(trajectory, options_.free_goal);
  return worstViolation(constraints_, trajectory, free, scratch_);
}

}  // namespace legible
