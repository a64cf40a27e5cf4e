// The world: legible.Scene, legible.CollisionChecker, legible.DistanceField and the seeded
// clutter scene (wrapped by python/legible/world.py). Conversion and validation only.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <mutex>
#include <sstream>

#include "bindings.hpp"
#include "collision_dicts.hpp"
#include "conversions.hpp"
#include "legible/world/collision_checker.hpp"
#include "legible/world/distance_field.hpp"
#include "legible/robot/mesh_io.hpp"
#include "legible/world/scene.hpp"
#include "legible/world/world_scenes.hpp"

namespace py = pybind11;

namespace legible::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

DoubleArray asArray(const py::object& obj, const std::string& arg) {
  auto arr = realArray(obj, arg);
  if (!arr) throw InvalidArgument(arg + " must be an array of numbers");
  return arr;
}

/// A fixed-size vector from an array-like of exactly n numbers.
template <int N>
Eigen::Matrix<double, N, 1> fixedVector(const py::object& obj, const std::string& arg) {
  const auto arr = asArray(obj, arg);
  if (arr.ndim() != 1 || arr.shape(0) != N) {
    std::ostringstream os;
    os << arg << " must have shape (" << N << ",), got " << arr.ndim() << " dimensions";
    if (arr.ndim() == 1) os << " of length " << arr.shape(0);
    throw InvalidArgument(os.str());
  }
  Eigen::Matrix<double, N, 1> v = Eigen::Map<const Eigen::Matrix<double, N, 1>>(arr.data());
  requireFinite(v, arg);
  return v;
}

Vector dynamicVector(const py::object& obj, const std::string& arg) {
  const auto arr = asArray(obj, arg);
  if (arr.ndim() != 1) throw InvalidArgument(arg + " must be 1-D, got " + std::to_string(arr.ndim()) + " dimensions");
  return Eigen::Map<const Vector>(arr.data(), arr.shape(0));
}

/// An (N, cols) row-major matrix from an array-like; cols < 0 accepts any width.
RowMatrix matrixArg(const py::object& obj, int cols, const std::string& arg) {
  const auto arr = asArray(obj, arg);
  if (arr.ndim() != 2 || (cols >= 0 && arr.shape(1) != cols)) {
    std::ostringstream os;
    os << arg << " must have shape (N, " << (cols >= 0 ? std::to_string(cols) : std::string("dof"))
       << "), got " << arr.ndim() << " dimensions";
    if (arr.ndim() == 2) os << " of shape (" << arr.shape(0) << ", " << arr.shape(1) << ")";
    throw InvalidArgument(os.str());
  }
  return Eigen::Map<const RowMatrix>(arr.data(), arr.shape(0), arr.shape(1));
}

/// The pose of an added or moved object: `pose` (4x4) or position + orientation (x, y, z, w).
Pose poseArgs(const py::object& position, const py::object& orientation, const py::object& pose) {
  if (!pose.is_none()) {
    if (!position.is_none() || !orientation.is_none())
      throw InvalidArgument("give either pose (4x4) or position/orientation, not both");
    const auto arr = asArray(pose, "pose");
    if (arr.ndim() != 2 || arr.shape(0) != 4 || arr.shape(1) != 4)
      throw InvalidArgument("pose must be a (4, 4) homogeneous transform");
    return poseFromMatrix(Eigen::Map<const Matrix4R>(arr.data()), "pose");
  }
  const Eigen::Vector3d p = position.is_none() ? Eigen::Vector3d::Zero() : fixedVector<3>(position, "position");
  const Eigen::Vector4d q = orientation.is_none() ? Eigen::Vector4d(0, 0, 0, 1) : fixedVector<4>(orientation, "orientation");
  return poseFromPositionQuaternion(p, q, "orientation");
}

std::string nameArg(const py::object& name) {
  if (name.is_none()) return "";
  if (!py::isinstance<py::str>(name)) throw InvalidArgument("name must be a string or None");
  const auto s = name.cast<std::string>();
  if (s.empty()) throw InvalidArgument("name must not be empty (pass None to generate one)");
  return s;
}

