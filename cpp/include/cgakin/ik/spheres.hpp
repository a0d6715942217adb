// The small entity helpers of the IK layer, in the paper's words (section 2-3).
//
// They are kept inside the ik layer on purpose (the geometry layer is built in
// parallel); each is a direct transcription of a formula and is tested against
// a closed-form Euclidean construction (tests/cpp/test_ik_spheres.cpp).
// IPNS ("inner product null space", the paper's plain symbols) entities meet by
// the outer product: z = S ^ pi (75, 80), P = S1 ^ S2 ^ pi (85), P = l ^ S (76).
// OPNS (starred) entities are IPNS.dual() = X I^-1; IPNS = OPNS.undual() = X I.
#pragma once

#include <array>
#include <cmath>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"

namespace cgakin::ik_entities {

/// Sphere s = up(c) - 1/2 r^2 einf (eq 15), IPNS.
[[nodiscard]] Multivector sphere(const double c[3], double r);
/// Plane pi = n + d einf (eq 16): the points x with n.x = d (n need not be unit).
[[nodiscard]] Multivector plane(const double n[3], double d);
/// IPNS line through p with direction dir: dual of the OPNS line p ^ (p + dir) ^ einf (eq 27).
[[nodiscard]] Multivector line(const double p[3], const double dir[3]);

/// What a point pair's square says about its two points.
enum class PairKind { real, tangent, imaginary };

/// The two points of an IPNS point pair P (grade 3), e.g. P = l ^ S (76) or
/// S1 ^ S2 ^ pi (85).  With the OPNS bivector B = P* = P I^-1 and w = einf _| B:
///   x_pm = down((B +- sqrt(B.B)) w^-1),
/// the standard split of a 2-blade of null vectors.  B.B > 0: two real points;
/// B.B = 0 (relative `tol`): a tangent (both outputs are the touching point,
/// taken as the flat point of B); B.B < 0: imaginary (outputs untouched).
PairKind point_pair_points(const Multivector& P, double a[3], double b[3], double tol = 1e-12);

/// Centre and radius of an IPNS circle C (grade 2), e.g. z = S ^ pi (75):
/// centre = down(C einf C) (the sandwich reflects einf into the centre),
/// radius^2 = -(C.C) / ((einf ^ C).(einf ^ C)).  Returns radius^2 (negative for
/// an imaginary circle).
double circle_centre_radius2(const Multivector& C, double centre[3]);

/// The joint line through p with direction dir (unit), as the motor generator of
/// motor_exp: L = T (n I_E) ~T with the translator T to p (Table I, eq 57);
/// motor_exp(L, theta) rotates by +theta about dir (right-hand rule).
[[nodiscard]] LineBivector joint_line(const double p[3], const double dir[3]);

/// Euclidean image of a vector under the rotor part of a unit motor.
void rotate(const Motor& m, const double v[3], double out[3]) noexcept;
/// Row-major 4x4 pose of the motor m acting on a home frame (origin o, axes x, y, z).
void pose_of(const Motor& m, const double o[3], const double x[3], const double y[3], const double z[3],
             double pose[16]) noexcept;

/// atan2(y, x) to within a few ulp, inlined for the IK hot path (libm's call was
/// 60 % of a 5-DOF solve).  Octant reduction to z = min/max in [0, 1], a second
/// reduction atan(z) = pi/4 + atan((z - 1)/(z + 1)) for z > 0.66, then the Cephes
/// rational approximation atan(x) = x + x^3 P(x^2)/Q(x^2) on |x| <= 0.66.
/// atan2(0, 0) = 0.  Tested against std::atan2 (tests/cpp/test_ik_pan_tilt.cpp).
[[nodiscard]] inline double fast_atan2(double y, double x) noexcept {
  constexpr double pi = 3.14159265358979323846, pi_2 = 1.57079632679489661923, pi_4 = 0.78539816339744830962;
  constexpr double morebits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double num = swap ? ax : ay, den = swap ? ay : ax;
  if (den == 0.0) return 0.0;
  // z = num/den in [0, 1]; for z > 0.66 use r = (z - 1)/(z + 1) = (num - den)/(num + den): one division
  const bool big = num > 0.66 * den;
  const double r = big ? (num - den) / (num + den) : num / den;
  const double r2 = r * r;
  const double P = (((-8.750608600031904122785e-1 * r2 - 1.615753718733365076637e1) * r2 - 7.500855792314704667340e1) * r2 -
                    1.228866684490136173410e2) * r2 - 6.485021904942025371773e1;
  const double Q = ((((r2 + 2.485846490142306297962e1) * r2 + 1.650270098316988542046e2) * r2 + 4.328810604912902668951e2) * r2 +
                    4.853903996359136964868e2) * r2 + 1.945506571482613964425e2;
  double a = r + r * (r2 * P / Q);
  if (big) a += pi_4 + 0.5 * morebits;
  if (swap) a = (pi_2 - a) + morebits;
  if (x < 0) a = pi - a;
  return y < 0 ? -a : a;
}

/// out[i] = fast_atan2(y[i], x[i]) for i < n, written without branches so that the
/// compiler can vectorize it (the 5-DOF solve needs 15 angles at once).
inline void atan2_batch(const double* y, const double* x, double* out, int n) noexcept {
  constexpr double pi = 3.14159265358979323846, pi_2 = 1.57079632679489661923, pi_4 = 0.78539816339744830962;
  constexpr double morebits = 6.123233995736765886130e-17;
  for (int i = 0; i < n; ++i) {
    const double ax = std::abs(x[i]), ay = std::abs(y[i]);
    const bool swap = ay > ax;
    const double num = swap ? ax : ay, den = swap ? ay : ax;
    const bool big = num > 0.66 * den;
    const double rn = big ? num - den : num, rd = big ? num + den : den;
    const double r = rn / (rd == 0.0 ? 1.0 : rd);
    const double r2 = r * r;
    const double P = (((-8.750608600031904122785e-1 * r2 - 1.615753718733365076637e1) * r2 - 7.500855792314704667340e1) * r2 -
                      1.228866684490136173410e2) * r2 - 6.485021904942025371773e1;
    const double Q = ((((r2 + 2.485846490142306297962e1) * r2 + 1.650270098316988542046e2) * r2 + 4.328810604912902668951e2) * r2 +
                      4.853903996359136964868e2) * r2 + 1.945506571482613964425e2;
    double a = r + r * (r2 * P / Q);
    a = big ? a + (pi_4 + 0.5 * morebits) : a;
    a = swap ? (pi_2 - a) + morebits : a;
    a = x[i] < 0 ? pi - a : a;
    a = y[i] < 0 ? -a : a;
    out[i] = den == 0.0 ? 0.0 : a;
  }
}

/// Angle wrapped to (-pi, pi].
[[nodiscard]] inline double wrap_angle(double a) noexcept {
  constexpr double pi = 3.14159265358979323846, two_pi = 2.0 * pi;
  if (a > pi || a <= -pi) a -= two_pi * std::floor((a + pi) / two_pi);
  if (a <= -pi) a += two_pi;  // floor may land exactly on -pi
  return a;
}

}  // namespace cgakin::ik_entities
