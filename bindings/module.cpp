// The compiled core of the Python package: conversion and documentation only, no logic.
#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of legible: robot models, collision checking, CHOMP, observers, OMPL.";
  using namespace legible::python;
  bindErrors(m);
  bindRobot(m);
  bindWorld(m);
  bindChomp(m);
  bindConstraints(m);
  bindObserver(m);
  bindFunctional(m);
  bindDemonstrations(m);
  bindTeleop(m);
  bindPointing(m);
  bindLearning(m);
  bindSphereCollision(m);
  bindOpenProblems(m);
}