std::shared_ptr<Mesh> meshArgs(const py::object& source, const py::object& triangles, const py::object& scale) {
  std::shared_ptr<Mesh> mesh;
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    if (!triangles.is_none()) throw InvalidArgument("triangles must be None when a mesh path is given");
    mesh = loadMesh(py::str(source).cast<std::string>());
  } else {
    if (triangles.is_none()) throw InvalidArgument("triangles (M, 3) are required with a vertex array");
    const RowMatrix v = matrixArg(source, 3, "vertices");
    requireFinite(v, "vertices");
    const auto t = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(triangles);
    if (!t || t.ndim() != 2 || t.shape(1) != 3) throw InvalidArgument("triangles must have shape (M, 3) of vertex indices");
    mesh = std::make_shared<Mesh>();
    for (Eigen::Index i = 0; i < v.rows(); ++i) mesh->vertices.emplace_back(v.row(i).transpose());
    const auto tt = t.unchecked<2>();
    for (py::ssize_t i = 0; i < t.shape(0); ++i) {
      std::array<int, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        if (tt(i, k) < 0 || tt(i, k) >= static_cast<long long>(v.rows()))
          throw InvalidArgument("triangles index " + std::to_string(tt(i, k)) + " out of range [0, " +
                                std::to_string(v.rows()) + ")");
        tri[k] = static_cast<int>(tt(i, k));
      }
      mesh->triangles.push_back(tri);
    }
  }
  Eigen::Vector3d s;
  const auto sarr = asArray(scale, "scale");
  if (sarr.ndim() == 0) {
    s.setConstant(*sarr.data());
  } else {
    s = fixedVector<3>(scale, "scale");
  }
  if (!(s.array() > 0.0).all() || !s.allFinite()) throw InvalidArgument("scale must be positive and finite");
  for (auto& v : mesh->vertices) v = v.cwiseProduct(s);
  return mesh;
}

py::dict objectDict(const SceneObject& o) {
  py::dict d;
  d["name"] = o.name;
  d["type"] = toString(o.shape.type);
  switch (o.shape.type) {
    case ShapeType::Box: d["size"] = Eigen::Vector3d(o.shape.size); break;
    case ShapeType::Sphere: d["radius"] = o.shape.radius; break;
    case ShapeType::Cylinder:
    case ShapeType::Capsule:
      d["radius"] = o.shape.radius;
      d["length"] = o.shape.length;
      break;
    case ShapeType::Mesh: {
      const Mesh& m = *o.shape.mesh;
      RowMatrix v(m.vertices.size(), 3);
      for (std::size_t i = 0; i < m.vertices.size(); ++i) v.row(i) = m.vertices[i].transpose();
      Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> t(m.triangles.size(), 3);
      for (std::size_t i = 0; i < m.triangles.size(); ++i) t.row(i) << m.triangles[i][0], m.triangles[i][1], m.triangles[i][2];
      d["vertices"] = v;
      d["triangles"] = t;
      break;
    }
  }
  d["pose"] = Matrix4R(o.pose.matrix());
  return d;
}

py::tuple boundsTuple(const Eigen::AlignedBox3d& b) {
  return py::make_tuple(Eigen::Vector3d(b.min()), Eigen::Vector3d(b.max()));
}

/// A checker with a lock: Python threads may share one, while the core's checker may not be
/// used by two threads at once. Checks run without the GIL on an immutable snapshot of the
/// scene, re-taken (under the GIL) after each edit, so that another Python thread editing the
/// scene cannot change it under a running check. A copy shares the core checker's model and
/// has its own data and lock, so copies check in parallel.
struct PyChecker {
  PyChecker(RobotHolder r, SceneHolder s, CollisionCheckerOptions o)
      : robot(std::move(r)), scene(std::move(s)), snapshot(std::make_shared<const Scene>(*scene)),
        checker(robot, snapshot, o) {}
  /// Copies under other's lock (a running check may replace its model on a scene edit).
  PyChecker(PyChecker& other, std::lock_guard<std::mutex>&)
      : robot(other.robot), scene(other.scene), snapshot(other.snapshot), checker(other.checker) {}
  RobotHolder robot;
  SceneHolder scene;
  std::shared_ptr<const Scene> snapshot;  // read and replaced under the GIL only
  CollisionChecker checker;
  std::mutex mutex;

