// The constants every layer shares.
#pragma once

#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(1, algebra);

namespace cgakin {

/// The one pi of the library (C++17 has no std::numbers::pi).
inline constexpr double pi = 3.14159265358979323846;

}  // namespace cgakin
