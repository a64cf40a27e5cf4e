#include "legible/observer/region_observer.hpp"

#include <cmath>
#include <limits>

namespace legible {

RegionObserver::RegionObserver(std::vector<ObserverRegionPtr> regions, ObserverPtr base, Vector prior)
    : regions_(std::move(regions)), base_(std::move(base)) {
  if (!base_) throw InvalidArgument("base observer must not be null");
  if (regions_.empty()) throw InvalidArgument("regions must contain at least one region, got none");
  for (std::size_t r = 0; r < regions_.size(); ++r) {
    const std::string arg = "regions[" + std::to_string(r) + "]";
    if (!regions_[r]) throw InvalidArgument(arg + " must not be null");
    regions_[r]->check(base_->weights(), arg);
  }
  const int k = numRegions();
  if (prior.size() == 0) {
    prior_ = Vector::Constant(k, 1.0 / k);
  } else {
    requireVector(prior, k, "prior");
    if ((prior.array() <= 0.0).any()) throw InvalidArgument("prior entries must be > 0");
    prior_ = prior / prior.sum();
  }
  log_prior_ = prior_.array().log().matrix();
}

void RegionObserver::checkRegionIndex(int index, const std::string& arg) const {
  if (index < 0 || index >= numRegions())
    throw InvalidArgument(arg + " must be in [0, " + std::to_string(numRegions()) + "), got " + std::to_string(index));
}

void RegionObserver::infer(const Trajectory& traj, RegionWorkspace& ws, bool with_gradients) const {
  base_->infer(traj, ws.base, with_gradients);  // observations, Jacobians, visibility
  const int n = static_cast<int>(traj.rows());
  const int k = numRegions();
  const int d = base_->observedDim();
  const Vector& w = base_->weights();
  const Vector start = ws.base.y.row(0).transpose();
  ws.log_p.resize(n, k);
  ws.p.resize(n, k);
  if (with_gradients) {
    ws.mean.resize(k);
    for (auto& m : ws.mean) m.setZero(n, d);
  }
  Vector s(k), mean(d);
  for (int i = 0; i < n; ++i) {
    if (ws.base.source[i] != i) continue;  // filled from its source below
    if (i == 0) {
      ws.log_p.row(0) = log_prior_.transpose();
      continue;
    }
    const Vector y = ws.base.y.row(i).transpose();
    if (i == n - 1) {
      // Limit t -> 1: the nearest regions keep the mass, shared by log P(R) + V_{g*}(S, 0).
      Vector d2(k), a(k);
      for (int r = 0; r < k; ++r) {
        const Vector g = regions_[r]->closestPoint(y, w);
        d2(r) = ((g - y).array().square() * w.array()).sum();
        a(r) = log_prior_(r) + 0.5 * ((g - start).array().square() * w.array()).sum();
      }
      const double dmin = d2.minCoeff();
      double amax = -std::numeric_limits<double>::infinity();
      for (int r = 0; r < k; ++r)
        if (d2(r) - dmin <= 1e-12 * (1.0 + dmin)) amax = std::max(amax, a(r));
      double sum = 0.0;
      for (int r = 0; r < k; ++r)
        if (d2(r) - dmin <= 1e-12 * (1.0 + dmin)) sum += std::exp(a(r) - amax);
      for (int r = 0; r < k; ++r)
        ws.log_p(i, r) = d2(r) - dmin <= 1e-12 * (1.0 + dmin) ? a(r) - amax - std::log(sum)
                                                               : -std::numeric_limits<double>::infinity();
      continue;
    }
    const double tau = static_cast<double>(n - 1 - i) / (n - 1);
    for (int r = 0; r < k; ++r) {
      s(r) = log_prior_(r) + regions_[r]->logMarginal(y, start, tau, w, with_gradients ? &mean : nullptr);
      if (with_gradients) ws.mean[r].row(i) = mean.transpose();
    }
    if (!s.allFinite())
      throw InvalidArgument("the region observer's scores overflow for this trajectory (rescale the problem)");
    const double smax = s.maxCoeff();
    const double lse = smax + std::log((s.array() - smax).exp().sum());
    ws.log_p.row(i) = (s.array() - lse).matrix().transpose();
  }
  for (int i = 1; i < n; ++i)
    if (ws.base.source[i] != i) ws.log_p.row(i) = ws.log_p.row(ws.base.source[i]);
  ws.p = ws.log_p.array().exp().matrix();
}

void RegionObserver::backpropagate(const Trajectory& traj, RegionWorkspace& ws, const RowMatrix& dlogp,
                                   Trajectory& gradient) const {
  const int n = static_cast<int>(traj.rows());
  const int k = numRegions();
  const int d = base_->observedDim();
  const Vector& w = base_->weights();
  if (dlogp.rows() != n || dlogp.cols() != k)
    throw InvalidArgument("dlogp must have shape (N, n_regions)");
  ws.ds.setZero(n, k);
  for (int i = 0; i < n; ++i) {
    const int src = ws.base.source[i];
    if (src == 0 || src == n - 1) continue;  // the prior and the t = 1 limit do not move locally
    ws.ds.row(src) += dlogp.row(i) - dlogp.row(i).sum() * ws.p.row(src);
  }
  ws.dy.setZero(n, d);
  for (int i = 1; i < n - 1; ++i) {
    if (ws.base.source[i] != i) continue;
    const double tau = static_cast<double>(n - 1 - i) / (n - 1);
    for (int r = 0; r < k; ++r) {
      const double c = ws.ds(i, r);
      if (c == 0.0) continue;
      ws.dy.row(i) += (c / tau) * ((ws.mean[r].row(i) - ws.base.y.row(i)).array() * w.transpose().array()).matrix();
      ws.dy.row(0) -= c * ((ws.mean[r].row(i) - ws.base.y.row(0)).array() * w.transpose().array()).matrix();
    }
  }
  gradient.resize(n, base_->configurationDim());
  if (base_->model().isIdentity()) {
    gradient = ws.dy;
  } else {
    for (int i = 0; i < n; ++i) gradient.row(i) = ws.dy.row(i) * ws.base.jacobian[i];
  }
}

RowMatrix RegionObserver::goalProbabilities(const Trajectory& trajectory) const {
  RegionWorkspace ws;
  infer(trajectory, ws, false);
  return ws.p;
}

RowMatrix RegionObserver::logGoalProbabilities(const Trajectory& trajectory) const {
  RegionWorkspace ws;
  infer(trajectory, ws, false);
  return ws.log_p;
}

double regionLegibility(const RegionObserver& observer, const Trajectory& trajectory, int region_index,
                        const TimeWeighting& weighting) {
  observer.checkRegionIndex(region_index);
  const RowMatrix p = observer.goalProbabilities(trajectory);
  return weighting.normalized(static_cast<int>(p.rows())).dot(p.col(region_index));
}

RegionLegibilityCost::RegionLegibilityCost(RegionObserverPtr observer, int region_index)
    : RegionLegibilityCost(observer, region_index, observer ? observer->base().weighting() : TimeWeighting{}) {}

RegionLegibilityCost::RegionLegibilityCost(RegionObserverPtr observer, int region_index, TimeWeighting weighting)
    : observer_(std::move(observer)), region_(region_index), weighting_(std::move(weighting)) {
  if (!observer_) throw InvalidArgument("region observer must not be null");
  observer_->checkRegionIndex(region_index);
}

namespace {

struct RegionLegibilityWorkspace : CostWorkspace {
  RegionWorkspace observer;
  RowMatrix dlogp;
};

}  // namespace

std::unique_ptr<CostWorkspace> RegionLegibilityCost::makeWorkspace() const {
  return std::make_unique<RegionLegibilityWorkspace>();
}

double RegionLegibilityCost::value(const Trajectory& trajectory, CostWorkspace& workspace) const {
  RegionWorkspace& ws = workspaceAs<RegionLegibilityWorkspace>(workspace, "RegionLegibilityCost").observer;
  observer_->infer(trajectory, ws, false);
  return -weighting_.normalized(static_cast<int>(trajectory.rows())).dot(ws.p.col(region_));
}

double RegionLegibilityCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                                              CostWorkspace& workspace) const {
  auto& w = workspaceAs<RegionLegibilityWorkspace>(workspace, "RegionLegibilityCost");
  observer_->infer(trajectory, w.observer, true);
  const Vector f = weighting_.normalized(static_cast<int>(trajectory.rows()));
  w.dlogp.setZero(trajectory.rows(), observer_->numRegions());
  w.dlogp.col(region_) = -(f.array() * w.observer.p.col(region_).array()).matrix();
  observer_->backpropagate(trajectory, w.observer, w.dlogp, gradient);
  return -f.dot(w.observer.p.col(region_));
}

}  // namespace legible
