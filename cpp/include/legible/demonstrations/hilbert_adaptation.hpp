// Hilbert-norm adaptation of a demonstration to new endpoints (thesis §5.2.1):
//   xi^ = argmin ||xi_D - xi||_M^2  s.t. xi(0) = s^, xi(1) = g^          (Eq. 5.1)
// in closed form: the endpoint change propagates to the free waypoints through the norm's
// cached influence -M_ff^-1 M_fc (Eq. 5.5's M^-1 (lambda, 0, ..., 0, gamma)^T). With free
// translations the demonstration is translated to start at 0, its goal corrected to g^ - s^
// through M~^-1 e_N (Eqs. 5.7-5.8; the thesis's "m" is the last diagonal entry of M~^-1 so that
// the goal is hit), and translated to s^. The endpoints are copied, so they are hit exactly.
#pragma once

#include "legible/norms/trajectory_norm.hpp"
#include "legible/core/types.hpp"

namespace legible {

/// Adapts `demo` (N, dof), N >= 3, to `start` and `goal` (dof entries each) under `norm`
/// (N waypoints). Throws InvalidArgument on shapes, NaN/inf, or a norm of another size.
Trajectory adapt(const Trajectory& demo, const Vector& start, const Vector& goal,
                 const TrajectoryNorm& norm);

/// The same into a caller-owned (N, dof) buffer (no allocation when it has the right shape).
void adaptInto(const Trajectory& demo, const Vector& start, const Vector& goal,
               const TrajectoryNorm& norm, Trajectory& out);

}  // namespace legible
