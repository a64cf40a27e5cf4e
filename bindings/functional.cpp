// Bindings of the OMPL functional baseline (legible/functional/ompl_planner.hpp). The Python entry point
// is legible.plan_functional (python/legible/functional.py), which builds FunctionalOptions.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.hpp"
#include "legible/functional/ompl_planner.hpp"

namespace legible::python {

namespace py = pybind11;

namespace {

/// The planner over a live Scene: every call plans on an immutable snapshot taken under the
/// GIL (re-taken after edits), then releases the GIL, so editing the scene from another thread
/// during a solve cannot change what the solver reads.
struct PyPlanner {
  PyPlanner(std::shared_ptr<RobotModel> r, std::shared_ptr<Scene> s)
      : robot(std::move(r)), scene(std::move(s)) {
    if (!robot) throw InvalidArgument("robot must be a legible.Robot");
    if (!scene) throw InvalidArgument("scene must be a legible.Scene");
    snapshot = std::make_shared<const Scene>(*scene);
  }
  OmplPlanner current() {
    if (snapshot->version() != scene->version()) snapshot = std::make_shared<const Scene>(*scene);
    return OmplPlanner(robot, snapshot);
  }
  std::shared_ptr<RobotModel> robot;
  std::shared_ptr<Scene> scene;
  std::shared_ptr<const Scene> snapshot;
};

}  // namespace

void bindFunctional(py::module_& m) {
  py::class_<FunctionalOptions>(m, "FunctionalOptions",
                                "Options of one OMPL planning call (see legible.plan_functional).")
      .def(py::init<>())
      .def_readwrite("planner", &FunctionalOptions::planner, "OMPL planner name")
      .def_readwrite("time_limit", &FunctionalOptions::time_limit, "wall-time budget (s)")
      .def_readwrite("seed", &FunctionalOptions::seed, "OMPL random seed")
      .def_readwrite("simplify", &FunctionalOptions::simplify,
                     "shortcut and smooth within the remaining budget")
      .def_readwrite("n_waypoints", &FunctionalOptions::n_waypoints,
                     "waypoints of the returned trajectory, uniform in arc length")
      .def_readwrite("resolution", &FunctionalOptions::resolution,
                     "motion-validation step (rad, max-norm); 0 derives it from workspace_resolution")
      .def_readwrite("workspace_resolution", &FunctionalOptions::workspace_resolution,
                     "largest motion (m) of any robot point between checked states")
      .def_readwrite("verify_resolution", &FunctionalOptions::verify_resolution,
                     "simplification and final re-check step (rad); 0 is half the validation step")
      .def_readwrite("range", &FunctionalOptions::range, "planner step size (rad); 0 derives it: 0.075 x the joint-space extent for rrt_connect, OMPL's 0.2 x for the others")
      .def_readwrite("goal_bias", &FunctionalOptions::goal_bias, "goal bias of RRT / RRT*")
      .def_readwrite("goal_tolerance", &FunctionalOptions::goal_tolerance,
                     "distance within which a state reaches the goal")
      .def_readwrite("verbose", &FunctionalOptions::verbose, "print OMPL's log")
      .def_readwrite("motion_check", &FunctionalOptions::motion_check,
                     "'auto', 'swept' (continuous sphere test of every motion) or 'sampled' (states at resolution)")
      .def_readwrite("sweep_step", &FunctionalOptions::sweep_step,
                     "largest box (rad) of the swept motion test (conservative advancement); 0: the default (1/8 rad)")
      .def_readwrite("direct_first", &FunctionalOptions::direct_first,
                     "check the straight motion to each goal before growing a tree; return the first free one")
      .def_readwrite("collision_checker", &FunctionalOptions::collision_checker,
                     "validity checker: 'auto' (spheres for sphere robots in mesh-free scenes), 'fcl', 'spheres'")
      .def("__repr__", [](const FunctionalOptions& o) {
        std::ostringstream s;
        s << "FunctionalOptions(planner='" << o.planner << "', time_limit=" << o.time_limit
          << ", seed=" << o.seed << ", simplify=" << (o.simplify ? "True" : "False")
          << ", n_waypoints=" << o.n_waypoints << ", resolution=" << o.resolution
          << ", workspace_resolution=" << o.workspace_resolution << ", range=" << o.range << ")";
        return s.str();
      });

  py::class_<PyPlanner>(m, "OmplPlanner",
                        "OMPL geometric planners (RRT-Connect, RRT*, ...) over a robot's joint "
                        "space with the project's FCL collision checker (thesis §4.1.4). Each "
                        "call plans on a snapshot of the scene as it is at the call.")
      .def(py::init<std::shared_ptr<RobotModel>, std::shared_ptr<Scene>>(), py::arg("robot"),
           py::arg("scene"))
      .def(
          "plan_to_any",
          [](PyPlanner& p, const Vector& start, const RowMatrix& goals,
             const FunctionalOptions& options) {
            const OmplPlanner planner = p.current();
            py::gil_scoped_release release;
            return planner.planToAny(start, goals, options);
          },
          py::arg("start"), py::arg("goals"), py::arg("options") = FunctionalOptions(),
          "Plans from start (dof,) to any row of goals (k, dof); returns a Result.")
      .def(
          "plan_to_region",
          [](PyPlanner& p, const Vector& start, const GoalRegion& region,
             const FunctionalOptions& options, int samples, int attempts, int tip) {
            GoalSamplingOptions sampling;
            sampling.samples = samples;
            sampling.attempts = attempts;
            sampling.tip = tip;
            sampling.seed = options.seed;
            const OmplPlanner planner = p.current();
            py::gil_scoped_release release;
            return planner.planToRegion(start, region, options, sampling);
          },
          py::arg("start"), py::arg("region"), py::arg("options") = FunctionalOptions(),
          py::arg("samples") = 8, py::arg("attempts") = 64, py::arg("tip") = 0,
          "Plans from start to a GoalRegion: IK on up to `attempts` sampled region poses gives\n"
          "up to `samples` goal configurations (a goal set); returns a Result.")
      .def("joint_resolution", [](PyPlanner& p, double step) { return p.current().jointResolution(step); },
           py::arg("workspace_step"),
           "Joint step (rad, max-norm) moving no robot point by more than workspace_step (m).")
      .def_property_readonly("lever_arms", [](PyPlanner& p) { return p.current().leverArms(); },
                             "per-joint bound on the distance to the geometry it carries (m)")
      .def_static("planner_names", &OmplPlanner::plannerNames, "valid planner names")
      .def("__repr__", [](const PyPlanner& p) {
        return "OmplPlanner(robot='" + p.robot->name() + "', dof=" + std::to_string(p.robot->dof()) +
               ", scene objects=" + std::to_string(p.scene->size()) + ")";
      });

  m.def("resample_uniform", &resampleUniform, py::arg("path"), py::arg("n"),
        "Resamples the polyline through the rows of path at n points uniform in arc length.");
}

}  // namespace legible::python
