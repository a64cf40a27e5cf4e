#include "validity.hpp"

#include <chrono>
#include <cmath>

#include <ompl/base/SpaceInformation.h>

namespace legible::functional {
namespace ob = ompl::base;

CheckerValidity::CheckerValidity(const JointSpace& space, CollisionTest in_collision, CheckStats& stats)
    : space_(space), in_collision_(std::move(in_collision)), stats_(stats), q_(space.dof()) {}

bool CheckerValidity::valid(const ob::State* state) {
  std::lock_guard<std::mutex> lock(mutex_);
  space_.fromState(state, q_);
  if (!q_.allFinite()) {  // a planner's sampler produced NaN: not a valid state
    ++stats_.invalid_samples;
    return false;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const bool free = !in_collision_(q_);
  stats_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++stats_.checks;
  return free;
}

bool CheckerValidity::valid(const Eigen::Ref<const Vector>& q) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!q.allFinite()) {
    ++stats_.invalid_samples;
    return false;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const bool free = !in_collision_(q);
  stats_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++stats_.checks;
  return free;
}

double CheckerValidity::motion(const MotionTest& test, const Vector& q0, const Vector& q1, bool in_order) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t checks = 0;
  const double free = test(q0, q1, in_order, checks);
  stats_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats_.checks += checks;
  return free;
}

StateValidity::StateValidity(const ob::SpaceInformationPtr& si, CheckerValidity& validity)
    : ob::StateValidityChecker(si), validity_(validity) {}

bool StateValidity::isValid(const ob::State* state) const {
  return si_->satisfiesBounds(state) && validity_.valid(state);
}

ResolutionMotionValidator::ResolutionMotionValidator(const ob::SpaceInformationPtr& si,
                                                     CheckerValidity& validity, double resolution)
    : ob::MotionValidator(si), validity_(validity), resolution_(resolution) {}

int ResolutionMotionValidator::prepare(const ob::State* s1, const ob::State* s2, Vector& q0,
                                       Vector& q1) const {
  const JointSpace& space = validity_.space();
  q0.resize(space.dof());
  q1.resize(space.dof());
  space.fromState(s1, q0);
  space.fromState(s2, q1);
  space.unwrapNear(q0, q1);
  const double span = (q1 - q0).lpNorm<Eigen::Infinity>();
  // In double: an int cast overflows for fine resolutions or long prismatic motions.
  const double steps = std::max(1.0, std::ceil(span / resolution_));
  if (!(steps <= static_cast<double>(CollisionChecker::kMaxPathChecks))) return -1;
  return static_cast<int>(steps);
}

namespace {
/// Per-thread scratch of the motion checks: allocated once per thread, not per motion.
struct MotionScratch {
  Vector q0, q1, q;
  std::vector<std::pair<int, int>> intervals;
};
MotionScratch& scratch() {
  thread_local MotionScratch s;
  return s;
}
}  // namespace

bool ResolutionMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  MotionScratch& m = scratch();
  Vector &q0 = m.q0, &q1 = m.q1, &q = m.q;
  const int n = prepare(s1, s2, q0, q1);
  if (n < 0 || !validity_.valid(q1)) {
    ++invalid_;
    return false;
  }
  // Interior states i = 1 .. n-1 at fraction i/n, midpoints first (a FIFO of index ranges).
  std::vector<std::pair<int, int>>& intervals = m.intervals;
  intervals.clear();
  if (n > 1) intervals.emplace_back(1, n - 1);
  q.resize(q0.size());
  for (std::size_t head = 0; head < intervals.size(); ++head) {
    const auto [lo, hi] = intervals[head];
    const int mid = (lo + hi) / 2;
    q = q0 + (static_cast<double>(mid) / n) * (q1 - q0);
    if (!validity_.valid(q)) {
      ++invalid_;
      return false;
    }
    if (lo < mid) intervals.emplace_back(lo, mid - 1);
    if (mid < hi) intervals.emplace_back(mid + 1, hi);
  }
  ++valid_;
  return true;
}

bool ResolutionMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                            std::pair<ob::State*, double>& last_valid) const {
  MotionScratch& m = scratch();
  Vector &q0 = m.q0, &q1 = m.q1, &q = m.q;
  const int n = prepare(s1, s2, q0, q1);
  if (n < 0) {
    last_valid.second = 0.0;
    if (last_valid.first != nullptr) validity_.space().toState(q0, last_valid.first);
    ++invalid_;
    return false;
  }
  q.resize(q0.size());
  // Walk from s1 so that the last valid state is the one just before the first collision.
  for (int i = 1; i <= n; ++i) {
    q = q0 + (static_cast<double>(i) / n) * (q1 - q0);
    if (!validity_.valid(q)) {
      last_valid.second = static_cast<double>(i - 1) / n;
      if (last_valid.first != nullptr) {
        q = q0 + last_valid.second * (q1 - q0);
        validity_.space().toState(q, last_valid.first);
      }
      ++invalid_;
      return false;
    }
  }
  ++valid_;
  return true;
}

SweptMotionValidator::SweptMotionValidator(const ob::SpaceInformationPtr& si, CheckerValidity& validity,
                                           MotionTest test)
    : ob::MotionValidator(si), validity_(validity), test_(std::move(test)) {}

bool SweptMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  MotionScratch& m = scratch();
  const JointSpace& space = validity_.space();
  m.q0.resize(space.dof());
  m.q1.resize(space.dof());
  space.fromState(s1, m.q0);
  space.fromState(s2, m.q1);
  space.unwrapNear(m.q0, m.q1);
  if (!m.q1.allFinite() || validity_.motion(test_, m.q0, m.q1, false) < 1.0) {
    ++invalid_;
    return false;
  }
  ++valid_;
  return true;
}

bool SweptMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                       std::pair<ob::State*, double>& last_valid) const {
  MotionScratch& m = scratch();
  const JointSpace& space = validity_.space();
  m.q0.resize(space.dof());
  m.q1.resize(space.dof());
  space.fromState(s1, m.q0);
  space.fromState(s2, m.q1);
  space.unwrapNear(m.q0, m.q1);
  const double f = m.q1.allFinite() ? validity_.motion(test_, m.q0, m.q1, true) : 0.0;
  if (f >= 1.0) {
    ++valid_;
    return true;
  }
  last_valid.second = f;
  if (last_valid.first != nullptr) {
    m.q = m.q0 + f * (m.q1 - m.q0);
    space.toState(m.q, last_valid.first);
  }
  ++invalid_;
  return false;
}

}  // namespace legible::functional
