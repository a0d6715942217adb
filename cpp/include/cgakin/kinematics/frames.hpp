// Small conversions the kinematics layer needs between motors, lines and
// matrices: the six-coordinate fast paths of the joint lines.  The entities
// and versors themselves (line_bivector, translator) are the geometry
// layer's (versors.hpp).
//
// Coordinates (algebra/motor.hpp): a LineBivector is (e12, e13, e23, e1inf,
// e2inf, e3inf).  Table I's IPNS line L = n I_E - einf m I_E, written out with
// I_E = e123, is
//     L = n3 e12 - n2 e13 + n1 e23 + (p x n)_i e_i^einf
// for the line through p with unit direction n: the Euclidean part is the dual
// n I_E of the direction, the einf part is the Plücker moment m = p x n.
// (Derivation: translating n I_E by T = 1 - 1/2 p einf gives
// n I_E - (p . n I_E) einf and p . (n I_E) = (p ^ n) I_E = -(p x n).)
// With this sign motor_exp(L, q) = exp(-q/2 L) (eq 57) turns by +q about n
// (right-hand rule), and the velocity of a point x under d/dq is n x x + m;
// tested against Rodrigues' formula in test_kinematics_frames.cpp.
//
// A line at infinity (eq 127) is L = d^einf: the coefficients (0,0,0,d);
// motor_exp(L, q) = 1 - q/2 d einf translates by +q d.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/geometry/versors.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(3, kinematics);

namespace cgakin::kin {

/// Direction part n of a line/screw (the dual of its e12, e13, e23 part).
[[nodiscard]] inline Eigen::Vector3d line_direction(const LineBivector& L) noexcept {
  return {L.c[2], -L.c[1], L.c[0]};
}

/// Screw (n, m) -> LineBivector: n the direction (angular part), m the moment.
[[nodiscard]] inline LineBivector line_from_plucker(const Eigen::Vector3d& n, const Eigen::Vector3d& m) noexcept {
  return LineBivector{{n[2], -n[1], n[0], m[0], m[1], m[2]}};
}

/// The IPNS line through point p with direction n (n need not be unit; it is
/// used as given): the geometry layer's line_bivector (versors.hpp), Table I
/// with m = p x n.
using cgakin::line_bivector;

/// The line at infinity d^einf of a prismatic joint (eq 127).
[[nodiscard]] inline LineBivector line_at_infinity(const Eigen::Vector3d& d) noexcept {
  return LineBivector{{0, 0, 0, d[0], d[1], d[2]}};
}

/// Rotation matrix (row-major 3x3) of the rotor part of a unit motor.  The
/// rotor w + b12 e12 + b13 e13 + b23 e23 is the unit quaternion
/// (w, -b23, b13, -b12) (see apply_point in algebra/motor.hpp).
inline void motor_rotation(const Motor& M, double R[9]) noexcept {
  const double w = M.c[0], x = -M.c[3], y = M.c[2], z = -M.c[1];
  const double xx = x * x, yy = y * y, zz = z * z, xy = x * y, xz = x * z, yz = y * z, wx = w * x, wy = w * y,
               wz = w * z;
  R[0] = 1 - 2 * (yy + zz), R[1] = 2 * (xy - wz), R[2] = 2 * (xz + wy);
  R[3] = 2 * (xy + wz), R[4] = 1 - 2 * (xx + zz), R[5] = 2 * (yz - wx);
  R[6] = 2 * (xz - wy), R[7] = 2 * (yz + wx), R[8] = 1 - 2 * (xx + yy);
}

/// L' = M L ~M in six coordinates (eq 71), without the 32-blade sandwich.
/// For a unit motor with rotation R and translation t the line's direction
/// and moment map as n' = R n, m' = R m + t x n' (the screw adjoint); tested
/// equal to apply(Motor, Bivector).
[[nodiscard]] inline LineBivector transform_line(const double R[9], const Eigen::Vector3d& t,
                                                 const LineBivector& L) noexcept {
  // Scalar arithmetic on purpose: this is the inner loop of forward() (eq 71).
  const double n[3] = {L.c[2], -L.c[1], L.c[0]};
  const double* m = &L.c[3];
  const double n2[3] = {R[0] * n[0] + R[1] * n[1] + R[2] * n[2], R[3] * n[0] + R[4] * n[1] + R[5] * n[2],
                        R[6] * n[0] + R[7] * n[1] + R[8] * n[2]};
  const double m2[3] = {R[0] * m[0] + R[1] * m[1] + R[2] * m[2] + t[1] * n2[2] - t[2] * n2[1],
                        R[3] * m[0] + R[4] * m[1] + R[5] * m[2] + t[2] * n2[0] - t[0] * n2[2],
                        R[6] * m[0] + R[7] * m[1] + R[8] * m[2] + t[0] * n2[1] - t[1] * n2[0]};
  return LineBivector{{n2[2], -n2[1], n2[0], m2[0], m2[1], m2[2]}};
}

/// L' = M L ~M for a unit motor M (its rotation and translation, then the form above).
[[nodiscard]] inline LineBivector transform_line(const Motor& M, const LineBivector& L) noexcept {
  double R[9];
  motor_rotation(M, R);
  return transform_line(R, motor_translation(M), L);
}

/// Homogeneous 4x4 (row-major) of a unit motor: [R t; 0 0 0 1].
inline void motor_to_matrix(const Motor& M, double T[16]) noexcept {
  double R[9];
  motor_rotation(M, R);
  const Eigen::Vector3d t = motor_translation(M);
  for (int r = 0; r < 3; ++r) {
    T[4 * r] = R[3 * r], T[4 * r + 1] = R[3 * r + 1], T[4 * r + 2] = R[3 * r + 2], T[4 * r + 3] = t[r];
  }
  T[12] = T[13] = T[14] = 0.0, T[15] = 1.0;
}

// The translator exp(-1/2 t einf) is the geometry layer's cgakin::translator (versors.hpp).

/// The rotor of the unit quaternion (w, x, y, z).
[[nodiscard]] inline Motor rotor_from_quaternion(double w, double x, double y, double z) noexcept {
  return Motor{{w, -z, y, -x, 0, 0, 0, 0}};
}

/// Rotor turning by +angle about the unit axis n (right-hand rule).
[[nodiscard]] inline Motor rotor_axis_angle(const Eigen::Vector3d& n, double angle) noexcept {
  const double s = std::sin(0.5 * angle);
  return rotor_from_quaternion(std::cos(0.5 * angle), s * n[0], s * n[1], s * n[2]);
}

/// Motor of the rigid transform x -> R x + t (R row-major, orthonormal within
/// 1e-6, det +1; throws std::invalid_argument otherwise or if not finite).
/// The rotor comes from R by Shepperd's method, then M = T R.
[[nodiscard]] Motor motor_from_rotation_translation(const double R[9], const Eigen::Vector3d& t);

/// Motor of a homogeneous 4x4 (row-major); the last row must be 0 0 0 1.
[[nodiscard]] Motor motor_from_matrix(const double T[16]);

/// URDF <origin rpy xyz>: x -> Rz(yaw) Ry(pitch) Rx(roll) x + xyz.
[[nodiscard]] Motor motor_from_rpy_xyz(const Eigen::Vector3d& rpy, const Eigen::Vector3d& xyz);

}  // namespace cgakin::kin
