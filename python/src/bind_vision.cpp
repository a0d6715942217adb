// Python bindings of the vision layer.
#include "bind.hpp"

void wrap_vision(pybind11::module_& m) { (void)m; }
