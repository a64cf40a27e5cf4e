// Mixed solvers on shared objects from four threads. The robot model, the scene, its distance
// field and the observer are immutable and shared (DESIGN.md: model/data split); each solve
// keeps its scratch to itself. So CHOMP, legible planning, RRT-Connect and FCL checks running
// at once on the same WAM and clutter scene must return exactly the bits of the same calls made
// one after another. `make test-tsan` runs this suite under ThreadSanitizer, which also flags
// any unsynchronised access on the way, even one that happens not to change a result.
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "legible/chomp/chomp_solver.hpp"
#include "legible/chomp/trajectory_init.hpp"
#include "legible/functional/ompl_planner.hpp"
#include "legible/observer/observation_model.hpp"
#include "legible/observer/observer.hpp"
#include "legible/observer/observer_planning.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/world/world_scenes.hpp"
#include "test_util.hpp"

namespace legible {
namespace {

Vector config(std::initializer_list<double> v) {
  Vector q(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

/// Everything a run returns, flattened to doubles so that two runs compare bit for bit.
using Outcome = std::vector<double>;

void append(Outcome& out, const Result& r) {
  out.push_back(static_cast<double>(r.status));
  out.push_back(r.success);
  out.push_back(r.collision_free);
  out.push_back(r.iterations);
  out.push_back(static_cast<double>(r.collision_checks));
  out.push_back(r.min_clearance);
  out.push_back(r.path_length);
  out.insert(out.end(), r.trajectory.data(), r.trajectory.data() + r.trajectory.size());
  for (const auto& [name, history] : r.cost_history) out.insert(out.end(), history.begin(), history.end());
  for (const auto& [name, score] : r.scores) out.push_back(score);
}

/// Table clutter plus a box on the hand's straight path from `start` to `left` (below).
ScenePtr clutterWithBlocker() {
  auto scene = std::make_shared<Scene>(tableClutterScene(8, 11));
  Pose at = Pose::Identity();
  at.translation() << 0.78, 0.24, 0.05;
  scene->addBox(Eigen::Vector3d::Constant(0.1), at, "blocker");
  return scene;
}

/// Shared inputs: one WAM, one clutter scene (and its SDF), one end-effector observer.
struct Shared {
  RobotModelPtr wam = robots::wam7();
  ScenePtr scene = clutterWithBlocker();
  std::shared_ptr<const DistanceField> sdf;
  ObserverPtr observer;
  Vector start = config({0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0});
  Vector left = config({0.6, 1.0, 0.0, 1.2, 0.0, 0.5, 0.0});
  Vector right = config({-0.6, 1.0, 0.0, 1.2, 0.0, 0.5, 0.0});

  Shared() {
    ChompOptions o;
    sdf = makeSceneDistanceField(*scene, fieldPadding(o), o.sdf_resolution);
    KinematicsData data(*wam);
    RowMatrix goals(2, 3);
    forwardKinematics(*wam, data, left);
    goals.row(0) = data.link_poses[wam->tips()[0]].translation().transpose();
    forwardKinematics(*wam, data, right);
    goals.row(1) = data.link_poses[wam->tips()[0]].translation().transpose();
    observer = std::make_shared<Observer>(goals, std::make_shared<WorkspaceObservation>(wam));
  }
};

/// The four kinds of job; each is deterministic (generous time limits, fixed seeds).
std::vector<std::function<Outcome()>> jobs(const Shared& s) {
  std::vector<std::function<Outcome()>> out;
  out.push_back([&s] {  // CHOMP in clutter, the shared SDF
    ChompProblem p;
    p.robot = s.wam;
    p.scene = s.scene;
    p.sdf = s.sdf;
    p.initial = straightLine(s.start, s.left, 30);
    ChompOptions o;
    o.max_iterations = 40;
    o.time_limit_s = 600.0;
    Outcome r;
    append(r, solveChomp(p, o));
    return r;
  });
  out.push_back([&s] {  // legible motion toward the right goal, shared observer, trust region
    ObserverPlanOptions o;
    o.n_waypoints = 20;
    o.optimizer.max_iterations = 25;
    o.optimizer.time_limit_s = o.predictable.time_limit_s = 600.0;
    o.trust_region = 1e3;
    o.sdf = s.sdf;
    Outcome r;
    append(r, planLegible(s.wam, s.scene, s.start, s.right, s.observer, 1, o));
    return r;
  });
  out.push_back([&s] {  // RRT-Connect (seeded, unsimplified: the clock cannot cut it short)
    FunctionalOptions o;
    o.time_limit = 600.0;
    o.seed = 5;
    o.simplify = false;
    o.n_waypoints = 25;
    Outcome r;
    append(r, planFunctional(s.wam, s.scene, s.start, s.left, o));
    return r;
  });
  out.push_back([&s] {  // per-thread checker on the shared scene: points, distances, a path
    CollisionChecker checker(s.wam, s.scene);
    std::mt19937_64 rng(9);
    RowMatrix qs(12, s.wam->dof());
    for (int i = 0; i < qs.rows(); ++i) qs.row(i) = test::randomConfiguration(*s.wam, rng).transpose();
    Outcome r;
    for (bool c : checker.inCollisionBatch(qs)) r.push_back(c);
    for (int i = 0; i < 4; ++i) {
      const DistanceReport d = checker.distance(qs.row(i).transpose());
      r.push_back(d.distance);
      r.insert(r.end(), d.point_on_link.data(), d.point_on_link.data() + 3);
    }
    const PathCheckReport path = checker.checkPath(straightLine(s.start, s.right, 10), 0.01);
    r.push_back(path.collision_free);
    r.push_back(path.first_colliding_segment);
    r.push_back(path.first_colliding_fraction);
    r.push_back(static_cast<double>(path.checks));
    return r;
  });
  return out;
}

bool sameBits(const Outcome& a, const Outcome& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (a[i] != a[i] && b[i] != b[i]))) return false;
  return true;
}

TEST(ConcurrentSolvers, FourThreadsOfMixedSolversGiveTheSequentialBits) {
  const Shared shared;
  const auto work = jobs(shared);
  std::vector<Outcome> expected;
  for (const auto& job : work) expected.push_back(job());
  // The jobs are not trivial: CHOMP and RRT-Connect find collision-free paths around the
  // blocker, legibility takes steps off the predictable start.
  {
    CollisionChecker checker(shared.wam, shared.scene);
    ASSERT_FALSE(checker.checkPath(straightLine(shared.start, shared.left, 10), 0.01).collision_free);
  }
  ASSERT_EQ(expected[0][1], 1.0) << "CHOMP did not succeed";
  ASSERT_GT(expected[0][3], 0.0) << "CHOMP took no step";
  ASSERT_EQ(expected[2][1], 1.0) << "RRT-Connect did not succeed";
  ASSERT_GT(expected[1][3], 0.0) << "legible planning took no step";
  // Each thread runs every job, starting at a different one, so that all kinds overlap.
  const int n_threads = 4, rounds = 2;
  std::vector<std::vector<std::string>> mismatches(n_threads);
  std::vector<std::thread> threads;
  for (int t = 0; t < n_threads; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < rounds; ++round)
        for (std::size_t k = 0; k < work.size(); ++k) {
          const std::size_t j = (k + t) % work.size();
          if (!sameBits(work[j](), expected[j]))
            mismatches[t].push_back("job " + std::to_string(j) + " round " + std::to_string(round));
        }
    });
  for (auto& t : threads) t.join();
  for (int t = 0; t < n_threads; ++t)
    for (const auto& m : mismatches[t]) ADD_FAILURE() << "thread " << t << ": " << m << " differs";
}

}  // namespace
}  // namespace legible
