// CHOMP (thesis §4.1): natural-gradient descent (Eq. 4.12) on U = U_prior + alpha U_obs +
// sum_k w_k U_k over the free waypoints of a trajectory, with joint limits kept by a correction
// smoothed through A^-1, FCL-verified feasibility, and the best feasible iterate kept (CHOMP can
// oscillate between feasible and infeasible iterates, §4.1.4 note 6).
//
// The update itself is a StepRule (default NaturalGradientStep); constraint projection and
// trust regions plug in there. Extra objective terms (legibility, deception) plug in as Costs.
// Problems with goals, goal sets and constraints reach solveChomp through plan() (plan.hpp),
// which chooses the rule. One solve runs three stages: prepare (checks, collision checker, the
// SDF from the shared cache within time_limit_s, terms, buffers), iterate (the restart attempts
// below), finalise (the status decision, including ConstraintsInfeasible for a returned
// trajectory that violates the rule's constraints by more than 1e-6).
//
// Step control. The thesis takes every step of size 1/eta (StepControl::Fixed). With a stiff
// obstacle term that step overshoots and U oscillates for hundreds of iterations. The default,
// StepControl::Safeguarded, treats 1/eta as the largest step and adapts eta_k >= eta: a trial
// xi + delta(eta_k) (joint limits enforced) is accepted only if it passes the filter below, else
// eta_k doubles and the trial is recomputed (at most max_backtracks times; then the solve stops
// with PlanStatus::Stalled). A step that needed backtracking keeps its eta_k. A step accepted at
// its first trial on U's Armijo test sets the next eta_k from rho = (U - U_trial) / (-g . d),
// the actual over the linearly predicted decrease: on a quadratic along d, rho = 1 - t / (2 t*)
// for the step t and the best step t*, so rho >= 3/4 (t <= t*/2) shrinks eta_k by 1.5 (down to
// eta), rho < 1/4 (t > 1.5 t*, a step the next trial would likely have to undo) grows it by 1.5,
// and anything between keeps it. Other first-trial successes (judged on the violation) shrink
// eta_k by 1.5. Before, every first-trial success shrank eta_k: the next step then often
// failed, and 82 of 283 trials were rejected on a 200-iteration WAM solve (30 of 231 now).
//   merit: the pair (v, U) with v = the step rule's constraint violation. A trial with
//   v_trial <= 1e-6 is accepted if v > 1e-6 (feasibility restored) or if it satisfies Armijo's
//   condition U_trial <= U + 1e-4 min(0, g . d) (d the step taken, g = dU/dxi), so U never rises
//   between feasible accepted iterates; a trial with v_trial > 1e-6 only if it lowers v by a
//   factor (1 - 1e-4). Without constraints (v = 0) this is plain backtracking on U.
//   second-order correction: the projected step of Eq. 4.16 meets the constraints only to first
//   order, so a full step from a feasible iterate along a curved constraint (a pose goal) lands
//   at v ~ |delta|^2 > 1e-6 and would be rejected however much it lowers U (the Maratos effect;
//   without the correction eta_k had to grow ~64x on MotionBenchMaker pose goals, and the solve
//   took ~8x the iterations of the fixed step). Before the filter, a trial with v_trial > 1e-6 is
//   moved by the rule's step at the trial with a zero gradient (the least-A-norm move onto the
//   constraints linearised there), up to 3 times while v falls; the filter then judges the
//   corrected trial, with d the whole corrected displacement. The filter itself is unchanged.
//
// Stationarity. At each iterate the solver measures r = eta_k ||d(eta_k)||_A, where d(eta_k) is
// the rule's proposed step at eta_k: for the plain step r = ||A^-1 g||_A = sqrt(g^T A^-1 g) (the
// natural-gradient norm); for a projecting rule (KKT, trust region) the same norm of its step,
// i.e. of the gradient plus the constraint multiplier terms, which vanishes only at a KKT
// point. Waypoints held at a joint limit (the effective gradient pushes them outward) are
// removed: r^2 = g_F^T A_FF^-1 g_F over the others, the bound-constrained KKT residual.
// "Converged" means
//   r <= max(absolute_tolerance, relative_tolerance * r_0),
// r_0 the residual at the initial trajectory; the result reports r in `stationarity`. The
// status is Converged only when the stationary iterate is the one returned and is feasible: a
// stationary iterate that collides is Stalled (with an earlier collision-free iterate if one
// was found, else with success false).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <optional>
#include <utility>
#include <vector>

