// One binder per room of the library; module.cpp calls them in dependency order.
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

}  // namespace legible::python
