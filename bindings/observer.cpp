#include "bindings.hpp"

namespace legible::python {

void bindObserver(pybind11::module_& m) { (void)m; }

}  // namespace legible::python
