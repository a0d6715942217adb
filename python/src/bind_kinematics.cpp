// Python bindings of the kinematics layer.
#include "bind.hpp"

void wrap_kinematics(pybind11::module_& m) { (void)m; }
