// One binder per room of the library; module.cpp calls them in dependency order.
// Holder conventions shared by all binders: RobotModel is bound with a
// std::shared_ptr<RobotModel> holder (Python name Robot), Scene with std::shared_ptr<Scene>;
// functions that take robots or scenes accept those holders and pass them on as the core's
// RobotModelPtr / ScenePtr (pointers to const). Result and PlanStatus are bound in chomp.cpp.
#pragma once

#include <pybind11/pybind11.h>

namespace legible::python {

void bindErrors(pybind11::module_& m);
void bindRobot(pybind11::module_& m);
void bindWorld(pybind11::module_& m);
void bindChomp(pybind11::module_& m);
void bindConstraints(pybind11::module_& m);
void bindObserver(pybind11::module_& m);
void bindFunctional(pybind11::module_& m);
void bindDemonstrations(pybind11::module_& m);
void bindTeleop(pybind11::module_& m);
void bindPointing(pybind11::module_& m);
void bindLearning(pybind11::module_& m);
void bindSphereCollision(pybind11::module_& m);
void bindOpenProblems(pybind11::module_& m);

}  // namespace legible::python
