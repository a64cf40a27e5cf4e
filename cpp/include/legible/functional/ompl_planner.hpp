// OmplPlanner: the functional baseline of the thesis (§4.1.4, §7.3.3): OMPL's sampling-based
// geometric planners (bi-directional RRT-Connect, RRT*, ...) over the robot's joint space, with
// the project's FCL CollisionChecker as the validity checker (or, for robots made of spheres, the
// SphereCollisionChecker on the same model), so that CHOMP and the RRTs see the same world. Paths are shortcut and smoothed within the remaining time budget and returned,
// resampled uniformly in arc length, in the common Result type.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "legible/world/collision_checker.hpp"
#include "legible/functional/goal_sampler.hpp"
#include "legible/core/result.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"

namespace legible {

/// Options of one functional planning call. Zero for a length or resolution means "derive it".
struct FunctionalOptions {
  /// OMPL geometric planner by name; see OmplPlanner::plannerNames().
  std::string planner = "rrt_connect";
  /// Wall-time budget (s) of the whole call: planning, simplification and verification.
  /// RRT* and the other asymptotically optimal planners use all of it (their objective,
  /// PathLengthOptimizationObjective, has no cost threshold).
  double time_limit = 1.0;
  /// Seed of OMPL's random numbers; the same seed and inputs give the same path.
  std::uint32_t seed = 0;
  /// Shortcut and B-spline-smooth the path (OMPL PathSimplifier) within the remaining budget.
  bool simplify = true;
  /// Number of waypoints of the returned trajectory (2 .. kMaxWaypoints), uniform in arc length.
  int n_waypoints = 100;
  /// Motion-validation step in joint space (rad, max-norm). 0: derived from
  /// workspace_resolution with OmplPlanner::jointResolution().
  double resolution = 0.0;
  /// Largest motion (m) of any point of the robot between two checked states (thesis: 2 cm).
  double workspace_resolution = 0.02;
  /// Resolution (rad, max-norm) of path simplification and of the final re-verification with
  /// CollisionChecker::checkPath; 0: half the motion-validation step. Edges of the raw
  /// planner path were validated at the coarser step only: if one of them fails this check
  /// the Result says Solved but not collision_free (and not success). Used with
  /// motion_check "sampled" only (swept checks leave no gap to re-check).
  double verify_resolution = 0.0;
  /// Planner step size (rad, OMPL's "range": the longest tree extension). 0 derives it from the
  /// state space's maximum extent E (for joints that all have limits, the diagonal of the
  /// joint-limit box): RRT-Connect takes 0.075 E (1.0 rad on the Panda, 0.99 rad on the WAM),
  /// the other planners OMPL's default 0.2 E. Long steps reach far in open space but, among
  /// obstacles, most long extensions end in collision. Against 0.2 E, 0.075 E found its first
  /// path 1.3 to 1.8 times sooner (median of paired ratios) with about 25% shorter raw paths
  /// on MotionBenchMaker Panda and the WAM grasp suites, solved more MBM problems (cage in 0.1 s:
  /// 27% -> 77%) and as many WAM ones within one run in 432 (benchmarks/results/rrt_range.md).
  double range = 0.0;
  /// Goal bias of RRT / RRT* (probability of sampling the goal), in [0, 1].
  double goal_bias = 0.05;
  /// Tolerance (OMPL state-space distance) within which a state counts as reaching a goal.
  double goal_tolerance = 1e-6;
  /// Print OMPL's log messages (otherwise OMPL is silenced).
  bool verbose = false;
  /// Checker of the planner's state and motion validity: "auto" (the SphereCollisionChecker
  /// when every collision shape of the robot is a sphere and the scene has no mesh, else FCL),
  /// "fcl", or "spheres" (covering spheres for robots of other shapes: conservative). See
  /// sphere_collision.hpp and the final verification in OmplPlanner's docs.
  std::string collision_checker = "auto";
  /// How motions (edges, shortcuts, the final verification) are checked: "swept" proves every
  /// configuration of a motion free with the sphere checker's continuous test
  /// (sphereMotionAdvance: spheres grown by a bound on their travel over boxes of up to
  /// sweep_step rad sized by the clearance), so the returned path is free between samples too; "sampled"
  /// checks states at `resolution` and verifies at verify_resolution; "auto" is "swept"
  /// whenever the planner checks with spheres (collision_checker) and "sampled" otherwise.
  /// "swept" with FCL checking is an InvalidArgument.
  std::string motion_check = "auto";
  /// Largest box (rad, max-norm) one evaluation of the swept test may prove free; 0:
  /// kDefaultSweepStep. The swept test is conservative advancement (sphereMotionAdvance):
  /// each box is sized by the clearance at its centre, so near obstacles boxes are smaller;
  /// every length is sound.
  double sweep_step = 0.0;
  /// Check the straight joint-space motion from the start to each goal (nearest first) with
  /// the planner's motion validator before growing any tree, and return the first free one
  /// (what MoveIt's and VAMP's RRT-Connect do first). Off for a planner meant to sample a
  /// distribution of paths (e.g. plan_functional(select_least_legible=)).
  bool direct_first = true;
};

/// Default FunctionalOptions::sweep_step (rad): on the MotionBenchMaker Panda problems longer
/// boxes gain little (the clearance limits them), and the linear bound of the margins is
/// tight for short ones (benchmarks/results/mbm_rrt.md).
constexpr double kDefaultSweepStep = 1.0 / 8.0;

/// Plans collision-free joint-space paths with OMPL for one robot in one scene.
///
/// The robot and scene are immutable and shared; every plan() call builds its own OMPL setup
/// and its own CollisionChecker, so one OmplPlanner may be used from several threads. The
/// planners used here call the validity checker from the planning thread only (one checker per
/// thread, as CollisionChecker requires).
///
/// State space: a RealVectorStateSpace bounded by the joint limits; if the robot has continuous
/// joints, a compound space with one SO(2) subspace per continuous joint (and a bounded real
/// line per other joint), in joint order. Returned trajectories unwrap continuous joints so that
/// consecutive waypoints differ by less than pi.
///
/// Motion validation (FunctionalOptions::motion_check): with the sphere checker, "swept" by
/// default: every configuration of a motion is proven free (sphereMotionAdvance), so edges,
/// shortcuts and the final verification leave no gap between samples. Otherwise ("sampled") a
/// segment is valid if every state on it at a max-norm joint step of `resolution` is
/// collision-free (states checked in bisection order, as OMPL's DiscreteMotionValidator, so
/// that collisions are found early); shortcuts and the final check use verify_resolution.
///
/// Determinism: ompl::RNG::setSeed(seed + 1) runs, under a process-wide lock, before the OMPL
/// objects are created; state samplers created later get local seeds derived from `seed`.
/// The path is then reproducible bit for bit for planners that stop at their first solution
/// (RRT-Connect, RRT) as long as simplification converges within the budget; planners cut by
/// the clock (RRT*, PRM*) or multi-threaded ones (PRM) depend on timing.
///
/// Final verification, once, continuous (swept) or at verify_resolution: with the sphere checker when the robot's
/// collision model is spheres (then it is the exact model), otherwise with FCL's checkPath
/// after a covering-sphere pre-pass (a path free under covering spheres is free under the
/// exact shapes, so FCL runs only when the pre-pass finds a contact; scenes with meshes go
/// straight to FCL). min_clearance uses the same exact checker's distance.
///
/// Result fields: status Solved / NoSolution / StartInCollision / GoalInCollision; trajectory
/// (n_waypoints, dof) when Solved, (0, dof) otherwise; collision_free re-verified at
/// verify_resolution as above; success = Solved and collision_free;
/// time_to_first_feasible_s when the planner first had an exact solution; time_s of the whole
/// call; path_length (rad) of the returned trajectory; min_clearance (m), the smallest signed
/// distance (CollisionChecker::distance) over its waypoints; collision_checks and us_per_check of
/// planning and simplification (not the final re-verification); iterations = number of path
/// vertices after simplification; scores["raw_path_length"], scores["simplified_path_length"]
/// (rad) of the planner's path before and after simplification; scores["sphere_checker"] is 1
/// when the sphere checker validated states and motions, 0 for FCL.
class OmplPlanner {
 public:
  /// Throws InvalidArgument if robot or scene is null.
  OmplPlanner(RobotModelPtr robot, ScenePtr scene);

