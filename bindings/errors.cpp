// C++ exception types -> Python exceptions. Later registrations are tried first, so the base
// class InvalidArgument is registered before its subclass ModelError.
#include "bindings.hpp"

#include "legible/core/errors.hpp"

namespace legible::python {

void bindErrors(pybind11::module_& m) {
  namespace py = pybind11;
  auto invalid = py::register_exception<InvalidArgument>(m, "InvalidArgumentError", PyExc_ValueError);
  py::register_exception<ModelError>(m, "ModelError", invalid.ptr());
  py::register_exception<FileError>(m, "FileError", PyExc_OSError);
  py::register_exception<PlanningError>(m, "PlanningError", PyExc_RuntimeError);
  // An argument pybind11 cannot convert (a str that is not valid UTF-8, an int beyond the C++
  // type) is the caller's type error, not a RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::cast_error& e) {
      PyErr_SetString(PyExc_TypeError, e.what());
    }
  });
}

}  // namespace legible::python
