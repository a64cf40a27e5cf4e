// Open problems of thesis Ch. 9: goal regions for the observer (region_goal.hpp,
// region_observer.hpp, region_planning.hpp) and several observers
// (multi_observer_legibility.hpp, multi_observer_planning.hpp). Conversion and documentation
// only; python/legible/{regions,observers}.py build the friendly layer on these.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "conversions.hpp"
#include "legible/observer/multi_observer_planning.hpp"
#include "legible/observer/region_planning.hpp"

namespace py = pybind11;

namespace legible::python {
namespace {

using ObserverHolder = std::shared_ptr<Observer>;

ScenePtr sceneOrNull(const py::object& scene_obj) {
  if (scene_obj.is_none()) return nullptr;
  const SceneHolder scene = scene_obj.cast<SceneHolder>();
  if (!scene) throw InvalidArgument("scene must be a legible.Scene or None");
  return std::make_shared<const Scene>(*scene);  // solves run without the GIL: use a copy
}

RobotHolder robotOf(const py::object& robot_obj) {
  const auto robot = robot_obj.cast<RobotHolder>();
  if (!robot) throw InvalidArgument("robot must be a legible.Robot");
  return robot;
}

std::vector<ObserverPtr> observerList(const std::vector<ObserverHolder>& obs) {
  std::vector<ObserverPtr> out;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    if (!obs[k]) throw InvalidArgument("observers[" + std::to_string(k) + "] must be a legible.Observer");
    out.push_back(obs[k]);
  }
  return out;
}

}  // namespace

