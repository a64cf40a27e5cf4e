// Dynamic Movement Primitive (thesis §5.2.2, Eqs. 5.9-5.14) written as a spring-damper
// tracking a moving target:
//   tau^2 y'' = K (T(z) - y) - D tau y'                                   (Eq. 5.11)
//   T(z) = s + z (g - s) + f(z)                                           (Eq. 5.12)
// with the phase u = exp(-alpha_phase t / tau) (Eq. 5.10) and z = (1 - u) / (1 - u(tau)),
// normalised so that z runs exactly from 0 to 1 over the movement. K = alpha * beta and
// D = alpha (critically damped for beta = alpha / 4).
//
// Discretisation: on the n-sample grid of the movement, beta: y -> T is the backward-difference
// form of Eq. 5.11 with the system at rest before t = 0. It is lower triangular with a positive
// diagonal, hence the linear bijection of Theorem 2, and tracking (beta^-1) is its exact inverse
// (implicit integration, stable for any gains). Fitting computes f_D = beta(xi_D) - s - z(g - s)
// (Eq. 5.13) and smooths it with normalised Gaussian basis functions in z (footnote 3), times z
// so that the target starts exactly at the start. Rolling out instantiates Eq. 5.14, or adapts
// the target under any TrajectoryNorm (Aside 1).
//
// Time scaling: tau multiplies the duration. In the normalised time t / tau Eq. 5.11 has no tau
// left, so an n-sample rollout is the same array for every tau and only its time stamps
// (times()) stretch; a rollout with tau = 2 at the demonstration's sample rate (2N - 1 samples)
// traces the tau = 1 path at half the speed, up to discretisation.
#pragma once

#include <string>

#include "legible/norms/trajectory_norm.hpp"
#include "legible/core/types.hpp"

namespace legible {

/// Gains and basis of a DMP.
struct DmpOptions {
  int n_basis = 30;           ///< Gaussian basis functions of the forcing term (>= 1)
  double alpha = 25.0;        ///< damping gain: D = alpha
  double beta = 6.25;         ///< stiffness factor: K = alpha * beta
  double alpha_phase = 4.0;   ///< phase decay alpha of Eq. 5.10 (> 0)
  double tau = 1.0;           ///< temporal scaling of the demonstration (> 0)
  double regularization = 1e-8;  ///< ridge weight of the basis least-squares fit (>= 0)
};

/// A DMP fitted to one demonstration. Immutable: fit() builds it, rollouts are const.
class Dmp {
 public:
  /// Fits the forcing term to `demo` (N >= 3 waypoints, t_i = i/(N-1) * tau seconds).
  static Dmp fit(const Trajectory& demo, const DmpOptions& options = DmpOptions());

  /// Phase z_i on an n-sample grid, z_0 = 0, z_{n-1} = 1 (Eq. 5.10 normalised).
  Vector phase(int n_waypoints) const;
  /// Time stamps of an n-sample rollout of duration tau (seconds).
  Vector times(int n_waypoints, double tau) const;
  /// Fitted deviation f(z) at the given phases, (len(z), dof).
  RowMatrix forcing(const Vector& z) const;
  /// Moving target of Eq. 5.14 for new endpoints on n samples.
  Trajectory target(const Vector& start, const Vector& goal, int n_waypoints) const;
  /// Moving target adapted under `norm` (Aside 1): the fitted demonstration target
  /// s + z (g - s) + f(z) moved by Hilbert-norm adaptation so that its endpoints shift by
  /// start - s and goal - g. With the velocity norm on the z grid this equals target()
  /// (Theorem 1). n is norm.waypoints().
  Trajectory target(const Vector& start, const Vector& goal, const TrajectoryNorm& norm) const;
  /// Rollout on n samples: track target(start, goal, n) from rest at start (Eq. 5.11).
  Trajectory rollout(const Vector& start, const Vector& goal, int n_waypoints) const;
  /// Rollout tracking the norm-adapted target (Aside 1), n = norm.waypoints().
  Trajectory rollout(const Vector& start, const Vector& goal, const TrajectoryNorm& norm) const;

  /// beta of Theorem 2: the target that makes the tracker follow `trajectory` (n, dof).
  Trajectory targetOf(const Trajectory& trajectory) const;
  /// beta^-1: the trajectory produced by tracking `target` from rest at target(0).
  Trajectory track(const Trajectory& target) const;
  /// The velocity norm in the phase variable z (the A of Theorem 1 on the non-uniform z grid:
  /// sum_i |T_{i+1} - T_i|^2 / (z_{i+1} - z_i), a reweighted velocity norm).
  TrajectoryNorm phaseVelocityNorm(int n_waypoints, bool free_translations = true) const;

  const DmpOptions& options() const { return options_; }
  int dof() const { return static_cast<int>(weights_.cols()); }
  /// Waypoints of the fitted demonstration.
  int demoWaypoints() const { return demo_waypoints_; }
  const Vector& demoStart() const { return start_; }
  const Vector& demoGoal() const { return goal_; }
  /// Basis weights theta, (n_basis, dof).
  const RowMatrix& weights() const { return weights_; }
  std::string describe() const;

 private:
  Dmp() = default;
  /// Normalised basis activations times z, (len(z), n_basis).
  RowMatrix features(const Vector& z) const;
  void requireEndpoints(const Vector& start, const Vector& goal) const;

  DmpOptions options_;
  int demo_waypoints_ = 0;
  Vector start_, goal_;
  Vector centers_, widths_;
  RowMatrix weights_;
};

}  // namespace legible
