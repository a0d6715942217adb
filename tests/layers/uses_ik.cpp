// A translation unit that includes a header of the ik layer.  CMake compiles
// it as a source of the ik layer (must build) and of the kinematics layer below
// (must stop with the layer check of cgakin/algebra/layer.hpp): the ctest
// layers.* tests (docs/design.md section 1).
#include "cgakin/ik/arm5.hpp"

int cgakin_layer_check_uses_ik() { return 0; }
