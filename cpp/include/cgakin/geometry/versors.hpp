// Rigid and conformal transformations as versors (paper section 4).
//
// Paper: eqs (50)-(58), (119)-(122).  Every versor acts on every entity, in
// either form, by cgakin::apply(V, X) (Python: V >> X): V X V^-1 for even V,
// V X^ V^-1 for odd V (a plane).  The motors are the typed cgakin::Motor of
// motor.hpp, built with its exp and taken apart with its log.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(2, geometry);

namespace cgakin {

/// The IPNS line through p with direction n in motor coordinates (LineBivector:
/// e12, e13, e23 = n3, -n2, n1; e_i^einf = the Plucker moment p x n), Table I's
/// L = n I_E - einf m I_E.  n is used as given: a unit n gives a unit line,
/// whose motor_exp(L, theta) = exp(-theta/2 L) (eq 57) turns by +theta,
/// right-handed about n (see line() in entities.hpp).
[[nodiscard]] inline LineBivector line_bivector(const Eigen::Vector3d& p, const Eigen::Vector3d& n) noexcept {
  const Eigen::Vector3d m = p.cross(n);
  return LineBivector{{n[2], -n[1], n[0], m[0], m[1], m[2]}};
}

/// The reflection versor of the IPNS plane pi, normalized to unit normal
/// (eqs 50-51).  apply(reflection(pi), X) mirrors X in the plane: for a
/// point that is x' = -pi x pi^-1 (50).  Eq (51) prints Q' = pi Q pi^-1 for
/// every entity; that holds for even grades, odd grades need the sign of (50)
/// - apply() takes the grade involution of X, so the image of an OPNS blade is
/// the blade of the mirrored points.  Mirroring flips orientation: for IPNS
/// forms apply(pi, to_ipns(X*)) = -to_ipns(apply(pi, X*)).  Throws
/// std::invalid_argument if pi is not a plane.
[[nodiscard]] Multivector reflection(const Multivector& pi);

/// Translator by t (eq 53): T = exp(-1/2 t einf) = 1 - 1/2 t einf.  Eq (53)
/// prints "1 + 1/2 a einf"; with einf = e- + e+ and X' = T X ~T that moves
/// points by -a, the exponential form moves them by +t (tested).
[[nodiscard]] Motor translator(const Eigen::Vector3d& t);
/// Rotor about the axis through the origin along `axis` by `angle`,
/// right-handed (eq 55): R = exp(-angle/2 u I_E) = cos(angle/2) - sin(angle/2) u I_E,
/// u I_E the plane bivector of the unit axis u (l = n2 ^ n1 in (55)).  Throws
/// std::invalid_argument for a zero axis.
[[nodiscard]] Motor rotor(const Eigen::Vector3d& axis, double angle);
/// Motor about the IPNS line L by `angle` (eqs 56-57): M = T R ~T = exp(-angle/2 L)
/// with L normalized to a unit direction.  Throws if L is not a line.
[[nodiscard]] Motor motor(const Multivector& L, double angle);
/// Motor about the line through p along `direction`.
[[nodiscard]] Motor motor(const Eigen::Vector3d& p, const Eigen::Vector3d& direction, double angle);
/// Screw motion: rotation by `angle` about the line L and translation by
/// `translation` along its unit direction u (they commute):
/// M = exp(-angle/2 L - 1/2 translation u einf).  The pitch is translation / angle.
[[nodiscard]] Motor screw(const Multivector& L, double angle, double translation);
/// Dilator about the origin scaling by factor > 0 (eqs 119-120):
/// D = exp(-1/2 ln(factor) E) with E = einf ^ e0.  The printed (119) places
/// E outside the exponent; it belongs inside.  A sphere of radius rho about
/// the origin becomes one of radius factor * rho (eq 121 with factor (gamma + rho) / rho).
/// Throws for factor <= 0 or not finite.
[[nodiscard]] Multivector dilator(double factor);
/// Dilator about the point c: T_c D ~T_c.
[[nodiscard]] Multivector dilator(const Eigen::Vector3d& center, double factor);

/// The kinematic-chain product M1 M2 ... Mn (eq 58); identity for none.
[[nodiscard]] Motor motor_product(const std::vector<Motor>& motors) noexcept;

/// The 4x4 homogeneous matrix [R t; 0 1] of a unit rigid motor: x' = R x + t
/// equals down(M up(x) ~M).  Throws std::domain_error if M is not a unit motor.
[[nodiscard]] Eigen::Matrix4d motor_to_matrix(const Motor& M);
/// Rotation and translation of a unit rigid motor.
void motor_to_rt(const Motor& M, Eigen::Matrix3d& R, Eigen::Vector3d& t);
/// The motor of x' = R x + t: M = T_t R (unique up to sign; the sign with
/// scalar part >= 0 is returned).  Throws std::invalid_argument unless R is a
/// rotation (R^T R = 1 and det R = 1, to 1e-6) and t is finite.
[[nodiscard]] Motor rt_to_motor(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
/// The motor of a homogeneous matrix; also checks that the last row is (0, 0, 0, 1).
[[nodiscard]] Motor matrix_to_motor(const Eigen::Matrix4d& T);

/// The screw of a motor (Chasles): M = exp(-angle/2 L - 1/2 translation u einf)
/// with L the unit IPNS line through `point` along `direction`.
struct Screw {
  Multivector axis;                                     ///< the IPNS line L
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      ///< the axis point nearest the origin
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ(); ///< unit
  double angle = 0.0;        ///< in [0, pi]: the least rotation of the motion
  double translation = 0.0;  ///< along direction
  double pitch = 0.0;        ///< translation / angle; +inf for a pure translation (0 for the identity)
};
/// The screw of a unit motor, from log(Motor) of motor.hpp, as the motion
/// with the least rotation: screw(axis, angle, translation) rebuilds the same
/// motion (the motor up to its sign: M and -M are one motion).  A pure
/// translation has angle 0, direction along the translation, the axis through
/// the origin and an infinite pitch; the identity has direction e3.  Throws
/// std::domain_error if M is not a unit motor.
[[nodiscard]] Screw motor_screw(const Motor& M);

}  // namespace cgakin
