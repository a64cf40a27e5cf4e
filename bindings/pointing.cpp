// Pointing room: the ray model of pointing, its costs and the observer's inference over
// candidate objects (Eqs. 8.4-8.8), and the predictable / legible pointing search.
// Conversion and documentation only.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "conversions.hpp"
#include "legible/pointing/pointing_model.hpp"
#include "legible/pointing/pointing_search.hpp"

namespace py = pybind11;

namespace legible::python {
namespace {

using ModelHolder = std::shared_ptr<PointingModel>;

Eigen::Vector3d vec3(const py::object& obj, const std::string& arg) {
  return toVector(obj, arg, 3);
}

PointerFrame frameArg(const py::object& origin, const py::object& axis) {
  PointerFrame p;
  p.origin = vec3(origin, "origin");
  const Eigen::Vector3d a = vec3(axis, "axis");
  if (a.norm() < 1e-12) throw InvalidArgument("axis must be a non-zero 3-vector");
  p.frame = frameAround(a.normalized());
  return p;
}

py::dict castDict(const PointingModel& model, const PointerFrame& p) {
  const PointingModel::RayCast c = model.castRays(p);
  const Eigen::Index n = c.directions.cols();
  RowMatrix dirs = c.directions.transpose();
  Eigen::VectorXi objects(n);
  Vector distance(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    objects(i) = c.hits[i].object;
    distance(i) = c.hits[i].distance;
  }
  std::vector<std::string> names;
  for (int i = 0; i < model.rayScene().size(); ++i) names.push_back(model.rayScene().name(i));
  py::dict d;
  d["origin"] = p.origin;
  d["axis"] = p.axis();
  d["directions"] = dirs;
  d["object"] = objects;
  d["distance"] = distance;
  d["weights"] = model.rays().weights;
  d["object_names"] = names;
  return d;
}

}  // namespace

void bindPointing(py::module_& m) {
  py::enum_<PointingStatus>(m, "PointingStatus", "Why the pointing search stopped.")
      .value("CONVERGED", PointingStatus::Converged)
      .value("EVALUATION_LIMIT", PointingStatus::EvaluationLimit)
      .value("NO_FEASIBLE_START", PointingStatus::NoFeasibleStart)
      .value("GOAL_NOT_HIT", PointingStatus::GoalNotHit)
      .def("__str__", [](PointingStatus s) { return toString(s); });

  py::class_<PointingEvaluation>(m, "PointingEvaluation",
                                 "The ray model at one pointer: R_g (Eq. 8.4), C_g (Eq. 8.5), log P(g | P) (Eq. 8.8).")
      .def_readonly("ray_value", &PointingEvaluation::ray_value)
      .def_readonly("cost", &PointingEvaluation::cost)
      .def_readonly("log_probability", &PointingEvaluation::log_probability)
      .def_property_readonly("probability",
                             [](const PointingEvaluation& e) {
                               return Vector(e.log_probability.unaryExpr([](double v) { return std::exp(v); }));
                             })
      .def_readonly("proximity", &PointingEvaluation::proximity)
      .def_property_readonly("origin", [](const PointingEvaluation& e) { return e.pointer.origin; })
      .def_property_readonly("axis", [](const PointingEvaluation& e) { return e.pointer.axis(); });

  py::class_<PointingResult>(m, "PointingResult", "A predictable or legible pointing configuration.")
      .def_readonly("q", &PointingResult::q)
      .def_readonly("status", &PointingResult::status)
      .def_readonly("success", &PointingResult::success)
      .def_readonly("evaluation", &PointingResult::evaluation)
      .def_readonly("objective", &PointingResult::objective)
      .def_readonly("evaluations", &PointingResult::evaluations)
      .def_readonly("collision_checks", &PointingResult::collision_checks)
      .def_readonly("starts", &PointingResult::starts)
      .def_readonly("feasible_starts", &PointingResult::feasible_starts)
      .def_readonly("time_s", &PointingResult::time_s)
      .def_readonly("message", &PointingResult::message);

  py::class_<PointingModel, ModelHolder>(m, "PointingModel",
                                         "Ray model of pointing with a robot's pointer over candidate scene objects.")
      .def(py::init([](const RobotHolder& robot, const SceneHolder& scene, const std::vector<std::string>& candidates,
                       const py::object& start, const std::string& link, const py::object& axis,
                       const py::object& offset, const std::string& aim, int n_rays, double half_angle,
                       const std::string& weight, double concentration, std::uint64_t seed, double lam, double standoff) {
             if (!robot) throw InvalidArgument("robot must be a legible.Robot");
             PointingOptions o;
             o.link = link;
             o.axis = vec3(axis, "axis");
             o.offset = vec3(offset, "offset");
             o.aim = pointerAimFromName(aim);
             o.rays.n_rays = n_rays;
             o.rays.half_angle = half_angle;
             o.rays.weight.kind = rayWeightKindFromName(weight);
             o.rays.weight.concentration = concentration;
             o.rays.seed = seed;
             o.lambda = lam;
             o.standoff = standoff;
             return std::make_shared<PointingModel>(robot, scene, candidates, toVector(start, "start", robot->dof()), o);
           }),
           py::arg("robot"), py::arg("scene"), py::arg("candidates"), py::arg("start"), py::arg("link"),
           py::arg("axis"), py::arg("offset"), py::arg("aim"), py::arg("n_rays"), py::arg("half_angle"),
           py::arg("weight"), py::arg("concentration"), py::arg("seed"), py::arg("lam"), py::arg("standoff"))
      .def_property_readonly("candidates", &PointingModel::candidates)
      .def_property_readonly("normalizer", &PointingModel::normalizer, "M of Eq. 8.6")
      .def_property_readonly("start", &PointingModel::start)
      .def_property_readonly("n_rays", [](const PointingModel& m) { return m.rays().weights.size(); })
      .def("evaluate",
           [](const PointingModel& m, const py::object& q, int goal) {
             KinematicsData data(m.robot());
             return m.evaluate(data, toVector(q, "q", m.robot().dof()), goal);
           },
           py::arg("q"), py::arg("goal"))
      .def("evaluate_pointer",
           [](const PointingModel& m, const py::object& origin, const py::object& axis, double proximity) {
             const PointerFrame p = frameArg(origin, axis);
             PointingEvaluation e = m.combine(m.rayValues(p), proximity);
             e.pointer = p;
             return e;
           },
           py::arg("origin"), py::arg("axis"), py::arg("proximity") = 0.0)
      .def("cast_rays",
           [](const PointingModel& m, const py::object& q, int goal) {
             m.checkGoal(goal);
             KinematicsData data(m.robot());
             return castDict(m, m.pointer(data, toVector(q, "q", m.robot().dof()), goal));
           },
           py::arg("q"), py::arg("goal"))
      .def("cast_rays_from",
           [](const PointingModel& m, const py::object& origin, const py::object& axis) {
             return castDict(m, frameArg(origin, axis));
           },
           py::arg("origin"), py::arg("axis"))
      .def("proximity", [](const PointingModel& m, const py::object& q) {
             return m.proximity(toVector(q, "q", m.robot().dof()));
           }, py::arg("q"));

  m.def("_optimize_pointing",
        [](const ModelHolder& model, int goal, const std::string& objective, int samples, int approach_samples, int restarts, int max_evaluations,
           int max_aim_evaluations, double initial_step, double min_step, std::uint64_t seed,
           const py::object& initial) {
          if (!model) throw InvalidArgument("model must be a legible.pointing.PointingModel");
          PointingSearchOptions o;
          o.samples = samples;
          o.approach_samples = approach_samples;
          o.restarts = restarts;
          o.max_evaluations = max_evaluations;
          o.max_aim_evaluations = max_aim_evaluations;
          o.initial_step = initial_step;
          o.min_step = min_step;
          o.seed = seed;
          if (!initial.is_none()) {
            const RowMatrix init = toMatrix(initial, "initial");
            for (Eigen::Index k = 0; k < init.rows(); ++k) o.initial.push_back(init.row(k).transpose());
          }
          const PointingObjective obj = pointingObjectiveFromName(objective);
          py::gil_scoped_release release;
          return optimizePointing(*model, goal, obj, o);
        },
        py::arg("model"), py::arg("goal"), py::arg("objective"), py::arg("samples"), py::arg("approach_samples"), py::arg("restarts"), py::arg("max_evaluations"),
        py::arg("max_aim_evaluations"), py::arg("initial_step"), py::arg("min_step"), py::arg("seed"),
        py::arg("initial") = py::none());
}

}  // namespace legible::python
