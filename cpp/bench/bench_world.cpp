// Micro-benchmarks of the world room, printed as one JSON object (medians over repeats):
// one WAM collision check against a seeded 20-object clutter scene (AABB loop and FCL
// broadphase manager, interleaved), one signed distance query, the SDF build of a 1.5 m cube
// at 1 cm, and one SDF value(+gradient) query at random points.
// Usage: bench_world [--quick]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "legible/robot/builtin_robots.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/world/distance_field.hpp"
#include "legible/world/world_scenes.hpp"
#include "bench_util.hpp"

using namespace legible;
using Clock = std::chrono::steady_clock;

namespace {

using legible::bench::median;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  auto robot = robots::wam7();
  auto scene = std::make_shared<Scene>(tableClutterScene(19, 2015));

  // Random configurations within the limits; the same set for every method.
  std::mt19937 rng(0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n_q = 1000;
  RowMatrix qs(n_q, robot->dof());
  const Vector lo = robot->lowerLimits(), hi = robot->upperLimits();
  for (int i = 0; i < n_q; ++i)
    for (int j = 0; j < robot->dof(); ++j) qs(i, j) = lo[j] + (hi[j] - lo[j]) * u(rng);

  CollisionChecker loop(robot, scene, {Broadphase::AabbLoop, true});
  CollisionChecker tree(robot, scene, {Broadphase::Manager, true});
  int colliding = 0;
  for (int i = 0; i < n_q; ++i) colliding += loop.inCollision(qs.row(i).transpose());
  // Small interleaved batches: the machine is shared, so both methods see the same load and
  // the median over many batches is robust to bursts.
  std::vector<double> t_loop, t_tree, t_dist;
  volatile int sink = 0;
  const int batch = 50, batches = quick ? 100 : 400;
  for (int r = 0; r < batches; ++r) {
    const int first = (r * batch) % n_q;
    auto a = Clock::now();
    for (int i = first; i < first + batch; ++i) sink += loop.inCollision(qs.row(i).transpose());
    auto b = Clock::now();
    for (int i = first; i < first + batch; ++i) sink += tree.inCollision(qs.row(i).transpose());
    auto c = Clock::now();
    for (int i = first; i < first + 5; ++i) sink += loop.distance(qs.row(i).transpose()).distance > 0;
    auto d = Clock::now();
    t_loop.push_back(seconds(a, b) / batch * 1e6);
    t_tree.push_back(seconds(b, c) / batch * 1e6);
    t_dist.push_back(seconds(c, d) / 5 * 1e6);
  }

  // SDF of the clutter scene over a 1.5 m cube at 1 cm.
  const Eigen::AlignedBox3d cube(Eigen::Vector3d(-0.1, -0.75, -0.5), Eigen::Vector3d(1.4, 0.75, 1.0));
  std::vector<double> t_build;
  std::unique_ptr<DistanceField> field;
  const int build_repeats = quick ? 3 : 7;
  for (int r = 0; r < build_repeats; ++r) {
    auto a = Clock::now();
    field = std::make_unique<DistanceField>(*scene, cube, 0.01);
    t_build.push_back(seconds(a, Clock::now()));
  }
  const int n_p = 20000, query_batches = quick ? 50 : 200;
  std::vector<Eigen::Vector3d> points(n_p);
  for (auto& p : points)
    p = cube.min() + (cube.max() - cube.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  std::vector<double> t_vg, t_v;
  double acc = 0.0;
  for (int r = 0; r < query_batches; ++r) {
    Eigen::Vector3d g;
    auto a = Clock::now();
    for (const auto& p : points) acc += field->valueAndGradient(p, g) + g.x();
    auto b = Clock::now();
    for (const auto& p : points) acc += field->value(p);
    auto c = Clock::now();
    t_vg.push_back(seconds(a, b) / n_p * 1e9);
    t_v.push_back(seconds(b, c) / n_p * 1e9);
  }
  const Eigen::Vector3i n = field->gridSize();
  std::printf(
      "{\n"
      "  \"scene_objects\": %zu,\n"
      "  \"robot_collision_objects\": %zu,\n"
      "  \"self_pairs\": %d,\n"
      "  \"configurations\": %d,\n"
      "  \"colliding_fraction\": %.4f,\n"
      "  \"collision_check_us\": %.4f,\n"
      "  \"collision_check_loop_us\": %.4f,\n"
      "  \"manager_over_loop\": %.3f,\n"
      "  \"distance_query_us\": %.4f,\n"
      "  \"sdf_grid\": [%d, %d, %d],\n"
      "  \"sdf_build_s\": %.4f,\n"
      "  \"sdf_value_gradient_ns\": %.3f,\n"
      "  \"sdf_value_ns\": %.3f,\n"
      "  \"batches\": %d,\n"
      "  \"checksum\": %.6g\n"
      "}\n",
      scene->size(), robot->collisionGeometry().size(), loop.numSelfPairs(), n_q,
      double(colliding) / n_q, median(t_tree), median(t_loop), median(t_tree) / median(t_loop),
      median(t_dist), n[0], n[1], n[2], median(t_build), median(t_vg), median(t_v), batches,
      acc + sink);
  return 0;
}
