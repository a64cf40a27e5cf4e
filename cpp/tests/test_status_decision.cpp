// One status decision for CHOMP, observer planning and OMPL (status_decision.hpp): the rule over
// every combination of its facts, and the same facts from both planners give the same status.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "legible/chomp/plan.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "legible/core/status_decision.hpp"
#include "legible/functional/ompl_planner.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "legible/world/scene.hpp"

using namespace legible;

TEST(StatusDecision, EveryCombinationFollowsTheRule) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (PlannerKind kind : {PlannerKind::Optimisation, PlannerKind::Sampling})
    for (int flags = 0; flags < 32; ++flags)
      for (double violation : {0.0, 0.5 * kConstraintTolerance, 2.0 * kConstraintTolerance, 1.0, nan}) {
        RunOutcome o;
        o.kind = kind;
        o.stopped = flags & 1;
        o.out_of_time = flags & 2;
        o.stalled = flags & 4;
        o.finished = flags & 8;
        o.collision_free = flags & 16;
        o.constraint_violation = violation;
        o.reason = "why";
        o.returned = "what";
        const StatusDecision d = decideStatus(o);
        const bool met = violation <= kConstraintTolerance;
        // Success: collision-free and the constraints met; a violation is never success.
        EXPECT_EQ(d.success, o.collision_free && met);
        if (!met) {
          EXPECT_EQ(d.status, PlanStatus::ConstraintsInfeasible);
          EXPECT_EQ(d.message.rfind("constraints not met: violation ", 0), 0u) << d.message;
          EXPECT_NE(d.message.find("(why; what)"), std::string::npos) << d.message;
          continue;
        }
        EXPECT_EQ(d.message, "why; what");
        // The observer's stop before the time limit before stalling before the planner's end.
        const bool sampling = kind == PlannerKind::Sampling;
        const PlanStatus expected = o.stopped       ? PlanStatus::Stopped
                                    : o.out_of_time ? PlanStatus::TimeLimit
                                    : o.stalled     ? PlanStatus::Stalled
                                    : o.finished    ? (sampling ? PlanStatus::Solved : PlanStatus::Converged)
                                                    : (sampling ? PlanStatus::NoSolution : PlanStatus::IterationLimit);
        EXPECT_EQ(d.status, expected);
        // Stop, time limit and stall mean the same whichever planner reports them.
        RunOutcome other = o;
        other.kind = sampling ? PlannerKind::Optimisation : PlannerKind::Sampling;
        if (o.stopped || o.out_of_time || o.stalled) {
          EXPECT_EQ(decideStatus(other).status, d.status);
        }
      }
  RunOutcome bare;
  bare.reason = "only a reason";
  EXPECT_EQ(decideStatus(bare).message, "only a reason");
}

namespace {

/// The facts of a finished run as its Result reports them.
RunOutcome factsOf(const Result& r, PlannerKind kind) {
  RunOutcome o;
  o.kind = kind;
  o.out_of_time = r.status == PlanStatus::TimeLimit;
  o.finished = r.status == PlanStatus::Converged || r.status == PlanStatus::Solved;
  o.collision_free = r.collision_free;
  o.constraint_violation = r.constraint_violation;
  return o;
}

}  // namespace

TEST(StatusDecision, ChompAndOmplReachTheSameDecisionOnTheSameProblem) {
  const RobotModelPtr arm = robots::planarArm({0.5, 0.4, 0.3});
  const ScenePtr scene = std::make_shared<const Scene>();
  const Vector start = (Vector(3) << 0.2, 0.3, -0.2).finished();
  const Vector goal = (Vector(3) << 1.2, -0.4, 0.5).finished();

  TrajectoryProblem problem;
  problem.robot = arm;
  problem.scene = scene;
  problem.start = start;
  problem.goal = goal;
  // A bent initial trajectory, so that CHOMP has to iterate to the straight line.
  problem.initial = straightLine(start, goal, 20);
  for (int i = 1; i < 19; ++i) problem.initial.row(i).array() += 0.3 * std::sin(3.14159 * i / 19.0);
  ChompOptions chomp_options;
  chomp_options.time_limit_s = 1e6;
  const Result chomp = plan(problem, chomp_options);

  FunctionalOptions ompl_options;
  ompl_options.n_waypoints = 20;
  ompl_options.time_limit = 5.0;
  const Result ompl = planFunctional(arm, scene, start, goal, ompl_options);

  // Both verified collision-free, constraint-free, at their own end: success from both.
  ASSERT_EQ(chomp.status, PlanStatus::Converged) << chomp.message;
  ASSERT_EQ(ompl.status, PlanStatus::Solved) << ompl.message;
  for (const auto& [r, kind] : {std::pair{&chomp, PlannerKind::Optimisation}, std::pair{&ompl, PlannerKind::Sampling}}) {
    EXPECT_TRUE(r->success && r->collision_free);
    const StatusDecision d = decideStatus(factsOf(*r, kind));
    EXPECT_EQ(d.status, r->status);
    EXPECT_EQ(d.success, r->success);
  }

  // A budget that runs out: CHOMP reports the time limit, as the rule says for either planner.
  ChompOptions tight = chomp_options;
  tight.time_limit_s = 1e-9;
  const Result late = plan(problem, tight);
  EXPECT_EQ(late.status, PlanStatus::TimeLimit) << late.message;
  for (PlannerKind kind : {PlannerKind::Optimisation, PlannerKind::Sampling}) {
    RunOutcome o = factsOf(late, kind);
    EXPECT_EQ(decideStatus(o).status, PlanStatus::TimeLimit);
    EXPECT_EQ(decideStatus(o).success, late.success);
  }
}
