// Robot models, built-in robots and inverse kinematics: legible.Robot, legible.IkResult and the
// module functions point_robot / planar_arm / wam7 (wrapped by python/legible/robots.py).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.hpp"
#include "conversions.hpp"
#include "legible/robot/builtin_robots.hpp"
#include "legible/robot/inverse_kinematics.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/robot/srdf.hpp"

namespace py = pybind11;

namespace legible::python {
namespace {

RobotHolder hold(RobotModelPtr p) { return std::const_pointer_cast<RobotModel>(std::move(p)); }

// Configurations arrive as any array-like; reshape and validate before touching memory.
Vector toConfiguration(const RobotModel& model, const py::object& q, const char* arg) {
  const auto arr = realArray(q, arg);
  if (!arr) throw InvalidArgument(std::string(arg) + " must be an array of numbers");
  if (arr.ndim() != 1)
    throw InvalidArgument(std::string(arg) + " must be 1-D with " + std::to_string(model.dof()) +
                          " entries, got " + std::to_string(arr.ndim()) + " dimensions");
  Vector v = Eigen::Map<const Vector>(arr.data(), arr.shape(0));
  model.checkConfiguration(v, arg, false);
  return v;
}

int linkArg(const RobotModel& model, const py::object& link) {
  if (link.is_none()) return model.tips()[0];
  if (py::isinstance<py::str>(link)) return model.linkIndex(link.cast<std::string>());
  if (py::isinstance<py::int_>(link)) {
    const std::string range = "link index must lie in [0, " + std::to_string(model.numLinks()) + ")";
    long long i = -1;
    try {
      i = link.cast<long long>();
    } catch (const py::cast_error&) {
      throw InvalidArgument(range + ", got " + py::repr(link).cast<std::string>());
    }
    if (i < 0 || i >= model.numLinks()) throw InvalidArgument(range + ", got " + std::to_string(i));
    return static_cast<int>(i);
  }
  throw InvalidArgument("link must be a link name (str) or index (int)");
}

int tipArg(const RobotModel& model, int tip) {
  const int n = static_cast<int>(model.tips().size());
  if (tip < 0 || tip >= n)
    throw InvalidArgument("tip must lie in [0, " + std::to_string(n) + "), got " + std::to_string(tip));
  return model.tips()[tip];
}

Matrix4R toMatrix(const Pose& T) { return T.matrix(); }

std::vector<std::string> stringList(const py::object& obj, const char* arg) {
  if (obj.is_none()) return {};
  if (py::isinstance<py::str>(obj)) return {obj.cast<std::string>()};
  try {
    return obj.cast<std::vector<std::string>>();
  } catch (const py::cast_error&) {
    throw InvalidArgument(std::string(arg) + " must be a string or a list of strings");
  }
}

BodySphere sphereArg(const py::handle& center, const py::handle& radius, const std::string& arg) {
  const auto c = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(center);
  if (!c || c.size() != 3) throw InvalidArgument(arg + " center must have 3 entries");
  BodySphere s;
  s.center = Eigen::Map<const Eigen::Vector3d>(c.data());
  s.radius = radius.cast<double>();
  return s;
}

// body_spheres: {link: (K, 4) array of x, y, z, r} or a list of (link, center, radius).
std::vector<std::pair<std::string, BodySphere>> bodySpheresArg(const py::object& obj) {
  std::vector<std::pair<std::string, BodySphere>> out;
  if (obj.is_none()) return out;
  if (py::isinstance<py::dict>(obj)) {
    for (auto item : obj.cast<py::dict>()) {
      const std::string link = item.first.cast<std::string>();
      const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(item.second);
      if (!arr) throw InvalidArgument("body_spheres['" + link + "'] must be an array");
      if (arr.ndim() == 1 && arr.shape(0) == 4) {
        out.push_back({link, BodySphere{-1, Eigen::Vector3d(arr.at(0), arr.at(1), arr.at(2)), arr.at(3)}});
        continue;
      }
      if (arr.ndim() != 2 || arr.shape(1) != 4)
        throw InvalidArgument("body_spheres['" + link + "'] must have shape (K, 4): x, y, z, radius");
      for (py::ssize_t k = 0; k < arr.shape(0); ++k)
        out.push_back({link, BodySphere{-1, Eigen::Vector3d(arr.at(k, 0), arr.at(k, 1), arr.at(k, 2)), arr.at(k, 3)}});
    }
    return out;
  }
  std::size_t k = 0;
  for (auto item : obj) {
    const std::string arg = "body_spheres[" + std::to_string(k++) + "]";
    const auto t = py::reinterpret_borrow<py::sequence>(item);
    if (!py::isinstance<py::sequence>(item) || py::len(t) != 3)
      throw InvalidArgument(arg + " must be (link, center, radius)");
    out.push_back({t[0].cast<std::string>(), sphereArg(t[1], t[2], arg)});
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> pairsArg(const py::object& obj) {
  std::vector<std::pair<std::string, std::string>> out;
  if (obj.is_none()) return out;
  try {
    return obj.cast<std::vector<std::pair<std::string, std::string>>>();
  } catch (const py::cast_error&) {
    throw InvalidArgument("disabled_collision_pairs must be a list of (link, link) name pairs");
  }
}

RobotHolder fromUrdf(const py::object& source, const py::object& base, const py::object& tip,
                     const py::object& tips, const py::object& package_dirs,
                     const py::object& disabled_pairs, const py::object& body_spheres,
                     double sphere_spacing, const py::object& srdf, const py::object& group) {
  // Paths may be str or os.PathLike; XML text is a str starting with '<'.
  const auto text = [](const py::object& obj, const char* arg) {
    if (!py::isinstance<py::str>(obj) && !py::hasattr(obj, "__fspath__"))
      throw InvalidArgument(std::string(arg) + " must be a file path or XML text (str)");
    return py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
  };
  const std::string path_or_xml = text(source, "path_or_xml");
  std::vector<std::string> tip_names;
  if (!tip.is_none() && !tips.is_none()) throw InvalidArgument("give tip or tips, not both");
  if (!tip.is_none()) tip_names = {tip.cast<std::string>()};
  if (!tips.is_none()) tip_names = stringList(tips, "tips");
  const std::string base_name = base.is_none() ? std::string() : base.cast<std::string>();
  const std::string group_name = group.is_none() ? std::string() : group.cast<std::string>();
  if (!group.is_none() && srdf.is_none()) throw InvalidArgument("group names an SRDF group: give srdf too");
  if (group_name.empty() && base_name.empty()) throw InvalidArgument("base (a link name) is required, or an SRDF group");
  if (group_name.empty() && tip_names.empty())
    throw InvalidArgument("tip (a link name) or tips (a list of names) is required, or an SRDF group");
  RobotModelOptions opt;
  opt.package_dirs = stringList(package_dirs, "package_dirs");
  opt.disabled_collision_pairs = pairsArg(disabled_pairs);
  opt.body_spheres = bodySpheresArg(body_spheres);
  opt.sphere_spacing = sphere_spacing;
  if (!srdf.is_none()) {
    const std::string srdf_text = text(srdf, "srdf");
    py::gil_scoped_release release;
    return std::make_shared<RobotModel>(robotModelWithSrdf(path_or_xml, srdf_text, group_name, base_name, tip_names, opt));
  }
  const bool is_xml = path_or_xml.find_first_not_of(" \t\r\n") != std::string::npos &&
                      path_or_xml[path_or_xml.find_first_not_of(" \t\r\n")] == '<';
  py::gil_scoped_release release;
  if (is_xml)
    return std::make_shared<RobotModel>(RobotModel::fromUrdfString(path_or_xml, base_name, tip_names, opt));
  return std::make_shared<RobotModel>(RobotModel::fromUrdfFile(path_or_xml, base_name, tip_names, opt));
}

RowMatrix spheresAt(const RobotModel& model, const py::object& q) {
  const auto& spheres = model.bodySpheres();
  RowMatrix out(spheres.size(), 4);
  KinematicsData data(model);
  if (!q.is_none()) forwardKinematics(model, data, toConfiguration(model, q, "q"));
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const auto& s = spheres[k];
    const Eigen::Vector3d c = q.is_none() ? s.center : Eigen::Vector3d(data.link_poses[s.link] * s.center);
    out.row(k) << c.x(), c.y(), c.z(), s.radius;
  }
  return out;
}

py::list collisionGeometry(const RobotModel& model) {
  py::list out;
  for (const auto& g : model.collisionGeometry()) {
    py::dict d;
    d["link"] = model.links()[g.link].name;
    d["type"] = toString(g.shape.type);
    switch (g.shape.type) {
      case ShapeType::Box: d["size"] = Eigen::Vector3d(g.shape.size); break;
      case ShapeType::Sphere: d["radius"] = g.shape.radius; break;
      case ShapeType::Cylinder:
      case ShapeType::Capsule:
        d["radius"] = g.shape.radius;
        d["length"] = g.shape.length;
        break;
      case ShapeType::Mesh: {
        const Mesh& mesh = *g.shape.mesh;
        RowMatrix v(mesh.vertices.size(), 3);
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i) v.row(i) = mesh.vertices[i].transpose();
        Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> t(mesh.triangles.size(), 3);
        for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
          t.row(i) << mesh.triangles[i][0], mesh.triangles[i][1], mesh.triangles[i][2];
        d["vertices"] = v;
        d["triangles"] = t;
        break;
      }
    }
    d["origin"] = toMatrix(g.origin);
    out.append(d);
  }
  return out;
}

std::string robotRepr(const RobotModel& m) {
  std::ostringstream s;
  s << "Robot(name='" << m.name() << "', dof=" << m.dof() << ", base='" << m.links()[0].name << "', tips=[";
  for (std::size_t i = 0; i < m.tips().size(); ++i) s << (i ? ", '" : "'") << m.links()[m.tips()[i]].name << "'";
  s << "], links=" << m.numLinks() << ", body_spheres=" << m.bodySpheres().size() << ")";
  return s.str();
}

}  // namespace

void bindRobot(py::module_& m) {
  py::class_<IkResult>(m, "IkResult",
                       "Outcome of Robot.ik: q, success, position_error (m), orientation_error "
                       "(rad), iterations, attempts. Unpacks as (q, success).")
      .def_readonly("success", &IkResult::success)
      .def_property_readonly("q", [](const IkResult& r) { return r.q; })
      .def_readonly("position_error", &IkResult::position_error)
      .def_readonly("orientation_error", &IkResult::orientation_error)
      .def_readonly("iterations", &IkResult::iterations)
      .def_readonly("attempts", &IkResult::attempts)
      .def_readonly("time_limit_reached", &IkResult::time_limit_reached)
      .def("__iter__", [](const IkResult& r) { return py::iter(py::make_tuple(r.q, r.success)); })
      .def("__bool__", [](const IkResult& r) { return r.success; })
      .def("__repr__", [](const IkResult& r) {
        std::ostringstream s;
        s << "IkResult(success=" << (r.success ? "True" : "False") << ", position_error=" << r.position_error
          << ", orientation_error=" << r.orientation_error << ", iterations=" << r.iterations
          << ", attempts=" << r.attempts << ")";
        return s.str();
      });

  py::class_<RobotModel, RobotHolder>(m, "Robot",
      "An immutable robot model: the chains of a URDF from a base link to one or more tip links,\n"
      "with joint limits, collision geometry and body spheres. Poses are in the base frame.")
      .def_static("from_urdf", &fromUrdf, py::arg("path_or_xml"), py::arg("base") = py::none(),
                  py::arg("tip") = py::none(), py::arg("tips") = py::none(), py::arg("package_dirs") = py::none(),
                  py::arg("disabled_collision_pairs") = py::none(), py::arg("body_spheres") = py::none(),
                  py::arg("sphere_spacing") = 1.0, py::arg("srdf") = py::none(), py::arg("group") = py::none(),
                  "Loads a URDF file, or URDF text when the string starts with '<'. `tip` names one\n"
                  "tip link, `tips` several (one tree, e.g. two arms). package_dirs resolve\n"
                  "package://NAME/... meshes; disabled_collision_pairs lists (link, link) pairs never\n"
                  "checked for self-collision; body_spheres ({link: (K,4) x,y,z,r} or [(link, center,\n"
                  "radius)]) replaces the spheres derived from the collision shapes. srdf (a path or\n"
                  "SRDF text) adds its disabled collision pairs and its group states (named_states);\n"
                  "group= picks the chains of an SRDF planning group instead of base/tip. Raises\n"
                  "ModelError for malformed URDF/SRDF or bad links, FileError for unreadable files.")
      .def_property_readonly("dof", &RobotModel::dof, "Number of actuated joints.")
      .def_property_readonly("name", &RobotModel::name, "The URDF robot name.")
      .def_property_readonly("joint_names", &RobotModel::jointNames, "Joint names in configuration order.")
      .def_property_readonly("link_names", &RobotModel::linkNames, "Links of the model, parents first.")
      .def("link_index", [](const RobotModel& r, const std::string& name) { return r.linkIndex(name); },
           py::arg("name"), "Index of a link in link_names; raises ModelError listing known links.")
      .def_property_readonly("base_link", [](const RobotModel& r) { return r.links()[0].name; })
      .def_property_readonly("tip_links", [](const RobotModel& r) {
        std::vector<std::string> names;
        for (int t : r.tips()) names.push_back(r.links()[t].name);
        return names;
      }, "Names of the tip links, in the order given.")
      .def_property_readonly("joint_limits", [](const RobotModel& r) {
        return py::make_tuple(r.lowerLimits(), r.upperLimits());
      }, "(lower, upper) arrays; continuous joints have -inf / inf.")
      .def_property_readonly("velocity_limits", [](const RobotModel& r) {
        Vector v(r.dof());
        for (int i = 0; i < r.dof(); ++i) v[i] = r.joints()[i].velocity;
        return v;
      }, "Per-joint velocity limits from the URDF (rad/s or m/s); inf where the URDF gives none.")
      .def_property_readonly("effort_limits", [](const RobotModel& r) {
        Vector v(r.dof());
        for (int i = 0; i < r.dof(); ++i) v[i] = r.joints()[i].effort;
        return v;
      }, "Per-joint effort limits from the URDF (N m or N); inf where the URDF gives none.")
      .def("fk", [](const RobotModel& r, const py::object& q, int tip) {
        KinematicsData data(r);
        forwardKinematics(r, data, toConfiguration(r, q, "q"));
        return toMatrix(data.link_poses[tipArg(r, tip)]);
      }, py::arg("q"), py::arg("tip") = 0, "Pose (4, 4) of tip number `tip` at configuration q.")
      .def("link_pose", [](const RobotModel& r, const py::object& q, const py::object& link) {
        KinematicsData data(r);
        const int l = linkArg(r, link);
        forwardKinematics(r, data, toConfiguration(r, q, "q"));
        return toMatrix(data.link_poses[l]);
      }, py::arg("q"), py::arg("link"), "Pose (4, 4) of a link (name or index) at q.")
      .def("link_poses", [](const RobotModel& r, const py::object& q) {
        KinematicsData data(r);
        forwardKinematics(r, data, toConfiguration(r, q, "q"));
        py::array_t<double> out({r.numLinks(), 4, 4});
        auto v = out.mutable_unchecked<3>();
        for (int l = 0; l < r.numLinks(); ++l)
          for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) v(l, i, j) = data.link_poses[l].matrix()(i, j);
        return out;
      }, py::arg("q"), "Poses (n_links, 4, 4) of all links, in link_names order.")
      .def("jacobian", [](const RobotModel& r, const py::object& q, const py::object& link,
                          const py::object& point) -> RowMatrix {
        KinematicsData data(r);
        const int l = linkArg(r, link);
        forwardKinematics(r, data, toConfiguration(r, q, "q"));
        if (point.is_none()) {
          Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, r.dof());
          frameJacobian(r, data, l, J);
          return J;
        }
        const auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(point);
        if (!p || p.size() != 3) throw InvalidArgument("point must have 3 entries (world coordinates)");
        Eigen::Vector3d pw = Eigen::Map<const Eigen::Vector3d>(p.data());
        requireFinite(pw, "point");
        Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, r.dof());
        pointJacobian(r, data, l, pw, J);
        return J;
      }, py::arg("q"), py::arg("link") = py::none(), py::arg("point") = py::none(),
         "Geometric Jacobian in the base frame. Without `point`: (6, dof), linear velocity of the\n"
         "link origin then angular velocity. With `point` (3,) in world coordinates, rigidly on\n"
         "the link: its (3, dof) positional Jacobian. `link` defaults to the first tip.")
      .def("body_spheres", &spheresAt, py::arg("q") = py::none(),
           "Body spheres (M, 4): centre x, y, z and radius; centres in the world at q, or in their\n"
           "link frames when q is None.")
      .def_property_readonly("body_sphere_links", [](const RobotModel& r) {
        std::vector<std::string> names;
        for (const auto& s : r.bodySpheres()) names.push_back(r.links()[s.link].name);
        return names;
      }, "Link name of each body sphere.")
      .def_property_readonly("collision_geometry", &collisionGeometry,
           "Collision shapes: dicts with link, type (box/sphere/cylinder/mesh), size or radius\n"
           "and length (or vertices and triangles), and origin (4, 4) in the link frame.")
      .def_property_readonly("named_states", [](const RobotModel& r) {
        py::dict out;
        for (const auto& [name, q] : r.namedStates()) out[py::str(name)] = q;
        return out;
      }, "Named configurations {name: (dof,) array} from the SRDF's group states (empty without SRDF).")
      .def("self_collision_disabled", [](const RobotModel& r, const py::object& a, const py::object& b) {
        return r.selfCollisionDisabled(linkArg(r, a), linkArg(r, b));
      }, py::arg("link_a"), py::arg("link_b"), "True if self-collision between two links is not checked.")
      .def("check_configuration", [](const RobotModel& r, const py::object& q, bool check_limits) {
        r.checkConfiguration(toConfiguration(r, q, "q"), "q", check_limits);
      }, py::arg("q"), py::arg("check_limits") = true,
         "Raises InvalidArgumentError unless q has dof finite entries within the limits.")
      .def("ik", [](const RobotModel& r, const py::object& pose, bool position_only, std::uint64_t seed,
                    int restarts, const py::object& q0, int tip, double position_tolerance,
                    double orientation_tolerance, int max_iterations, double time_limit) {
        IkOptions opt;
        Pose target = Pose::Identity();
        const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pose);
        if (arr && arr.ndim() == 1 && arr.shape(0) == 3) {
          target.translation() = Eigen::Map<const Eigen::Vector3d>(arr.data());
          requireFinite(target.translation(), "pose");
          position_only = true;
        } else {
          target = toPose(pose, "pose");
        }
        opt.position_only = position_only;
        opt.seed = seed;
        opt.max_restarts = restarts;
        opt.tip = tip;
        opt.position_tolerance = position_tolerance;
        opt.orientation_tolerance = orientation_tolerance;
        opt.max_iterations = max_iterations;
        opt.time_limit = time_limit;
        if (!q0.is_none()) opt.initial_guess = toConfiguration(r, q0, "q0");
        py::gil_scoped_release release;
        return solveIk(r, target, opt);
      }, py::arg("pose"), py::arg("position_only") = false, py::arg("seed") = 0, py::arg("restarts") = 20,
         py::arg("q0") = py::none(), py::arg("tip") = 0, py::arg("position_tolerance") = 1e-5,
         py::arg("orientation_tolerance") = 1e-4, py::arg("max_iterations") = 150, py::arg("time_limit") = 0.0,
         "Inverse kinematics of tip `tip` for a (4, 4) pose (or a (3,) position, which implies\n"
         "position_only): damped least squares within the joint limits, started at q0 (or the\n"
         "middle of the limits) and then at `restarts` random configurations drawn from a\n"
         "generator seeded with `seed`, within `time_limit` seconds of wall time (0: no limit; the best\n"
         "configuration so far comes back, time_limit_reached set). Returns an IkResult (unpacks as q, success).")
      .def("__repr__", &robotRepr);

  m.def("point_robot", [](int dim, double radius, double bound) { return hold(robots::pointRobot(dim, radius, bound)); },
        py::arg("dim") = 2, py::arg("radius") = 0.05, py::arg("bound") = 10.0,
        "A point robot in 2-D or 3-D: prismatic x, y(, z) joints within [-bound, bound], one sphere.");
  m.def("planar_arm", [](const std::vector<double>& lengths, double radius) {
          return hold(robots::planarArm(lengths, radius));
        }, py::arg("link_lengths"), py::arg("link_radius") = 0.03,
        "A planar arm of revolute z joints (limits [-pi, pi]) with cylinder links of the given lengths.");
  m.def("wam7", [] { return hold(robots::wam7()); }, "The project's 7-DOF Barrett WAM (tip wam_hand).");
  m.def("point_robot_urdf", &robots::pointRobotUrdf, py::arg("dim") = 2, py::arg("radius") = 0.05,
        py::arg("bound") = 10.0, "URDF text of point_robot.");
  m.def("planar_arm_urdf", &robots::planarArmUrdf, py::arg("link_lengths"), py::arg("link_radius") = 0.03,
        "URDF text of planar_arm.");
}

}  // namespace legible::python
