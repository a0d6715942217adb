// Classification and decomposition of entities back to Euclidean parameters.
//
// Paper: Table I, eqs (15)-(17), (28), (31)-(33), (162).  Every blade is read
// through its OPNS (starred) form D = to_opns(X) (or X itself for form opns):
//   * flat  iff einf ^ D = 0 and einf . D != 0   (plane, line, flat point);
//   * free  iff einf ^ D = 0 and einf . D  = 0   (a direction, e.g. the meet
//            of two parallel planes);
//   * round otherwise (sphere, circle, point pair; tangent if of radius 0).
// A round is taken apart through its sphere sigma = D (D ^ einf)^-1
// (eqs 31-32, 162): the sphere centred in the carrier flat D ^ einf that cuts
// the carrier in D.  Its centre is the round's centre and sigma^2 / (einf .
// sigma)^2 its squared radius (eq 16), negative for an imaginary round.  A
// point pair's two points are c -+ r u with u the unit direction of its
// carrier line, so point_pair_through(a, b) gives back (a, b) in that order.
//
// Vectors (grade 1, IPNS) are read directly: s = alpha e0 + s_E + beta einf
// is a plane if alpha = 0, else a sphere of centre s_E / alpha and squared
// radius s^2 / alpha^2.  A grade-4 OPNS blade is read through its IPNS vector.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "cgakin/algebra/multivector.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(2, geometry);

namespace cgakin {

/// Which null space a blade is given in: IPNS = the paper's plain symbols, OPNS = starred.
enum class Form { ipns, opns };

/// What a blade represents.
enum class Kind {
  zero,                  ///< the zero blade (e.g. the meet of a plane with a line in it)
  sphere,                ///< real sphere, r^2 > 0
  imaginary_sphere,      ///< s^2 < 0: no real points
  point,                 ///< conformal point: sphere of radius 0
  plane,
  line,
  circle,
  imaginary_circle,
  point_pair,
  imaginary_point_pair,
  tangent,               ///< round of radius 0 of grade 2 or 3 (touching entities)
  flat_point,            ///< x ^ einf: the meet of a line and a plane
  free,                  ///< direction element (einf ^ D = einf . D = 0)
  infinity,              ///< the point at infinity einf (times a scalar)
  unknown                ///< not one of the above (mixed grade, or a degenerate round)
};

/// The coarse family of a kind (round, flat, tangent, free).
enum class Family { none, round, flat, tangent, free };

/// The name of a kind as Python spells it ("sphere", "imaginary_circle", "point_pair", ...).
[[nodiscard]] const char* kind_name(Kind k) noexcept;
/// "none", "round", "flat", "tangent" or "free".
[[nodiscard]] const char* family_name(Family f) noexcept;
/// The family of a kind: spheres, circles, point pairs (real or imaginary) and points are
/// round; planes, lines and flat points flat; tangents tangent; free vectors and infinity
/// free; zero and unknown none.
[[nodiscard]] Family family_of(Kind k) noexcept;

/// Euclidean parameters of an entity.  Only the fields that the kind has are
/// set; the others are zero.
struct Decomposition {
  Kind kind = Kind::unknown;
  Family family = Family::none;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();     ///< rounds (and point: the point)
  double radius = 0.0;                                  ///< rounds: sqrt(|r^2|)
  double radius2 = 0.0;                                 ///< rounds: signed squared radius
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();     ///< plane, circle (of its carrier plane): unit
  double distance = 0.0;                                ///< plane, circle's plane: normal . x on the plane
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< line, point pair's carrier line, free vector: unit
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();     ///< line: Plucker moment p x direction
  Eigen::Vector3d location = Eigen::Vector3d::Zero();   ///< line: closest point to the origin; flat point, tangent: the point
  std::array<Eigen::Vector3d, 2> points{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< point pair, tangent pair
  double weight = 0.0;  ///< scale of the blade relative to its normalized form (sign = orientation)
};

/// Tolerances of the classification, dimensionless: every test is made on the
/// blade dilated to unit length scale (entity_length_scale below), so the
/// verdicts are the same in metres and millimetres.  flat: einf ^ D (or the e0
/// weight of a vector) counts as zero below flat * max|D|.  radius: a round
/// with |r^2| <= radius * (l^2 + |c|^2) is a point / tangent (l the length
/// scale; the rounding of r^2 = c^2 - 2 beta / alpha is ~1e-16 |c|^2).
struct ClassifyTolerance {
  double flat = 1e-11;
  double radius = 1e-9;
};

/// The length scale l of a blade (either form).  In the null basis {e0, e_i,
/// einf} a coefficient with j Euclidean factors and a factors einf has length
/// dimension j + 2a (up(x) = e0 + x + 1/2 x^2 einf); l is the largest
/// (M_k / M_k0)^(1 / (k - k0)) over the classes k above the lowest nonzero one
/// k0, M_k the largest meaningful coefficient of dimension k.  Meaningful: above
/// 16 eps times the blade's largest coefficient; rounding-level coefficients
/// define no class.  0 if the blade
/// has a single class (it has no length scale: dilations only multiply it) or is zero.
[[nodiscard]] double entity_length_scale(const Multivector& X) noexcept;
/// The outermorphism of e0 -> e0, e_i -> s e_i, einf -> s^2 einf: the dilation
/// x -> s x of the entity, exactly in either form (scale_lengths(up(x), s) ==
/// up(s x); spheres, planes and the blades wedged from them go to the dilated
/// ones, up to a positive factor).  s must be positive and finite.
[[nodiscard]] Multivector scale_lengths(const Multivector& X, double s) noexcept;

/// Decompose X given in the form `form`.  The verdicts are taken on X
/// dilated to unit length scale, the Euclidean results scaled back.  Throws std::invalid_argument if X
/// is not finite; a blade that is none of the entities gets Kind::unknown.
[[nodiscard]] Decomposition decompose(const Multivector& X, Form form = Form::ipns, ClassifyTolerance tol = {});
/// Only the kind.
[[nodiscard]] inline Kind classify(const Multivector& X, Form form = Form::ipns, ClassifyTolerance tol = {}) {
  return decompose(X, form, tol).kind;
}

}  // namespace cgakin
