// Robot geometry: mesh files (binary/ASCII STL, OBJ), mesh path resolution, and body spheres
// that cover every collision shape (sampled surface points of each shape lie in some sphere).
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "legible/robot/body_spheres.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "legible/robot/mesh_io.hpp"
#include "legible/robot/robot_model.hpp"

using namespace legible;

namespace {

const std::string kData = LEGIBLE_TEST_DATA_DIR;
const std::string kMeshes = kData + "/fixture_pkg/meshes";

// Points on the surface of a shape, in its own frame (meshes: vertices and points inside
// triangles, which for a convex mesh bound the solid).
std::vector<Eigen::Vector3d> surfaceSamples(const Shape& s, std::mt19937_64& rng, int n = 400) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d p;
    switch (s.type) {
      case ShapeType::Sphere: p = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * s.radius; break;
      case ShapeType::Box: {
        p = Eigen::Vector3d(u(rng), u(rng), u(rng));
        p[k % 3] = k % 2 ? 1.0 : -1.0;  // on a face
        p = p.cwiseProduct(0.5 * s.size);
        break;
      }
      case ShapeType::Cylinder:
      case ShapeType::Capsule: {
        const double a = M_PI * u(rng);
        Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
        const double half = 0.5 * s.length;
        if (k % 3 == 0 && s.type == ShapeType::Cylinder) {  // cap disc, rim included
          p = radial * s.radius * std::sqrt(0.5 * (u(rng) + 1.0)) + Eigen::Vector3d(0, 0, k % 2 ? half : -half);
          if (k % 9 == 0) p = radial * s.radius + Eigen::Vector3d(0, 0, half);
        } else if (k % 3 == 0) {  // hemispherical cap
          Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), std::abs(u(rng))).normalized();
          if (k % 2) d.z() = -d.z();
          p = d * s.radius + Eigen::Vector3d(0, 0, d.z() > 0 ? half : -half);
        } else {
          p = radial * s.radius + Eigen::Vector3d(0, 0, half * u(rng));
        }
        break;
      }
      case ShapeType::Mesh: {
        const auto& m = *s.mesh;
        const auto& t = m.triangles[k % m.triangles.size()];
        double b0 = 0.5 * (u(rng) + 1.0), b1 = 0.5 * (u(rng) + 1.0);
        if (b0 + b1 > 1.0) { b0 = 1.0 - b0; b1 = 1.0 - b1; }
        p = m.vertices[t[0]] + b0 * (m.vertices[t[1]] - m.vertices[t[0]]) + b1 * (m.vertices[t[2]] - m.vertices[t[0]]);
        if (k < static_cast<int>(m.vertices.size())) p = m.vertices[k];
        break;
      }
    }
    out.push_back(p);
  }
  return out;
}

void expectCovered(const RobotModel& model) {
  std::mt19937_64 rng(21);
  ASSERT_FALSE(model.collisionGeometry().empty());
  for (const auto& g : model.collisionGeometry()) {
    for (const auto& p_shape : surfaceSamples(g.shape, rng)) {
      const Eigen::Vector3d p = g.origin * p_shape;
      bool inside = false;
      for (const auto& s : model.bodySpheres())
        if (s.link == g.link && (p - s.center).norm() <= s.radius + 1e-9) inside = true;
      EXPECT_TRUE(inside) << toString(g.shape.type) << " on " << model.links()[g.link].name
                          << " point " << p.transpose();
      if (!inside) return;
    }
  }
}

RobotModel everyJoint() {
  RobotModelOptions opt;
  opt.package_dirs = {kData};
  return RobotModel::fromUrdfFile(kData + "/every_joint.urdf", "base", {"l_hand", "r_tip"}, opt);
}

}  // namespace

TEST(MeshIo, ThreeFormatsGiveTheSameCube) {
  for (const char* name : {"cube_binary.stl", "cube_ascii.stl", "cube.obj", "CUBE_COPY.STL"}) {
    std::string path = kMeshes + "/" + name;
    if (std::string(name) == "CUBE_COPY.STL") {  // extension matching is case-insensitive
      path = (std::filesystem::temp_directory_path() / "legible_cube_copy.STL").string();
      std::filesystem::copy_file(kMeshes + "/cube_binary.stl", path,
                                 std::filesystem::copy_options::overwrite_existing);
    }
    const auto mesh = loadMesh(path);
    ASSERT_EQ(mesh->triangles.size(), 12u) << name;
    Eigen::Vector3d lo = mesh->vertices[0], hi = mesh->vertices[0];
    double area = 0.0;
    for (const auto& v : mesh->vertices) { lo = lo.cwiseMin(v); hi = hi.cwiseMax(v); }
    for (const auto& t : mesh->triangles)
      area += 0.5 * (mesh->vertices[t[1]] - mesh->vertices[t[0]]).cross(mesh->vertices[t[2]] - mesh->vertices[t[0]]).norm();
    EXPECT_LT((lo + Eigen::Vector3d::Constant(0.5)).norm(), 1e-7) << name;
    EXPECT_LT((hi - Eigen::Vector3d::Constant(0.5)).norm(), 1e-7) << name;
    EXPECT_NEAR(area, 6.0, 1e-6) << name;
  }
}

