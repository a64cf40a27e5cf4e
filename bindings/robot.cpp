#include "bindings.hpp"

namespace legible::python {

void bindRobot(pybind11::module_& m) { (void)m; }

}  // namespace legible::python
