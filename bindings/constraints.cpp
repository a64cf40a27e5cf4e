#include "bindings.hpp"

namespace legible::python {

void bindConstraints(pybind11::module_& m) { (void)m; }

}  // namespace legible::python
