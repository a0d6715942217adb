// Incidence (meet, join), the sphere of a round, and distances.
//
// Paper: section 2.3 eqs (24)-(34); section 3.2 eqs (45)-(47); the meets of
// section 6: (75), (76), (80), (82), (85), (116).
//
// The meet of IPNS (plain-symbol) entities is their outer product when their
// OPNS join is the whole space (eq 25: z = s1 ^ s2): sphere ^ sphere = circle,
// sphere ^ plane = circle (75, 80), circle ^ plane = point pair (82),
// line ^ sphere = point pair (76), s1 ^ s2 ^ pi = point pair (85, 116),
// plane ^ plane = line, line ^ plane = flat point.  Eq (82) writes
// z0 ^ pi1 with pi1 built in OPNS form (81): pass to_ipns(pi1*) - the outer
// product of an IPNS circle with an OPNS plane is not their meet.
// Two lines are met through their common perpendicular (the outer product of
// two IPNS lines is zero when they intersect).
#pragma once

#include <Eigen/Core>

#include "cgakin/algebra/multivector.hpp"
#include "cgakin/geometry/decompose.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(2, geometry);

namespace cgakin {

/// How two entities meet.
enum class Verdict {
  real,        ///< a real round or flat (circle, point pair, line, flat point, point)
  tangent,     ///< the entities touch: a round of radius 0
  empty,       ///< no common point: an imaginary round, or two skew lines
  parallel,    ///< parallel flats or concentric spheres: they meet only at infinity
  coincident   ///< one entity contains the other (the outer product is 0)
};
[[nodiscard]] const char* verdict_name(Verdict v) noexcept;

/// The result of a meet: the IPNS blade, what it is, and the verdict.
struct Meet {
  Multivector blade;  ///< IPNS form of the intersection (for lines: the flat point)
  Verdict verdict = Verdict::empty;
  Kind kind = Kind::unknown;
  double distance = 0.0;  ///< for two lines: their distance (0 if they meet)
};

/// Meet of two IPNS entities (see the header comment).  Throws
/// std::invalid_argument for inputs that are not entities, or for pairs whose
/// outer product is not their meet (grades adding up to more than 3, other
/// than two lines).
[[nodiscard]] Meet meet(const Multivector& A, const Multivector& B, ClassifyTolerance tol = {});
/// Meet of three IPNS entities, A ^ B ^ C (eqs 85, 116: S1 ^ S2 ^ pi).
[[nodiscard]] Meet meet(const Multivector& A, const Multivector& B, const Multivector& C, ClassifyTolerance tol = {});
/// Join of OPNS entities: their outer product (eqs 21, 22, 26, 27).  Throws
/// std::domain_error if it is zero (the entities share a point, so the join
/// is not their outer product).
[[nodiscard]] Multivector join(const Multivector& A, const Multivector& B);

/// Sphere of a round (eqs 31-33, 162): the sphere whose centre is the round's
/// centre and whose intersection with the round's carrier flat is the round.
/// s = X pi^-1 (32) for an IPNS circle X = z with its IPNS carrier plane pi,
/// or s = z* / (z* ^ einf) (162) for an OPNS one.  Normalized to einf . s = -1
/// (so it is a plain-symbol sphere, eq 15); an imaginary round gives an
/// imaginary sphere.  Throws std::invalid_argument if X is not a round.
[[nodiscard]] Multivector sphere_of(const Multivector& X, Form form = Form::ipns);
/// PP = s ^ L (eq 34): the point pair where the line L meets the sphere s (both IPNS).
[[nodiscard]] Meet point_pair_of(const Multivector& s, const Multivector& L, ClassifyTolerance tol = {});

// ------------------------------------------------------------ distances
/// |a - b| of two conformal points (any weight): sqrt(-2 A . B) after normalization (eq 12).
[[nodiscard]] double point_distance(const Multivector& A, const Multivector& B);
/// Signed distance of x from the IPNS plane pi: n . x - d, positive on the side
/// the normal points to (x . pi / |n|, eq 14 with Table I's plane).
[[nodiscard]] double point_plane_distance(const Eigen::Vector3d& x, const Multivector& pi);
/// Distance of x from the IPNS line L.
[[nodiscard]] double point_line_distance(const Eigen::Vector3d& x, const Multivector& L);
/// Signed distance of x from the surface of the real IPNS sphere s:
/// |x - c| - r (negative inside).  Throws std::invalid_argument if s is not a
/// real sphere or point.
[[nodiscard]] double point_sphere_distance(const Eigen::Vector3d& x, const Multivector& s);
/// Support point p^a of an IPNS flat (line or plane): its point nearest to the
/// origin, the paper's directed distance D_u . A (eqs 45-46).
[[nodiscard]] Eigen::Vector3d support_point(const Multivector& flat);
/// Directed distance from an IPNS flat (line or plane) to the point x (eq 47):
/// the vector from the foot of x on the flat to x.  Its norm is the distance.
[[nodiscard]] Eigen::Vector3d directed_distance(const Multivector& flat, const Eigen::Vector3d& x);

/// Closest points of two lines (the common perpendicular).
struct LineClosestPoints {
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();  ///< on the first line
  Eigen::Vector3d p2 = Eigen::Vector3d::Zero();  ///< on the second line
  double distance = 0.0;
  bool parallel = false;  ///< then p1 is the first line's support point and p2 its foot on the second
};
/// Where the closest points of the lines p1 + s u1 and p2 + t u2 lie: the
/// allocation-free typed form of closest_points, for hot loops (the vision
/// layer's triangulation).  The directions need not be unit: s and t are in
/// units of u1 and u2.  s and t minimize |p1 + s u1 - p2 - t u2|^2, the 2x2
/// normal equations
///   [u1.u1  -u1.u2] [s]   [-u1.w]
///   [u1.u2  -u2.u2] [t] = [-u2.w],   w = p1 - p2,
/// with determinant |u1 x u2|^2.  When sin^2 of the angle between the lines is
/// at most parallel_sin2 they count as parallel: then t = 0 and s is the foot
/// of p2 on the first line (so the distance is that of p2 from line 1).  No
/// checks: the directions must be finite and non-zero.
struct LineParameters {
  double s = 0.0, t = 0.0;
  bool parallel = false;
};
[[nodiscard]] inline LineParameters closest_point_parameters(const Eigen::Vector3d& p1, const Eigen::Vector3d& u1,
                                                             const Eigen::Vector3d& p2, const Eigen::Vector3d& u2,
                                                             double parallel_sin2 = 1e-12) noexcept {
  const Eigen::Vector3d w = p1 - p2;
  const double a = u1.dot(u1), b = u1.dot(u2), c = u2.dot(u2), d = u1.dot(w), e = u2.dot(w);
  const double den = a * c - b * b;  // |u1 x u2|^2
  LineParameters r;
  if (!(den > parallel_sin2 * a * c)) {
    r.parallel = true;
    r.s = -d / a;
    return r;
  }
  const double inv = 1.0 / den;
  r.s = (b * e - c * d) * inv;
  r.t = (a * e - b * d) * inv;
  return r;
}

/// For IPNS lines L1, L2.  Parallel lines (|u1 x u2| < 1e-12) are reported as
/// such, never NaN.  Throws std::invalid_argument if an input is not a line.
[[nodiscard]] LineClosestPoints closest_points(const Multivector& L1, const Multivector& L2);
/// The same for lines given by a point and a direction each.
[[nodiscard]] LineClosestPoints closest_points(const Eigen::Vector3d& p1, const Eigen::Vector3d& u1,
                                               const Eigen::Vector3d& p2, const Eigen::Vector3d& u2);

}  // namespace cgakin
