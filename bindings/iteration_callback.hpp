// A Python callable as CHOMP's per-iteration observer (ChompOptions::on_iteration). The solve
// runs without the GIL, so each call re-acquires it. An exception raised by the callable
// leaves the solver as py::error_already_set (the solver holds no state that needs it caught)
// and reaches the caller as the original Python exception. The observer owns the callable
// through a shared_ptr whose deleter takes the GIL, so options carrying it may be copied and
// destroyed without the GIL (as the planners do while the GIL is released).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "legible/chomp/chomp_solver.hpp"

namespace legible::python {

/// The observer calling `callback` (None: no observer). Raises TypeError naming `argument`
/// unless `callback` is None or callable. The callable's return value stops the solve when it
/// is falsy and not None (so a callable returning nothing never stops it).
inline IterationObserver iterationObserver(const pybind11::object& callback, const char* argument = "callback") {
  namespace py = pybind11;
  if (callback.is_none()) return {};
  if (!PyCallable_Check(callback.ptr()))
    throw py::type_error(std::string(argument) + " must be callable or None, got " +
                         std::string(py::str(py::type::handle_of(callback).attr("__name__"))));
  std::shared_ptr<py::object> fn(new py::object(callback), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
  return [fn](const IterationInfo& info) {
    py::gil_scoped_acquire gil;
    py::object r = (*fn)(info);
    return r.is_none() || PyObject_IsTrue(r.ptr()) == 1;
  };
}

}  // namespace legible::python
