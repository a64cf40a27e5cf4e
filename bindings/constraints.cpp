// Trajectory-wide constraints, goal regions and the projection step rules (thesis §4.2); they
// are solved by legible.plan / legible.chomp (bindings/chomp.cpp).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.hpp"
#include "conversions.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/chomp/goal_region_choice.hpp"
#include "legible/constraints/discrete_goal_set.hpp"
#include "legible/constraints/goal_region.hpp"
#include "legible/constraints/goal_set.hpp"
#include "legible/constraints/joint_limit_constraint.hpp"
#include "legible/constraints/kkt_projection_step.hpp"
#include "legible/constraints/linear_constraint.hpp"
#include "legible/norms/metric.hpp"
#include "legible/constraints/path_constraints.hpp"

namespace py = pybind11;

namespace legible::python {
namespace {

/// A (4, 4) pose, or the identity for None.
Pose poseArg(const py::object& obj, const char* arg) {
  return obj.is_none() ? Pose::Identity() : toPose(obj, arg);
}

Eigen::Vector3d vec3(const py::object& obj, const char* arg) {
  return toVector(obj, arg, 3);
}

Pose tipOffsetArg(const py::object& obj) {
  if (obj.is_none()) return Pose::Identity();
  const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (arr && arr.ndim() == 1) {
    Pose T = Pose::Identity();
    T.translation() = vec3(obj, "tip_offset");
    return T;
  }
  return poseArg(obj, "tip_offset");
}

Matrix4R matrix(const Pose& T) { return T.matrix(); }

RegionBounds boundsArg(const py::object& obj) {
  const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!arr || arr.ndim() != 2 || arr.shape(0) != 6 || arr.shape(1) != 2)
    throw InvalidArgument("bounds must have shape (6, 2): rows x y z roll pitch yaw, columns lo hi");
  RegionBounds b;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 2; ++j) b(i, j) = arr.at(i, j);
  return b;
}

std::string robotName(const Constraint& c) {
  return c.robotModel() ? " on robot '" + c.robotModel()->name() + "'" : std::string();
}

FreeRows layout(const RowMatrix& t, bool free_goal) {
  if (t.rows() < 3) throw InvalidArgument("trajectory must have at least 3 waypoints");
  return FreeRows::of(t, free_goal);
}

py::dict reportDict(const ProjectionReport& r) {
  py::dict d;
  d["feasible"] = r.feasible;
  d["linearised_residual"] = r.linearised_residual;
  d["rows"] = r.rows;
  d["active_rows"] = r.active_rows;
  d["active_inequalities"] = r.active_inequalities;
  d["passes"] = r.passes;
  d["max_multiplier"] = r.max_multiplier;
  return d;
}

// One projection step from Python, (trajectory, gradient) -> delta, in a fresh workspace
// (the rules are stateless; a Python call is one step of its own).
template <typename Rule>
RowMatrix stepFromPython(const Rule& rule, const py::object& traj, const py::object& grad,
                         const Metric& metric, double eta, bool free_goal, StepWorkspace& workspace) {
  const RowMatrix t = toMatrix(traj, "trajectory");
  const RowMatrix g = toMatrix(grad, "gradient");
  if (g.rows() != t.rows() || g.cols() != t.cols())
    throw InvalidArgument("gradient must have the trajectory's shape");
  const FreeRows free = layout(t, free_goal);
  RowMatrix delta;
  py::gil_scoped_release release;
  rule.step(StepContext{t, g, metric, eta, free.first, free.last}, delta, workspace);
  return delta;
}

}  // namespace

