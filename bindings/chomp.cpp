// CHOMP and the shared result types: legible.PlanStatus, legible.Result, legible.Metric,
// legible.ChompOptions (base of the Python class), legible.Cost (subclassable from Python),
// TrajectoryProblem (base of the Python class) and _plan (wrapped by
// python/legible/optimization.py as legible.plan and legible.chomp).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

#include "bindings.hpp"
#include "conversions.hpp"
#include "iteration_callback.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/chomp/plan.hpp"
#include "legible/chomp/trajectory_problem.hpp"
#include "legible/constraints/constraint.hpp"
#include "legible/norms/metric.hpp"
#include "legible/core/result.hpp"

namespace py = pybind11;

namespace legible::python {
namespace {

/// A Cost written in Python (class MyCost(legible.Cost)). Every call takes the GIL, so such a
/// term is slower than a C++ one and serialises concurrent solves while it runs.
class PyCost : public Cost {
 public:
  std::string name() const override {
    py::gil_scoped_acquire gil;
    const py::object attr = self().attr("name");
    return py::str(PyCallable_Check(attr.ptr()) ? attr() : attr);
  }
  using Cost::value;
  using Cost::valueAndGradient;
  double value(const Trajectory& trajectory, CostWorkspace&) const override {
    py::gil_scoped_acquire gil;
    const py::object v = self().attr("value")(trajectory);
    return checkedValue(v, "value");
  }
  double valueAndGradient(const Trajectory& trajectory, Trajectory& gradient, CostWorkspace&) const override {
    py::gil_scoped_acquire gil;
    const py::object out = self().attr("value_and_gradient")(trajectory);
    if (!py::isinstance<py::tuple>(out) || py::len(out) != 2)
      throw InvalidArgument(name() + ".value_and_gradient must return (value, gradient)");
    const py::tuple t = out.cast<py::tuple>();
    gradient = toMatrix(t[1], name() + " gradient");
    if (gradient.rows() != trajectory.rows() || gradient.cols() != trajectory.cols())
      throw InvalidArgument(name() + " gradient must have the trajectory's shape (" +
                            std::to_string(trajectory.rows()) + ", " + std::to_string(trajectory.cols()) + ")");
    requireFinite(gradient, name() + " gradient");
    return checkedValue(t[0], "value_and_gradient");
  }

