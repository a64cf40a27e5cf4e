// Validity checking for OMPL (internal to the functional planner): states through the
// project's CollisionChecker, motions at a fixed max-norm joint resolution.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include "joint_space.hpp"
#include "legible/world/collision_checker.hpp"

namespace legible::functional {

/// Counts and times the collision checks of one planning call.
struct CheckStats {
  std::int64_t checks = 0;
  double seconds = 0.0;
  std::int64_t invalid_samples = 0;  ///< non-finite states a planner asked about (rejected)
};

/// The collision test of one configuration: the planner's choice of checker (FCL's
/// CollisionChecker or the SphereCollisionChecker, see FunctionalOptions::collision_checker).
using CollisionTest = std::function<bool(const Eigen::Ref<const Vector>&)>;

/// A continuous motion test (sphereMotionAdvance through the call's SphereCollisionChecker): the
/// fraction of q0 -> q1 proven free (1: all of it; in_order false: 1 or 0), adding the
/// configurations it checked to `checks`.
using MotionTest = std::function<double(const Vector& q0, const Vector& q1, bool in_order, std::int64_t& checks)>;

/// A configuration is valid if it lies within the joint limits and the collision test finds
/// no scene or self collision. The call's single checker (not thread-safe) is guarded
/// by a mutex: RRT-Connect and RRT* check from the planning thread only, but PRM and PRM* grow
/// their roadmap in a second thread while the first one looks for solutions.
class CheckerValidity {
 public:
  CheckerValidity(const JointSpace& space, CollisionTest in_collision, CheckStats& stats);
  bool valid(const ompl::base::State* state);
  bool valid(const Eigen::Ref<const Vector>& q);
  /// The fraction of q0 -> q1 that `test` proves free, counted and timed with the state checks.
  double motion(const MotionTest& test, const Vector& q0, const Vector& q1, bool in_order);
  const JointSpace& space() const { return space_; }

 private:
  const JointSpace& space_;
  CollisionTest in_collision_;
  CheckStats& stats_;
  Vector q_;
  std::mutex mutex_;
};

/// OMPL adapter of CheckerValidity.
class StateValidity : public ompl::base::StateValidityChecker {
 public:
  StateValidity(const ompl::base::SpaceInformationPtr& si, CheckerValidity& validity);
  bool isValid(const ompl::base::State* state) const override;

 private:
  CheckerValidity& validity_;
};

/// A motion s1 -> s2 (s1 assumed valid) is valid if s2 and every interior state at a max-norm
/// joint step of `resolution` is valid. Interior states are checked in bisection order (coarse
/// to fine) so that collisions are found early; continuous joints go the short way round.
/// Thread-safe: the scratch of a check is per thread (thread_local, allocated once).
class ResolutionMotionValidator : public ompl::base::MotionValidator {
 public:
  ResolutionMotionValidator(const ompl::base::SpaceInformationPtr& si, CheckerValidity& validity,
                            double resolution);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;
  /// Changes the step (between planning and simplification; not during a check).
  void setResolution(double resolution) { resolution_ = resolution; }

 private:
  /// Fills q0, q1 (q1 unwrapped near q0) and returns the number of steps, or -1 when the motion
  /// needs more than CollisionChecker::kMaxPathChecks (it is then invalid: never checked coarser).
  int prepare(const ompl::base::State* s1, const ompl::base::State* s2, Vector& q0, Vector& q1) const;

  CheckerValidity& validity_;
  double resolution_;
};

/// A motion s1 -> s2 is valid if every configuration on it is proven free by a continuous
/// test (MotionTest: spheres grown by their travel bound, sphere_collision.hpp), not only
/// samples; continuous joints go the short way round. The last_valid form walks from s1 and
/// reports the end of the part proven free.
class SweptMotionValidator : public ompl::base::MotionValidator {
 public:
  SweptMotionValidator(const ompl::base::SpaceInformationPtr& si, CheckerValidity& validity, MotionTest test);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  CheckerValidity& validity_;
  MotionTest test_;
};

}  // namespace legible::functional