TEST(MeshIo, ResolvesPackageRelativeAndFileUris) {
  const std::string expect = kMeshes + "/cube.obj";
  auto same = [](const std::string& a, const std::string& b) {
    return std::filesystem::equivalent(a, b);
  };
  EXPECT_TRUE(same(resolveMeshPath("package://fixture_pkg/meshes/cube.obj", {"/nonexistent", kData}, ""), expect));
  EXPECT_TRUE(same(resolveMeshPath("package://fixture_pkg/meshes/cube.obj", {kData + "/fixture_pkg/"}, ""), expect));
  EXPECT_TRUE(same(resolveMeshPath("meshes/cube.obj", {}, kData + "/fixture_pkg"), expect));
  EXPECT_TRUE(same(resolveMeshPath("file://" + expect, {}, ""), expect));
  EXPECT_THROW(resolveMeshPath("package://other_pkg/meshes/cube.obj", {kData}, ""), FileError);
  EXPECT_THROW(resolveMeshPath("package://fixture_pkg", {kData}, ""), FileError);
  EXPECT_THROW(resolveMeshPath("meshes/cube.obj", {}, kData), FileError);
}

TEST(MeshIo, UrdfMeshesAreScaled) {
  const RobotModel m = everyJoint();
  int meshes = 0;
  for (const auto& g : m.collisionGeometry()) {
    if (g.shape.type != ShapeType::Mesh) continue;
    ++meshes;
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1.0);
    for (const auto& v : g.shape.mesh->vertices) hi = hi.cwiseMax(v);
    const std::string link = m.links()[g.link].name;
    const Eigen::Vector3d expected = link == "l_hand" ? Eigen::Vector3d(0.025, 0.025, 0.05) : Eigen::Vector3d(0.02, 0.02, 0.06);
    EXPECT_LT((hi - expected).norm(), 1e-8) << link;
  }
  EXPECT_EQ(meshes, 2);
}

TEST(BodySpheres, CoverEveryWamShape) { expectCovered(*robots::wam7()); }
TEST(BodySpheres, CoverFixtureShapesIncludingMeshes) { expectCovered(everyJoint()); }
TEST(BodySpheres, CoverPlanarArmAndPointRobot) {
  expectCovered(*robots::planarArm({0.7, 0.3, 0.05}));
  expectCovered(*robots::pointRobot(2, 0.2));
}

TEST(BodySpheres, CapsuleSpacingAndCounts) {
  Pose origin = Pose::Identity();
  origin.translation() = Eigen::Vector3d(1, 2, 3);
  const auto sphere = coveringSpheres(Shape::sphere(0.3), origin);
  ASSERT_EQ(sphere.size(), 1u);
  EXPECT_DOUBLE_EQ(sphere[0].radius, 0.3);
  EXPECT_LT((sphere[0].center - origin.translation()).norm(), 1e-15);
  // Cylinder r = 0.1, L = 1 with spacing 1: ceil(1 / 0.1) = 10 spheres of radius sqrt(0.01 + 0.0025).
  const auto cyl = coveringSpheres(Shape::cylinder(0.1, 1.0), Pose::Identity());
  ASSERT_EQ(cyl.size(), 10u);
  EXPECT_NEAR(cyl[0].radius, std::sqrt(0.0125), 1e-15);
  EXPECT_GT(coveringSpheres(Shape::cylinder(0.1, 1.0), Pose::Identity(), 0.5).size(), cyl.size());
  const auto cap = coveringSpheres(Shape::capsule(0.1, 1.0), Pose::Identity());
  EXPECT_EQ(cap.size(), 11u);  // both cap centres included
  EXPECT_THROW(coveringSpheres(Shape::sphere(0.1), Pose::Identity(), 0.0), InvalidArgument);
  std::mt19937_64 rng(4);
  const Shape capsule = Shape::capsule(0.07, 0.4);
  const auto spheres = coveringSpheres(capsule, Pose::Identity());
  for (const auto& p : surfaceSamples(capsule, rng)) {
    bool inside = false;
    for (const auto& s : spheres) inside |= (p - s.center).norm() <= s.radius + 1e-12;
    EXPECT_TRUE(inside) << p.transpose();
  }
}

TEST(BodySpheres, UserSpheresReplaceDerivedOnes) {
  RobotModelOptions opt;
  opt.body_spheres = {{"wam_link3", BodySphere{-1, Eigen::Vector3d(0, 0, 0.2), 0.07}},
                      {"wam_hand", BodySphere{-1, Eigen::Vector3d::Zero(), 0.05}}};
  const RobotModel m = RobotModel::fromUrdfString(robots::wam7Urdf(), "wam_base", {"wam_hand"}, opt);
  ASSERT_EQ(m.bodySpheres().size(), 2u);
  EXPECT_EQ(m.bodySpheres()[0].link, m.linkIndex("wam_link3"));
  EXPECT_EQ(m.bodySpheres()[1].link, m.linkIndex("wam_hand"));
  EXPECT_DOUBLE_EQ(m.bodySpheres()[1].radius, 0.05);
}

// The WAM's home configuration must be free of self-collision; the covering spheres contain
// the shapes, so spheres of checked link pairs that do not overlap prove the shapes do not.
TEST(BodySpheres, WamHomeIsSelfCollisionFree) {
  const auto wam = robots::wam7();
  KinematicsData data(*wam);
  forwardKinematics(*wam, data, Vector::Zero(7));
  const auto& spheres = wam->bodySpheres();
  for (std::size_t i = 0; i < spheres.size(); ++i)
    for (std::size_t j = i + 1; j < spheres.size(); ++j) {
      const auto &a = spheres[i], &b = spheres[j];
      if (wam->selfCollisionDisabled(a.link, b.link)) continue;
      const double d = (data.link_poses[a.link] * a.center - data.link_poses[b.link] * b.center).norm();
      EXPECT_GT(d, a.radius + b.radius) << wam->links()[a.link].name << " vs " << wam->links()[b.link].name;
    }
}