 private:
  py::object self() const {
    const py::handle h = py::detail::get_object_handle(this, py::detail::get_type_info(typeid(Cost)));
    if (!h) throw InvalidArgument("a Python Cost outlived its Python object");
    return py::reinterpret_borrow<py::object>(h);
  }
  double checkedValue(const py::handle& v, const char* method) const {
    const double x = v.cast<double>();
    if (!std::isfinite(x)) throw InvalidArgument(name() + "." + method + " returned a non-finite value");
    return x;
  }
};

Result planSolve(const TrajectoryProblem& problem, const ChompOptions& options) {
  const TrajectoryProblem copy = problem;  // Python may edit the problem while the GIL is released
  py::gil_scoped_release release;
  return plan(copy, options);
}

std::string resultRepr(const Result& r) {
  std::ostringstream os;
  os << "Result(status='" << toString(r.status) << "', success=" << (r.success ? "True" : "False")
     << ", waypoints=" << r.trajectory.rows() << ", iterations=" << r.iterations
     << ", time_s=" << r.time_s << ", min_clearance=" << r.min_clearance
     << ", path_length=" << r.path_length << ")";
  return os.str();
}

std::string metricRepr(const Metric& m) {
  std::ostringstream os;
  os << "Metric(size=" << m.size() << ", bandwidth=" << m.bandwidth();
  if (m.jointWeights().size() > 0) os << ", joint_weights=" << m.jointWeights().size();
  if (m.hasDifferencing()) os << ", waypoints=" << m.trajectoryLength();
  os << ")";
  return os.str();
}

std::string optionsRepr(const ChompOptions& o) {
  std::ostringstream os;
  os << "ChompOptions(max_iterations=" << o.max_iterations << ", eta=" << o.eta
     << ", obstacle_weight=" << o.obstacle_weight << ", epsilon=" << o.epsilon << ", goal_dwell=" << o.goal_dwell
     << ", relative_tolerance=" << o.relative_tolerance << ", time_limit_s=" << o.time_limit_s
     << ", collision_check_resolution=" << o.collision_check_resolution
     << ", check_interval=" << o.check_interval
     << ", stop_when_feasible=" << (o.stop_when_feasible ? "True" : "False")
     << ", restarts=" << o.restarts << ", seed=" << o.seed << ", perturbation=" << o.perturbation
     << ", verify_with_fcl=" << (o.verify_with_fcl ? "True" : "False")
     << ", sdf_resolution=" << o.sdf_resolution
     << ", joint_limit_iterations=" << o.joint_limit_iterations
     << ", absolute_tolerance=" << o.absolute_tolerance << ", step_control='" << toString(o.step_control)
     << "', max_backtracks=" << o.max_backtracks << ")";
  return os.str();
}

}  // namespace

void bindChomp(py::module_& m) {
  py::enum_<PlanStatus>(m, "PlanStatus", "Why a planner stopped (str() gives the snake_case name).")
      .value("CONVERGED", PlanStatus::Converged)
      .value("ITERATION_LIMIT", PlanStatus::IterationLimit)
      .value("TIME_LIMIT", PlanStatus::TimeLimit)
      .value("SOLVED", PlanStatus::Solved)
      .value("NO_SOLUTION", PlanStatus::NoSolution)
      .value("START_IN_COLLISION", PlanStatus::StartInCollision)
      .value("GOAL_IN_COLLISION", PlanStatus::GoalInCollision)
      .value("GOAL_UNREACHABLE", PlanStatus::GoalUnreachable)
      .value("CONSTRAINTS_INFEASIBLE", PlanStatus::ConstraintsInfeasible)
      .value("TRUST_REGION_INFEASIBLE", PlanStatus::TrustRegionInfeasible)
      .value("STALLED", PlanStatus::Stalled)
      .value("STOPPED", PlanStatus::Stopped)
      .def("__str__", [](PlanStatus s) { return toString(s); });

  py::class_<Result>(m, "Result", "What every planner returns; failure to plan is a status here.")
      .def(py::init<>())
      .def_property(
          "trajectory", [](const Result& r) { return r.trajectory; },
          [](Result& r, const py::object& t) { r.trajectory = toMatrix(t, "trajectory"); },
          "(N, dof) trajectory, both endpoints included.")
      .def_property(
          "status", [](const Result& r) { return toString(r.status); },
          [](Result& r, PlanStatus s) { r.status = s; },
          "Why the planner stopped, as a string ('converged', 'iteration_limit', 'time_limit', ...);\n"
          "assign a PlanStatus to change it.")
      .def_readwrite("plan_status", &Result::status, "The status as a PlanStatus enum.")
      .def_readwrite("success", &Result::success, "A collision-free trajectory meeting the constraints.")
      .def_readwrite("collision_free", &Result::collision_free,
                     "FCL-verified collision-free over the whole path at a fine resolution.")
      .def_readwrite("iterations", &Result::iterations)
      .def_readwrite("time_s", &Result::time_s, "Wall time of the whole call (s).")
      .def_readwrite("time_to_first_feasible_s", &Result::time_to_first_feasible_s,
                     "Seconds until the first collision-free iterate (-1 if never).")
      .def_property_readonly(
          "time_to_first_feasible",
          [](const Result& r) -> py::object {
            if (r.time_to_first_feasible_s < 0) return py::none();
            return py::float_(r.time_to_first_feasible_s);
          },
          "Seconds until the first collision-free iterate, or None if there was none.")
      .def_readwrite("min_clearance", &Result::min_clearance,
                     "Minimum signed distance to the scene and self along the path's waypoints (m).")
      .def_readwrite("path_length", &Result::path_length, "Configuration-space path length (rad).")
      .def_readwrite("constraint_violation", &Result::constraint_violation)
      .def_readwrite("stationarity", &Result::stationarity,
                     "Stationarity residual at the last iterate (CHOMP: the projected natural-gradient\n"
                     "norm ||A^-1 grad U||_A); -1 when the planner has none.")
      .def_readwrite("stationarity_tolerance", &Result::stationarity_tolerance,
                     "The tolerance `stationarity` was compared with for 'converged' (-1 if none).")
      .def_readwrite("rejected_steps", &Result::rejected_steps,
                     "Backtracking trials rejected by the safeguarded CHOMP step.")
      .def_readwrite("collision_checks", &Result::collision_checks)
      .def_readwrite("us_per_check", &Result::us_per_check)
      .def_property(
          "cost_history",
          [](const Result& r) {
            py::dict d;
            for (const auto& [name, values] : r.cost_history)
              d[py::str(name)] = py::array_t<double>(values.size(), values.data());
            return d;
          },
          [](Result& r, const std::map<std::string, std::vector<double>>& h) { r.cost_history = h; },
          "Per-term cost per iteration, dict of 1-D arrays (iteration 0 = the initial trajectory).")
      .def_readwrite("scores", &Result::scores, "Named scalar scores (e.g. final cost terms).")
      .def_readwrite("message", &Result::message)
      .def("__repr__", &resultRepr);

  m.def("path_length", [](const py::object& t) { return pathLength(toMatrix(t, "trajectory")); },
        py::arg("trajectory"), "Configuration-space length: sum of norms of consecutive differences.");

  py::class_<Metric>(m, "Metric",
                     "Banded SPD metric A over the free waypoints (Eq. 4.7), factorised once.\n"
                     "Discretisation: dt = 1/(N-1); velocity A = K^T K / dt so that\n"
                     "C = 1/2 * integral |xi'|^2 dt = 1/2 x^T A x + x^T b + c exactly.")
      .def_static("velocity", &Metric::velocity, py::arg("n_free"), py::arg("free_end") = false,
                  "A = K^T K of Eq. 4.7 for n_free free waypoints (free_end: last row free too).")
      .def_static("acceleration", &Metric::acceleration, py::arg("n_free"), py::arg("free_end") = false)
      .def_static("jerk", &Metric::jerk, py::arg("n_free"), py::arg("free_end") = false)
      .def_static("differences", &Metric::differences, py::arg("order"), py::arg("n_free"),
                  py::arg("free_end") = false, "Finite-difference metric of any order >= 1.")
      .def_static("from_bands", [](const py::object& bands) { return Metric::fromBands(toMatrix(bands, "bands")); },
                  py::arg("bands"), "SPD matrix from its lower bands: bands[k, i] = M[i + k, i].")
      .def("reweighted", [](const Metric& m, const py::object& w) { return m.reweighted(toVector(w, "weights")); },
           py::arg("weights"), "K^T diag(weights) K (one weight per row of K, Fig. 5.5).")
      .def("with_joint_weights",
           [](const Metric& m, const py::object& w) { return m.withJointWeights(toVector(w, "joint_weights")); },
           py::arg("joint_weights"), "Per-joint weights W of Eq. 5.20.")
      .def("__add__", &Metric::operator+)
      .def("__mul__", &Metric::operator*)
      .def("__rmul__", &Metric::operator*)
      .def("solve", [](const Metric& m, const py::object& b) {
             RowMatrix x = toMatrix(b, "block");
             m.solveInPlace(x);
             return x;
           }, py::arg("block"), "A^-1 X for an (n, dof) block (banded, O(n dof bandwidth)).")
      .def("multiply", [](const Metric& m, const py::object& b) {
             const RowMatrix x = toMatrix(b, "block");
             RowMatrix out(x.rows(), x.cols());
             m.multiply(x, out);
             return out;
           }, py::arg("block"), "A X for an (n, dof) block.")
      .def("squared_norm", [](const Metric& m, const py::object& b) { return m.squaredNorm(toMatrix(b, "block")); },
           py::arg("block"), "||X||_A^2 = sum_j w_j X_j^T A X_j.")
      .def("dense", &Metric::dense, "Dense copy of A (small problems and tests only).")
      .def_property_readonly("size", &Metric::size)
      .def_property_readonly("bandwidth", &Metric::bandwidth)
      .def_property_readonly("joint_weights", &Metric::jointWeights)
      .def_property_readonly("bands", &Metric::bands)
      .def_property_readonly("differencing_rows", &Metric::differencingRows)
      .def("__repr__", &metricRepr);

  py::class_<IterationInfo>(m, "IterationInfo", "What a CHOMP callback sees after each accepted step.")
      .def_readonly("iteration", &IterationInfo::iteration, "Accepted steps so far (1, 2, ...).")
      .def_readonly("attempt", &IterationInfo::attempt, "Restart attempt (0 = the first run).")
      .def_readonly("cost", &IterationInfo::cost, "U at the new iterate (cost_history['total']).")
      .def_readonly("terms", &IterationInfo::terms, "Unweighted value of each term at the new iterate.")
      .def_readonly("stationarity", &IterationInfo::stationarity,
                    "Stationarity residual at the iterate the step left.")
      .def_readonly("eta", &IterationInfo::eta, "eta_k of the accepted step (step size 1/eta_k).")
      .def_readonly("rejected_trials", &IterationInfo::rejected_trials,
                    "Backtracking trials rejected before the step was accepted.")
      .def("__repr__", [](const IterationInfo& i) {
        std::ostringstream os;
        os << "IterationInfo(iteration=" << i.iteration << ", cost=" << i.cost
           << ", stationarity=" << i.stationarity << ", eta=" << i.eta << ")";
        return os.str();
      });

  py::class_<ChompOptions>(m, "ChompOptions", "CHOMP settings (see legible.ChompOptions).")
      .def(py::init<>())
      .def_readwrite("max_iterations", &ChompOptions::max_iterations)
      .def_readwrite("eta", &ChompOptions::eta)
      .def_readwrite("obstacle_weight", &ChompOptions::obstacle_weight)
      .def_readwrite("epsilon", &ChompOptions::epsilon)
      .def_readwrite("goal_dwell", &ChompOptions::goal_dwell)
      .def_readwrite("relative_tolerance", &ChompOptions::relative_tolerance)
      .def_readwrite("time_limit_s", &ChompOptions::time_limit_s)
      .def_readwrite("collision_check_resolution", &ChompOptions::collision_check_resolution)
      .def_readwrite("check_interval", &ChompOptions::check_interval)
      .def_readwrite("stop_when_feasible", &ChompOptions::stop_when_feasible)
      .def_readwrite("defer_checks", &ChompOptions::defer_checks)
      .def_readwrite("restarts", &ChompOptions::restarts)
      .def_readwrite("seed", &ChompOptions::seed)
      .def_readwrite("perturbation", &ChompOptions::perturbation)
      .def_readwrite("verify_with_fcl", &ChompOptions::verify_with_fcl)
      .def_readwrite("sdf_resolution", &ChompOptions::sdf_resolution)
      .def_readwrite("joint_limit_iterations", &ChompOptions::joint_limit_iterations)
      .def_readwrite("absolute_tolerance", &ChompOptions::absolute_tolerance)
      .def_readwrite("max_backtracks", &ChompOptions::max_backtracks)
      .def_property(
          "step_control", [](const ChompOptions& o) { return toString(o.step_control); },
          [](ChompOptions& o, const std::string& name) { o.step_control = stepControlFromString(name); },
          "'safeguarded' (adaptive 1/eta with backtracking, default) or 'fixed' (the thesis's step).")
      .def("_set_on_iteration",
           [](ChompOptions& o, const py::object& callback) { o.on_iteration = iterationObserver(callback); },
           py::arg("callback"),
           "Per-iteration observer: callback(IterationInfo) after each accepted step; a falsy\n"
           "return other than None stops the solve ('stopped'). None removes it (use legible.chomp).")
      .def("validate", [](const ChompOptions& o) { validate(o); },
           "Raises InvalidArgumentError naming the first invalid option.")
      .def("__repr__", &optionsRepr);

  py::class_<Cost, PyCost, CostPtr>(
      m, "Cost",
      "One term of a trajectory objective. Subclass it in Python to prototype a term: define\n"
      "name (a str, or a method returning one), value(trajectory) -> float and\n"
      "value_and_gradient(trajectory) -> (float, (N, dof) gradient). A Python term is called\n"
      "with the GIL once per evaluation, so it is much slower than a C++ term.")
      .def(py::init<>())
      .def_property_readonly("name", [](const Cost& c) { return c.name(); })
      .def("value", [](Cost& c, const py::object& t) { return c.value(toMatrix(t, "trajectory")); },
           py::arg("trajectory"))
      .def("value_and_gradient", [](Cost& c, const py::object& t) {
             const RowMatrix xi = toMatrix(t, "trajectory");
             RowMatrix g = RowMatrix::Zero(xi.rows(), xi.cols());
             const double v = c.valueAndGradient(xi, g);
             return py::make_tuple(v, g);
           }, py::arg("trajectory"));

  py::enum_<Projection>(m, "Projection", "How goal sets and constraints are projected.")
      .value("KKT", Projection::Kkt)
      .value("GOAL_SET", Projection::GoalSet)
      .def("__str__", [](Projection p) { return toString(p); });

  py::class_<TrajectoryProblem>(m, "TrajectoryProblem", "One trajectory-optimisation problem (legible.TrajectoryProblem).")
      .def(py::init<>())
      .def_property(
          "robot", [](const TrajectoryProblem& p) { return std::const_pointer_cast<RobotModel>(p.robot); },
          [](TrajectoryProblem& p, const RobotHolder& robot) {
            if (!robot) throw InvalidArgument("robot must be a legible.Robot");
            p.robot = robot;
          })
      .def_property(
          "scene",
          [](const TrajectoryProblem& p) { return p.scene ? std::make_shared<Scene>(*p.scene) : SceneHolder(); },
          [](TrajectoryProblem& p, const py::object& scene) {
            if (scene.is_none()) { p.scene = nullptr; return; }
            const SceneHolder s = scene.cast<SceneHolder>();
            if (!s) throw InvalidArgument("scene must be a legible.Scene or None");
            p.scene = std::make_shared<const Scene>(*s);  // a snapshot: solves run without the GIL
          },
          "A snapshot of the scene taken when set (None: no obstacles).")
      .def_property(
          "start", [](const TrajectoryProblem& p) { return p.start; },
          [](TrajectoryProblem& p, const py::object& v) { p.start = v.is_none() ? Vector() : toVector(v, "start"); })
      .def_property(
          "goal", [](const TrajectoryProblem& p) { return p.goal; },
          [](TrajectoryProblem& p, const py::object& v) {
            if (v.is_none()) p.goal.reset();
            else p.goal = toVector(v, "goal");
          })
      .def_readwrite("goal_set", &TrajectoryProblem::goal_set)
      .def_readwrite("n_waypoints", &TrajectoryProblem::n_waypoints)
      .def_property(
          "initial", [](const TrajectoryProblem& p) { return p.initial; },
          [](TrajectoryProblem& p, const py::object& v) { p.initial = v.is_none() ? Trajectory() : toMatrix(v, "initial"); })
      .def_readwrite("metric", &TrajectoryProblem::metric)
      .def_readwrite("norm", &TrajectoryProblem::norm,
                     "A TrajectoryNorm over the problem's N waypoints as the metric (plan() takes "
                     "its block over the free rows); at most one of metric, norm, joint_weights.")
      .def_property(
          "joint_weights", [](const TrajectoryProblem& p) { return p.joint_weights; },
          [](TrajectoryProblem& p, const py::object& v) {
            p.joint_weights = v.is_none() ? Vector() : toVector(v, "joint_weights");
          })
      .def_readwrite("prior", &TrajectoryProblem::prior)
      .def_readwrite("costs", &TrajectoryProblem::costs)
      .def_readwrite("constraints", &TrajectoryProblem::constraints)
      .def_property(
          "projection", [](const TrajectoryProblem& p) { return toString(p.projection); },
          [](TrajectoryProblem& p, const std::string& name) { p.projection = projectionFromString(name); })
      .def_readwrite("joint_limits", &TrajectoryProblem::joint_limits);

  m.def("_plan", &planSolve, py::arg("problem"), py::arg("options"),
        "Solves a TrajectoryProblem with CHOMP (use legible.plan or legible.chomp).");
}

}  // namespace legible::python
