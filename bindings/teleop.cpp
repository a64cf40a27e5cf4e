// Teleop room: assistive teleoperation by policy blending (thesis §8.4) over the C++ core:
// goal predictors, arbitration functions, the per-tick controller and its fixed-rate loop.
// Conversion and documentation only.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "conversions.hpp"
#include "legible/teleop/arbitration.hpp"
#include "legible/teleop/goal_predictor.hpp"
#include "legible/teleop/teleop_controller.hpp"

namespace py = pybind11;

namespace legible::python {
namespace {

using namespace legible::teleop;

RobotHolder robotArg(const py::object& obj) {
  const auto robot = obj.cast<RobotHolder>();
  if (!robot) throw InvalidArgument("robot must be a legible.Robot");
  return robot;
}

ConfidenceKind confidenceArg(const std::string& name) {
  if (name == "distance") return ConfidenceKind::Distance;
  if (name == "probability") return ConfidenceKind::Probability;
  throw InvalidArgument("confidence must be 'distance' or 'probability', got '" + name + "'");
}

std::string confidenceName(ConfidenceKind k) { return k == ConfidenceKind::Distance ? "distance" : "probability"; }

py::dict reportDict(const TickReport& r) {
  py::dict d;
  d["q"] = r.q;
  d["u"] = r.u;
  d["p"] = r.p;
  d["step"] = r.step;
  d["probabilities"] = r.probabilities;
  d["predicted_goal"] = r.predicted_goal;
  d["confidence"] = r.confidence;
  d["alpha"] = r.alpha;
  d["time"] = r.time;
  d["blocked"] = r.blocked;
  return d;
}

}  // namespace

void bindTeleop(py::module_& m) {
  m.def("_teleop_distance_confidence", &distanceConfidence, py::arg("distance"), py::arg("max_distance"),
        "c = max(0, 1 - d / D) (thesis §8.4.2).");
  m.def("_teleop_blend", [](const py::object& u, const py::object& p, double alpha) {
        return blend(toVector(u, "u"), toVector(p, "p"), alpha);
      }, py::arg("u"), py::arg("p"), py::arg("alpha"), "(1 - alpha) u + alpha p (policy blending, thesis §8.4).");

  py::class_<GoalPredictor, GoalPredictorPtr>(m, "GoalPredictor", "Predicts the teleoperator's goal (thesis §8.4).")
      .def_property_readonly("name", &GoalPredictor::name)
      .def_property_readonly("n_goals", &GoalPredictor::numGoals)
      .def("predict", [](GoalPredictor& g, const py::object& start, const py::object& current, double t) {
             Vector out(g.numGoals());
             g.predict(toVector(start, "start", g.configurationDim()), toVector(current, "current", g.configurationDim()), t, out);
             return out;
           }, py::arg("start"), py::arg("current"), py::arg("t") = 0.5,
           "P(G | xi_{start->current}) at time fraction t in [0, 1).");
  py::class_<ObserverGoalPredictor, GoalPredictor, std::shared_ptr<ObserverGoalPredictor>>(
      m, "ObserverGoalPredictor", "Eq. 3.18 of an existing legible.Observer, run on the user's input.")
      .def(py::init([](std::shared_ptr<Observer> o) {
             if (!o) throw InvalidArgument("observer must be a legible.Observer");
             return std::make_shared<ObserverGoalPredictor>(o);
           }), py::arg("observer"));
  py::class_<AmnesicGoalPredictor, GoalPredictor, std::shared_ptr<AmnesicGoalPredictor>>(
      m, "AmnesicGoalPredictor", "The goal closest to the tip in workspace distance (thesis §8.4.3).")
      .def(py::init([](const py::object& robot, const py::object& goal_positions) {
             return std::make_shared<AmnesicGoalPredictor>(robotArg(robot), toMatrix(goal_positions, "goal_positions"));
           }), py::arg("robot"), py::arg("goal_positions"));
  py::class_<KnownGoalPredictor, GoalPredictor, std::shared_ptr<KnownGoalPredictor>>(
      m, "KnownGoalPredictor", "The robot is told the goal.")
      .def(py::init<int, int, int>(), py::arg("n_goals"), py::arg("goal"), py::arg("dof"));

  py::class_<Arbitration, std::shared_ptr<Arbitration>>(m, "Arbitration", "alpha(c): how much the robot's policy counts (Fig. 8.22).")
      .def_property_readonly("name", &Arbitration::name)
      .def("__call__", &Arbitration::alpha, py::arg("confidence"));
  py::class_<TimidArbitration, Arbitration, std::shared_ptr<TimidArbitration>>(
      m, "TimidArbitration", "alpha = plateau * min(1, c / saturation): never takes full charge.")
      .def(py::init<double, double>(), py::arg("plateau") = 0.5, py::arg("saturation") = 0.6)
      .def_property_readonly("plateau", &TimidArbitration::plateau)
      .def_property_readonly("saturation", &TimidArbitration::saturation);
  py::class_<AggressiveArbitration, Arbitration, std::shared_ptr<AggressiveArbitration>>(
      m, "AggressiveArbitration", "alpha = maximum * clamp((c - threshold) / ramp, 0, 1): takes charge past a threshold.")
      .def(py::init<double, double, double>(), py::arg("threshold") = 0.3, py::arg("ramp") = 0.1, py::arg("maximum") = 1.0)
      .def_property_readonly("threshold", &AggressiveArbitration::threshold)
      .def_property_readonly("ramp", &AggressiveArbitration::ramp)
      .def_property_readonly("maximum", &AggressiveArbitration::maximum);
  py::class_<ConstantArbitration, Arbitration, std::shared_ptr<ConstantArbitration>>(m, "ConstantArbitration")
      .def(py::init<double>(), py::arg("value"));
  py::class_<FunctionArbitration, Arbitration, std::shared_ptr<FunctionArbitration>>(
      m, "FunctionArbitration", "A user-supplied alpha(c) (a Python callable); values are checked to lie in [0, 1].")
      .def(py::init<std::function<double(double)>, std::string>(), py::arg("function"), py::arg("name") = "custom");

  py::class_<TeleopOptions>(m, "TeleopOptions", "Options of TeleopController (see legible.teleop).")
      .def(py::init<>())
      .def_readwrite("rate_hz", &TeleopOptions::rate_hz)
      .def_readwrite("max_joint_speed", &TeleopOptions::max_joint_speed)
      .def_property("confidence", [](const TeleopOptions& o) { return confidenceName(o.confidence); },
                    [](TeleopOptions& o, const std::string& s) { o.confidence = confidenceArg(s); })
      .def_readwrite("confidence_distance", &TeleopOptions::confidence_distance)
      .def_readwrite("horizon", &TeleopOptions::horizon)
      .def_readwrite("max_time_fraction", &TeleopOptions::max_time_fraction)
      .def_readwrite("collision_resolution", &TeleopOptions::collision_resolution);

  py::class_<TeleopController>(m, "TeleopController",
                               "Assistive teleoperation by policy blending, one tick at a time (thesis §8.4).")
      .def(py::init([](const py::object& robot, const py::object& scene, const py::object& goal_configurations,
                       GoalPredictorPtr predictor, std::shared_ptr<Arbitration> arbitration, const TeleopOptions& options,
                       const py::object& goal_positions) {
             ScenePtr s;
             if (!scene.is_none()) {
               const auto holder = scene.cast<SceneHolder>();
               if (!holder) throw InvalidArgument("scene must be a legible.Scene or None");
               s = std::make_shared<const Scene>(*holder);
             }
             if (!predictor) throw InvalidArgument("predictor must be a legible.teleop predictor");
             if (!arbitration) throw InvalidArgument("arbitration must be a legible.teleop arbitration");
             const RowMatrix gx = goal_positions.is_none() ? RowMatrix() : toMatrix(goal_positions, "goal_positions");
             return std::make_unique<TeleopController>(robotArg(robot), s, toMatrix(goal_configurations, "goal_configurations"),
                                                       std::move(predictor), std::move(arbitration), options, gx);
           }), py::arg("robot"), py::arg("scene"), py::arg("goal_configurations"), py::arg("predictor"),
           py::arg("arbitration"), py::arg("options") = TeleopOptions(), py::arg("goal_positions") = py::none())
      .def("reset", [](TeleopController& c, const py::object& start, const py::object& user_start) {
             std::optional<Vector> us;
             if (!user_start.is_none()) us = toVector(user_start, "user_start");
             c.reset(toVector(start, "start"), us);
           }, py::arg("start"), py::arg("user_start") = py::none())
      .def("tick", [](TeleopController& c, const py::object& u) { return reportDict(c.tick(toVector(u, "user_input"))); },
           py::arg("user_input"), "One control tick for the user's target configuration; returns the tick's report.")
      .def("tip_position", [](TeleopController& c, const py::object& q) -> Eigen::Vector3d {
             return c.tipPosition(toVector(q, "q", c.robot().dof()));
           }, py::arg("q"))
      .def_property_readonly("q", &TeleopController::configuration)
      .def_property_readonly("time", &TeleopController::time)
      .def_property_readonly("step_limit", &TeleopController::stepLimit)
      .def_property_readonly("n_goals", &TeleopController::numGoals)
      .def_property_readonly("goal_configurations", &TeleopController::goalConfigurations)
      .def_property_readonly("goal_positions", &TeleopController::goalPositions)
      .def_property_readonly("options", &TeleopController::options);

  m.def("_teleop_run_fixed_rate",
        [](TeleopController& c, const py::function& input, int ticks, bool realtime, const py::object& stop) {
          auto in = [&input](const TickReport* r) {
            const py::object out = r ? input(reportDict(*r)) : input(py::none());
            return toVector(out, "input(...) result");
          };
          std::function<bool(const TickReport&)> st;
          if (!stop.is_none()) {
            const py::function f = stop.cast<py::function>();
            st = [f](const TickReport& r) { return f(reportDict(r)).cast<bool>(); };
          }
          const LoopLog log = runFixedRate(c, in, ticks, realtime, st);
          py::dict d;
          d["q"] = log.q;
          d["inputs"] = log.inputs;
          d["alpha"] = log.alpha;
          d["confidence"] = log.confidence;
          d["predicted_goal"] = log.predicted_goal;
          d["blocked"] = log.blocked;
          d["compute_us"] = log.compute_us;
          d["overruns"] = log.overruns;
          d["ticks"] = log.ticks;
          return d;
        },
        py::arg("controller"), py::arg("input"), py::arg("ticks"), py::arg("realtime") = false, py::arg("stop") = py::none());
}

}  // namespace legible::python
