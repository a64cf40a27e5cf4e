// Scene: named posed FCL objects, edits bump the version, bad input throws InvalidArgument.
#include <gtest/gtest.h>

#include <fcl/narrowphase/collision_object.h>

#include <cmath>
#include <limits>

#include "legible/world/scene.hpp"

using namespace legible;

namespace {
Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}
}  // namespace

TEST(Scene, AddsEveryShapeTypeWithGeneratedAndGivenNames) {
  Scene scene;
  EXPECT_TRUE(scene.empty());
  EXPECT_TRUE(scene.bounds().isEmpty());
  const auto box = scene.addBox({0.2, 0.4, 0.6}, at(1, 0, 0));
  const auto sphere = scene.addSphere(0.1, at(0, 1, 0), "ball");
  scene.addCylinder(0.05, 0.3, at(0, 0, 1));
  scene.addCapsule(0.05, 0.2, at(-1, 0, 0));
  auto mesh = std::make_shared<Mesh>();
  mesh->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh->triangles = {{{0, 2, 1}}, {{0, 1, 3}}, {{0, 3, 2}}, {{1, 2, 3}}};
  scene.addMesh(mesh, at(0, 0, -2), "tetra");
  EXPECT_EQ(box, "box_0");
  EXPECT_EQ(sphere, "ball");
  EXPECT_EQ(scene.size(), 5u);
  EXPECT_EQ(scene.version(), 5u);
  EXPECT_TRUE(scene.contains("tetra"));
  EXPECT_EQ(scene.names().front(), "box_0");
  // Bounds enclose every object: box reaches x = 1.1, the tetrahedron z = -2.
  const auto b = scene.bounds();
  EXPECT_NEAR(b.max().x(), 1.1, 1e-9);
  EXPECT_NEAR(b.min().z(), -2.0, 1e-9);
  EXPECT_NEAR(b.max().z(), 1.15, 1e-9);
  EXPECT_NEAR(b.min().x(), -1.05, 1e-9);
}

TEST(Scene, RemoveAndSetPoseEditAndBumpVersion) {
  Scene scene;
  scene.addBox({1, 1, 1}, at(0, 0, 0), "a");
  scene.addSphere(0.5, at(3, 0, 0), "b");
  const auto v = scene.version();
  Scene copy = scene;
  scene.setPose("b", at(5, 0, 0));
  EXPECT_GT(scene.version(), v);
  EXPECT_NEAR(scene.object("b").fcl_object->getAABB().max_.x(), 5.5, 1e-9);
  // The copy keeps its own posed FCL object.
  EXPECT_NEAR(copy.object("b").fcl_object->getAABB().max_.x(), 3.5, 1e-9);
  scene.remove("a");
  EXPECT_FALSE(scene.contains("a"));
  EXPECT_EQ(scene.size(), 1u);
}

TEST(Scene, QuaternionPosesNormaliseNearUnitAndRejectOthers) {
  const double s = std::sqrt(0.5);
  const Pose p = poseFromPositionQuaternion({1, 2, 3}, {0, 0, s * (1 + 5e-7), s});
  EXPECT_NEAR((p.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-6);
  EXPECT_NEAR(p.linear().determinant(), 1.0, 1e-12);
  EXPECT_THROW(poseFromPositionQuaternion({0, 0, 0}, {0, 0, 0, 2}), InvalidArgument);
  EXPECT_THROW(poseFromPositionQuaternion({0, 0, 0}, {0, 0, 0, 0}), InvalidArgument);
  EXPECT_THROW(poseFromPositionQuaternion({0, NAN, 0}, {0, 0, 0, 1}), InvalidArgument);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 3) = 2.0;
  EXPECT_NEAR(poseFromMatrix(m).translation().x(), 2.0, 0.0);
  m(3, 0) = 1.0;
  EXPECT_THROW(poseFromMatrix(m), InvalidArgument);
  m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2.0;
  EXPECT_THROW(poseFromMatrix(m), InvalidArgument);
  m = Eigen::Matrix4d::Identity();
  m(2, 2) = -1.0;  // a reflection is not a rotation
  EXPECT_THROW(poseFromMatrix(m), InvalidArgument);
}

TEST(Scene, BadInputThrowsNamingTheProblem) {
  Scene scene;
  scene.addBox({1, 1, 1}, at(0, 0, 0), "a");
  try {
    scene.addSphere(0.1, at(0, 0, 0), "a");
    FAIL() << "duplicate name accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'a'"), std::string::npos);
  }
  EXPECT_THROW(scene.addBox({1, 0, 1}, at(0, 0, 0)), InvalidArgument);
  EXPECT_THROW(scene.addSphere(-1, at(0, 0, 0)), InvalidArgument);
  EXPECT_THROW(scene.addCylinder(0.1, 0, at(0, 0, 0)), InvalidArgument);
  EXPECT_THROW(scene.addCapsule(0, 1, at(0, 0, 0)), InvalidArgument);
  EXPECT_THROW(scene.addSphere(std::numeric_limits<double>::infinity(), at(0, 0, 0)), InvalidArgument);
  EXPECT_THROW(scene.addSphere(0.1, at(NAN, 0, 0)), InvalidArgument);
  Pose sheared = Pose::Identity();
  sheared.linear()(0, 1) = 0.5;
  EXPECT_THROW(scene.addSphere(0.1, sheared), InvalidArgument);
  // A Shape built by hand bypasses the factories; add() validates it again.
  Shape bad;
  bad.type = ShapeType::Box;
  EXPECT_THROW(scene.add(bad, at(0, 0, 0)), InvalidArgument);
  auto mesh = std::make_shared<Mesh>();
  mesh->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh->triangles = {{{0, 1, 7}}};
  EXPECT_THROW(scene.addMesh(mesh, at(0, 0, 0)), InvalidArgument);
  try {
    scene.remove("nope");
    FAIL() << "unknown name accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("known objects: [a]"), std::string::npos);
  }
  EXPECT_THROW(scene.setPose("nope", at(0, 0, 0)), InvalidArgument);
  EXPECT_THROW(scene.setPose("a", at(0, INFINITY, 0)), InvalidArgument);
  EXPECT_THROW(scene.object("nope"), InvalidArgument);
  EXPECT_EQ(scene.size(), 1u);
  EXPECT_EQ(scene.version(), 1u);  // failed edits change nothing
}
