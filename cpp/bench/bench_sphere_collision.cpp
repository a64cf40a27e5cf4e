// Micro-benchmark of one collision check per configuration: the sphere checker
// (SphereCollisionChecker) against FCL (CollisionChecker), interleaved in small batches over
// the same random configurations, printed as one JSON object (medians over batches).
//
// Cases:
//   wam_clutter      the WAM's primitive shapes in FCL vs their covering spheres (a different,
//                    conservative model: a timing comparison, not an agreement one), on the
//                    seeded 20-object table-clutter scene;
//   urdf_shelf       (with --urdf) a spherized robot, e.g. MotionBenchMaker's
//                    panda_spherized.urdf, with the same spheres in both checkers, on a
//                    bookshelf-like scene of boxes and cylinders; reports disagreements too.
// Usage: bench_sphere_collision [--quick] [--out DIR] [--urdf PATH --base LINK --tip LINK [--srdf PATH]]
// With --out, also writes DIR/sphere_collision_cpp.{json,md}.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "legible/robot/builtin_robots.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/world/sphere_collision.hpp"
#include "legible/world/world_scenes.hpp"
#include "bench_util.hpp"

using namespace legible;
using Clock = std::chrono::steady_clock;

namespace {

using legible::bench::median;

struct CaseResult {
  std::string name;
  int spheres = 0, obstacles = 0, configurations = 0;
  double colliding = 0.0, disagreements = -1.0;
  double sphere_ns = 0.0, fcl_ns = 0.0;
  std::string kind;
};

RowMatrix randomConfigurations(const RobotModel& robot, int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RowMatrix qs(n, robot.dof());
  const Vector lo = robot.lowerLimits(), hi = robot.upperLimits();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < robot.dof(); ++j) qs(i, j) = lo[j] + (hi[j] - lo[j]) * u(rng);
  return qs;
}

CaseResult run(const std::string& name, const RobotModelPtr& robot, const ScenePtr& scene,
               bool quick, bool compare) {
  SphereCollisionChecker spheres(robot, scene);
  CollisionChecker fcl(robot, scene);
  const int n_q = 2000;
  const RowMatrix qs = randomConfigurations(*robot, n_q, 7);
  CaseResult out;
  out.name = name;
  out.kind = toString(spheres.kind());
  out.spheres = spheres.model().numSpheres();
  out.obstacles = spheres.model().numObstacles();
  out.configurations = n_q;
  int colliding = 0, disagree = 0;
  for (int i = 0; i < n_q; ++i) {
    const bool a = spheres.inCollision(qs.row(i).transpose());
    colliding += a;
    disagree += a != fcl.inCollision(qs.row(i).transpose());
  }
  out.colliding = double(colliding) / n_q;
  if (compare) out.disagreements = disagree;
  // Interleaved batches: both checkers see the same load on a shared machine.
  std::vector<double> ts, tf;
  volatile int sink = 0;
  const int batch = 100, batches = quick ? 100 : 600;
  for (int r = 0; r < batches; ++r) {
    const int first = (r * batch) % n_q;
    const auto a = Clock::now();
    for (int i = first; i < first + batch; ++i) sink += spheres.inCollision(qs.row(i).transpose());
    const auto b = Clock::now();
    for (int i = first; i < first + batch; ++i) sink += fcl.inCollision(qs.row(i).transpose());
    const auto c = Clock::now();
    ts.push_back(std::chrono::duration<double>(b - a).count() / batch * 1e9);
    tf.push_back(std::chrono::duration<double>(c - b).count() / batch * 1e9);
  }
  out.sphere_ns = median(ts);
  out.fcl_ns = median(tf);
  return out;
}

