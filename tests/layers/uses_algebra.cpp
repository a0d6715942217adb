// A translation unit that includes a header of the algebra layer.  CMake
// compiles it as a source of the algebra layer (must build) and of the
// numeric module below it (must stop with the layer check of
// cgakin/algebra/layer.hpp): the ctest layers.* tests (docs/design.md section 1).
#include "cgakin/algebra/motor.hpp"

int cgakin_layer_check_uses_algebra() { return 0; }
