// How much of a constrained step's offset correction to take (Eq. 4.16, Eq. 4.19).
//
// Both projections move the trajectory onto the constraints linearised at the current
// iterate: the offset term -B^T (B A^-1 B^T)^-1 b is a Gauss-Newton step on H = 0. CHOMP's
// step control (chomp_solver) lengthens eta on a rejected trial, which shortens only the
// gradient part of the step: the offset correction stays whole. Near the constraint set that
// is what one wants (the linearisation error is O(|b|^2)), but far from a nonlinear one a full
// Gauss-Newton step can overshoot and leave the trajectory further away than it was: a goal
// configuration 0.7 rad off a grasp circle (pitch), projected in one step, lands 1.4 rad off,
// and so does every trial with a longer eta, so the solve stalls before its first iteration
// with status constraints_infeasible. solveGoalRegionIk, by contrast, caps its steps.
//
// The rule here backtracks on the correction alone: when the current violation exceeds
// kCorrectionCheckThreshold, try the fractions s = 1, 1/2, 1/4, ... of the correction and take
// the first whose violation is at most (1 - s/2) times the current one (a sufficient decrease
// on the merit |H|_inf that the linear model promises with slope -1). For linear constraints,
// and for nonlinear ones once the iterate is near them, s = 1: the steps of Eq. 4.16 and 4.19
// are unchanged there. When no fraction qualifies within kCorrectionHalvings halvings the full
// correction is kept (the solver's filter then decides, as before).
#pragma once

#include <functional>

namespace legible::detail {

/// Violations (constraint units: rad, m) at or below this take the full correction unchecked.
inline constexpr double kCorrectionCheckThreshold = 1e-3;
/// Halvings tried before giving up (s down to 2^-kCorrectionHalvings).
inline constexpr int kCorrectionHalvings = 12;

/// The fraction s of the offset correction to take (file comment): `current` is the violation
/// at the iterate, `violation_at(s)` the violation after the iterate moves by s times the
/// correction. Throws InvalidArgument for a negative or non-finite `current`.
double correctionScale(double current, const std::function<double(double)>& violation_at);

}  // namespace legible::detail
