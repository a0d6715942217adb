// Typed fast kernels for the kinematics hot path: motors, vectors, bivectors.
//
// Coefficient orders (also in generated/motor_kernels.hpp):
//   Motor    (8):  1, e12, e13, e23, e1inf, e2inf, e3inf, e123inf
//                  (null-basis coordinates: e_i inf = e_i ^ einf)
//   Vector   (5):  e1, e2, e3, e0, einf      (grade-1 storage order)
//   Bivector (10): e12, e13, e23, e1o, e2o, e3o, e1i, e2i, e3i, eoi
//                  (grade-2 storage order, i.e. ascending bitmask; o = e0, i = einf)
//
// A motor M = exp(-theta/2 L) of a unit line L (eq 57) acts as X' = M X ~M
// (eq 56, 58).  All functions here are allocation-free and noexcept unless
// stated.
#pragma once

#include <Eigen/Core>
#include <array>

#include "cgakin/algebra/generated/motor_kernels.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(1, algebra);

namespace cgakin {

/// Rigid motor in 8 null-basis coefficients (see the header comment).
struct Motor {
  std::array<double, 8> c{1, 0, 0, 0, 0, 0, 0, 0};

  /// The identity motor 1 (no motion).
  [[nodiscard]] static constexpr Motor identity() noexcept { return Motor{}; }
  /// ~M: bivector coefficients change sign.
  [[nodiscard]] constexpr Motor reverse() const noexcept {
    return Motor{{c[0], -c[1], -c[2], -c[3], -c[4], -c[5], -c[6], c[7]}};
  }
  [[nodiscard]] Multivector to_multivector() const noexcept;
  /// Throws std::invalid_argument if X has components outside the motor
  /// subspace (relative 1e-9) or is not finite.
  static Motor from_multivector(const Multivector& X);
  /// |R|^2 of the rotor part: <M ~M>_0.
  [[nodiscard]] constexpr double rotor_norm2() const noexcept {
    return c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3];
  }
  /// Half the e123inf coefficient of M ~M; zero for a rigid motor (the
  /// dual-quaternion orthogonality of rotor and translation parts).
  [[nodiscard]] constexpr double rigidity_defect() const noexcept {
    return c[0] * c[7] - c[1] * c[6] + c[2] * c[5] - c[3] * c[4];
  }
  /// M ~M = 1 to within tol.
  [[nodiscard]] bool is_unit(double tol = 1e-12) const noexcept {
    const double n = rotor_norm2() - 1.0, q = rigidity_defect();
    return n <= tol && -n <= tol && q <= tol && -q <= tol;
  }
};

/// If X lies exactly in the motor subspace (no other stored blade), store its
/// coefficients in m and return true.  Cheap: used to route
/// Multivector versor actions to the typed kernels.
[[nodiscard]] bool exact_motor(const Multivector& X, Motor& m) noexcept;

/// Grade-1 element in storage order e1, e2, e3, e0, einf.
struct Vector {
  std::array<double, 5> c{};
  [[nodiscard]] Multivector to_multivector() const noexcept;
  static Vector from_multivector(const Multivector& X);
};

/// Grade-2 element in storage order (see the header comment).
struct Bivector {
  std::array<double, 10> c{};
  [[nodiscard]] Multivector to_multivector() const noexcept;
  static Bivector from_multivector(const Multivector& X);
};

/// Storage index (0..31) of each Bivector coefficient.
inline constexpr std::array<int, 10> bivector_blades{3, 5, 6, 9, 10, 12, 17, 18, 20, 24};

/// Motor product a b.
[[nodiscard]] inline Motor operator*(const Motor& a, const Motor& b) noexcept {
  Motor r;
  generated::motor_mul(a.c.data(), b.c.data(), r.c.data());
  return r;
}

/// M x ~M for a vector x (point, sphere, plane).
[[nodiscard]] inline Vector apply(const Motor& m, const Vector& x) noexcept {
  Vector r;
  generated::motor_apply_vector(m.c.data(), x.c.data(), r.c.data());
  return r;
}

/// M L ~M for a bivector (line, circle, point pair in IPNS form: eq 71).
[[nodiscard]] inline Bivector apply(const Motor& m, const Bivector& x) noexcept {
  Bivector r;
  generated::motor_apply_bivector(m.c.data(), x.c.data(), r.c.data());
  return r;
}

/// Translation part of a unit rigid motor: the image of the origin, down(M e0 ~M).
/// Raw-array form (3 doubles), see apply_point.
inline void motor_translation(const Motor& m, double t[3]) noexcept {
  const double one = 1.0;
  generated::motor_origin_raw(m.c.data(), &one, t);
}
/// Translation part of a unit rigid motor (Eigen form, the API type).
[[nodiscard]] inline Eigen::Vector3d motor_translation(const Motor& m) noexcept {
  Eigen::Vector3d t;
  motor_translation(m, t.data());
  return t;
}

