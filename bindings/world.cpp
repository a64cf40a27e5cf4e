#include "bindings.hpp"

namespace legible::python {

void bindWorld(pybind11::module_& m) { (void)m; }

}  // namespace legible::python