#include "legible/core/cost.hpp"
#include "legible/world/distance_field.hpp"
#include "legible/norms/metric.hpp"
#include "legible/core/result.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"
#include "legible/chomp/step_rule.hpp"

namespace legible {

/// How CHOMP sizes its steps (see the file comment).
enum class StepControl {
  Safeguarded,  ///< adaptive 1/eta with backtracking: U never increases (default)
  Fixed,        ///< every step of size 1/eta, as in the thesis (U may oscillate)
};

std::string toString(StepControl control);
/// "safeguarded" or "fixed"; throws InvalidArgument naming `step_control` otherwise.
StepControl stepControlFromString(const std::string& name);

/// What the iteration observer (ChompOptions::on_iteration) sees after each accepted step.
struct IterationInfo {
  int iteration = 0;  ///< accepted steps so far in this call (1, 2, ...; = Result::iterations)
  int attempt = 0;    ///< restart attempt (0 = the first run)
  double cost = 0.0;  ///< U at the new iterate (the value cost_history["total"] records)
  std::map<std::string, double> terms;  ///< unweighted value of each term at the new iterate
  /// Stationarity residual r measured at the start of this iteration, i.e. at the iterate the
  /// step left (the new iterate's r is measured at the next iteration).
  double stationarity = -1.0;
  double eta = 0.0;        ///< eta_k of the accepted step (step size 1/eta_k)
  int rejected_trials = 0;  ///< backtracking trials rejected before this step was accepted
};

/// Called after each accepted iteration; returning false stops the solve with
/// PlanStatus::Stopped (the best feasible iterate so far, or the current one, comes back).
using IterationObserver = std::function<bool(const IterationInfo&)>;

/// Where one solve's wall time went, for benchmarks (ChompOptions::timings). The stages add up
/// to Result::time_s except for the SDF lookup and the gaps between the timers.
struct ChompTimings {
  double prepare_s = 0.0;   ///< checks, collision checker, SDF from the cache, terms, buffers
  double finalise_s = 0.0;  ///< status, scores, clearance
  double evaluations_s = 0.0;  ///< U with dU/dxi (the initial iterate and every trial)
  double steps_s = 0.0;        ///< step rule (A^-1 solves), stationarity residual, joint limits
  double checks_s = 0.0;       ///< FCL path checks of iterates
  int evaluations = 0, steps = 0, path_checks = 0;
};

/// Solver settings. Units: radians, metres, seconds. With the discretisation of metric.hpp the
/// prior's Hessian is A itself, so eta = 1 is a full Newton step on the smoothness prior.
struct ChompOptions {
  int max_iterations = 200;          ///< iteration cap (>= 0)
  double eta = 10.0;                 ///< step regulariser: delta = -(1/eta) A^-1 grad U (> 0)
  double obstacle_weight = 10.0;     ///< alpha, weight of U_obs (>= 0)
  double epsilon = 0.05;             ///< clearance band of Eq. 4.1 (m, > 0)
  /// With a free goal: the obstacle cost of the last waypoint also counts this dwell length
  /// (m, >= 0; obstacle_cost.hpp), since the robot rests there. 0 is the thesis's Eq. 4.2.
  double goal_dwell = 0.5;
  /// Converged when r <= max(absolute_tolerance, relative_tolerance r_0), r the natural-
  /// gradient norm ||A^-1 g||_A (projected; see the file comment), r_0 its initial value.
  double relative_tolerance = 1e-2;
  double absolute_tolerance = 1e-9;  ///< (>= 0), in the units of sqrt(U)
  StepControl step_control = StepControl::Safeguarded;
  int max_backtracks = 30;           ///< trials per iteration before Stalled (>= 1)
  double time_limit_s = 10.0;        ///< wall-time budget of the whole call (s, > 0)
  double collision_check_resolution = 0.01;  ///< max joint step between FCL checks (rad, > 0)
  /// After the first feasible iterate, FCL-check only every this many iterations (>= 1);
  /// before it, every iterate whose body spheres clear the SDF is checked.
  int check_interval = 5;
  /// Safeguarded step without constraints: after the first feasible iterate, the scheduled
  /// FCL checks wait and run newest first at the end, so a feasible final iterate is the only
  /// one checked. The trajectory, status and scores equal those of checking at once (see
  /// chomp_solver.cpp; the first step that does not lower U returns to checking at once); only
  /// Result::collision_checks and the time differ. false: check at once.
  bool defer_checks = true;
  bool stop_when_feasible = false;   ///< return the first FCL-feasible iterate at once
  int restarts = 0;                  ///< randomized restarts after an infeasible run (>= 0)
  std::uint64_t seed = 0;            ///< seed of the restart perturbations
  double perturbation = 0.3;         ///< max joint offset of a restart perturbation (rad, >= 0)
  bool verify_with_fcl = true;       ///< false: feasibility = every body sphere clears the SDF
  double sdf_resolution = 0.02;      ///< voxel size of the SDF built when none is given (m)
  int joint_limit_iterations = 10;   ///< smoothed joint-limit corrections per step (>= 0)
  IterationObserver on_iteration;    ///< optional per-iteration observer (empty: none)
  /// When set, the solve adds its stage timings here (not thread-safe: one per solve).
  ChompTimings* timings = nullptr;
};

/// One planning problem. Trajectories follow DESIGN.md: (N, dof), row 0 the start, row N-1
/// the goal; the free rows are 1..N-2, or 1..N-1 when `free_goal`.
struct ChompProblem {
  RobotModelPtr robot;
  ScenePtr scene;  ///< may be null: no obstacles (self-collision still checked)
  /// Optional SDF of `scene`; when null it comes from sharedDistanceFieldCache() (built at
  /// sdf_resolution inside time_limit_s: a field not ready in time is PlanStatus::TimeLimit).
  std::shared_ptr<const DistanceField> sdf;
  Trajectory initial;      ///< initial trajectory (N >= 3 rows)
  bool free_goal = false;  ///< the last row is free too (goal sets; pair with a projecting rule)
  /// Step metric A over the free rows; default Metric::velocity(n_free, free_goal).
  std::optional<Metric> metric;
  /// Prior term U_prior (weight 1); default SmoothnessCost over the metric when the metric
  /// has a differencing matrix, else over the velocity metric.
  CostPtr prior;
  /// Extra weighted terms, e.g. legibility: U += weight * cost.
  std::vector<std::pair<CostPtr, double>> extra_costs;
  /// Update rule; null means NaturalGradientStep (Eq. 4.12).
  StepRulePtr step_rule;
  /// When the call began, if before solveChomp (e.g. while the SDF was built for it): the
  /// time budget (ChompOptions::time_limit_s) and Result::time_s count from here.
  std::optional<std::chrono::steady_clock::time_point> start_time;
};

/// Runs CHOMP. Throws InvalidArgument (naming the argument) for bad input: null robot, dof
/// mismatch, NaN, N < 3, a metric of the wrong size, start/goal/initial outside the joint
/// limits, bad options. A start (or fixed goal) in collision is a Result status.
Result solveChomp(const ChompProblem& problem, const ChompOptions& options = {});

/// The SDF solveChomp builds when none is given: `scene` over its bounds padded by
/// `padding` metres (>= epsilon, so that beyond the grid, where the field extrapolates, the
/// obstacle cost is zero as it should be), at `resolution` metres; `cancel` as in DistanceField.
std::shared_ptr<const DistanceField> makeSceneDistanceField(const Scene& scene, double padding,
                                                            double resolution,
                                                            const std::atomic<bool>* cancel = nullptr);

/// Padding of the SDF solveChomp builds: max(2 epsilon, 0.1) metres.
double fieldPadding(const ChompOptions& options);

/// Throws InvalidArgument naming the offending option unless `options` is valid.
void validate(const ChompOptions& options);

}  // namespace legible