  /// Plans from `start` to the goal configuration `goal`.
  /// Throws InvalidArgument for a wrong size, NaN/inf or a configuration outside the joint
  /// limits, an unknown planner, a non-positive time limit or resolution, n_waypoints < 2.
  /// A start or goal in collision gives status StartInCollision / GoalInCollision; no path
  /// within the budget gives NoSolution.
  Result plan(const Vector& start, const Vector& goal, const FunctionalOptions& options = {}) const;

  /// Plans from `start` to any of the goal configurations (rows of `goals`, a goal set).
  /// Goals in collision are dropped; if all collide the status is GoalInCollision.
  Result planToAny(const Vector& start, const RowMatrix& goals,
                   const FunctionalOptions& options = {}) const;

  /// Plans from `start` to a workspace goal region: sampleGoalConfigurations (IK from the
  /// start) gives a goal set, then planToAny. No IK solution in the region that is free of
  /// collision gives status GoalUnreachable.
  Result planToRegion(const Vector& start, const GoalRegion& region,
                      const FunctionalOptions& options = {},
                      const GoalSamplingOptions& sampling = {}) const;

  /// Joint-space step (rad, max-norm) that moves no point of the robot by more than
  /// `workspace_step` metres. Bound: a max-norm step d moves any point by at most
  /// d * sum_j r_j, where r_j is an upper bound on the distance from joint j to the farthest
  /// point of the geometry it carries (the sum of the link offsets down the chain plus the body
  /// sphere radii), and r_j = 1 for prismatic joints.
  double jointResolution(double workspace_step) const;

  /// The per-joint lever arms r_j of jointResolution().
  const Vector& leverArms() const { return lever_arms_; }

  /// Valid planner names: rrt_connect, rrt_star, rrt, prm, prm_star, lazy_prm_star.
  static std::vector<std::string> plannerNames();

  const RobotModel& robot() const { return *robot_; }
  const Scene& scene() const { return *scene_; }

 private:
  RobotModelPtr robot_;
  ScenePtr scene_;
  Vector lever_arms_;
};

/// One-call form: OmplPlanner(robot, scene).plan(start, goal, options).
Result planFunctional(RobotModelPtr robot, ScenePtr scene, const Vector& start, const Vector& goal,
                      const FunctionalOptions& options = {});

/// One-call form for a goal set (rows of `goals`).
Result planFunctional(RobotModelPtr robot, ScenePtr scene, const Vector& start,
                      const RowMatrix& goals, const FunctionalOptions& options = {});

/// Most waypoints resampleUniform and a functional plan return.
constexpr int kMaxWaypoints = 100000;

/// Resamples the polyline through the rows of `path` at `n` points uniform in arc length
/// (Euclidean joint-space length), both endpoints kept. Throws InvalidArgument for n < 2 or
/// n > kMaxWaypoints, an empty path, NaN/inf entries, or a length that overflows.
Trajectory resampleUniform(const Trajectory& path, int n);

}  // namespace legible
