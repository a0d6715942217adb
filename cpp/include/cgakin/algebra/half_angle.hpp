// sin(q/2) and cos(q/2) of joint angles: the one implementation that the
// scalar loop (half_angle_sincos) and the SIMD batch kernels of the
// kinematics layer share.
//
// Cody-Waite reduction of x = q/2 to r in [-pi/4, pi/4] with pi/2 split as
// P1 (33 significant bits, so k * P1 is exact for |k| < 2^20) plus P1t
// (fdlibm's pio2_1 / pio2_1t), then Taylor series of sin and cos on r to
// degree 17/18 (next terms < 1e-19): error below 2 ulp, tested against
// std::sin / std::cos (test_kinematics_frames.cpp).  Exact for |q/2| <= 1e5;
// beyond that the callers fall back to the library functions.
#pragma once

#include <cstddef>

#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(1, algebra);

namespace cgakin {

/// |q| beyond which the reduction is not exact: callers use std::sin/std::cos.
inline constexpr double half_angle_exact_limit = 2e5;

namespace detail {

/// The reduced half angle: x = q/2 = k pi/2 + r, and sin r, cos r.  T is
/// double or a GCC vector of doubles (the same code runs lane-parallel).
template <class T>
struct HalfAngleReduced {
  T k;       ///< the nearest integer to x / (pi/2)
  T sin_r;   ///< sin r
  T cos_r;   ///< cos r
};

template <class T>
inline __attribute__((always_inline)) HalfAngleReduced<T> half_angle_reduce(T q) noexcept {
  constexpr double two_over_pi = 0.63661977236758134308, P1 = 1.57079632673412561417e+00,
                   P1t = 6.07710050650619224932e-11, round_magic = 6755399441055744.0;  // 1.5 * 2^52
  const T x = 0.5 * q;
  const T k = (x * two_over_pi + round_magic) - round_magic;  // nearest integer
  const T r = (x - k * P1) - k * P1t;
  const T r2 = r * r;
  const T sr = r * (1.0 + r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 +
               r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000 +
               r2 * (1.0 / 355687428096000)))))))));
  const T cr = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 +
               r2 * (-1.0 / 3628800 + r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200 +
               r2 * (1.0 / 20922789888000 + r2 * (-1.0 / 6402373705728000)))))))));
  return {k, sr, cr};
}

}  // namespace detail

/// s[j] = sin(q[j]/2), c[j] = cos(q[j]/2) for j < n: a branch-free polynomial
/// loop the compiler vectorizes over the joints (see the header comment).
/// Arguments with |q| > half_angle_exact_limit fall back to the library functions.
void half_angle_sincos(const double* q, std::size_t n, double* s, double* c) noexcept;

}  // namespace cgakin
