// The sphere checker against FCL (the reference): on a spherized WAM (its body spheres as the
// URDF's collision spheres) both must agree on every random configuration except within a
// stated margin of contact; on the primitive WAM the covering spheres must be conservative.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include "legible/robot/builtin_robots.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/functional/ompl_planner.hpp"
#include "spherized_wam.hpp"
#include "legible/world/sphere_collision.hpp"
#include "test_util.hpp"

namespace legible {
namespace {

/// Disagreements with FCL are allowed only where the exact sphere distance is within this
/// margin of contact (FCL's sphere-box and sphere-cylinder tests run through libccd's GJK with
/// a tolerance; measured disagreements sit well inside 1e-6 m).
constexpr double kMargin = 1e-6;

using test::spherizedWam;

/// A swept verdict against samples at a fine step: free only if every sample is free; otherwise
/// its proven-free part [0, f) ends inside the motion and no later than the first colliding sample.
void expectSoundAgainstFineSamples(const PathCheckReport& swept, const PathCheckReport& fine, double step) {
  if (swept.collision_free) {
    EXPECT_TRUE(fine.collision_free) << "step " << step;
    return;
  }
  EXPECT_GE(swept.first_colliding_fraction, 0.0);
  EXPECT_LT(swept.first_colliding_fraction, 1.0);
  if (!fine.collision_free) {
    EXPECT_LE(swept.first_colliding_fraction, fine.first_colliding_fraction + 1e-12) << "step " << step;
  }
}

/// A hand-built scene with every primitive kind, rotated, around the arm's reach.
ScenePtr mixedScene() {
  auto scene = std::make_shared<Scene>();
  const Eigen::Vector4d tilted(0.2, -0.1, 0.3, 0.93);
  scene->addBox({0.8, 1.2, 0.05}, poseFromPositionQuaternion({0.7, 0.0, -0.3}, {0, 0, 0, 1}), "table");
  scene->addBox({0.1, 0.3, 0.4}, poseFromPositionQuaternion({0.5, 0.4, 0.1}, tilted.normalized()), "crate");
  scene->addSphere(0.12, poseFromPositionQuaternion({0.3, -0.5, 0.4}, {0, 0, 0, 1}), "ball");
  scene->addCylinder(0.05, 0.4, poseFromPositionQuaternion({0.6, -0.2, 0.0}, {0, 0, 0, 1}), "bottle");
  scene->addCylinder(0.08, 0.6, poseFromPositionQuaternion({-0.4, 0.3, 0.3}, Eigen::Vector4d(0.6, 0.1, 0, 0.8).normalized()), "pipe");
  scene->addCapsule(0.06, 0.5, poseFromPositionQuaternion({0.0, 0.6, 0.5}, Eigen::Vector4d(0.7, 0, 0, 0.7).normalized()), "rail");
  return scene;
}

TEST(SphereCollision, LinkPosesEqualForwardKinematics) {
  const RobotModelPtr wam = spherizedWam();
  SphereCollisionModel model(wam, *mixedScene());
  SphereCollisionData data(model);
  KinematicsData kin(*wam);
  std::mt19937_64 rng(3);
  for (int t = 0; t < 20; ++t) {
    const Vector q = test::randomConfiguration(*wam, rng);
    sphereDistance(model, data, q);  // places every link
    forwardKinematics(*wam, kin, q);
    for (int i = 0; i < data.placed_links; ++i) {
      EXPECT_TRUE(data.rotations[i].isApprox(kin.link_poses[i].linear(), 1e-14)) << "link " << i;
      EXPECT_LT((data.translations[i] - kin.link_poses[i].translation()).norm(), 1e-14) << "link " << i;
    }
  }
}

TEST(SphereCollision, SpherizedWamAgreesWithFcl) {
  const RobotModelPtr wam = spherizedWam();
  const ScenePtr scene = mixedScene();
  SphereCollisionChecker spheres(wam, scene);
  CollisionChecker fcl(wam, scene);
  ASSERT_EQ(spheres.kind(), SphereModelKind::Exact);
  ASSERT_EQ(spheres.model().numSpheres(), static_cast<int>(wam->bodySpheres().size()));
  std::mt19937_64 rng(11);
  int colliding = 0, near_contact = 0;
  for (int t = 0; t < 3000; ++t) {
    const Vector q = test::randomConfiguration(*wam, rng);
    const bool a = spheres.inCollision(q), b = fcl.inCollision(q);
    const double d = spheres.distance(q).distance;
    colliding += a;
    EXPECT_EQ(a, d < 0.0) << "the collision test and the distance disagree at distance " << d;
    if (a != b) {
      ++near_contact;
      EXPECT_LT(std::abs(d), kMargin) << "sphere checker " << a << ", FCL " << b << ", distance " << d;
    }
  }
  // Both outcomes occur often enough for the comparison to mean something.
  EXPECT_GT(colliding, 300);
  EXPECT_LT(colliding, 2700);
  EXPECT_LE(near_contact, 3);
}

TEST(SphereCollision, DistanceMatchesFclOnSeparatedPairs) {
  const RobotModelPtr wam = spherizedWam();
  const ScenePtr scene = mixedScene();
  SphereCollisionChecker spheres(wam, scene);
  CollisionChecker fcl(wam, scene);
  std::mt19937_64 rng(5);
  int compared = 0;
  for (int t = 0; t < 300; ++t) {
    const Vector q = test::randomConfiguration(*wam, rng);
    const DistanceReport a = spheres.distance(q), b = fcl.distance(q);
    if (a.distance <= 0.0 || b.distance <= 0.0) continue;
    ++compared;
    // libccd's GJK distance is accurate to about a millimetre on curved primitives.
    EXPECT_NEAR(a.distance, b.distance, 2e-3);
    EXPECT_NEAR((a.point_on_link - a.point_on_other).norm(), a.distance, 1e-9);
  }
  EXPECT_GT(compared, 50);
}

TEST(SphereCollision, CoveringSpheresAreConservativeOnTheWam) {
  const RobotModelPtr wam = robots::wam7();
  const ScenePtr scene = mixedScene();
  SphereCollisionChecker spheres(wam, scene);
  CollisionChecker fcl(wam, scene);
  ASSERT_EQ(spheres.kind(), SphereModelKind::Covering);
  std::mt19937_64 rng(17);
  int free_both = 0;
  for (int t = 0; t < 2000; ++t) {
    const Vector q = test::randomConfiguration(*wam, rng);
    if (!spheres.inCollision(q)) {
      EXPECT_FALSE(fcl.inCollision(q)) << "covering spheres free but FCL collides";
      ++free_both;
    }
  }
  EXPECT_GT(free_both, 200);
}

TEST(SphereCollision, PathChecksAgreeWithFcl) {
  const RobotModelPtr wam = spherizedWam();
  const ScenePtr scene = mixedScene();
  SphereCollisionChecker spheres(wam, scene);
  CollisionChecker fcl(wam, scene);
  std::mt19937_64 rng(23);
  for (int t = 0; t < 40; ++t) {
    RowMatrix path(3, wam->dof());
    for (int i = 0; i < 3; ++i) path.row(i) = test::randomConfiguration(*wam, rng).transpose();
    const PathCheckReport a = spheres.checkPath(path, 0.02), b = fcl.checkPath(path, 0.02);
    EXPECT_EQ(a.collision_free, b.collision_free);
    EXPECT_EQ(a.first_colliding_segment, b.first_colliding_segment);
    EXPECT_EQ(a.checks, b.checks);
  }
}

TEST(SphereCollision, SelfPairsHonourDisabledPairsAndTheSwitch) {
  const RobotModelPtr wam = spherizedWam();
  auto empty = std::make_shared<Scene>();
  SphereCollisionChecker with(wam, empty);
  SphereCheckerOptions off;
  off.self_collision = false;
  SphereCollisionChecker without(wam, empty, off);
  CollisionChecker fcl(wam, empty);
  EXPECT_EQ(without.model().numSelfLinkPairs(), 0);
  // Link pairs with spheres, minus adjacent and user-disabled ones (wam_link1 - wam_link3).
  int expected = 0;
  std::vector<int> with_spheres;
  for (const auto& s : wam->bodySpheres())
    if (std::find(with_spheres.begin(), with_spheres.end(), s.link) == with_spheres.end()) with_spheres.push_back(s.link);
  for (std::size_t i = 0; i < with_spheres.size(); ++i)
    for (std::size_t j = i + 1; j < with_spheres.size(); ++j)
      expected += !wam->selfCollisionDisabled(with_spheres[i], with_spheres[j]);
  EXPECT_EQ(with.model().numSelfLinkPairs(), expected);
  std::mt19937_64 rng(29);
  int self_hits = 0;
  for (int t = 0; t < 2000; ++t) {
    const Vector q = test::randomConfiguration(*wam, rng);
    const bool a = with.inCollision(q);
    self_hits += a;
    EXPECT_FALSE(without.inCollision(q));
    if (a != fcl.inCollision(q)) {
      EXPECT_LT(std::abs(with.distance(q).distance), kMargin);
    }
  }
  EXPECT_GT(self_hits, 20);
}

TEST(SphereCollision, SeesSceneEditsAndCopiesWorkInThreads) {
  const RobotModelPtr wam = spherizedWam();
  auto scene = std::make_shared<Scene>();
  SphereCollisionChecker checker(wam, scene);
  const Vector q = Vector::Zero(wam->dof());
  EXPECT_FALSE(checker.inCollision(q));
  scene->addSphere(0.1, poseFromPositionQuaternion({0, 0, 0.3}, {0, 0, 0, 1}), "blocker");
  EXPECT_TRUE(checker.inCollision(q));
  EXPECT_EQ(checker.distance(q).other, "blocker");
  scene->remove("blocker");
  EXPECT_FALSE(checker.inCollision(q));

  const ScenePtr mixed = mixedScene();
  SphereCollisionChecker reference(wam, mixed);
  std::mt19937_64 rng(31);
  RowMatrix qs(400, wam->dof());
  for (int i = 0; i < qs.rows(); ++i) qs.row(i) = test::randomConfiguration(*wam, rng).transpose();
  const std::vector<bool> expected = reference.inCollisionBatch(qs);
  std::vector<std::vector<bool>> got(2);
  std::vector<std::thread> threads;
  for (int k = 0; k < 2; ++k)
    threads.emplace_back([&, k] {
      SphereCollisionChecker copy(reference);
      got[k] = copy.inCollisionBatch(qs);
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(got[0], expected);
  EXPECT_EQ(got[1], expected);
}

TEST(SphereCollision, PlannerValidatesThroughSpheresAndItsPathsAreFreeUnderFcl) {
  const RobotModelPtr wam = spherizedWam();
  const ScenePtr scene = mixedScene();
  CollisionChecker fcl(wam, scene);
  std::mt19937_64 rng(41);
  std::vector<Vector> free;
  while (free.size() < 6) {
    const Vector q = test::randomConfiguration(*wam, rng);
    if (!fcl.inCollision(q)) free.push_back(q);
  }
  OmplPlanner planner(wam, scene);
  for (const std::string choice : {"auto", "fcl"}) {
    int solved = 0;
    for (std::size_t k = 0; k + 1 < free.size(); k += 2) {
      FunctionalOptions options;
      options.collision_checker = choice;
      options.time_limit = 1.0;
      options.simplify = false;
      options.seed = static_cast<std::uint32_t>(k);
      const Result r = planner.plan(free[k], free[k + 1], options);
      EXPECT_EQ(r.scores.at("sphere_checker"), choice == "auto" ? 1.0 : 0.0);
      if (!r.success) continue;
      ++solved;
      // An independent check at a finer step than the planner's verification.
      EXPECT_TRUE(fcl.checkPath(r.trajectory, 0.001).collision_free) << choice << " problem " << k;
    }
    EXPECT_GE(solved, 2) << choice;
  }
  FunctionalOptions bad;
  bad.collision_checker = "vamp";
  EXPECT_THROW(planner.plan(free[0], free[1], bad), InvalidArgument);
}

// sphereSweepMargins(c, h) bounds the travel of every sphere centre from its place at c over the
// box |q - c| <= h: at the box's corners, on random points inside and along straight lines
// through c; and the bound is not vacuous (at most a few times the largest travel seen).
TEST(SphereSweep, MarginsBoundTheTravelOfEveryCentre) {
  const RobotModelPtr wam = spherizedWam();
  SphereCollisionModel model(wam, Scene());
  SphereCollisionData data(model), probe(model);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 40; ++t) {
    const Vector c = test::randomConfiguration(*wam, rng);
    Vector h(wam->dof());
    const double width = t < 20 ? 0.03 : 0.4;
    for (int j = 0; j < wam->dof(); ++j) h[j] = width * u(rng);
    const Eigen::ArrayXd margin = sphereSweepMargins(model, data, c, h);
    const Eigen::MatrixXd c0 = data.centers;
    double seen = 0.0;
    for (int k = 0; k < 200; ++k) {
      Vector q = c;
      for (int j = 0; j < wam->dof(); ++j)
        q[j] += h[j] * (k < 64 ? ((k >> (j % 6)) & 1 ? 1.0 : -1.0) : 2.0 * u(rng) - 1.0);
      sphereDistance(model, probe, q);  // places every link
      for (int i = 0; i < model.numSpheres(); ++i) {
        const double travel = (probe.centers.row(i) - c0.row(i)).norm();
        EXPECT_LE(travel, margin[i] + 1e-12) << "sphere " << i;
        seen = std::max(seen, travel);
      }
    }
    EXPECT_LE(margin.maxCoeff(), 4.0 * seen + 1e-9);
  }
}

/// Random motions of the spherized WAM in the mixed scene, from a free start, up to `reach` rad per joint.
std::vector<std::pair<Vector, Vector>> randomMotions(const RobotModel& robot, SphereCollisionChecker& checker,
                                                     int count, double reach, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-reach, reach);
  std::vector<std::pair<Vector, Vector>> out;
  while (static_cast<int>(out.size()) < count) {
    const Vector q0 = test::randomConfiguration(robot, rng);
    if (checker.inCollision(q0)) continue;
    Vector q1 = q0;
    for (int j = 0; j < robot.dof(); ++j)
      q1[j] = std::clamp(q0[j] + u(rng), robot.joints()[j].lower, robot.joints()[j].upper);
    out.emplace_back(q0, q1);
  }
  return out;
}

// Soundness: a motion proven free has no colliding configuration at a fine step (1 mrad),
// and in order the part [0, f] proven free ends before the first colliding sample. Not
// too conservative: most motions free at the fine step are proven free.
TEST(SphereSweep, ProvenFreeMotionsAreFreeAtEveryFineSample) {
  const RobotModelPtr wam = spherizedWam();
  const ScenePtr scene = mixedScene();
  SphereCollisionChecker spheres(wam, scene);
  int fine_free = 0, proven = 0, colliding = 0;
  for (const auto& [q0, q1] : randomMotions(*wam, spheres, 300, 0.8, 7)) {
    const PathCheckReport fine = spheres.checkSegment(q0, q1, 1e-3);
    for (double step : {1.0 / 32.0, 1.0 / 8.0, 0.5}) {
      const PathCheckReport swept = spheres.checkMotion(q0, q1, step);
      expectSoundAgainstFineSamples(swept, fine, step);
      if (step == 1.0 / 32.0) {
        fine_free += fine.collision_free;
        proven += swept.collision_free;
        colliding += !fine.collision_free;
      }
    }
  }
  EXPECT_GT(colliding, 20);  // the scene makes many motions collide
  EXPECT_GT(fine_free, 50);
  EXPECT_GE(proven, 0.9 * fine_free);
}

// A grazing motion: the last part that cannot be proven free within the tolerance counts as
// colliding, never as free; an unprovable piece costs a bounded number of checks.
TEST(SphereSweep, NearContactIsRejectedWithBoundedWork) {
  const RobotModelPtr wam = spherizedWam();
  auto scene = std::make_shared<Scene>();
  SphereCollisionChecker empty(wam, scene);
  const Vector q0 = Vector::Zero(wam->dof());
  Vector q1 = q0;
  q1[0] = 1.0;
  EXPECT_TRUE(empty.checkMotion(q0, q1, 1.0 / 16.0).collision_free);
  // A ball touching the hand's path: the exact distance at q0 decides where to put it.
  SphereCollisionModel model(wam, *scene);
  SphereCollisionData data(model);
  sphereDistance(model, data, q0);
  int far = 0;
  for (int i = 1; i < model.numSpheres(); ++i)
    if (data.centers.row(i).norm() > data.centers.row(far).norm()) far = i;
  const Eigen::Vector3d c = data.centers.row(far).transpose();
  const double gap = 1e-5;  // below the tolerance: unprovable
  const Eigen::Vector3d out = Eigen::Vector3d(c.x(), c.y(), 0).normalized();
  scene->addSphere(0.05, poseFromPositionQuaternion(c + (model.sphereRadius(far) + 0.05 + gap) * out, {0, 0, 0, 1}), "ball");
  SphereCollisionChecker near(wam, scene);
  EXPECT_FALSE(near.inCollision(q0));
  Vector back = q0;
  back[0] = -1.0;
  const PathCheckReport r = near.checkMotion(q0, back, 1.0 / 16.0);
  EXPECT_FALSE(r.collision_free);
  EXPECT_LT(r.checks, 2000);
  // Moving away from it with room to spare is proven free once the first piece clears.
  EXPECT_TRUE(near.checkMotion(back, Vector(0.5 * back), 1.0 / 16.0).collision_free);
}

// The planner with swept motion checks (the default for robots of spheres): paths, also
// shortcut ones, are free at a fine step under FCL; "sampled" verifies shortcuts at the fine
// verification step, so its simplified paths are free at verify_resolution.
TEST(SphereSweep, PlannerPathsAreFreeBetweenSamples) {
  const RobotModelPtr wam = spherizedWam();
  const ScenePtr scene = mixedScene();
  CollisionChecker fcl(wam, scene);
  SphereCollisionChecker spheres(wam, scene);
  const auto motions = randomMotions(*wam, spheres, 40, 3.0, 43);
  OmplPlanner planner(wam, scene);
  for (const std::string mode : {"auto", "sampled"}) {
    int solved = 0;
    for (std::size_t k = 0; k < motions.size() && solved < 3; ++k) {
      const auto& [q0, q1] = motions[k];
      if (spheres.inCollision(q1) || spheres.checkMotion(q0, q1, 1.0 / 16.0).collision_free) continue;
      FunctionalOptions options;
      options.motion_check = mode;
      options.time_limit = 1.0;
      options.simplify = true;
      options.seed = static_cast<std::uint32_t>(k);
      const Result r = planner.plan(q0, q1, options);
      EXPECT_EQ(r.scores.at("swept_motion_check"), mode == "auto" ? 1.0 : 0.0);
      if (!r.success) continue;
      ++solved;
      EXPECT_TRUE(fcl.checkPath(r.trajectory, 0.001).collision_free) << mode << " problem " << k;
      if (mode == "auto") {
        EXPECT_TRUE(spheres.checkPathSwept(r.trajectory, 0.5).collision_free);
      }
    }
    EXPECT_GE(solved, 2) << mode;
  }
  FunctionalOptions bad;
  bad.motion_check = "continuous";
  EXPECT_THROW(planner.plan(motions[0].first, motions[0].first, bad), InvalidArgument);
  bad.motion_check = "swept";
  bad.collision_checker = "fcl";
  EXPECT_THROW(planner.plan(motions[0].first, motions[0].first, bad), InvalidArgument);
  EXPECT_THROW(spheres.checkMotion(motions[0].first, motions[0].second, 0.0), InvalidArgument);
  EXPECT_THROW(spheres.checkMotion(motions[0].first, motions[0].second, 0.1, -1.0), InvalidArgument);
  EXPECT_THROW(spheres.checkMotion(motions[0].first, Vector::Zero(3), 0.1), InvalidArgument);
}

// CollisionChecker's covering-sphere pre-pass of path checks (the primitive WAM: boxes and
// cylinders) changes no report: the same first collision, fraction and number of checks as
// FCL alone, on random paths through the mixed scene.
TEST(SphereCollision, PathPrepassGivesFclsReports) {
  const RobotModelPtr wam = robots::wam7();
  const ScenePtr scene = mixedScene();
  CollisionCheckerOptions plain;
  plain.sphere_prepass = false;
  CollisionChecker with(wam, scene), without(wam, scene, plain);
  std::mt19937_64 rng(29);
  int free = 0, colliding = 0;
  for (int t = 0; t < 60; ++t) {
    RowMatrix path(3, wam->dof());
    path.row(0) = test::randomConfiguration(*wam, rng).transpose();
    for (int i = 1; i < 3; ++i)
      path.row(i) = path.row(i - 1) + 0.3 * (test::randomConfiguration(*wam, rng).transpose() - path.row(i - 1));
    const PathCheckReport a = with.checkPath(path, 0.01), b = without.checkPath(path, 0.01);
    EXPECT_EQ(a.collision_free, b.collision_free);
    EXPECT_EQ(a.first_colliding_segment, b.first_colliding_segment);
    EXPECT_EQ(a.first_colliding_fraction, b.first_colliding_fraction);
    EXPECT_EQ(a.checks, b.checks);
    const PathCheckReport c = with.checkSegment(path.row(0).transpose(), path.row(2).transpose(), 0.01);
    const PathCheckReport d = without.checkSegment(path.row(0).transpose(), path.row(2).transpose(), 0.01);
    EXPECT_EQ(c.collision_free, d.collision_free);
    EXPECT_EQ(c.first_colliding_fraction, d.first_colliding_fraction);
    (a.collision_free ? free : colliding)++;
  }
  EXPECT_GT(free, 5);
  EXPECT_GT(colliding, 5);
}

TEST(SphereCollision, RejectsBadInput) {
  const RobotModelPtr wam = spherizedWam();
  auto scene = std::make_shared<Scene>();
  auto mesh = std::make_shared<Mesh>();
  mesh->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh->triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  SphereCollisionChecker checker(wam, scene);
  EXPECT_THROW(checker.inCollision(Vector::Zero(3)), InvalidArgument);
  Vector nan = Vector::Zero(wam->dof());
  nan[2] = std::nan("");
  EXPECT_THROW(checker.inCollision(nan), InvalidArgument);
  EXPECT_THROW(checker.checkSegment(Vector::Zero(7), Vector::Ones(7), 0.0), InvalidArgument);
  EXPECT_THROW(SphereCollisionChecker(nullptr, scene), InvalidArgument);
  scene->addMesh(mesh, Pose::Identity(), "tetra");
  EXPECT_THROW(SphereCollisionChecker(wam, scene), InvalidArgument);
  EXPECT_THROW(checker.inCollision(Vector::Zero(7)), InvalidArgument);  // re-read: now has a mesh
  EXPECT_FALSE(useSphereChecker(CheckerChoice::Auto, *wam, *scene));
  EXPECT_THROW(useSphereChecker(CheckerChoice::Spheres, *wam, *scene), InvalidArgument);
  EXPECT_TRUE(useSphereChecker(CheckerChoice::Auto, *wam, *mixedScene()));
  EXPECT_FALSE(useSphereChecker(CheckerChoice::Auto, *robots::wam7(), *mixedScene()));
  EXPECT_THROW(parseCheckerChoice("vamp"), InvalidArgument);
  SphereCheckerOptions bad;
  bad.spacing = -1.0;
  EXPECT_THROW(SphereCollisionChecker(robots::wam7(), mixedScene(), bad), InvalidArgument);
}

// Conservative advancement (sphereMotionAdvance, Schwarzer, Saha & Latombe 2005): sound as
// the fixed pieces (no motion proven free has a colliding sample at 1 mrad; in order, the
// part proven free ends before the first colliding sample), and as decisive: where the fine
// samples collide both refuse the motion, and it proves (almost) every motion the pieces prove.
TEST(SphereAdvance, ProvenFreeMotionsAreFreeAtEveryFineSampleAndAgreeWithPieces) {
  const RobotModelPtr wam = spherizedWam();
  const ScenePtr scene = mixedScene();
  SphereCollisionChecker spheres(wam, scene);
  SphereCollisionModel model(wam, *scene);
  SphereCollisionData data(model);
  int fine_free = 0, proven = 0, pieces_proven = 0, both = 0, colliding = 0;
  for (const auto& [q0, q1] : randomMotions(*wam, spheres, 300, 0.8, 11)) {
    const PathCheckReport fine = spheres.checkSegment(q0, q1, 1e-3);
    const PathCheckReport pieces = spheres.checkMotion(q0, q1, 1.0 / 64.0);
    for (double step : {1.0 / 32.0, 1.0 / 8.0, 0.5, 4.0}) {
      const PathCheckReport swept = spheres.checkMotion(q0, q1, step, SphereCollisionChecker::kSweepTolerance,
                                                        SweepMethod::Advance);
      std::int64_t checks = 0;
      const double any_order = sphereMotionAdvance(model, data, q0, q1, step,
                                                   SphereCollisionChecker::kSweepTolerance, false, checks);
      EXPECT_EQ(any_order == 1.0, swept.collision_free) << "step " << step;
      EXPECT_TRUE(any_order == 0.0 || any_order == 1.0);
      expectSoundAgainstFineSamples(swept, fine, step);
      if (step == 1.0 / 8.0) {
        fine_free += fine.collision_free;
        proven += swept.collision_free;
        pieces_proven += pieces.collision_free;
        both += swept.collision_free && pieces.collision_free;
        colliding += !fine.collision_free;
      }
    }
  }
  EXPECT_GT(colliding, 20);
  EXPECT_GT(fine_free, 50);
  EXPECT_GE(proven, 0.9 * fine_free);
  EXPECT_GE(both, 0.97 * pieces_proven);
}

// Near-contact motions: from a free start towards a colliding configuration, stopped just
// before the contact (found by bisection to 1e-9 of the motion) and just after it. Past the
// contact the motion is never proven free; just before it, it is proven free or refused,
// never with a colliding fine sample.
TEST(SphereAdvance, NearContactMotionsAreNeverWronglyFree) {
  const RobotModelPtr wam = spherizedWam();
  const ScenePtr scene = mixedScene();
  SphereCollisionChecker spheres(wam, scene);
  int tested = 0;
  for (const auto& [q0, q1] : randomMotions(*wam, spheres, 400, 1.5, 23)) {
    if (!spheres.inCollision(q1) || tested >= 40) continue;
    double lo = 0.0, hi = 1.0;  // q(lo) free, q(hi) colliding
    for (int k = 0; k < 30; ++k) {
      const double mid = 0.5 * (lo + hi);
      (spheres.inCollision(Vector(q0 + mid * (q1 - q0))) ? hi : lo) = mid;
    }
    const Vector before = q0 + lo * (q1 - q0), after = q0 + hi * (q1 - q0);
    const PathCheckReport up_to = spheres.checkMotion(q0, before, 1.0 / 8.0, SphereCollisionChecker::kSweepTolerance,
                                                      SweepMethod::Advance);
    if (up_to.collision_free) {
      EXPECT_TRUE(spheres.checkSegment(q0, before, 1e-3).collision_free);
    }
    EXPECT_LT(up_to.checks, 20000);
    const PathCheckReport past = spheres.checkMotion(q0, after, 1.0 / 8.0, SphereCollisionChecker::kSweepTolerance,
                                                     SweepMethod::Advance);
    EXPECT_FALSE(past.collision_free);
    ++tested;
  }
  EXPECT_EQ(tested, 40);
}

// Off the happy path: a zero-length motion is the exact check of its one configuration; a
// motion too long for the check budget, or with NaN or inf, is not provable (0, never 1);
// the checker rejects them by name before that.
TEST(SphereAdvance, DegenerateMotions) {
  const RobotModelPtr wam = spherizedWam();
  const ScenePtr scene = mixedScene();
  SphereCollisionModel model(wam, *scene);
  SphereCollisionData data(model);
  SphereCollisionChecker spheres(wam, scene);
  std::mt19937_64 rng(5);
  int free_seen = 0, colliding_seen = 0;
  for (int k = 0; k < 200; ++k) {
    const Vector q = test::randomConfiguration(*wam, rng);
    std::int64_t checks = 0;
    const double f = sphereMotionAdvance(model, data, q, q, 1.0 / 8.0, 1e-4, true, checks);
    EXPECT_EQ(checks, 1);
    EXPECT_EQ(f, spheres.inCollision(q) ? 0.0 : 1.0);
    (f == 1.0 ? free_seen : colliding_seen)++;
  }
  EXPECT_GT(free_seen, 10);
  EXPECT_GT(colliding_seen, 10);
  const Vector q0 = Vector::Zero(wam->dof());
  Vector huge = q0;
  huge[0] = 1e9;
  Vector nan = q0;
  nan[1] = std::numeric_limits<double>::quiet_NaN();
  Vector inf = q0;
  inf[2] = std::numeric_limits<double>::infinity();
  for (const Vector& q1 : {huge, nan, inf}) {
    for (bool in_order : {false, true}) {
      std::int64_t checks = 0;
      EXPECT_EQ(sphereMotionAdvance(model, data, q0, q1, 1.0 / 8.0, 1e-4, in_order, checks), 0.0);
      EXPECT_EQ(sphereMotionAdvance(model, data, q1, q0, 1.0 / 8.0, 1e-4, in_order, checks), 0.0);
      EXPECT_EQ(sphereMotionCheck(model, data, q0, q1, 1.0 / 64.0, 1e-4, in_order, checks), 0.0);
      EXPECT_EQ(sphereMotionCheck(model, data, q1, q0, 1.0 / 64.0, 1e-4, in_order, checks), 0.0);
      EXPECT_EQ(checks, 0);
    }
  }
  EXPECT_THROW(spheres.checkMotion(q0, nan, 0.1, 1e-4, SweepMethod::Advance), InvalidArgument);
  EXPECT_THROW(spheres.checkMotion(q0, q0, 0.0, 1e-4, SweepMethod::Advance), InvalidArgument);
  EXPECT_THROW(parseSweepMethod("bisect"), InvalidArgument);
  // A sphere that does not move (the base's; or any link above the moving joints) touching an
  // obstacle exactly limits nothing: placed at a few ulps around exact contact, every motion
  // of the arm ends after few evaluations (it is free, or the contact is an overlap).
  {
    SphereCollisionModel bare(wam, Scene());
    SphereCollisionData scratch(bare);
    const Eigen::ArrayXd still =
        sphereSweepMargins(bare, scratch, q0, Vector::Constant(wam->dof(), 0.1));
    int base = -1;
    for (int i = 0; i < bare.numSpheres() && base < 0; ++i)
      if (still[i] == 0.0) base = i;
    ASSERT_GE(base, 0) << "the WAM has a sphere that no joint moves";
    const Eigen::Vector3d c = scratch.centers.row(base).transpose();
    const double R = 0.0625, gap = bare.sphereRadius(base) + R;
    Vector q1 = q0;
    q1[0] = 1.0;
    q1[3] = 0.5;
    for (int k = -3; k <= 3; ++k) {
      auto touching = std::make_shared<Scene>();
      const double x = c.x() - gap + k * std::numeric_limits<double>::epsilon();
      touching->addSphere(R, poseFromPositionQuaternion({x, c.y(), c.z()}, {0, 0, 0, 1}), "touching");
      SphereCollisionChecker contact(wam, touching);
      const PathCheckReport r = contact.checkMotion(q0, q1, 1.0 / 8.0, 1e-4, SweepMethod::Advance);
      EXPECT_LT(r.checks, 1000) << "offset " << k;
      if (r.collision_free) {
        EXPECT_TRUE(contact.checkSegment(q0, q1, 1e-3).collision_free);
      }
    }
  }
  // In an empty scene long motions are proven free with few evaluations (boxes of max_step).
  SphereCollisionChecker empty(wam, std::make_shared<Scene>());
  Vector q1 = q0;
  q1[0] = 2.0;
  const PathCheckReport r = empty.checkMotion(q0, q1, 0.5, 1e-4, SweepMethod::Advance);
  EXPECT_TRUE(r.collision_free);
  EXPECT_LE(r.checks, 8);
}

}  // namespace
}  // namespace legible
