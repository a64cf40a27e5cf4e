#include "bindings.hpp"

namespace legible::python {

void bindDemonstrations(pybind11::module_& m) { (void)m; }

}  // namespace legible::python
