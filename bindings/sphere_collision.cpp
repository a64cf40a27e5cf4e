// Binds SphereCollisionChecker (legible.SphereCollisionChecker) with the method names of the FCL
// CollisionChecker. One checker per Python object, guarded by a mutex (the C++ checker is
// single-threaded); batch and path checks release the GIL.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <mutex>
#include <sstream>

#include "bindings.hpp"
#include "collision_dicts.hpp"
#include "conversions.hpp"
#include "legible/world/sphere_collision.hpp"

namespace legible::python {
namespace py = pybind11;

namespace {

/// As PyChecker in world.cpp: checks run on an immutable snapshot of the scene, so that a
/// Python thread editing the scene cannot change it under a check running without the GIL.
struct PySphereChecker {
  PySphereChecker(RobotHolder r, SceneHolder s, SphereCheckerOptions o)
      : robot(std::move(r)), scene(std::move(s)), options(o), snapshot(std::make_shared<const Scene>(*scene)),
        checker(robot, snapshot, o) {}
  RobotHolder robot;
  SceneHolder scene;
  SphereCheckerOptions options;
  std::shared_ptr<const Scene> snapshot;  // read and replaced under the GIL only
  SphereCollisionChecker checker;
  std::mutex mutex;

  /// Under the GIL, before a check: a new snapshot (and checker) after the scene was edited.
  void sync() {
    if (snapshot->version() == scene->version()) return;
    auto current = std::make_shared<const Scene>(*scene);
    SphereCollisionChecker fresh(robot, current, options);
    std::lock_guard<std::mutex> lock(mutex);
    snapshot = std::move(current);
    checker = std::move(fresh);
  }
};

SphereSource sourceArg(const std::string& s) {
  if (s == "geometry") return SphereSource::Geometry;
  if (s == "body_spheres") return SphereSource::BodySpheres;
  throw InvalidArgument("source must be 'geometry' or 'body_spheres', got '" + s + "'");
}

RowMatrix rowsArg(const py::object& obj, int dof, const std::string& arg) {
  RowMatrix m = toMatrix(obj, arg);
  if (m.cols() != dof)
    throw InvalidArgument(arg + " must have " + std::to_string(dof) + " columns (the robot's dof), got " +
                          std::to_string(m.cols()));
  return m;
}

}  // namespace

void bindSphereCollision(py::module_& m) {
  py::class_<PySphereChecker, std::shared_ptr<PySphereChecker>>(m, "SphereCollisionChecker",
      "Collision checks of a robot made of spheres against a scene of primitives (boxes,\n"
      "spheres, cylinders, capsules) and itself: forward kinematics link by link with early\n"
      "exit, a bounding-sphere broadphase per link and exact sphere-primitive tests.\n"
      "source='geometry' uses the robot's collision spheres (kind 'exact': the same model\n"
      "as FCL's CollisionChecker) or, for other shapes, spheres covering them (kind\n"
      "'covering': free here implies free under FCL); 'body_spheres' uses robot.body_spheres.\n"
      "A scene with meshes raises ValueError. Same methods as CollisionChecker.")
      .def(py::init([](RobotHolder robot, SceneHolder scene, const std::string& source, double spacing,
                       bool self_collision) {
        if (!robot) throw InvalidArgument("robot must be a legible.Robot");
        if (!scene) throw InvalidArgument("scene must be a legible.Scene");
        SphereCheckerOptions o;
        o.source = sourceArg(source);
        o.spacing = spacing;
        o.self_collision = self_collision;
        return std::make_shared<PySphereChecker>(robot, scene, o);
      }), py::arg("robot"), py::arg("scene"), py::arg("source") = "geometry", py::arg("spacing") = 1.0,
         py::arg("self_collision") = true)
      .def("in_collision", [](PySphereChecker& c, const py::object& q) {
        const Vector v = toVector(q, "q");
        c.sync();
        std::lock_guard<std::mutex> lock(c.mutex);
        return c.checker.inCollision(v);
      }, py::arg("q"), "True if configuration q (dof,) overlaps the scene or the robot itself.")
      .def("distance", [](PySphereChecker& c, const py::object& q) {
        const Vector v = toVector(q, "q");
        c.sync();
        std::lock_guard<std::mutex> lock(c.mutex);
        return c.checker.distance(v).distance;
      }, py::arg("q"), "Smallest signed distance (m) between a robot sphere and a primitive or another\n"
                       "sphere of an enabled self pair; inf when there is nothing to measure.")
      .def("closest", [](PySphereChecker& c, const py::object& q) {
        const Vector v = toVector(q, "q");
        DistanceReport r;
        {
          c.sync();
          std::lock_guard<std::mutex> lock(c.mutex);
          r = c.checker.distance(v);
        }
        return distanceDict(r);
      }, py::arg("q"), "The closest (or deepest) pair, as CollisionChecker.closest.")
      .def("in_collision_batch", [](PySphereChecker& c, const py::object& qs) {
        const RowMatrix Q = rowsArg(qs, c.robot->dof(), "configurations");
        std::vector<bool> flags;
        {
          c.sync();
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> lock(c.mutex);
          flags = c.checker.inCollisionBatch(Q);
        }
        py::array_t<bool> out(static_cast<py::ssize_t>(flags.size()));
        for (std::size_t i = 0; i < flags.size(); ++i) out.mutable_at(i) = flags[i];
        return out;
      }, py::arg("configurations"), "One bool per row of configurations (N, dof).")
      .def("check_segment", [](PySphereChecker& c, const py::object& q0, const py::object& q1, double resolution) {
        const Vector a = toVector(q0, "q0"), b = toVector(q1, "q1");
        PathCheckReport r;
        {
          c.sync();
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> lock(c.mutex);
          r = c.checker.checkSegment(a, b, resolution);
        }
        return pathDict(r);
      }, py::arg("q0"), py::arg("q1"), py::arg("resolution") = 0.01,
         "Checks the straight joint-space segment at `resolution` rad (max-norm step), from q0.")
      .def("check_path", [](PySphereChecker& c, const py::object& traj, double resolution) {
        const RowMatrix T = rowsArg(traj, c.robot->dof(), "trajectory");
        PathCheckReport r;
        {
          c.sync();
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> lock(c.mutex);
          r = c.checker.checkPath(T, resolution);
        }
        return pathDict(r);
      }, py::arg("trajectory"), py::arg("resolution") = 0.01,
         "Checks every waypoint and segment of a trajectory (N, dof); dict as check_segment.")
      .def("check_motion", [](PySphereChecker& c, const py::object& q0, const py::object& q1, double step,
                              double tolerance, const std::string& method) {
        const Vector a = toVector(q0, "q0"), b = toVector(q1, "q1");
        const SweepMethod how = parseSweepMethod(method);
        PathCheckReport r;
        {
          c.sync();
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> lock(c.mutex);
          r = c.checker.checkMotion(a, b, step, tolerance, how);
        }
        return pathDict(r);
      }, py::arg("q0"), py::arg("q1"), py::arg("step") = 1.0 / 32.0,
         py::arg("tolerance") = SphereCollisionChecker::kSweepTolerance, py::arg("method") = "pieces",
         "Continuous check of the straight motion q0 -> q1 (every configuration on it). method\n"
         "\"pieces\": pieces of `step` rad with spheres grown by a bound on their travel, halved\n"
         "near obstacles down to a growth of `tolerance` m; \"advance\": conservative advancement,\n"
         "boxes of up to `step` rad sized by the clearance (sphereMotionAdvance). Unprovable counts\n"
         "as colliding. first_colliding_fraction: end of the part proven free.")
      .def("check_path_swept", [](PySphereChecker& c, const py::object& traj, double step, double tolerance,
                                  const std::string& method) {
        const RowMatrix T = rowsArg(traj, c.robot->dof(), "trajectory");
        const SweepMethod how = parseSweepMethod(method);
        PathCheckReport r;
        {
          c.sync();
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> lock(c.mutex);
          r = c.checker.checkPathSwept(T, step, tolerance, how);
        }
        return pathDict(r);
      }, py::arg("trajectory"), py::arg("step") = 1.0 / 32.0,
         py::arg("tolerance") = SphereCollisionChecker::kSweepTolerance, py::arg("method") = "pieces",
         "check_motion over every segment of a trajectory (N, dof); dict as check_path.")
      .def("sweep_margins", [](PySphereChecker& c, const py::object& q, const py::object& h) {
        const Vector a = toVector(q, "q"), b = toVector(h, "h");
        const int dof = c.robot->dof();
        if (a.size() != dof || b.size() != dof)
          throw InvalidArgument("q and h must have " + std::to_string(dof) + " entries (the robot's dof)");
        if (!a.allFinite() || !b.allFinite() || (b.array() < 0.0).any())
          throw InvalidArgument("q must be finite and h finite and >= 0");
        c.sync();
        std::lock_guard<std::mutex> lock(c.mutex);
        SphereCollisionData data(c.checker.model());
        return Eigen::VectorXd(sphereSweepMargins(c.checker.model(), data, a, b).matrix());
      }, py::arg("q"), py::arg("h"),
         "(num_spheres,) bound (m) on how far each sphere centre gets from its place at q for any\n"
         "configuration q' with |q'_j - q_j| <= h_j (the growth of the swept check).")
      .def_property_readonly("kind", [](PySphereChecker& c) {
        c.sync();
        std::lock_guard<std::mutex> lock(c.mutex);
        return toString(c.checker.kind());
      }, "'exact', 'covering' or 'body_spheres': what a free answer promises (see the class doc).")
      .def_property_readonly("num_spheres", [](PySphereChecker& c) {
        c.sync();
        std::lock_guard<std::mutex> lock(c.mutex);
        return c.checker.model().numSpheres();
      })
      .def_property_readonly("num_self_link_pairs", [](PySphereChecker& c) {
        c.sync();
        std::lock_guard<std::mutex> lock(c.mutex);
        return c.checker.model().numSelfLinkPairs();
      }, "Link pairs checked for self-collision (adjacent and disabled pairs excluded).")
      .def_property_readonly("num_checks", [](PySphereChecker& c) {
        c.sync();
        std::lock_guard<std::mutex> lock(c.mutex);
        return c.checker.numChecks();
      }, "Configurations checked so far.")
      .def("reset_counters", [](PySphereChecker& c) {
        c.sync();
        std::lock_guard<std::mutex> lock(c.mutex);
        c.checker.resetCounters();
      })
      .def_property_readonly("robot", [](const PySphereChecker& c) { return c.robot; })
      .def_property_readonly("scene", [](const PySphereChecker& c) { return c.scene; })
      .def("__repr__", [](PySphereChecker& c) {
        c.sync();
        std::lock_guard<std::mutex> lock(c.mutex);
        std::ostringstream os;
        os << "SphereCollisionChecker(robot=" << c.robot->name() << ", kind=" << toString(c.checker.kind())
           << ", spheres=" << c.checker.model().numSpheres() << ", scene objects=" << c.scene->size()
           << ", self link pairs=" << c.checker.model().numSelfLinkPairs() << ")";
        return os.str();
      });

  m.def("uses_sphere_checker", [](RobotHolder robot, SceneHolder scene, const std::string& choice) {
    if (!robot) throw InvalidArgument("robot must be a legible.Robot");
    if (!scene) throw InvalidArgument("scene must be a legible.Scene");
    return useSphereChecker(parseCheckerChoice(choice), *robot, *scene);
  }, py::arg("robot"), py::arg("scene"), py::arg("collision_checker") = "auto",
     "True if a planner with this collision_checker option ('auto', 'fcl', 'spheres') validates\n"
     "states with the SphereCollisionChecker for this robot and scene.");
}

}  // namespace legible::python
