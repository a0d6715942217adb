// Angles for the closed-form IK hot paths: a fast atan2, its branch-free batch
// form, and wrapping to (-pi, pi].  The numeric module sits below the ik layer
// and uses only the standard library and the shared constants (docs/design.md
// section 1).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(0, numeric);

#include <cmath>

#include "cgakin/algebra/constants.hpp"

namespace cgakin::numeric {

using ::cgakin::pi;  // the one pi of the library (cgakin/algebra/constants.hpp)
/// 2 pi, one full turn.
inline constexpr double two_pi = 2.0 * pi;

namespace detail {
inline constexpr double pi_2 = 1.57079632679489661923, pi_4 = 0.78539816339744830962;
inline constexpr double morebits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
/// Cephes rational approximation atan(r) = r + r^3 P(r^2)/Q(r^2) on |r| <= 0.66.
inline double atan_cephes(double r) noexcept {
  const double r2 = r * r;
  const double P = (((-8.750608600031904122785e-1 * r2 - 1.615753718733365076637e1) * r2 - 7.500855792314704667340e1) * r2 -
                    1.228866684490136173410e2) * r2 - 6.485021904942025371773e1;
  const double Q = ((((r2 + 2.485846490142306297962e1) * r2 + 1.650270098316988542046e2) * r2 + 4.328810604912902668951e2) * r2 +
                    4.853903996359136964868e2) * r2 + 1.945506571482613964425e2;
  return r + r * (r2 * P / Q);
}
}  // namespace detail

/// atan2(y, x) to within a few ulp, inlined for the IK hot path (libm's call was
/// most of a 5-DOF solve).  Octant reduction to z = min/max in [0, 1], a second
/// reduction atan(z) = pi/4 + atan((z - 1)/(z + 1)) for z > 0.66, then the Cephes
/// rational approximation on |x| <= 0.66.  atan2(0, 0) = 0.  Tested against
/// std::atan2 (tests/cpp/test_numeric_angles.cpp).
[[nodiscard]] inline double fast_atan2(double y, double x) noexcept {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double num = swap ? ax : ay, den = swap ? ay : ax;
  if (den == 0.0) return 0.0;
  // z = num/den in [0, 1]; for z > 0.66 use r = (z - 1)/(z + 1) = (num - den)/(num + den): one division
  const bool big = num > 0.66 * den;
  const double r = big ? (num - den) / (num + den) : num / den;
  double a = detail::atan_cephes(r);
  if (big) a += detail::pi_4 + 0.5 * detail::morebits;
  if (swap) a = (detail::pi_2 - a) + detail::morebits;
  if (x < 0) a = pi - a;
  return y < 0 ? -a : a;
}

/// out[i] = fast_atan2(y[i], x[i]) for i < n, written without branches so that the
/// compiler can vectorize it (the 5-DOF solve needs up to 15 angles at once).
inline void atan2_batch(const double* y, const double* x, double* out, int n) noexcept {
  for (int i = 0; i < n; ++i) {
    const double ax = std::abs(x[i]), ay = std::abs(y[i]);
    const bool swap = ay > ax;
    const double num = swap ? ax : ay, den = swap ? ay : ax;
    const bool big = num > 0.66 * den;
    const double rn = big ? num - den : num, rd = big ? num + den : den;
    const double r = rn / (rd == 0.0 ? 1.0 : rd);
    double a = detail::atan_cephes(r);
    a = big ? a + (detail::pi_4 + 0.5 * detail::morebits) : a;
    a = swap ? (detail::pi_2 - a) + detail::morebits : a;
    a = x[i] < 0 ? pi - a : a;
    a = y[i] < 0 ? -a : a;
    out[i] = den == 0.0 ? 0.0 : a;
  }
}

/// Angle wrapped to (-pi, pi].
[[nodiscard]] inline double wrap_angle(double a) noexcept {
  if (a > pi || a <= -pi) a -= two_pi * std::floor((a + pi) / two_pi);
  if (a <= -pi) a += two_pi;  // floor may land exactly on -pi
  return a;
}

}  // namespace cgakin::numeric
