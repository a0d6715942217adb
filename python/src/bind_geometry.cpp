// Python bindings of the geometry layer.
#include "bind.hpp"

void wrap_geometry(pybind11::module_& m) { (void)m; }
