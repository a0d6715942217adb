// Python bindings of the control layer.
#include "bind.hpp"

void wrap_control(pybind11::module_& m) { (void)m; }
