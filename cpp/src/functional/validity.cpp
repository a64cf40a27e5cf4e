#include "validity.hpp"

#include <chrono>
#include <cmath>

#include <ompl/base/SpaceInformation.h>

namespace legible::functional {
namespace ob = ompl::base;

CheckerValidity::CheckerValidity(const JointSpace& space, CollisionChecker& checker, CheckStats& stats)
    : space_(space), checker_(checker), stats_(stats), q_(space.dof()) {}

bool CheckerValidity::valid(const ob::State* state) {
  space_.fromState(state, q_);
  return valid(q_);
}

bool CheckerValidity::valid(const Eigen::Ref<const Vector>& q) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool free = !checker_.inCollision(q);
  stats_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++stats_.checks;
  return free;
}

StateValidity::StateValidity(const ob::SpaceInformationPtr& si, CheckerValidity& validity)
    : ob::StateValidityChecker(si), validity_(validity) {}

bool StateValidity::isValid(const ob::State* state) const {
  return si_->satisfiesBounds(state) && validity_.valid(state);
}

ResolutionMotionValidator::ResolutionMotionValidator(const ob::SpaceInformationPtr& si,
                                                     CheckerValidity& validity, double resolution)
    : ob::MotionValidator(si),
      validity_(validity),
      resolution_(resolution),
      q0_(validity.space().dof()),
      q1_(validity.space().dof()),
      q_(validity.space().dof()) {}

int ResolutionMotionValidator::prepare(const ob::State* s1, const ob::State* s2) const {
  const JointSpace& space = validity_.space();
  space.fromState(s1, q0_);
  space.fromState(s2, q1_);
  space.unwrapNear(q0_, q1_);
  const double span = (q1_ - q0_).lpNorm<Eigen::Infinity>();
  return std::max(1, static_cast<int>(std::ceil(span / resolution_)));
}

bool ResolutionMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const int n = prepare(s1, s2);
  if (!validity_.valid(q1_)) {
    ++invalid_;
    return false;
  }
  // Interior states i = 1 .. n-1 at fraction i/n, midpoints first.
  intervals_.clear();
  if (n > 1) intervals_.emplace_back(1, n - 1);
  for (std::size_t head = 0; head < intervals_.size(); ++head) {
    const auto [lo, hi] = intervals_[head];
    const int mid = (lo + hi) / 2;
    q_ = q0_ + (static_cast<double>(mid) / n) * (q1_ - q0_);
    if (!validity_.valid(q_)) {
      ++invalid_;
      return false;
    }
    if (lo < mid) intervals_.emplace_back(lo, mid - 1);
    if (mid < hi) intervals_.emplace_back(mid + 1, hi);
  }
  ++valid_;
  return true;
}

bool ResolutionMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                            std::pair<ob::State*, double>& last_valid) const {
  const int n = prepare(s1, s2);
  // Walk from s1 so that the last valid state is the one just before the first collision.
  for (int i = 1; i <= n; ++i) {
    q_ = q0_ + (static_cast<double>(i) / n) * (q1_ - q0_);
    if (!validity_.valid(q_)) {
      last_valid.second = static_cast<double>(i - 1) / n;
      if (last_valid.first != nullptr) {
        q_ = q0_ + last_valid.second * (q1_ - q0_);
        validity_.space().toState(q_, last_valid.first);
      }
      ++invalid_;
      return false;
    }
  }
  ++valid_;
  return true;
}

}  // namespace legible::functional
