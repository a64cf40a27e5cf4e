// Learning from experience (thesis §4.3): the per-goal features of §4.3.2.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "conversions.hpp"
#include "legible/learning/goal_features.hpp"

namespace py = pybind11;

namespace legible::python {

void bindLearning(py::module_& m) {
  using namespace legible::learning;
  m.def(
      "_goal_features",
      [](RobotHolder robot, SceneHolder scene, const py::object& start, const py::object& goals,
         const GoalRegion& region, const std::string& target, int n_waypoints, int target_waypoints,
         double epsilon, double sdf_resolution, int radius_steps, double radius_step, int free_axis,
         const std::string& elbow_link, const std::string& tip_link) {
        if (!robot) throw InvalidArgument("robot must not be None");
        if (!scene) throw InvalidArgument("scene must not be None");
        GoalFeatureOptions o;
        o.n_waypoints = n_waypoints;
        o.target_waypoints = target_waypoints;
        o.epsilon = epsilon;
        o.sdf_resolution = sdf_resolution;
        o.radius_steps = radius_steps;
        o.radius_step = radius_step;
        o.free_axis = free_axis;
        o.elbow_link = elbow_link;
        o.tip_link = tip_link;
        const Vector q0 = toVector(start, "start", robot->dof());
        const RowMatrix g = toMatrix(goals, "goals");
        RowMatrix out;
        {
          py::gil_scoped_release release;
          out = goalFeatures(robot, scene, q0, g, region, target, o);
        }
        return out;
      },
      py::arg("robot"), py::arg("scene"), py::arg("start"), py::arg("goals"), py::arg("region"),
      py::arg("target"), py::arg("n_waypoints"), py::arg("target_waypoints"), py::arg("epsilon"),
      py::arg("sdf_resolution"), py::arg("radius_steps"), py::arg("radius_step"),
      py::arg("free_axis"), py::arg("elbow_link"), py::arg("tip_link"),
      "Raw goal features of thesis §4.3.2, (k, 6); see legible.learning.goal_features.");
  m.def("_goal_region_free_axis", &goalRegionFreeAxis, py::arg("region"), py::arg("free_axis") = -1,
        "The region axis the goal radius feature steps along.");
}

}  // namespace legible::python