/// A bookshelf in front of the robot: base, two sides, three shelves, a back panel, two cans.
ScenePtr shelfScene() {
  auto s = std::make_shared<Scene>();
  const Eigen::Vector4d up(0, 0, 0, 1);
  s->addBox({0.35, 0.9, 0.02}, poseFromPositionQuaternion({0.65, 0, 0.0}, up), "shelf_0");
  s->addBox({0.35, 0.9, 0.02}, poseFromPositionQuaternion({0.65, 0, 0.35}, up), "shelf_1");
  s->addBox({0.35, 0.9, 0.02}, poseFromPositionQuaternion({0.65, 0, 0.7}, up), "shelf_2");
  s->addBox({0.35, 0.02, 0.9}, poseFromPositionQuaternion({0.65, 0.45, 0.35}, up), "side_left");
  s->addBox({0.35, 0.02, 0.9}, poseFromPositionQuaternion({0.65, -0.45, 0.35}, up), "side_right");
  s->addBox({0.02, 0.9, 0.9}, poseFromPositionQuaternion({0.83, 0, 0.35}, up), "back");
  s->addCylinder(0.03, 0.14, poseFromPositionQuaternion({0.6, 0.15, 0.08}, up), "can_0");
  s->addCylinder(0.03, 0.14, poseFromPositionQuaternion({0.55, -0.2, 0.43}, up), "can_1");
  return s;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw FileError("cannot read " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Disabled self pairs of an SRDF (<disable_collisions link1= link2= />), for this benchmark only.
std::vector<std::pair<std::string, std::string>> srdfDisabledPairs(const std::string& path) {
  const std::string xml = readFile(path);
  const std::regex tag("<disable_collisions\\s+link1=\"([^\"]+)\"\\s+link2=\"([^\"]+)\"");
  std::vector<std::pair<std::string, std::string>> pairs;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it)
    pairs.emplace_back((*it)[1].str(), (*it)[2].str());
  return pairs;
}

std::string json(const CaseResult& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
      "    {\"case\": \"%s\", \"sphere_model\": \"%s\", \"spheres\": %d, \"obstacles\": %d, "
      "\"configurations\": %d, \"colliding_fraction\": %.4f, \"disagreements\": %s, "
      "\"sphere_check_ns\": %.1f, \"fcl_check_ns\": %.1f, \"fcl_over_sphere\": %.2f}",
      r.name.c_str(), r.kind.c_str(), r.spheres, r.obstacles, r.configurations, r.colliding,
      r.disagreements < 0 ? "null" : std::to_string(static_cast<int>(r.disagreements)).c_str(),
      r.sphere_ns, r.fcl_ns, r.fcl_ns / r.sphere_ns);
  return buf;
}

std::string markdown(const std::vector<CaseResult>& results) {
  std::ostringstream md;
  md << "# Sphere collision checker vs FCL (C++ micro-benchmark)\n\n"
     << "`build/bench_sphere_collision --out benchmarks/results --urdf data/mbm/panda/panda_spherized.urdf "
        "--base panda_link0 --tip panda_hand --srdf data/mbm/panda/panda.srdf` (after `make bench-data`): "
        "one collision check of a random configuration within the "
        "joint limits, both checkers interleaved in batches of 100 over the same configurations; "
        "medians over batches. The machine is shared with other jobs: compare the ratio.\n\n"
     << "| case | sphere model | spheres | obstacles | colliding | disagreements | sphere checker | FCL | FCL / spheres |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    char row[256];
    std::snprintf(row, sizeof row, "| %s | %s | %d | %d | %.0f%% | %s | %.0f ns | %.0f ns | %.1fx |\n",
                  r.name.c_str(), r.kind.c_str(), r.spheres, r.obstacles, 100 * r.colliding,
                  r.disagreements < 0 ? "-" : std::to_string(static_cast<int>(r.disagreements)).c_str(),
                  r.sphere_ns, r.fcl_ns, r.fcl_ns / r.sphere_ns);
    md << row;
  }
  md << "\n`wam_clutter`: the WAM's primitive shapes (FCL) against their covering spheres (a "
        "conservative, different model: timing only). `urdf_shelf`: the same spheres in both "
        "checkers (MotionBenchMaker's spherized Panda with its SRDF's disabled pairs, in a "
        "bookshelf of boxes and cylinders); disagreements count configurations where the two differ.\n";
  return md.str();
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string urdf, base, tip, srdf, out_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InvalidArgument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--quick") quick = true;
    else if (a == "--urdf") urdf = value();
    else if (a == "--base") base = value();
    else if (a == "--tip") tip = value();
    else if (a == "--srdf") srdf = value();
    else if (a == "--out") out_dir = value();
    else throw InvalidArgument("unknown argument " + a);
  }
  std::vector<CaseResult> results;
  results.push_back(run("wam_clutter", robots::wam7(),
                        std::make_shared<Scene>(tableClutterScene(19, 2015)), quick, false));
  if (!urdf.empty()) {
    RobotModelOptions options;
    if (!srdf.empty()) options.disabled_collision_pairs = srdfDisabledPairs(srdf);
    auto robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(urdf, base, {tip}, options));
    results.push_back(run("urdf_shelf", robot, shelfScene(), quick, true));
  }
  std::string text = "{\n  \"cases\": [\n";
  for (std::size_t i = 0; i < results.size(); ++i)
    text += json(results[i]) + (i + 1 == results.size() ? "\n" : ",\n");
  text += "  ]\n}\n";
  std::fputs(text.c_str(), stdout);
  if (!out_dir.empty()) {
    std::ofstream(out_dir + "/sphere_collision_cpp.json") << text;
    std::ofstream(out_dir + "/sphere_collision_cpp.md") << markdown(results);
  }
  return 0;
}
