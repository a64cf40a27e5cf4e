// Observer room: the observer's goal inference, its scores and gradients, and observer-aware
// planning (legible, deceptive), all over the C++ core. Conversion and documentation only.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.hpp"
#include "conversions.hpp"
#include "legible/observer/deception_cost.hpp"
#include "legible/observer/goal_configuration.hpp"
#include "legible/observer/legibility_cost.hpp"
#include "legible/observer/observer.hpp"
#include "legible/observer/observer_planning.hpp"
#include "legible/observer/obstacle_potential.hpp"
#include "legible/observer/predictability.hpp"

namespace py = pybind11;

namespace legible::python {
namespace {

using ObserverHolder = std::shared_ptr<Observer>;

// Goals: a 2-D array (n_goals, dim), or a 1-D array for a single goal.
RowMatrix goalsArg(const py::object& obj) {
  const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!arr) throw InvalidArgument("goals must be an array of numbers of shape (n_goals, dim)");
  if (arr.size() == 0) throw InvalidArgument("goals must contain at least one goal, got none");
  if (arr.ndim() == 1) return toMatrix(py::reinterpret_borrow<py::object>(arr).attr("reshape")(1, -1), "goals");
  return toMatrix(obj, "goals");
}

TimeWeighting weightingArg(const py::object& obj, double discount) {
  if (obj.is_none()) return TimeWeighting::linear();
  if (py::isinstance<py::str>(obj)) return TimeWeighting::fromName(obj.cast<std::string>(), discount);
  return TimeWeighting::custom(toVector(obj, "weighting"));
}

PinholeCamera cameraArg(const py::object& obj) {
  if (py::isinstance<PinholeCamera>(obj)) return obj.cast<PinholeCamera>();
  throw InvalidArgument("camera must be a legible.Camera (e.g. legible.Camera.look_at(eye, target))");
}

// inference_options: a dict of GoalInferenceOptions fields (unknown keys rejected here, the
// values checked by makeGoalInference).
GoalInferenceOptions inferenceOptionsArg(const py::object& obj) {
  GoalInferenceOptions o;
  if (obj.is_none()) return o;
  if (!py::isinstance<py::dict>(obj)) throw InvalidArgument("inference_options must be a dict or None");
  for (const auto& item : obj.cast<py::dict>()) {
    const std::string key = py::str(item.first);
    const py::handle v = item.second;
    if (key == "max_iterations") o.max_iterations = v.cast<int>();
    else if (key == "tolerance") o.tolerance = v.cast<double>();
    else if (key == "lower") o.lower = toVector(py::reinterpret_borrow<py::object>(v), "inference_options lower");
    else if (key == "upper") o.upper = toVector(py::reinterpret_borrow<py::object>(v), "inference_options upper");
    else if (key == "resolution") o.resolution = v.cast<double>();
    else
      throw InvalidArgument("inference_options has an unknown key '" + key +
                            "' (known: max_iterations, tolerance, lower, upper, resolution)");
  }
  return o;
}

// obstacles: a list of (centre, radius) pairs in the observed space, or a Scene.
ObserverPotentialPtr obstaclesArg(const py::object& obj, double weight, const ObservationModel& space) {
  if (obj.is_none()) return nullptr;
  if (py::isinstance<Scene>(obj)) return ObstaclePotential::fromScene(*obj.cast<SceneHolder>(), weight, space);
  std::vector<Vector> centres;
  std::vector<double> radii;
  for (const py::handle& item : obj) {
    const auto pair = py::reinterpret_borrow<py::sequence>(item);
    if (py::len(pair) != 2) throw InvalidArgument("obstacles must be a list of (centre, radius) pairs");
    centres.push_back(toVector(pair[0], "obstacle centre"));
    radii.push_back(pair[1].cast<double>());
  }
  if (centres.empty()) throw InvalidArgument("obstacles must contain at least one (centre, radius), got none");
  RowMatrix c(static_cast<Eigen::Index>(centres.size()), centres[0].size());
  for (std::size_t k = 0; k < centres.size(); ++k) {
    requireVector(centres[k], c.cols(), "obstacle centre " + std::to_string(k));
    c.row(static_cast<Eigen::Index>(k)) = centres[k].transpose();
  }
  return std::make_shared<ObstaclePotential>(c, Eigen::Map<const Vector>(radii.data(), radii.size()), weight);
}

ObserverHolder makeObserver(const py::object& goals, const py::object& prior, const std::string& space,
                            const py::object& robot_obj, const py::object& weighting,
                            const py::object& weights, const py::object& camera,
                            const py::object& occluders, const py::object& link,
                            const py::object& extra_joints, double discount, const py::object& inference,
                            const py::object& inference_options, const py::object& obstacles,
                            double obstacle_weight, double orientation_scale, const py::object& orientation_axis) {
  ObserverOptions o;
  if (!inference.is_none()) {
    if (!py::isinstance<py::str>(inference))
      throw InvalidArgument("inference must be 'closed_form', 'laplace' or 'soft_value_iteration'");
    o.inference = makeGoalInference(inference.cast<std::string>(), inferenceOptionsArg(inference_options));
  } else if (!inference_options.is_none()) {
    o.inference = makeGoalInference(obstacles.is_none() ? "closed_form" : "laplace", inferenceOptionsArg(inference_options));
  }
  if (!prior.is_none()) o.prior = toVector(prior, "prior");
  if (!weights.is_none()) o.weights = toVector(weights, "weights");
  o.weighting = weightingArg(weighting, discount);
  if (!occluders.is_none()) {
    for (const py::handle& item : occluders) {
      const auto pair = py::reinterpret_borrow<py::sequence>(item);
      if (py::len(pair) != 2) throw InvalidArgument("occluders must be a list of (lower, upper) corner pairs");
      o.occluders.push_back({toVector(pair[0], "occluder lower corner"), toVector(pair[1], "occluder upper corner")});
    }
  }
  const RowMatrix g = goalsArg(goals);
  ObservationModelPtr model;
  if (space == "configuration") {
    int dof = static_cast<int>(g.cols());
    if (!robot_obj.is_none()) {
      const auto robot = robot_obj.cast<RobotHolder>();
      if (!robot) throw InvalidArgument("robot must be a legible.Robot or None");
      dof = robot->dof();
    }
    if (!camera.is_none()) throw InvalidArgument("camera needs space='camera'");
    if (orientation_scale != 0.0) throw InvalidArgument("orientation_scale needs space='end_effector'");
    model = std::make_shared<ConfigurationObservation>(dof);
  } else if (space == "end_effector" || space == "camera") {
    if (robot_obj.is_none()) throw InvalidArgument("space='" + space + "' needs robot=");
    const auto robot = robot_obj.cast<RobotHolder>();
    if (!robot) throw InvalidArgument("robot must be a legible.Robot");
    int li = -1;
    if (!link.is_none()) li = py::isinstance<py::str>(link) ? robot->linkIndex(link.cast<std::string>()) : link.cast<int>();
    std::vector<int> extra;
    if (!extra_joints.is_none()) extra = extra_joints.cast<std::vector<int>>();
    const Eigen::Vector3d axis =
        orientation_axis.is_none() ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(toVector(orientation_axis, "orientation_axis", 3));
    if (space == "camera") {
      if (camera.is_none()) throw InvalidArgument("space='camera' needs camera=legible.Camera(...)");
      if (orientation_scale != 0.0) throw InvalidArgument("orientation_scale needs space='end_effector'");
      model = std::make_shared<WorkspaceObservation>(robot, cameraArg(camera), li, Eigen::Vector3d::Zero(), extra);
    } else {
      model = std::make_shared<WorkspaceObservation>(robot, li, Eigen::Vector3d::Zero(), extra, orientation_scale, axis);
    }
  } else {
    throw InvalidArgument("space must be 'configuration', 'end_effector' or 'camera', got '" + space + "'");
  }
  o.potential = obstaclesArg(obstacles, obstacle_weight, *model);
  return std::make_shared<Observer>(g, model, o);
}

std::string observerRepr(const Observer& o) {
  std::ostringstream os;
  os << "Observer(n_goals=" << o.numGoals() << ", space='" << o.model().space()
     << "', observed_dim=" << o.observedDim() << ", weighting='" << o.weighting().name()
     << "', occluders=" << o.occluders().size() << ", inference='" << o.inference().name() << "')";
  return os.str();
}

ObserverPlanOptions planOptions(int n_waypoints, const py::object& trust_region, int multi_start,
                                std::uint64_t seed, double perturbation, const py::object& initial,
                                const py::object& predictable_options, const py::object& options) {
  ObserverPlanOptions o;
  o.n_waypoints = n_waypoints;
  if (!trust_region.is_none()) o.trust_region = trust_region.cast<double>();
  o.multi_start = multi_start;
  o.seed = seed;
  o.perturbation = perturbation;
  if (!initial.is_none()) o.initial = toMatrix(initial, "initial");
  if (!predictable_options.is_none()) o.predictable = predictable_options.cast<ChompOptions>();
  if (!options.is_none()) o.optimizer = options.cast<ChompOptions>();
  validate(o.predictable);
  validate(o.optimizer);
  return o;
}

ScenePtr sceneArg(const py::object& scene_obj) {
  if (scene_obj.is_none()) return nullptr;
  const SceneHolder scene = scene_obj.cast<SceneHolder>();
  if (!scene) throw InvalidArgument("scene must be a legible.Scene or None");
  return std::make_shared<const Scene>(*scene);  // solves run without the GIL: use a copy
}

RobotHolder robotArg(const py::object& robot_obj) {
  const auto robot = robot_obj.cast<RobotHolder>();
  if (!robot) throw InvalidArgument("robot must be a legible.Robot");
  return robot;
}

}  // namespace

