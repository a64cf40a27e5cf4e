// Validity checking for OMPL (internal to the functional planner): states through the
// project's CollisionChecker, motions at a fixed max-norm joint resolution.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include "joint_space.hpp"
#include "legible/collision_checker.hpp"

namespace legible::functional {

/// Counts and times the collision checks of one planning call.
struct CheckStats {
  std::int64_t checks = 0;
  double seconds = 0.0;
};

/// A configuration is valid if it lies within the joint limits and the CollisionChecker finds
/// no scene or self collision. Holds the call's CollisionChecker and a scratch configuration,
/// so it must be used by one thread at a time (OMPL's geometric planners used here call it from
/// the planning thread only).
class CheckerValidity {
 public:
  CheckerValidity(const JointSpace& space, CollisionChecker& checker, CheckStats& stats);
  bool valid(const ompl::base::State* state);
  bool valid(const Eigen::Ref<const Vector>& q);
  const JointSpace& space() const { return space_; }

 private:
  const JointSpace& space_;
  CollisionChecker& checker_;
  CheckStats& stats_;
  Vector q_;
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
class ResolutionMotionValidator : public ompl::base::MotionValidator {
 public:
  ResolutionMotionValidator(const ompl::base::SpaceInformationPtr& si, CheckerValidity& validity,
                            double resolution);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  /// Fills q0_, q1_ (q1_ unwrapped near q0_) and returns the number of steps.
  int prepare(const ompl::base::State* s1, const ompl::base::State* s2) const;

  CheckerValidity& validity_;
  double resolution_;
  // Scratch reused across calls (one planning thread; see CheckerValidity).
  mutable Vector q0_, q1_, q_;
  mutable std::vector<std::pair<int, int>> intervals_;
};

}  // namespace legible::functional
