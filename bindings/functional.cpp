#include "bindings.hpp"

namespace legible::python {

void bindFunctional(pybind11::module_& m) { (void)m; }

}  // namespace legible::python
