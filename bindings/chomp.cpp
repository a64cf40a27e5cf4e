#include "bindings.hpp"

namespace legible::python {

void bindChomp(pybind11::module_& m) { (void)m; }

}  // namespace legible::python
