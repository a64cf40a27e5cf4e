#include "legible/observer/multi_observer_legibility.hpp"

#include <cmath>

namespace legible {

MultiObserverMode multiObserverModeFromString(const std::string& name) {
  if (name == "expected") return MultiObserverMode::Expected;
  if (name == "weighted") return MultiObserverMode::Weighted;
  if (name == "worst") return MultiObserverMode::Worst;
  throw InvalidArgument("mode must be 'expected', 'weighted' or 'worst', got '" + name + "'");
}

std::string toString(MultiObserverMode mode) {
  switch (mode) {
    case MultiObserverMode::Expected: return "expected";
    case MultiObserverMode::Weighted: return "weighted";
    case MultiObserverMode::Worst: return "worst";
  }
  return "expected";
}

MultiObserverLegibilityCost::MultiObserverLegibilityCost(std::vector<ObserverPtr> observers,
                                                         std::vector<int> goal_indices, MultiObserverMode mode,
                                                         Vector weights, double temperature)
    : observers_(std::move(observers)), mode_(mode), temperature_(temperature) {
  if (observers_.empty()) throw InvalidArgument("observers must contain at least one observer, got none");
  if (goal_indices.size() != observers_.size())
    throw InvalidArgument("goal_indices must have one entry per observer (" + std::to_string(observers_.size()) +
                          "), got " + std::to_string(goal_indices.size()));
  const int k = static_cast<int>(observers_.size());
  for (int o = 0; o < k; ++o) {
    if (!observers_[o]) throw InvalidArgument("observers[" + std::to_string(o) + "] must not be null");
    if (observers_[o]->configurationDim() != observers_[0]->configurationDim())
      throw InvalidArgument("observers[" + std::to_string(o) + "] watches another configuration dimension than observers[0]");
    observers_[o]->checkGoalIndex(goal_indices[o], "goal_indices[" + std::to_string(o) + "]");
    terms_.push_back(std::make_shared<LegibilityCost>(observers_[o], goal_indices[o]));
  }
  if (weights.size() == 0) {
    weights_ = Vector::Ones(k);
  } else {
    requireVector(weights, k, "weights");
    if ((weights.array() < 0.0).any() || weights.sum() <= 0.0)
      throw InvalidArgument("weights must be >= 0 with a positive sum");
    weights_ = weights;
  }
  if (!(temperature > 0.0) || !std::isfinite(temperature))
    throw InvalidArgument("temperature must be a finite number > 0, got " + std::to_string(temperature));
}

namespace {

/// One workspace and one gradient per observer's legibility term.
struct MultiObserverWorkspace : CostWorkspace {
  std::vector<std::unique_ptr<CostWorkspace>> terms;
  std::vector<Trajectory> gradients;
};

}  // namespace

std::unique_ptr<CostWorkspace> MultiObserverLegibilityCost::makeWorkspace() const {
  auto ws = std::make_unique<MultiObserverWorkspace>();
  for (const auto& term : terms_) ws->terms.push_back(term->makeWorkspace());
  ws->gradients.resize(terms_.size());
  return ws;
}

Vector MultiObserverLegibilityCost::legibilities(const Trajectory& trajectory) const {
  Vector l(numObservers());
  for (int o = 0; o < numObservers(); ++o) l(o) = -terms_[o]->value(trajectory);
  return l;
}

double MultiObserverLegibilityCost::combine(const Vector& l, Vector* derivative) const {
  const double total = weights_.sum();
  if (mode_ == MultiObserverMode::Weighted) {
    if (derivative) *derivative = weights_;
    return weights_.dot(l);
  }
  if (mode_ == MultiObserverMode::Expected) {
    if (derivative) *derivative = weights_ / total;
    return weights_.dot(l) / total;
  }
  // Worst: -T log sum_k pi_k exp(-L_k / T), evaluated about the minimum (exponents <= 0).
  const int k = static_cast<int>(l.size());
  double lmin = std::numeric_limits<double>::infinity();
  for (int o = 0; o < k; ++o)
    if (weights_(o) > 0.0) lmin = std::min(lmin, l(o));
  Vector e = Vector::Zero(k);
  for (int o = 0; o < k; ++o)
    if (weights_(o) > 0.0) e(o) = weights_(o) / total * std::exp(-(l(o) - lmin) / temperature_);
  const double sum = e.sum();
  if (derivative) *derivative = e / sum;
  return lmin - temperature_ * std::log(sum);
}

double MultiObserverLegibilityCost::value(const Trajectory& trajectory, CostWorkspace& workspace) const {
  auto& w = workspaceAs<MultiObserverWorkspace>(workspace, "MultiObserverLegibilityCost");
  Vector l(numObservers());
  for (int o = 0; o < numObservers(); ++o) l(o) = -terms_[o]->value(trajectory, *w.terms[o]);
  return -combine(l, nullptr);
}

double MultiObserverLegibilityCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                                                     CostWorkspace& workspace) const {
  auto& w = workspaceAs<MultiObserverWorkspace>(workspace, "MultiObserverLegibilityCost");
  const int k = numObservers();
  Vector l(k);
  std::vector<Trajectory>& grads = w.gradients;
  for (int o = 0; o < k; ++o) l(o) = -terms_[o]->valueAndGradient(trajectory, grads[o], *w.terms[o]);
  Vector dl;
  const double v = combine(l, &dl);
  gradient.setZero(trajectory.rows(), trajectory.cols());
  for (int o = 0; o < k; ++o)
    if (dl(o) != 0.0) gradient += dl(o) * grads[o];  // grads are d(-L_k)/dxi
  return -v;
}

}  // namespace legible
