// Demonstrations room: TrajectoryNorm, Hilbert-norm adaptation (Eq. 5.1), DMPs (Eqs. 5.9-5.14).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>

#include "bindings.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/demonstrations/dmp.hpp"
#include "legible/demonstrations/hilbert_adaptation.hpp"
#include "legible/demonstrations/obstacle_adaptation.hpp"
#include "legible/norms/trajectory_norm.hpp"

namespace legible::python {

namespace py = pybind11;

void bindDemonstrations(py::module_& m) {
  using Norm = TrajectoryNorm;
  using Release = py::call_guard<py::gil_scoped_release>;
  py::class_<Norm>(m, "TrajectoryNorm",
                   "An SPD inner product on trajectory space that decides how demonstrations "
                   "adapt (thesis §5.2.1). Build it with the static factories.")
      .def_static("velocity", &Norm::velocity, py::arg("n_waypoints"),
                  py::arg("free_translations") = false, Release(),
                  "Velocity norm A of Eq. 4.7, (N-1) D1^T D1.")
      .def_static("acceleration", &Norm::acceleration, py::arg("n_waypoints"),
                  py::arg("free_translations") = false, Release(),
                  "Acceleration norm (N-1)^3 D2^T D2 with endpoints held still outside [0, 1].")
      .def_static("jerk", &Norm::jerk, py::arg("n_waypoints"),
                  py::arg("free_translations") = false, Release(),
                  "Jerk norm (N-1)^5 D3^T D3 (Fig. 5.4).")
      .def_static("reweighted", &Norm::reweighted, py::arg("segment_weights"),
                  py::arg("free_translations") = false, Release(),
                  "Velocity norm with one positive weight per segment (Fig. 5.5).")
      .def_static("from_time_matrix", &Norm::fromTimeMatrix, py::arg("matrix"),
                  py::arg("free_translations") = false, Release(),
                  "SPD time matrix (N x N, or N-1 x N-1 with free translations) applied to "
                  "every joint; matrix is a scipy.sparse matrix.")
      .def_static("general", &Norm::general, py::arg("matrix"), py::arg("dof"),
                  py::arg("free_translations") = false, Release(),
                  "SPD matrix over the waypoint-major (n * dof) space (joint coupling).")
      .def("with_coupled_waypoints", &Norm::withCoupledWaypoints, py::arg("i"), py::arg("j"),
           py::arg("weight"), Release(), "Adds weight * |x_i - x_j|^2 (Fig. 5.6).")
      .def("with_joint_coupling", &Norm::withJointCoupling, py::arg("joint_matrix"), Release(),
           "M ⊗ J for a dof x dof SPD joint matrix J.")
      .def_property_readonly("n_waypoints", &Norm::waypoints)
      .def_property_readonly("dof", &Norm::dof, "joint count of a general norm, 0 if time-only")
      .def_property_readonly("free_translations", &Norm::freeTranslations)
      .def_property_readonly("bandwidth", &Norm::bandwidth)
      .def_property_readonly("matrix", &Norm::matrix, "the norm matrix (scipy.sparse)")
      .def_property_readonly("influence", &Norm::influence,
                             "-M_ff^-1 M_fc: how endpoint changes move the free waypoints")
      .def("metric", &Norm::metric, py::arg("free_end") = false, Release(),
           "The block over CHOMP's free rows (waypoints 1..N-2, 1..N-1 with free_end) as a "
           "legible.Metric; finite-difference norms keep their differencing matrix.")
      .def("squared_distance", &Norm::squaredDistance, py::arg("a"), py::arg("b"),
           "||a - b||_M^2 (translated to a common start with free translations).")
      .def("__repr__", &Norm::describe);

  m.def("_adapt", &adapt, py::arg("demo"), py::arg("start"), py::arg("goal"), py::arg("norm"),
        "Hilbert-norm adaptation of a demonstration to new endpoints (Eq. 5.1 / 5.8).");

  m.def("_adapt_with_obstacles",
        [](const std::shared_ptr<RobotModel>& robot, const std::shared_ptr<Scene>& scene,
           const Trajectory& demo, const Vector& start, const Vector& goal,
           const TrajectoryNorm& norm, const ChompOptions& options) {
          // The solve runs without the GIL: it reads a snapshot, not the caller's live scene.
          const auto snapshot = scene ? std::make_shared<Scene>(*scene) : nullptr;
          py::gil_scoped_release release;
          return adaptWithObstacles(robot, snapshot, demo, start, goal, norm, options);
        },
        py::arg("robot"), py::arg("scene"), py::arg("demo"), py::arg("start"), py::arg("goal"),
        py::arg("norm"), py::arg("options"),
        "CHOMP with the adaptation norm as the prior (use adapt_with_obstacles).");

  py::class_<Dmp>(m, "Dmp", "A DMP fitted to one demonstration (Eqs. 5.9-5.14).")
      .def_static(
          "fit",
          [](const Trajectory& demo, int n_basis, double alpha, double beta, double alpha_phase,
             double tau, double regularization) {
            DmpOptions o;
            o.n_basis = n_basis;
            o.alpha = alpha;
            o.beta = beta;
            o.alpha_phase = alpha_phase;
            o.tau = tau;
            o.regularization = regularization;
            return Dmp::fit(demo, o);
          },
          py::arg("demo"), py::arg("n_basis") = 30, py::arg("alpha") = 25.0,
          py::arg("beta") = 6.25, py::arg("alpha_phase") = 4.0, py::arg("tau") = 1.0,
          py::arg("regularization") = 1e-8, "Fits the forcing term to a demonstration.")
      .def("phase", &Dmp::phase, py::arg("n_waypoints"))
      .def("times", &Dmp::times, py::arg("n_waypoints"), py::arg("tau"))
      .def("forcing", &Dmp::forcing, py::arg("z"))
      .def("target", py::overload_cast<const Vector&, const Vector&, int>(&Dmp::target, py::const_),
           py::arg("start"), py::arg("goal"), py::arg("n_waypoints"))
      .def("target",
           py::overload_cast<const Vector&, const Vector&, const TrajectoryNorm&>(&Dmp::target,
                                                                                  py::const_),
           py::arg("start"), py::arg("goal"), py::arg("norm"))
      .def("rollout",
           py::overload_cast<const Vector&, const Vector&, int>(&Dmp::rollout, py::const_),
           py::arg("start"), py::arg("goal"), py::arg("n_waypoints"))
      .def("rollout",
           py::overload_cast<const Vector&, const Vector&, const TrajectoryNorm&>(&Dmp::rollout,
                                                                                   py::const_),
           py::arg("start"), py::arg("goal"), py::arg("norm"))
      .def("target_of", &Dmp::targetOf, py::arg("trajectory"))
      .def("track", &Dmp::track, py::arg("target"))
      .def("phase_velocity_norm", &Dmp::phaseVelocityNorm, py::arg("n_waypoints"),
           py::arg("free_translations") = true)
      .def_property_readonly("dof", &Dmp::dof)
      .def_property_readonly("demo_waypoints", &Dmp::demoWaypoints)
      .def_property_readonly("demo_start", &Dmp::demoStart)
      .def_property_readonly("demo_goal", &Dmp::demoGoal)
      .def_property_readonly("weights", &Dmp::weights)
      .def("__repr__", &Dmp::describe);
}

}  // namespace legible::python
