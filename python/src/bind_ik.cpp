// Python bindings of the ik layer.
#include "bind.hpp"

void wrap_ik(pybind11::module_& m) { (void)m; }