void bindObserver(py::module_& m) {
  py::class_<PinholeCamera>(m, "Camera",
                            "A pinhole camera for a viewpoint observer (thesis §8.1): `pose` maps camera to "
                            "world coordinates, the camera looks along its +z axis and projects p to f (x/z, y/z).")
      .def(py::init([](const py::object& pose, double focal_length) {
             PinholeCamera c;
             if (!pose.is_none()) {
               const RowMatrix p = toMatrix(pose, "pose");
               if (p.rows() != 4 || p.cols() != 4) throw InvalidArgument("pose must be a (4, 4) transform");
               c.pose.matrix() = p;
             }
             if (!(focal_length > 0.0)) throw InvalidArgument("focal_length must be > 0");
             c.focal_length = focal_length;
             return c;
           }),
           py::arg("pose") = py::none(), py::arg("focal_length") = 1.0)
      .def_static("look_at",
                  [](const py::object& eye, const py::object& target, const py::object& up, double f) {
                    const Vector e = toVector(eye, "eye"), t = toVector(target, "target"), u = toVector(up, "up");
                    requireVector(e, 3, "eye");
                    requireVector(t, 3, "target");
                    requireVector(u, 3, "up");
                    return lookAtCamera(e, t, u, f);
                  },
                  py::arg("eye"), py::arg("target"), py::arg("up") = std::vector<double>{0, 0, 1},
                  py::arg("focal_length") = 1.0, "A camera at `eye` looking at `target`.")
      .def_property_readonly("pose", [](const PinholeCamera& c) { return Matrix4R(c.pose.matrix()); })
      .def_readonly("focal_length", &PinholeCamera::focal_length)
      .def("__repr__", [](const PinholeCamera& c) {
        std::ostringstream os;
        const auto t = c.pose.translation();
        os << "Camera(position=(" << t.x() << ", " << t.y() << ", " << t.z() << "), focal_length=" << c.focal_length << ")";
        return os.str();
      });

  py::class_<Observer, ObserverHolder>(m, "Observer",
                                       "The model of a person watching the robot (thesis §3.3): goals, prior, the cost C it "
                                       "assumes (Eq. 3.7, weights C_W) in an observed space, occluders. See legible.Observer.")
      .def(py::init(&makeObserver), py::arg("goals"), py::arg("prior") = py::none(),
           py::arg("space") = "configuration", py::arg("robot") = py::none(), py::arg("weighting") = "linear",
           py::arg("weights") = py::none(), py::arg("camera") = py::none(), py::arg("occluders") = py::none(),
           py::arg("link") = py::none(), py::arg("extra_joints") = py::none(), py::arg("discount") = 3.0,
           py::arg("inference") = py::none(), py::arg("inference_options") = py::none(),
           py::arg("obstacles") = py::none(), py::arg("obstacle_weight") = 1.0,
           py::arg("orientation_scale") = 0.0, py::arg("orientation_axis") = py::none())
      .def_property_readonly("inference", [](const Observer& o) { return o.inference().name(); },
                             "How P(G | snippet) is computed: 'closed_form' (Eq. 3.18), 'laplace' (Eq. 3.17) "
                             "or 'soft_value_iteration' (Eq. 3.13).")
      .def_property_readonly("has_gradient", [](const Observer& o) { return o.inference().hasGradient(); },
                             "False for an inference without a gradient (the planners refuse it).")
      .def_property_readonly("n_goals", &Observer::numGoals)
      .def_property_readonly("dof", &Observer::configurationDim, "Configuration size of the watched robot.")
      .def_property_readonly("observed_dim", &Observer::observedDim)
      .def_property_readonly("space", [](const Observer& o) { return o.model().space(); })
      .def_property_readonly("goals", &Observer::userGoals, "Goals as given, (n_goals, dim).")
      .def_property_readonly("observed_goals", &Observer::goals, "Goals in the observed space.")
      .def_property_readonly("prior", &Observer::prior)
      .def_property_readonly("weights", &Observer::weights)
      .def_property_readonly("weighting", [](const Observer& o) { return o.weighting().name(); })
      .def("goal_probabilities",
           [](const Observer& o, const py::object& t) { return o.goalProbabilities(toMatrix(t, "trajectory")); },
           py::arg("trajectory"), "P(G | xi_{S->xi(t_i)}) at every waypoint, (N, n_goals) (Eqs. 3.11-3.18).")
      .def("log_goal_probabilities",
           [](const Observer& o, const py::object& t) { return o.logGoalProbabilities(toMatrix(t, "trajectory")); },
           py::arg("trajectory"), "log P(G | xi_{S->xi(t_i)}), (N, n_goals).")
      .def("legibility",
           [](const Observer& o, const py::object& t, int g, const py::object& w, double discount) {
             const TimeWeighting tw = w.is_none() ? o.weighting() : weightingArg(w, discount);
             return legibilityScore(o, toMatrix(t, "trajectory"), g, tw);
           },
           py::arg("trajectory"), py::arg("goal_index"), py::arg("weighting") = py::none(), py::arg("discount") = 3.0,
           "LEGIBILITY[xi] of Eq. 3.19 for goal `goal_index`.")
      .def("legibility_gradient",
           [](const ObserverHolder& o, const py::object& t, int g) {
             LegibilityCost c(o, g);
             Trajectory grad;
             c.valueAndGradient(toMatrix(t, "trajectory"), grad);
             return Trajectory(-grad);
           },
           py::arg("trajectory"), py::arg("goal_index"), "d LEGIBILITY / d xi, (N, dof) (Eqs. 6.6-6.9).")
      .def("predictability", [](const Observer& o, const py::object& t) { return predictability(o, toMatrix(t, "trajectory")); },
           py::arg("trajectory"), "PREDICTABILITY[xi] = exp(-C[xi]) (Eq. 3.9).")
      .def("log_predictability",
           [](const Observer& o, const py::object& t) { return logPredictability(o, toMatrix(t, "trajectory")); },
           py::arg("trajectory"), "-C[xi] (Eq. 3.9 in log space).")
      .def("cost", [](const Observer& o, const py::object& t) { return o.cost(toMatrix(t, "trajectory")); },
           py::arg("trajectory"), "The observer's cost C[xi] = 1/2 sum ||y_{i+1} - y_i||_W^2 / dt (Eq. 3.7).")
      .def("cost_gradient",
           [](const Observer& o, const py::object& t) {
             ObserverWorkspace ws;
             Trajectory grad;
             o.costAndGradient(toMatrix(t, "trajectory"), ws, grad);
             return grad;
           },
           py::arg("trajectory"), "dC/dxi (§5.1).")
      .def("deception",
           [](const ObserverHolder& o, const py::object& t, int g, const std::string& s, int decoy) {
             DeceptionCost c(o, deceptionStrategyFromName(s), g, decoy);
             return c.value(toMatrix(t, "trajectory"));
           },
           py::arg("trajectory"), py::arg("goal_index"), py::arg("strategy") = "decoy", py::arg("decoy_index") = -1,
           "The deception functional the planner minimises (Eqs. 8.1-8.3; see deception_cost.hpp).")
      .def("deception_gradient",
           [](const ObserverHolder& o, const py::object& t, int g, const std::string& s, int decoy) {
             DeceptionCost c(o, deceptionStrategyFromName(s), g, decoy);
             Trajectory grad;
             c.valueAndGradient(toMatrix(t, "trajectory"), grad);
             return grad;
           },
           py::arg("trajectory"), py::arg("goal_index"), py::arg("strategy") = "decoy", py::arg("decoy_index") = -1)
      .def("value_function",
           [](const Observer& o, const py::object& y, int g, double t) { return o.valueFunction(toVector(y, "y"), g, t); },
           py::arg("y"), py::arg("goal"), py::arg("t"), "V_G(y, t) = ||G - y||_W^2 / (2 (1 - t)) (Eq. 3.18).")
      .def("visibility", [](const Observer& o, const py::object& t) { return o.visibility(toMatrix(t, "trajectory")); },
           py::arg("trajectory"), "Which waypoints the observer sees (occluders).")
      .def("first_confident_time",
           [](const Observer& o, const py::object& t, int g, double thr) {
             return firstConfidentTime(o, toMatrix(t, "trajectory"), g, thr);
           },
           py::arg("trajectory"), py::arg("goal_index"), py::arg("threshold") = 0.8,
           "First t at which P(goal) exceeds `threshold`, -1 if never.")
      .def("observe",
           [](const Observer& o, const py::object& t) { return o.observedPoints(toMatrix(t, "trajectory")); },
           py::arg("trajectory"), "The observed points y_i = T(xi_i), (N, observed_dim).")
      .def("goal_configuration",
           [](const Observer& o, int g, const py::object& start, std::uint64_t seed) {
             const Vector s = start.is_none() ? Vector() : toVector(start, "start");
             py::gil_scoped_release release;
             return goalConfiguration(o, g, s, seed);
           },
           py::arg("goal_index"), py::arg("start") = py::none(), py::arg("seed") = 0,
           "The configuration a planner ends at for goal `goal_index`: the goal itself for a configuration "
           "observer, else position-only IK of the observed link from `start` (with the goal's extra-joint "
           "values). Raises PlanningError if IK fails.")
      .def("__repr__", &observerRepr);

  m.def("_default_observer_optimizer", &ObserverPlanOptions::defaultObserverOptimizer,
        "The default CHOMP settings of the observer-aware solve (plan_legible's options=None).");
  m.def("_default_predictable_options", &ObserverPlanOptions::defaultPredictableOptions,
        "The default CHOMP settings of the predictable solve.");
  m.def("_plan_predictable",
        [](const py::object& robot, const py::object& scene, const py::object& start, const py::object& goal,
           int n, const py::object& options, const py::object& observer) {
          ObserverPlanOptions o = planOptions(n, py::none(), 0, 0, 0.0, py::none(), options, py::none());
          const RobotHolder r = robotArg(robot);
          const ScenePtr s = sceneArg(scene);
          const Vector a = toVector(start, "start"), b = toVector(goal, "goal");
          const ObserverHolder obs = observer.is_none() ? ObserverHolder() : observer.cast<ObserverHolder>();
          py::gil_scoped_release release;
          return planPredictable(r, s, a, b, o, obs);
        },
        py::arg("robot"), py::arg("scene"), py::arg("start"), py::arg("goal"), py::arg("n_waypoints"),
        py::arg("options") = py::none(), py::arg("observer") = py::none());

  m.def("_plan_observer",
        [](const py::object& robot, const py::object& scene, const py::object& start, const py::object& goal,
           const ObserverHolder& observer, int goal_index, const std::string& strategy, int decoy_index, int n,
           const py::object& trust_region, int multi_start, std::uint64_t seed, double perturbation,
           const py::object& initial, const py::object& predictable_options, const py::object& options,
           const std::vector<ConstraintPtr>& constraints) {
          if (!observer) throw InvalidArgument("observer must be a legible.Observer");
          ObserverPlanOptions o = planOptions(n, trust_region, multi_start, seed, perturbation, initial,
                                              predictable_options, options);
          o.constraints = constraints;
          const RobotHolder r = robotArg(robot);
          const ScenePtr s = sceneArg(scene);
          const Vector a = toVector(start, "start"), b = toVector(goal, "goal");
          const bool legible = strategy == "legible";
          const DeceptionStrategy ds = legible ? DeceptionStrategy::Decoy : deceptionStrategyFromName(strategy);
          py::gil_scoped_release release;
          return legible ? planLegible(r, s, a, b, observer, goal_index, o)
                         : planDeceptive(r, s, a, b, observer, goal_index, ds, decoy_index, o);
        },
        py::arg("robot"), py::arg("scene"), py::arg("start"), py::arg("goal"), py::arg("observer"),
        py::arg("goal_index"), py::arg("strategy"), py::arg("decoy_index"), py::arg("n_waypoints"),
        py::arg("trust_region"), py::arg("multi_start"), py::arg("seed"), py::arg("perturbation"),
        py::arg("initial"), py::arg("predictable_options"), py::arg("options"),
        py::arg("constraints") = std::vector<ConstraintPtr>{});
}

}  // namespace legible::python
