#include "legible/observer/deception_cost.hpp"

#include <cmath>
#include <limits>

namespace legible {
namespace {
constexpr double kAbsSmoothing = 1e-3;
}

DeceptionStrategy deceptionStrategyFromName(const std::string& name) {
  if (name == "decoy") return DeceptionStrategy::Decoy;
  if (name == "switching") return DeceptionStrategy::Switching;
  if (name == "ambiguity") return DeceptionStrategy::Ambiguity;
  if (name == "max_entropy") return DeceptionStrategy::MaxEntropy;
  throw InvalidArgument("strategy must be 'decoy', 'switching', 'ambiguity' or 'max_entropy', got '" +
                        name + "'");
}

std::string toString(DeceptionStrategy strategy) {
  switch (strategy) {
    case DeceptionStrategy::Decoy: return "decoy";
    case DeceptionStrategy::Switching: return "switching";
    case DeceptionStrategy::Ambiguity: return "ambiguity";
    case DeceptionStrategy::MaxEntropy: return "max_entropy";
  }
  return "unknown";
}

DeceptionCost::DeceptionCost(ObserverPtr observer, DeceptionStrategy strategy, int actual, int other,
                             std::vector<int> schedule)
    : observer_(std::move(observer)), strategy_(strategy), actual_(actual), other_(other),
      schedule_(std::move(schedule)) {
  if (!observer_) throw InvalidArgument("observer must not be null");
  observer_->checkGoalIndex(actual, "goal_index");
  const int k = observer_->numGoals();
  if (k < 2 && strategy != DeceptionStrategy::MaxEntropy)
    throw InvalidArgument("deception strategy '" + toString(strategy) + "' needs at least two goals");
  if (other_ < 0 && k >= 2) {
    // The most confusable goal: nearest to the actual one in the observer's metric.
    double best = std::numeric_limits<double>::infinity();
    for (int g = 0; g < k; ++g) {
      if (g == actual) continue;
      const double d = ((observer_->goals().row(g) - observer_->goals().row(actual)).array().square() *
                        observer_->weights().transpose().array()).sum();
      if (d < best) { best = d; other_ = g; }
    }
  } else if (other_ >= 0) {
    observer_->checkGoalIndex(other_, "decoy_index");
    if (other_ == actual) throw InvalidArgument("decoy_index must differ from goal_index");
  }
  for (int s : schedule_)
    if (s < 0 || s >= k)
      throw InvalidArgument("schedule entries must be goal indices in [0, " + std::to_string(k) + ")");
}

std::vector<int> DeceptionCost::schedule(int n) const {
  if (strategy_ != DeceptionStrategy::Switching) return std::vector<int>(n, actual_);
  if (!schedule_.empty()) {
    if (static_cast<int>(schedule_.size()) != n)
      throw InvalidArgument("schedule must have one entry per waypoint: expected " + std::to_string(n) +
                            ", got " + std::to_string(schedule_.size()));
    return schedule_;
  }
  std::vector<int> sigma(n);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    const bool other_phase = t < 0.25 || (t >= 0.5 && t < 0.75);
    sigma[i] = other_phase ? other_ : actual_;
  }
  return sigma;
}

namespace {

struct DeceptionWorkspace : CostWorkspace {
  ObserverWorkspace observer;
  RowMatrix dlogp;
};

}  // namespace

std::unique_ptr<CostWorkspace> DeceptionCost::makeWorkspace() const {
  return std::make_unique<DeceptionWorkspace>();
}

double DeceptionCost::evaluate(const Trajectory& trajectory, bool with_gradient, ObserverWorkspace& ws_,
                               RowMatrix& dlogp_) const {
  observer_->infer(trajectory, ws_, with_gradient);
  const int n = static_cast<int>(trajectory.rows());
  const double w = 1.0 / n;
  dlogp_.setZero(n, observer_->numGoals());
  double value = 0.0;
  switch (strategy_) {
    case DeceptionStrategy::Decoy:
    case DeceptionStrategy::Switching: {
      const std::vector<int> sigma =
          strategy_ == DeceptionStrategy::Decoy ? std::vector<int>(n, other_) : schedule(n);
      for (int i = 0; i < n; ++i) {
        const double p = ws_.p(i, sigma[i]);
        value -= w * p;
        dlogp_(i, sigma[i]) = -w * p;
      }
      break;
    }
    case DeceptionStrategy::Ambiguity:
      for (int i = 0; i < n; ++i) {
        const double x = ws_.p(i, actual_) - ws_.p(i, other_);
        const double r = std::sqrt(x * x + kAbsSmoothing * kAbsSmoothing);
        value += w * (r - kAbsSmoothing);
        const double ds = w * x / r;
        dlogp_(i, actual_) = ds * ws_.p(i, actual_);
        dlogp_(i, other_) = -ds * ws_.p(i, other_);
      }
      break;
    case DeceptionStrategy::MaxEntropy:
      for (int i = 0; i < n; ++i)
        for (int g = 0; g < observer_->numGoals(); ++g) {
          const double p = ws_.p(i, g);
          if (p <= 0.0) continue;  // p log p -> 0, and so does its log-derivative p (log p + 1)
          value += w * p * ws_.log_p(i, g);
          dlogp_(i, g) = w * p * (ws_.log_p(i, g) + 1.0);
        }
      break;
  }
  return value;
}

double DeceptionCost::value(const Trajectory& trajectory, CostWorkspace& workspace) const {
  auto& w = workspaceAs<DeceptionWorkspace>(workspace, "DeceptionCost");
  return evaluate(trajectory, false, w.observer, w.dlogp);
}

double DeceptionCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                                       CostWorkspace& workspace) const {
  auto& w = workspaceAs<DeceptionWorkspace>(workspace, "DeceptionCost");
  const double v = evaluate(trajectory, true, w.observer, w.dlogp);
  observer_->backpropagate(trajectory, w.observer, w.dlogp, gradient);
  return v;
}

}  // namespace legible
