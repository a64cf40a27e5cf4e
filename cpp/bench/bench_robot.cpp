// Robot kinematics benchmark: forward kinematics of every WAM link plus the positional Jacobian
// of every body-sphere centre (what one CHOMP obstacle-gradient waypoint needs), FK alone, and
// inverse kinematics of random reachable poses. Medians over many runs; JSON on stdout.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "legible/robot/builtin_robots.hpp"
#include "legible/robot/inverse_kinematics.hpp"
#include "bench_util.hpp"

using namespace legible;
using Clock = std::chrono::steady_clock;

namespace {

using legible::bench::median;

Vector randomConfiguration(const RobotModel& m, std::mt19937_64& rng) {
  Vector q(m.dof());
  for (int i = 0; i < m.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(m.joints()[i].lower, m.joints()[i].upper)(rng);
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const auto wam = robots::wam7();
  const RobotModel& m = *wam;
  KinematicsData data(m);
  std::mt19937_64 rng(0);
  const int n_configs = 64;
  std::vector<Vector> qs;
  for (int i = 0; i < n_configs; ++i) qs.push_back(randomConfiguration(m, rng));
  const auto& spheres = m.bodySpheres();
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, m.dof());
  double sink = 0.0;  // keeps the work observable

  // Each sample times a batch of `reps` calls, reported per call in microseconds.
  const int samples = quick ? 51 : 301, reps = 200;
  std::vector<double> fk_us, fkjac_us;
  for (int s = 0; s < samples; ++s) {
    auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r) {
      forwardKinematics(m, data, qs[r % n_configs]);
      sink += data.link_poses.back().translation().x();
    }
    auto t1 = Clock::now();
    for (int r = 0; r < reps; ++r) {
      forwardKinematics(m, data, qs[r % n_configs]);
      for (const auto& b : spheres) {
        pointJacobian(m, data, b.link, data.link_poses[b.link] * b.center, J);
        sink += J(0, 0);
      }
    }
    auto t2 = Clock::now();
    fk_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / reps);
    fkjac_us.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count() / reps);
  }

  const int ik_trials = quick ? 20 : 100;
  std::vector<double> ik_us;
  int ik_success = 0;
  for (int t = 0; t < ik_trials; ++t) {
    forwardKinematics(m, data, randomConfiguration(m, rng));
    const Pose target = data.link_poses[m.tips()[0]];
    IkOptions opt;
    opt.seed = t;
    auto t0 = Clock::now();
    const IkResult r = solveIk(m, target, opt);
    ik_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    ik_success += r.success;
    sink += r.q[0];
  }

  std::printf(
      "{\n  \"robot\": \"wam7\",\n  \"dof\": %d,\n  \"links\": %d,\n  \"body_spheres\": %zu,\n"
      "  \"fk_all_links_us\": %.4f,\n  \"fk_and_all_body_point_jacobians_us\": %.4f,\n"
      "  \"jacobians_per_fk\": %zu,\n  \"ik_median_us\": %.2f,\n  \"ik_success_rate\": %.3f,\n"
      "  \"ik_trials\": %d,\n  \"samples\": %d,\n  \"calls_per_sample\": %d,\n  \"checksum\": %.6g\n}\n",
      m.dof(), m.numLinks(), spheres.size(), median(fk_us), median(fkjac_us), spheres.size(),
      median(ik_us), static_cast<double>(ik_success) / ik_trials, ik_trials, samples, reps, sink);
  return 0;
}