  /// Runs f(checker) without the GIL on the current snapshot.
  template <typename F>
  auto run(F&& f) {
    if (snapshot->version() != scene->version()) snapshot = std::make_shared<const Scene>(*scene);
    std::shared_ptr<const Scene> current = snapshot;
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex);
    if (&checker.scene() != current.get()) checker.setScene(current);
    return f(checker);
  }
};

Broadphase broadphaseArg(const std::string& s) {
  if (s == "manager") return Broadphase::Manager;
  if (s == "loop") return Broadphase::AabbLoop;
  throw InvalidArgument("broadphase must be 'manager' or 'loop', got '" + s + "'");
}

/// Points as (M, 3) (or a single (3,) point, flagged by `single`).
RowMatrix pointsArg(const py::object& obj, bool& single) {
  const auto arr = asArray(obj, "points");
  single = arr.ndim() == 1;
  if (single) {
    if (arr.shape(0) != 3) throw InvalidArgument("points must have shape (3,) or (M, 3)");
    RowMatrix p = Eigen::Map<const RowMatrix>(arr.data(), 1, 3);
    requireFinite(p, "points");
    return p;
  }
  RowMatrix p = matrixArg(obj, 3, "points");
  requireFinite(p, "points");
  return p;
}

}  // namespace

void bindWorld(py::module_& m) {
  const auto pos = py::arg("position") = py::none();
  const auto ori = py::arg("orientation") = py::none();
  const auto name = py::arg("name") = py::none();
  const auto pose = py::arg("pose") = py::none();

  py::class_<Scene, SceneHolder>(m, "Scene",
      "The static world: named, posed FCL objects (box, sphere, cylinder, capsule, mesh).\n"
      "Positions in metres; orientations are quaternions (x, y, z, w), normalised when within\n"
      "1e-6 of unit norm; `pose` (4, 4) may replace position/orientation. Add methods return\n"
      "the object's name (generated as '<type>_<k>' when not given).")
      .def(py::init<>())
      .def("add_box", [](Scene& s, const py::object& size, const py::object& p, const py::object& o,
                         const py::object& n, const py::object& T) {
        return s.addBox(fixedVector<3>(size, "size"), poseArgs(p, o, T), nameArg(n));
      }, py::arg("size"), pos, ori, name, pose, "Adds a box of full side lengths `size` (3,), centred on its pose.")
      .def("add_sphere", [](Scene& s, double radius, const py::object& p, const py::object& n, const py::object& T) {
        return s.addSphere(radius, poseArgs(p, py::none(), T), nameArg(n));
      }, py::arg("radius"), pos, name, pose, "Adds a sphere.")
      .def("add_cylinder", [](Scene& s, double radius, double length, const py::object& p, const py::object& o,
                              const py::object& n, const py::object& T) {
        return s.addCylinder(radius, length, poseArgs(p, o, T), nameArg(n));
      }, py::arg("radius"), py::arg("length"), pos, ori, name, pose,
         "Adds a cylinder along its local z axis, centred on its pose.")
      .def("add_capsule", [](Scene& s, double radius, double length, const py::object& p, const py::object& o,
                             const py::object& n, const py::object& T) {
        return s.addCapsule(radius, length, poseArgs(p, o, T), nameArg(n));
      }, py::arg("radius"), py::arg("length"), pos, ori, name, pose,
         "Adds a capsule along its local z axis; `length` excludes the hemispherical caps.")
      .def("add_mesh", [](Scene& s, const py::object& src, const py::object& tris, const py::object& p,
                          const py::object& o, const py::object& scale, const py::object& n, const py::object& T) {
        return s.addMesh(meshArgs(src, tris, scale), poseArgs(p, o, T), nameArg(n));
      }, py::arg("path_or_vertices"), py::arg("triangles") = py::none(), pos, ori,
         py::arg("scale") = 1.0, name, pose,
         "Adds a triangle mesh: a file (.stl binary/ASCII, .obj) or vertices (N, 3) with\n"
         "triangles (M, 3). `scale` (a number or (3,)) multiplies the vertices. Closed meshes\n"
         "are treated as solids by the distance field and the checker.")
      .def("remove", &Scene::remove, py::arg("name"), "Removes an object; ValueError for unknown names.")
      .def("set_pose", [](Scene& s, const std::string& n, const py::object& p, const py::object& o, const py::object& T) {
        if (p.is_none() && o.is_none() && T.is_none()) throw InvalidArgument("set_pose needs position/orientation or pose");
        s.setPose(n, poseArgs(p, o, T));
      }, py::arg("name"), pos, ori, pose, "Moves an object (missing position/orientation default to the origin/identity).")
      .def("object", [](const Scene& s, const std::string& n) { return objectDict(s.object(n)); }, py::arg("name"),
           "The object as a dict: name, type, size or radius/length (or vertices/triangles), pose (4, 4).")
      .def_property_readonly("objects", [](const Scene& s) {
        py::list out;
        for (const auto& o : s.objects()) out.append(objectDict(o));
        return out;
      }, "All objects as dicts (see object()).")
      .def_property_readonly("names", &Scene::names, "Object names in insertion order.")
      .def_property_readonly("version", &Scene::version, "Incremented by every edit.")
      .def("bounds", [](const Scene& s) {
        if (s.empty()) throw InvalidArgument("bounds() of an empty scene: there are no objects");
        return boundsTuple(s.bounds());
      }, "Axis-aligned bounds (lower (3,), upper (3,)) of all objects; ValueError when empty.")
      .def("__len__", &Scene::size)
      .def("__contains__", [](const Scene& s, const std::string& n) { return s.contains(n); })
      .def("__repr__", [](const Scene& s) {
        std::ostringstream os;
        os << "Scene(" << s.size() << " objects";
        std::size_t shown = 0;
        for (const auto& o : s.objects()) {
          if (shown++ == 6) { os << ", ..."; break; }
          os << (shown == 1 ? ": " : ", ") << o.name << " (" << toString(o.shape.type) << ")";
        }
        os << ")";
        return os.str();
      });

  m.def("table_clutter_scene", [](int n, std::uint32_t seed) { return std::make_shared<Scene>(tableClutterScene(n, seed)); },
        py::arg("n_clutter") = 19, py::arg("seed") = 0,
        "The thesis's grasping-in-clutter setting (Sec. 4.1.4): a table (top at z = -0.25 in the\n"
        "WAM base frame) with `n_clutter` seeded boxes and bottles on it; 19 gives 20 objects.");

  py::class_<PyChecker, std::shared_ptr<PyChecker>>(m, "CollisionChecker",
      "FCL collision checks of a robot against a scene and itself. Edits of the scene are seen\n"
      "on the next call. broadphase: 'manager' (FCL dynamic AABB tree, default) or 'loop'.\n"
      "pair_spheres: sphere pre-tests per pair before FCL's narrow phase (same verdicts; False\n"
      "sends every pair whose boxes overlap to FCL, for comparisons).")
      .def(py::init([](RobotHolder robot, SceneHolder scene, const std::string& broadphase, bool self_collision,
                       bool pair_spheres) {
        if (!robot) throw InvalidArgument("robot must be a legible.Robot");
        if (!scene) throw InvalidArgument("scene must be a legible.Scene");
        CollisionCheckerOptions options{broadphaseArg(broadphase), self_collision};
        options.pair_spheres = pair_spheres;
        return std::make_shared<PyChecker>(robot, scene, options);
      }), py::arg("robot"), py::arg("scene"), py::arg("broadphase") = "manager", py::arg("self_collision") = true,
         py::arg("pair_spheres") = true)
      .def("in_collision", [](PyChecker& c, const py::object& q) {
        const Vector v = dynamicVector(q, "q");
        return c.run([&](CollisionChecker& k) { return k.inCollision(v); });
      }, py::arg("q"), "True if configuration q (dof,) collides with the scene or the robot itself.")
      .def("distance", [](PyChecker& c, const py::object& q) {
        const Vector v = dynamicVector(q, "q");
        return c.run([&](CollisionChecker& k) { return k.distance(v).distance; });
      }, py::arg("q"), "Minimum signed distance (m, negative when penetrating) over scene and self pairs;\n"
                       "inf when there is nothing to measure.")
      .def("closest", [](PyChecker& c, const py::object& q) {
        const Vector v = dynamicVector(q, "q");
        const DistanceReport r = c.run([&](CollisionChecker& k) { return k.distance(v); });
        return distanceDict(r);
      }, py::arg("q"), "The closest (or deepest) pair: dict with distance, link, other (object or link\n"
                       "name), self (bool) and points (2, 3): on the link, on the other.")
      .def("in_collision_batch", [](PyChecker& c, const py::object& qs) {
        const RowMatrix Q = matrixArg(qs, c.robot->dof(), "configurations");
        const std::vector<bool> flags = c.run([&](CollisionChecker& k) { return k.inCollisionBatch(Q); });
        py::array_t<bool> out(static_cast<py::ssize_t>(flags.size()));
        for (std::size_t i = 0; i < flags.size(); ++i) out.mutable_at(i) = flags[i];
        return out;
      }, py::arg("configurations"), "One bool per row of configurations (N, dof).")
      .def("check_segment", [](PyChecker& c, const py::object& q0, const py::object& q1, double resolution) {
        const Vector a = dynamicVector(q0, "q0"), b = dynamicVector(q1, "q1");
        const PathCheckReport r = c.run([&](CollisionChecker& k) { return k.checkSegment(a, b, resolution); });
        return pathDict(r);
      }, py::arg("q0"), py::arg("q1"), py::arg("resolution") = 0.01,
         "Checks the straight joint-space segment at `resolution` rad (max-norm step), from q0.\n"
         "Returns dict collision_free, first_colliding_segment, first_colliding_fraction, checks.")
      .def("check_path", [](PyChecker& c, const py::object& traj, double resolution) {
        const RowMatrix T = matrixArg(traj, c.robot->dof(), "trajectory");
        const PathCheckReport r = c.run([&](CollisionChecker& k) { return k.checkPath(T, resolution); });
        return pathDict(r);
      }, py::arg("trajectory"), py::arg("resolution") = 0.01,
         "Checks every waypoint and segment of a trajectory (N, dof); dict as check_segment.")
      .def("path_distance", [](PyChecker& c, const py::object& traj) {
        const RowMatrix T = matrixArg(traj, c.robot->dof(), "trajectory");
        const PathDistanceReport r = c.run([&](CollisionChecker& k) { return k.pathDistance(T); });
        py::dict d = distanceDict(r.closest);
        d["waypoint"] = r.waypoint;
        d["pairs"] = r.pairs;
        d["exact_pairs"] = r.exact_pairs;
        return d;
      }, py::arg("trajectory"),
         "Closest pair over the waypoints of a trajectory (N, dof): min of distance() over the rows,\n"
         "the same value, by branch and bound on covering-sphere and box bounds. Dict as closest()\n"
         "plus waypoint (row, -1 when nothing to measure), pairs and exact_pairs (FCL queries).")
      .def("copy", [](PyChecker& c) {
        std::lock_guard<std::mutex> lock(c.mutex);
        return std::make_shared<PyChecker>(c, lock);
      }, "A checker on the same robot, scene and options that shares this one's FCL model (no\n"
         "geometry rebuilt) and has its own state, for use in another thread.")
      .def("__copy__", [](PyChecker& c) {
        std::lock_guard<std::mutex> lock(c.mutex);
        return std::make_shared<PyChecker>(c, lock);
      })
      .def_property_readonly("num_checks", [](PyChecker& c) {
        std::lock_guard<std::mutex> lock(c.mutex);
        return c.checker.numChecks();
      }, "Configurations checked so far.")
      .def("reset_counters", [](PyChecker& c) {
        std::lock_guard<std::mutex> lock(c.mutex);
        c.checker.resetCounters();
      })
      .def_property_readonly("robot", [](const PyChecker& c) { return c.robot; })
      .def_property_readonly("scene", [](const PyChecker& c) { return c.scene; })
      .def("__repr__", [](const PyChecker& c) {
        std::ostringstream os;
        os << "CollisionChecker(robot=" << c.robot->name() << ", scene objects=" << c.scene->size()
           << ", self pairs=" << c.checker.numSelfPairs() << ", broadphase="
           << (c.checker.options().broadphase == Broadphase::Manager ? "manager" : "loop") << ")";
        return os.str();
      });

  py::class_<DistanceField, std::shared_ptr<DistanceField>>(m, "DistanceField",
      "Voxel signed distance field of a scene (exact analytic distances of primitives sampled\n"
      "at the nodes, meshes through an exact Euclidean distance transform), with trilinear\n"
      "interpolation and the gradient of the interpolant. Outside the grid: value at the\n"
      "nearest grid point plus the distance to the grid box. bounds=(lower, upper), or None for\n"
      "the scene's bounds padded by 0.3 m.")
      .def(py::init([](const Scene& scene, const py::object& bounds, double resolution) {
        Eigen::AlignedBox3d box;
        if (bounds.is_none()) {
          if (scene.empty()) throw InvalidArgument("bounds are required for an empty scene");
          box = scene.bounds();
          box.min().array() -= 0.3;
          box.max().array() += 0.3;
        } else {
          py::sequence seq;
          try {
            seq = bounds.cast<py::sequence>();
          } catch (const py::cast_error&) {
            throw InvalidArgument("bounds must be (lower (3,), upper (3,))");
          }
          if (py::len(seq) != 2) throw InvalidArgument("bounds must be (lower (3,), upper (3,))");
          box = Eigen::AlignedBox3d(fixedVector<3>(seq[0], "bounds[0]"), fixedVector<3>(seq[1], "bounds[1]"));
        }
        const Scene snapshot = scene;  // the build runs without the GIL: read a copy
        py::gil_scoped_release release;
        return std::make_shared<DistanceField>(snapshot, box, resolution);
      }), py::arg("scene"), py::arg("bounds") = py::none(), py::arg("resolution") = 0.02)
      .def("value", [](const DistanceField& f, const py::object& points) -> py::object {
        bool single = false;
        const RowMatrix P = pointsArg(points, single);
        Vector out(P.rows());
        {
          py::gil_scoped_release release;
          for (Eigen::Index i = 0; i < P.rows(); ++i) out[i] = f.value(P.row(i).transpose());
        }
        if (single) return py::float_(out[0]);
        return py::cast(out);
      }, py::arg("points"), "Signed distance at points (M, 3) -> (M,), or at one point (3,) -> float.")
      .def("gradient", [](const DistanceField& f, const py::object& points) -> py::object {
        bool single = false;
        const RowMatrix P = pointsArg(points, single);
        RowMatrix g(P.rows(), 3);
        {
          py::gil_scoped_release release;
          Eigen::Vector3d gi;
          for (Eigen::Index i = 0; i < P.rows(); ++i) {
            f.valueAndGradient(P.row(i).transpose(), gi);
            g.row(i) = gi.transpose();
          }
        }
        if (single) return py::cast(Eigen::Vector3d(g.row(0).transpose()));
        return py::cast(g);
      }, py::arg("points"), "Gradient at points (M, 3) -> (M, 3), or at one point (3,) -> (3,).")
      .def("value_and_gradient", [](const DistanceField& f, const py::object& points) -> py::tuple {
        bool single = false;
        const RowMatrix P = pointsArg(points, single);
        Vector v(P.rows());
        RowMatrix g(P.rows(), 3);
        {
          py::gil_scoped_release release;
          Eigen::Vector3d gi;
          for (Eigen::Index i = 0; i < P.rows(); ++i) {
            v[i] = f.valueAndGradient(P.row(i).transpose(), gi);
            g.row(i) = gi.transpose();
          }
        }
        if (single) return py::make_tuple(v[0], Eigen::Vector3d(g.row(0).transpose()));
        return py::make_tuple(v, g);
      }, py::arg("points"), "(values, gradients) as value() and gradient().")
      .def_property_readonly("bounds", [](const DistanceField& f) { return boundsTuple(f.bounds()); },
                             "The grid's box (lower, upper): the requested one rounded up to whole voxels.")
      .def_property_readonly("resolution", &DistanceField::resolution, "Voxel size in metres.")
      .def_property_readonly("shape", [](const DistanceField& f) {
        const auto n = f.gridSize();
        return py::make_tuple(n[0], n[1], n[2]);
      }, "Number of grid nodes along x, y, z.")
      .def_property_readonly("build_time", &DistanceField::buildSeconds, "Seconds spent building the field.")
      .def("__repr__", [](const DistanceField& f) {
        std::ostringstream os;
        const auto n = f.gridSize();
        os << "DistanceField(shape=(" << n[0] << ", " << n[1] << ", " << n[2] << "), resolution="
           << f.resolution() << ", lower=(" << f.bounds().min().transpose() << "), upper=("
           << f.bounds().max().transpose() << "))";
        return os.str();
      });
}

}  // namespace legible::python