void bindOpenProblems(py::module_& m) {
  py::class_<ObserverRegion, std::shared_ptr<ObserverRegion>>(m, "ObserverRegion",
                                                "A goal region in an observer's observed space (region_goal.hpp).")
      .def_property_readonly("kind", &ObserverRegion::kind)
      .def_property_readonly("dim", &ObserverRegion::dim)
      .def_property_readonly("centre", &ObserverRegion::centre)
      .def("closest_point",
           [](const ObserverRegion& r, const py::object& y, const py::object& w) {
             return r.closestPoint(toVector(y, "y", r.dim()), toVector(w, "weights", r.dim()));
           },
           py::arg("y"), py::arg("weights"), "The point of the region nearest y in ||.||_W.")
      .def("log_marginal",
           [](const ObserverRegion& r, const py::object& y, const py::object& s, double tau, const py::object& w) {
             Vector mean;
             const double v = r.checkedLogMarginal(toVector(y, "y", r.dim()), toVector(s, "start", r.dim()), tau,
                                                   toVector(w, "weights", r.dim()), &mean);
             return py::make_tuple(v, mean);
           },
           py::arg("y"), py::arg("start"), py::arg("tau"), py::arg("weights"),
           "(log M_R(y, S, tau), tilted mean m_R) of region_goal.hpp.");

  py::class_<BoxRegion, ObserverRegion, std::shared_ptr<BoxRegion>>(
      m, "BoxRegion", "g = origin + D s, s in [lower, upper]: closed form (W-orthogonal directions).")
      .def(py::init([](const py::object& origin, const py::object& directions, const py::object& lower,
                       const py::object& upper) {
             return std::make_shared<BoxRegion>(toVector(origin, "origin"), toMatrix(directions, "directions"),
                                                toVector(lower, "lower"), toVector(upper, "upper"));
           }),
           py::arg("origin"), py::arg("directions"), py::arg("lower"), py::arg("upper"))
      .def_static("box", [](const py::object& lo, const py::object& hi) {
            return BoxRegion::box(toVector(lo, "lower"), toVector(hi, "upper"));
          }, py::arg("lower"), py::arg("upper"), "The axis-aligned box [lower, upper].")
      .def_static("segment", [](const py::object& a, const py::object& b) {
            return BoxRegion::segment(toVector(a, "a"), toVector(b, "b"));
          }, py::arg("a"), py::arg("b"), "The segment from a to b.")
      .def_property_readonly("origin", &BoxRegion::origin)
      .def_property_readonly("directions", &BoxRegion::directions)
      .def_property_readonly("lower", &BoxRegion::lower)
      .def_property_readonly("upper", &BoxRegion::upper);

  py::class_<SampledRegion, ObserverRegion, std::shared_ptr<SampledRegion>>(
      m, "SampledRegion", "A weighted set of goals (quadrature nodes or samples).")
      .def(py::init([](const py::object& points, const py::object& weights) {
             return std::make_shared<SampledRegion>(toMatrix(points, "points"),
                                                    weights.is_none() ? Vector() : toVector(weights, "weights"));
           }),
           py::arg("points"), py::arg("weights") = py::none())
      .def_property_readonly("points", &SampledRegion::points)
      .def_property_readonly("weights", &SampledRegion::quadratureWeights);

  py::class_<CircleRegion, SampledRegion, std::shared_ptr<CircleRegion>>(
      m, "CircleRegion", "A circle c + r (cos a u + sin a v), trapezoidal rule of `nodes` points.")
      .def(py::init([](const py::object& c, const py::object& u, const py::object& v, double r, int nodes) {
             return std::make_shared<CircleRegion>(toVector(c, "centre"), toVector(u, "u"), toVector(v, "v"), r, nodes);
           }),
           py::arg("centre"), py::arg("u"), py::arg("v"), py::arg("radius"), py::arg("nodes") = 64)
      .def_property_readonly("radius", &CircleRegion::radius);

  m.def("gauss_legendre_box", [](const py::object& lo, const py::object& hi, int order) {
          return gaussLegendreBox(toVector(lo, "lower"), toVector(hi, "upper"), order);
        }, py::arg("lower"), py::arg("upper"), py::arg("order"),
        "Tensor Gauss-Legendre rule of `order` nodes per axis over a box, as a SampledRegion.");
  m.def("gauss_legendre", [](int n) {
          Vector x, w;
          gaussLegendre(n, x, w);
          return py::make_tuple(x, w);
        }, py::arg("n"), "Gauss-Legendre nodes and weights on [-1, 1].");

  py::class_<RegionObserver, std::shared_ptr<RegionObserver>>(
      m, "RegionObserver", "Goal inference over goal regions, watching as a base Observer does.")
      .def(py::init([](const std::vector<std::shared_ptr<ObserverRegion>>& regions, const ObserverHolder& base,
                       const py::object& prior) {
             if (!base) throw InvalidArgument("base must be a legible.Observer");
             const std::vector<ObserverRegionPtr> rs(regions.begin(), regions.end());
             return std::make_shared<RegionObserver>(rs, base, prior.is_none() ? Vector() : toVector(prior, "prior"));
           }),
           py::arg("regions"), py::arg("base"), py::arg("prior") = py::none())
      .def_property_readonly("n_regions", &RegionObserver::numRegions)
      .def_property_readonly("prior", &RegionObserver::prior)
      .def_property_readonly("regions",
                             [](const RegionObserver& o) {
                               std::vector<std::shared_ptr<ObserverRegion>> out;
                               for (const auto& r : o.regions()) out.push_back(std::const_pointer_cast<ObserverRegion>(r));
                               return out;
                             })
      .def_property_readonly("base", [](const RegionObserver& o) { return std::const_pointer_cast<Observer>(o.basePtr()); })
      .def("goal_probabilities", [](const RegionObserver& o, const py::object& t) {
             return o.goalProbabilities(toMatrix(t, "trajectory"));
           }, py::arg("trajectory"), "P(R | xi_{0..i}) (N, n_regions).")
      .def("log_goal_probabilities", [](const RegionObserver& o, const py::object& t) {
             return o.logGoalProbabilities(toMatrix(t, "trajectory"));
           }, py::arg("trajectory"))
      .def("legibility", [](const RegionObserver& o, const py::object& t, int r) {
             return regionLegibility(o, toMatrix(t, "trajectory"), r, o.base().weighting());
           }, py::arg("trajectory"), py::arg("region_index"), "LEGIBILITY over regions (Eq. 3.19).")
      .def("legibility_gradient",
           [](const std::shared_ptr<RegionObserver>& o, const py::object& t, int r) {
             RegionLegibilityCost cost(o, r);
             Trajectory g;
             const double v = cost.valueAndGradient(toMatrix(t, "trajectory"), g);
             return py::make_tuple(-v, RowMatrix(-g));
           },
           py::arg("trajectory"), py::arg("region_index"), "(LEGIBILITY, dLEGIBILITY/dxi).");

  m.def("_plan_region",
        [](const py::object& robot, const py::object& scene, const py::object& start, const py::object& goal,
           const std::shared_ptr<RegionObserver>& observer, int region_index, const std::string& strategy, int n,
           const py::object& trust_region, const py::object& options, const py::object& predictable_options) {
          if (!observer) throw InvalidArgument("observer must be a RegionObserver");
          if (strategy != "legible" && strategy != "predictable")
            throw InvalidArgument("strategy must be 'legible' or 'predictable', got '" + strategy + "'");
          RegionPlanOptions o;
          o.n_waypoints = n;
          if (!trust_region.is_none()) o.trust_region = trust_region.cast<double>();
          if (!options.is_none()) o.optimizer = options.cast<ChompOptions>();
          if (!predictable_options.is_none()) o.predictable = predictable_options.cast<ChompOptions>();
          const RobotHolder r = robotOf(robot);
          const ScenePtr s = sceneOrNull(scene);
          const Vector a = toVector(start, "start"), b = toVector(goal, "goal");
          py::gil_scoped_release release;
          return strategy == "legible" ? planLegibleRegion(r, s, a, b, observer, region_index, o)
                                       : planPredictableRegion(r, s, a, b, observer, region_index, o);
        },
        py::arg("robot"), py::arg("scene"), py::arg("start"), py::arg("goal"), py::arg("observer"),
        py::arg("region_index"), py::arg("strategy"), py::arg("n_waypoints"), py::arg("trust_region"),
        py::arg("options"), py::arg("predictable_options"));

  py::class_<MultiObserverLegibilityCost, std::shared_ptr<MultiObserverLegibilityCost>>(
      m, "MultiObserverLegibility", "The combination of several observers' LEGIBILITY (expected, weighted, worst).")
      .def(py::init([](const std::vector<ObserverHolder>& observers, const std::vector<int>& goals,
                       const std::string& mode, const py::object& weights, double temperature) {
             return std::make_shared<MultiObserverLegibilityCost>(
                 observerList(observers), goals, multiObserverModeFromString(mode),
                 weights.is_none() ? Vector() : toVector(weights, "weights"), temperature);
           }),
           py::arg("observers"), py::arg("goal_indices"), py::arg("mode") = "expected", py::arg("weights") = py::none(),
           py::arg("temperature") = 0.02)
      .def("value", [](MultiObserverLegibilityCost& c, const py::object& t) {
             return -c.value(toMatrix(t, "trajectory"));
           }, py::arg("trajectory"), "The combined legibility (not its negative).")
      .def("gradient", [](MultiObserverLegibilityCost& c, const py::object& t) {
             Trajectory g;
             const double v = c.valueAndGradient(toMatrix(t, "trajectory"), g);
             return py::make_tuple(-v, RowMatrix(-g));
           }, py::arg("trajectory"), "(combined legibility, its gradient).")
      .def("legibilities", [](MultiObserverLegibilityCost& c, const py::object& t) {
             return c.legibilities(toMatrix(t, "trajectory"));
           }, py::arg("trajectory"))
      .def("combine", [](const MultiObserverLegibilityCost& c, const py::object& l) {
             return c.combine(toVector(l, "legibilities", c.numObservers()), nullptr);
           }, py::arg("legibilities"));

  m.def("_plan_legible_multi",
        [](const py::object& robot, const py::object& scene, const py::object& start, const py::object& goal,
           const std::vector<ObserverHolder>& observers, const std::vector<int>& goals, const std::string& mode,
           const py::object& weights, double temperature, int n, const py::object& trust_ratio,
           const py::object& options, const py::object& predictable_options) {
          MultiObserverPlanOptions o;
          o.n_waypoints = n;
          o.mode = multiObserverModeFromString(mode);
          if (!weights.is_none()) o.weights = toVector(weights, "weights");
          o.temperature = temperature;
          if (!trust_ratio.is_none()) o.trust_ratio = trust_ratio.cast<double>();
          if (!options.is_none()) o.optimizer = options.cast<ChompOptions>();
          if (!predictable_options.is_none()) o.predictable = predictable_options.cast<ChompOptions>();
          const RobotHolder r = robotOf(robot);
          const ScenePtr s = sceneOrNull(scene);
          const Vector a = toVector(start, "start"), b = toVector(goal, "goal");
          const std::vector<ObserverPtr> obs = observerList(observers);
          py::gil_scoped_release release;
          return planLegibleMulti(r, s, a, b, obs, goals, o);
        },
        py::arg("robot"), py::arg("scene"), py::arg("start"), py::arg("goal"), py::arg("observers"),
        py::arg("goal_indices"), py::arg("mode"), py::arg("weights"), py::arg("temperature"),
        py::arg("n_waypoints"), py::arg("trust_ratio"), py::arg("options"), py::arg("predictable_options"));
}

}  // namespace legible::python
