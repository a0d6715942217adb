// The constants every layer shares.  Header-only and free of the algebra, so
// its level is numeric's (0): every layer may include it, numeric too.
#pragma once

#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(0, numeric);

namespace cgakin {

/// The one pi of the library (C++17 has no std::numbers::pi).
inline constexpr double pi = 3.14159265358979323846;

}  // namespace cgakin
