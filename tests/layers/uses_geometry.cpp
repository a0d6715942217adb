// A translation unit that includes a header of the geometry layer.  CMake compiles
// it as a source of the geometry layer (must build) and of the layer below (must
// stop with the layer check of cgakin/algebra/layer.hpp): the ctest
// layers.* tests (docs/design.md section 1).
#include "cgakin/geometry/incidence.hpp"

int cgakin_layer_check_uses_geometry() { return 0; }