void bindConstraints(py::module_& m) {
  py::enum_<ConstraintKind>(m, "ConstraintKind", "Row kind: EQUALITY (h = 0) or INEQUALITY (h <= 0).")
      .value("EQUALITY", ConstraintKind::Equality)
      .value("INEQUALITY", ConstraintKind::Inequality);

  py::class_<Constraint, std::shared_ptr<Constraint>>(
      m, "Constraint",
      "A trajectory-wide constraint H[xi] (thesis Eq. 4.13): rows h(xi) = 0 or h(xi) <= 0 over the "
      "free waypoints, with a sparse Jacobian.")
      .def_property_readonly("name", &Constraint::name)
      .def("size", [](const Constraint& c, int rows, int dof, bool free_goal) {
             FreeRows f; f.rows = rows; f.dof = dof; f.first = 1; f.last = free_goal ? rows - 1 : rows - 2;
             f.check();
             return c.size(f);
           }, py::arg("n_waypoints"), py::arg("dof"), py::arg("free_goal") = false,
           "Number of rows for an (n_waypoints, dof) trajectory.")
      .def("value", [](Constraint& c, const py::object& traj, bool free_goal) {
             const RowMatrix t = toMatrix(traj, "trajectory");
             ConstraintBlock b;
             c.evaluate(t, layout(t, free_goal), b);
             return b.value;
           }, py::arg("trajectory"), py::arg("free_goal") = false, "h(xi), one entry per row.")
      .def("kinds", [](Constraint& c, const py::object& traj, bool free_goal) {
             const RowMatrix t = toMatrix(traj, "trajectory");
             ConstraintBlock b;
             c.evaluate(t, layout(t, free_goal), b);
             return b.kind;
           }, py::arg("trajectory"), py::arg("free_goal") = false, "Kind of every row.")
      .def("jacobian", [](Constraint& c, const py::object& traj, bool free_goal) {
             const RowMatrix t = toMatrix(traj, "trajectory");
             return RowMatrix(Eigen::MatrixXd(constraintJacobian(c, t, layout(t, free_goal))));
           }, py::arg("trajectory"), py::arg("free_goal") = false,
           "Dense copy of B (k, n_free * dof); column (i - 1) * dof + j is waypoint i, joint j.")
      .def("violation", [](Constraint& c, const py::object& traj, bool free_goal) {
             const RowMatrix t = toMatrix(traj, "trajectory");
             ConstraintBlock b;
             c.evaluate(t, layout(t, free_goal), b);
             return constraintViolation(b);
           }, py::arg("trajectory"), py::arg("free_goal") = false,
           "max |h| over equalities and max(h, 0) over inequalities.")
      .def("__repr__", [](const Constraint& c) { return "<legible.Constraint '" + c.name() + "'" + robotName(c) + ">"; });

  py::class_<JointLimitConstraint, Constraint, std::shared_ptr<JointLimitConstraint>>(
      m, "JointLimitConstraint", "Joint limits as hard inequalities on every free waypoint.")
      .def(py::init([](const py::object& lower, const py::object& upper) {
             return std::make_shared<JointLimitConstraint>(toVector(lower, "lower", -1, true), toVector(upper, "upper", -1, true));
           }), py::arg("lower"), py::arg("upper"))
      .def_property_readonly("lower", &JointLimitConstraint::lower)
      .def_property_readonly("upper", &JointLimitConstraint::upper);

  py::class_<LinearConstraint, Constraint, std::shared_ptr<LinearConstraint>>(
      m, "LinearConstraint", "h = G x - c over the free variables x (row-major waypoint order).")
      .def(py::init([](const py::object& G, const py::object& c, bool inequality) {
             const RowMatrix g = toMatrix(G, "G");
             return std::make_shared<LinearConstraint>(g.sparseView(), toVector(c, "c"),
                 inequality ? ConstraintKind::Inequality : ConstraintKind::Equality);
           }), py::arg("G"), py::arg("c"), py::arg("inequality") = false);

  py::class_<OrientationConstraint, Constraint, std::shared_ptr<OrientationConstraint>>(
      m, "OrientationConstraint",
      "Keeps R_tip * tip_axis along world_axis at every free waypoint (2 rows each; Fig. 4.13).")
      .def(py::init([](const RobotHolder& robot, const py::object& tip_axis, const py::object& world_axis,
                       const std::string& link) {
             return std::make_shared<OrientationConstraint>(robot, vec3(tip_axis, "tip_axis"),
                                                            vec3(world_axis, "world_axis"), link);
           }), py::arg("robot"), py::arg("tip_axis") = Eigen::Vector3d(0, 0, 1),
           py::arg("world_axis") = Eigen::Vector3d(0, 0, 1), py::arg("link") = "")
      .def_property_readonly("tip_axis", &OrientationConstraint::tipAxis)
      .def_property_readonly("world_axis", &OrientationConstraint::worldAxis);

  py::class_<PlaneConstraint, Constraint, std::shared_ptr<PlaneConstraint>>(
      m, "PlaneConstraint", "Keeps a tip point on the plane normal . (p - point) = 0.")
      .def(py::init([](const RobotHolder& robot, const py::object& point, const py::object& normal,
                       const std::string& link, const py::object& offset) {
             return std::make_shared<PlaneConstraint>(robot, vec3(point, "point"), vec3(normal, "normal"), link,
                                                      offset.is_none() ? Eigen::Vector3d::Zero() : vec3(offset, "tip_offset"));
           }), py::arg("robot"), py::arg("point"), py::arg("normal"), py::arg("link") = "",
           py::arg("tip_offset") = py::none());

  py::class_<LineConstraint, Constraint, std::shared_ptr<LineConstraint>>(
      m, "LineConstraint", "Keeps a tip point on the line through point along direction.")
      .def(py::init([](const RobotHolder& robot, const py::object& point, const py::object& direction,
                       const std::string& link, const py::object& offset) {
             return std::make_shared<LineConstraint>(robot, vec3(point, "point"), vec3(direction, "direction"), link,
                                                     offset.is_none() ? Eigen::Vector3d::Zero() : vec3(offset, "tip_offset"));
           }), py::arg("robot"), py::arg("point"), py::arg("direction"), py::arg("link") = "",
           py::arg("tip_offset") = py::none());

  py::class_<RelativeTransformConstraint, Constraint, std::shared_ptr<RelativeTransformConstraint>>(
      m, "RelativeTransformConstraint",
      "Keeps the pose of link_b in link_a fixed (6 rows per waypoint; bimanual carrying).")
      .def(py::init([](const RobotHolder& robot, const std::string& a, const std::string& b,
                       const py::object& relative) {
             return std::make_shared<RelativeTransformConstraint>(robot, a, b, poseArg(relative, "relative"));
           }), py::arg("robot"), py::arg("link_a"), py::arg("link_b"), py::arg("relative"))
      .def_static("relative_at", [](const RobotHolder& robot, const std::string& a, const std::string& b,
                                    const py::object& q) {
             return matrix(RelativeTransformConstraint::relativeAt(robot, a, b, toVector(q, "q")));
           }, py::arg("robot"), py::arg("link_a"), py::arg("link_b"), py::arg("q"),
           "The (4, 4) pose of link_b in link_a at configuration q.");

  py::class_<GoalRegion>(m, "GoalRegion",
                         "A TSR-like tip goal region: pose (4, 4), bounds (6, 2) on x y z roll pitch "
                         "yaw in the region frame, and the tip offset (4, 4) from that frame.")
      .def(py::init([](const py::object& pose, const py::object& bounds, const py::object& offset) {
             GoalRegion r;
             r.pose = poseArg(pose, "pose");
             r.bounds = boundsArg(bounds);
             r.offset = poseArg(offset, "offset");
             r.validate();
             return r;
           }), py::arg("pose"), py::arg("bounds"), py::arg("offset") = py::none())
      .def_property_readonly("pose", [](const GoalRegion& r) { return matrix(r.pose); })
      .def_property_readonly("bounds", [](const GoalRegion& r) { return Eigen::Matrix<double, 6, 2, Eigen::RowMajor>(r.bounds); })
      .def_property_readonly("offset", [](const GoalRegion& r) { return matrix(r.offset); })
      .def_property_readonly("empty", &GoalRegion::empty, "True if some lower bound exceeds its upper bound.")
      .def("contains", [](const GoalRegion& r, const py::object& tip, double tol) {
             return r.contains(poseArg(tip, "tip_pose"), tol);
           }, py::arg("tip_pose"), py::arg("tolerance") = 1e-6)
      .def("distance", [](const GoalRegion& r, const py::object& tip) { return r.distance(poseArg(tip, "tip_pose")); },
           py::arg("tip_pose"), "Largest bound violation of a tip pose (0 inside).")
      .def("displacement", [](const GoalRegion& r, const py::object& tip) {
             return Vector(r.displacement(poseArg(tip, "tip_pose")));
           }, py::arg("tip_pose"), "(x, y, z, roll, pitch, yaw) of the tip's region frame.")
      .def("sample", [](const GoalRegion& r, const py::object& u) {
             const Vector v = toVector(u, "u", 6);
             if ((v.array() < 0).any() || (v.array() > 1).any()) throw InvalidArgument("u must lie in [0, 1]^6");
             return matrix(r.sample(v));
           }, py::arg("u"), "The tip pose at fractions u in [0, 1]^6 of the bounded axes.")
      .def("__repr__", [](const GoalRegion& r) {
             std::ostringstream os;
             os << "GoalRegion(position=(" << r.pose.translation().transpose() << "), bounds="
                << r.bounds.transpose().format(Eigen::IOFormat(4, 0, ", ", "; ", "", "", "[", "]"))
                << (r.empty() ? ", empty" : "") << ")";
             return os.str();
           });

  py::class_<GoalRegionConstraint, Constraint, std::shared_ptr<GoalRegionConstraint>>(
      m, "GoalRegionConstraint", "The rows of a GoalRegion on the last (free) waypoint.")
      .def(py::init([](const RobotHolder& robot, const GoalRegion& region, const std::string& link,
                       const py::object& offset) {
             return std::make_shared<GoalRegionConstraint>(robot, region, link, tipOffsetArg(offset));
           }), py::arg("robot"), py::arg("region"), py::arg("link") = "", py::arg("tip_offset") = py::none())
      .def_property_readonly("region", &GoalRegionConstraint::region)
      .def("tip_pose", [](GoalRegionConstraint& c, const py::object& q) {
             return matrix(c.tipPose(toVector(q, "q", c.robotModel()->dof())));
           }, py::arg("q"))
      .def("ik", [](GoalRegionConstraint& c, const py::object& seed, int iterations, double tol) -> py::object {
             const auto q = solveGoalRegionIk(c, toVector(seed, "seed", c.robotModel()->dof()), iterations, tol);
             if (!q) return py::none();
             return py::cast(*q);
           }, py::arg("seed"), py::arg("max_iterations") = 200, py::arg("tolerance") = 1e-8,
           "A configuration with the tip in the region (damped least squares from seed), or None.")
      .def("choose_configuration", [](const GoalRegionConstraint& c, const py::object& start, const py::object& scene,
                                      std::uint64_t seed, int attempts) -> py::object {
             const Vector q0 = start.is_none() ? Vector() : toVector(start, "start", c.robotModel()->dof());
             ScenePtr snapshot;
             if (!scene.is_none()) {
               const SceneHolder s = scene.cast<SceneHolder>();
               if (!s) throw InvalidArgument("scene must be a legible.Scene or None");
               snapshot = std::make_shared<const Scene>(*s);
             }
             std::optional<Vector> q;
             {
               py::gil_scoped_release release;
               q = chooseGoalRegionConfiguration(c, snapshot, q0, seed, attempts);
             }
             if (!q) return py::none();
             return py::cast(*q);
           }, py::arg("start") = py::none(), py::arg("scene") = py::none(), py::arg("seed") = 0,
           py::arg("attempts") = kGoalRegionIkAttempts,
           "The goal configuration planners start from (C++ goal_region_choice.hpp): the collision-free "
           "IK solution nearest start, from start and `attempts` seeded restarts; None if there is none.");

  py::class_<ConfigurationGoalConstraint, Constraint, std::shared_ptr<ConfigurationGoalConstraint>>(
      m, "ConfigurationGoalConstraint",
      "A configuration-space goal manifold f(q) = 0 (or <= 0) on the last waypoint; f(q) returns "
      "(value (k,), jacobian (k, dof)).")
      .def(py::init([](py::function f, int k, int dof, bool inequality) {
             auto fn = [f, k, dof](const Vector& q, Vector& value, RowMatrix& jacobian) {
               py::gil_scoped_acquire gil;
               py::tuple out = f(q);
               if (out.size() != 2) throw InvalidArgument("goal function must return (value, jacobian)");
               value = toVector(out[0], "goal value", k);
               jacobian = toMatrix(out[1], "goal jacobian");
               requireFinite(value, "goal value");
               (void)dof;
             };
             return std::make_shared<ConfigurationGoalConstraint>(
                 fn, k, dof, inequality ? ConstraintKind::Inequality : ConstraintKind::Equality);
           }), py::arg("function"), py::arg("k"), py::arg("dof"), py::arg("inequality") = false)
      .def_static("linear", [](const py::object& G, const py::object& c) {
             return ConfigurationGoalConstraint::linear(toMatrix(G, "G"), toVector(c, "c"));
           }, py::arg("G"), py::arg("c"), "The goal set G q = c.");

  py::class_<DiscreteGoalSet, Constraint, std::shared_ptr<DiscreteGoalSet>>(
      m, "DiscreteGoalSet",
      "A finite configuration-space goal set: (k, dof) goal configurations, one per row. Each "
      "projection step moves the free endpoint exactly onto the member nearest the end of the "
      "unconstrained step (the Euclidean projection of Eq. 4.19 onto a finite set).")
      .def(py::init([](const py::object& goals) {
             return std::make_shared<DiscreteGoalSet>(toMatrix(goals, "goal_set"));
           }), py::arg("goals"))
      .def_property_readonly("goals", &DiscreteGoalSet::goals, "The (k, dof) goal configurations.")
      .def_property_readonly("dof", &DiscreteGoalSet::dof)
      .def("__len__", &DiscreteGoalSet::count)
      .def("nearest", [](const DiscreteGoalSet& s, const py::object& q) {
             return s.nearest(toVector(q, "q", s.dof()));
           }, py::arg("q"), "Index of the member nearest q (Euclidean).")
      .def("distance", [](const DiscreteGoalSet& s, const py::object& q) {
             return s.distance(toVector(q, "q", s.dof()));
           }, py::arg("q"), "Euclidean distance from q to the set.")
      .def("__repr__", [](const DiscreteGoalSet& s) {
             return "DiscreteGoalSet(k=" + std::to_string(s.count()) + ", dof=" + std::to_string(s.dof()) + ")";
           });

  py::class_<KktProjectionStep, std::shared_ptr<KktProjectionStep>>(
      m, "KktProjectionStep",
      "The constrained step of Eq. 4.16 by one sparse KKT solve, with an active set for inequalities.")
      .def(py::init([](const std::vector<ConstraintPtr>& constraints, bool free_goal, double regularization) {
             ProjectionOptions o;
             o.free_goal = free_goal;
             o.regularization = regularization;
             return std::make_shared<KktProjectionStep>(constraints, o);
           }), py::arg("constraints"), py::arg("free_goal") = false, py::arg("regularization") = 1e-7)
      .def("step", [](const KktProjectionStep& r, const py::object& traj, const py::object& grad, const Metric& metric,
                      double eta, bool free_goal, bool report) -> py::object {
             const auto workspace = r.makeWorkspace();
             RowMatrix delta = stepFromPython(r, traj, grad, metric, eta, free_goal, *workspace);
             if (!report) return py::cast(std::move(delta));
             return py::make_tuple(std::move(delta), reportDict(r.lastReport(*workspace)));
           }, py::arg("trajectory"), py::arg("gradient"), py::arg("metric"), py::arg("eta") = 1.0,
           py::arg("free_goal") = false, py::arg("report") = false,
           "The update delta (N, dof) for one iteration; with report=True, (delta, the step's report dict).")
      .def("violation", [](const KktProjectionStep& r, const py::object& t) { return r.violation(toMatrix(t, "trajectory")); })
      .def("__repr__", [](const KktProjectionStep& r) {
             return "KktProjectionStep(constraints=" + std::to_string(r.constraints().size()) + ")";
           });

  py::class_<GoalSetStep, std::shared_ptr<GoalSetStep>>(
      m, "GoalSetStep", "The goal-set update of Eq. 4.19 (endpoint projection smoothed back).")
      .def(py::init<std::vector<ConstraintPtr>, double>(), py::arg("constraints"), py::arg("regularization") = 1e-12)
      .def("step", [](const GoalSetStep& r, const py::object& traj, const py::object& grad, const Metric& metric,
                      double eta, bool free_goal) {
             return stepFromPython(r, traj, grad, metric, eta, free_goal, *r.makeWorkspace());
           }, py::arg("trajectory"), py::arg("gradient"), py::arg("metric"), py::arg("eta") = 1.0,
           py::arg("free_goal") = true)
      .def("violation", [](const GoalSetStep& r, const py::object& t) { return r.violation(toMatrix(t, "trajectory")); })
      .def("__repr__", [](const GoalSetStep&) { return std::string("GoalSetStep()"); });

}

}  // namespace legible::python
