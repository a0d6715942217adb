// A translation unit that includes a header of the control layer.  CMake
// compiles it as a source of the control layer (must build) and of the vision
// and ik layers below (must stop with the layer check of
// cgakin/algebra/layer.hpp): the ctest layers.* tests (docs/design.md section 1).
#include "cgakin/control/visual_jacobian.hpp"

int cgakin_layer_check_uses_control() { return 0; }