/// Euclidean image of the point x under a unit rigid motor: down(M up(x) ~M).
/// Computed as R x ~R + t: the rotor part (c[0..3]) rotates like the unit
/// quaternion (w, -b23, b13, -b12), and t is motor_translation(m).  Tested
/// equal to the generic sandwich.  Raw-array form (x, out: 3 doubles each)
/// for array-based hot paths (the ik layer); Eigen::Vector3d is the API type
/// (docs/design.md section 2), the form below.
inline void apply_point(const Motor& m, const double x[3], double out[3]) noexcept {
  const double w = m.c[0], q1 = -m.c[3], q2 = m.c[2], q3 = -m.c[1];
  // x' = x + 2 w (q x x) + 2 q x (q x x)
  const double c1 = q2 * x[2] - q3 * x[1], c2 = q3 * x[0] - q1 * x[2], c3 = q1 * x[1] - q2 * x[0];
  const double d1 = q2 * c3 - q3 * c2, d2 = q3 * c1 - q1 * c3, d3 = q1 * c2 - q2 * c1;
  double t[3];
  motor_translation(m, t);
  out[0] = x[0] + 2.0 * (w * c1 + d1) + t[0];
  out[1] = x[1] + 2.0 * (w * c2 + d2) + t[1];
  out[2] = x[2] + 2.0 * (w * c3 + d3) + t[2];
}
/// apply_point on an Eigen vector (the API type): the same kernel.
[[nodiscard]] inline Eigen::Vector3d apply_point(const Motor& m, const Eigen::Vector3d& x) noexcept {
  Eigen::Vector3d y;
  apply_point(m, x.data(), y.data());
  return y;
}

/// Batch form: out[3i..3i+2] = apply_point(m, x[3i..3i+2]) for i < n (x and
/// out may alias).  Raw row-major (n, 3) buffers on purpose: the batch API
/// works in place on numpy's (N,3) arrays and on the callers' point buffers
/// without a copy into Eigen vectors.
inline void apply_points(const Motor& m, const double* x, double* out, long n) noexcept {
  const double w = m.c[0], q1 = -m.c[3], q2 = m.c[2], q3 = -m.c[1];
  double t[3];
  motor_translation(m, t);
  for (long i = 0; i < n; ++i, x += 3, out += 3) {
    const double x0 = x[0], x1 = x[1], x2 = x[2];
    const double c1 = q2 * x2 - q3 * x1, c2 = q3 * x0 - q1 * x2, c3 = q1 * x1 - q2 * x0;
    const double d1 = q2 * c3 - q3 * c2, d2 = q3 * c1 - q1 * c3, d3 = q1 * c2 - q2 * c1;
    out[0] = x0 + 2.0 * (w * c1 + d1) + t[0];
    out[1] = x1 + 2.0 * (w * c2 + d2) + t[1];
    out[2] = x2 + 2.0 * (w * c3 + d3) + t[2];
  }
}

/// Line bivector in the paper's IPNS form L = n I_E - einf m I_E (Table I),
/// written in motor coordinates: (e12, e13, e23) carry the direction's dual,
/// (e1inf, e2inf, e3inf) the moment.  A 6-array in the order of Motor::c[1..6].
struct LineBivector {
  std::array<double, 6> c{};
  /// From a Bivector; throws std::invalid_argument if it has e0 or E parts
  /// (i.e. is not in the span of e12, e13, e23, e_i ^ einf) relative 1e-9.
  static LineBivector from_bivector(const Bivector& b);
  [[nodiscard]] Bivector to_bivector() const noexcept;
};

/// exp(B) for a rigid-motion bivector B (screw closed form, exact for any
/// size, stable at small angles).  Derivation: B^2 = -theta^2 + 2 P with
/// P = B_rot ^ B_trans = p e123inf; the invariant decomposition gives
///   exp(B) = cos(theta) + sinc(theta) B + f(theta) P B_rot + sinc(theta) P,
///   f(theta) = (sinc(theta) - cos(theta)) / theta^2.
[[nodiscard]] Motor exp(const LineBivector& B) noexcept;

/// The paper's joint motor M = exp(-theta/2 L) for a line L (eq 57).
[[nodiscard]] inline Motor motor_exp(const LineBivector& L, double theta) noexcept {
  LineBivector B = L;
  for (auto& v : B.c) v *= -0.5 * theta;
  return exp(B);
}

/// log of a unit rigid motor: the B with exp(B) = M (full range: rotation
/// angle 2|B_rot| in [0, 2pi]).  Throws std::domain_error if M is not a
/// unit motor (|M ~M - 1| > 1e-9).
[[nodiscard]] LineBivector log(const Motor& M);

/// Normalize a motor that drifted from M ~M = 1 (after many products).
[[nodiscard]] Motor normalized(const Motor& M);

}  // namespace cgakin
