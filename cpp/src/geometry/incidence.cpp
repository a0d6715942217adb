// Meet, join, spheres of rounds and distances; see incidence.hpp.
#include "cgakin/geometry/incidence.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <initializer_list>
#include <string>

#include "cgakin/geometry/entities.hpp"

namespace cgakin {

const char* verdict_name(Verdict v) noexcept {
  switch (v) {
    case Verdict::real: return "real";
    case Verdict::tangent: return "tangent";
    case Verdict::empty: return "empty";
    case Verdict::parallel: return "parallel";
    case Verdict::coincident: return "coincident";
  }
  return "empty";
}

namespace {

int single_grade(const Multivector& X, const char* fn, const char* what) {
  if (!X.is_finite()) throw std::invalid_argument(std::string(fn) + ": " + what + " is not finite");
  const double scale = X.max_abs();
  for (int k = 1; k <= 4; ++k)
    if (scale > 0 && (X - X.grade(k)).max_abs() <= 1e-9 * scale) return k;
  throw std::invalid_argument(std::string(fn) + ": " + what + " is not a blade of grade 1 to 4: " + X.str());
}

Decomposition expect_kind(const Multivector& X, Kind k1, Kind k2, const char* fn, const char* what) {
  const Decomposition d = decompose(X, Form::ipns);
  if (d.kind != k1 && d.kind != k2)
    throw std::invalid_argument(std::string(fn) + ": " + what + " must be a " + kind_name(k1) + ", got a " + kind_name(d.kind));
  return d;
}

Verdict verdict_of(Kind k) {
  switch (k) {
    case Kind::circle: case Kind::point_pair: case Kind::line: case Kind::flat_point: case Kind::point:
      return Verdict::real;
    case Kind::tangent: return Verdict::tangent;
    case Kind::imaginary_circle: case Kind::imaginary_point_pair: case Kind::imaginary_sphere:
      return Verdict::empty;
    case Kind::zero: return Verdict::coincident;
    default: return Verdict::parallel;
  }
}

/// The blades dilated by one common factor to unit length scale, each of unit size, and
/// their outer product W: zero below a unit-free tolerance (the same in metres and
/// millimetres).  (The null-basis storage keeps every coefficient to relative rounding at
/// any scale, so the tolerance needs no scale-dependent floor.)
Multivector unit_wedge(std::initializer_list<const Multivector*> blades) {
  double l = 0.0;
  for (const Multivector* X : blades) l = std::max(l, entity_length_scale(*X));
  if (!(l > 0.0)) l = 1.0;
  Multivector W(1.0);
  for (const Multivector* X : blades) {
    if (!(X->max_abs() > 0.0)) return Multivector();  // a zero blade: the outer product is zero
    const Multivector Y = scale_lengths(*X * (1.0 / X->max_abs()), 1.0 / l);  // normalized first: no overflow
    W = W ^ (Y * (1.0 / Y.max_abs()));
  }
  return W;
}

/// The meet blade with the coefficients that are rounding in the unit-scale wedge W set to
/// zero.  W's terms are all of size ~1, so its rounding is ~eps; the raw blade's small
/// coefficients can be rounding of terms much larger than the blade (two parallel planes:
/// their e_ij parts cancel to ~1e-17 while the e_i ^ einf parts are the planes' offset).
/// The dilation is diagonal on the stored blades, so the zero pattern carries over.
Multivector clean_meet(Multivector blade, const Multivector& W) {
  const double floor = 64.0 * 2.220446049250313e-16 * W.max_abs();
  for (int k = 0; k < Multivector::size; ++k)
    if (std::abs(W[k]) <= floor) blade[k] = 0.0;
  return blade;
}

Meet classify_meet(const Multivector& blade, const Multivector& W, const ClassifyTolerance& tol) {
  Meet r;
  if (W.max_abs() <= 1e-12) {
    r.blade = Multivector();
    r.kind = Kind::zero;
  } else {
    r.blade = clean_meet(blade, W);
    r.kind = decompose(r.blade, Form::ipns, tol).kind;
  }
  r.verdict = verdict_of(r.kind);
  return r;
}

Meet meet_lines(const Multivector& L1, const Multivector& L2) {
  const LineClosestPoints c = closest_points(L1, L2);
  Meet r;
  r.distance = c.distance;
  // rounding of the closest points is relative to the lines' own positions (no absolute 1)
  const Decomposition a = decompose(L1), b = decompose(L2);
  const double scale = std::max({c.p1.norm(), c.p2.norm(), a.location.norm(), b.location.norm()});
  if (c.distance <= 1e-9 * scale) {
    if (c.parallel) {
      r.kind = Kind::zero;
      r.verdict = Verdict::coincident;
      return r;
    }
    r.blade = to_ipns(up(0.5 * (c.p1 + c.p2)) ^ basis::einf);  // the flat point x ^ einf
    r.kind = Kind::flat_point;
    r.verdict = Verdict::real;
    return r;
  }
  r.kind = c.parallel ? Kind::free : Kind::unknown;
  r.verdict = c.parallel ? Verdict::parallel : Verdict::empty;
  return r;
}

}  // namespace

Meet meet(const Multivector& A, const Multivector& B, ClassifyTolerance tol) {
  const int ga = single_grade(A, "meet", "A"), gb = single_grade(B, "meet", "B");
  if (ga == 2 && gb == 2 && decompose(A).kind == Kind::line && decompose(B).kind == Kind::line) return meet_lines(A, B);
  if (ga + gb > 3)
    throw std::invalid_argument("meet: grades " + std::to_string(ga) + " and " + std::to_string(gb) +
                                " (IPNS) add up to more than 3; expected spheres, planes, circles, lines and their meets");
  return classify_meet(A ^ B, unit_wedge({&A, &B}), tol);
}

Meet meet(const Multivector& A, const Multivector& B, const Multivector& C, ClassifyTolerance tol) {
  const int ga = single_grade(A, "meet", "A"), gb = single_grade(B, "meet", "B"), gc = single_grade(C, "meet", "C");
  if (ga + gb + gc > 3) throw std::invalid_argument("meet: the three grades add up to more than 3");
  return classify_meet(A ^ B ^ C, unit_wedge({&A, &B, &C}), tol);
}

Multivector join(const Multivector& A, const Multivector& B) {
  const Multivector J = A ^ B;
  if (!(J.max_abs() > 0.0) || !(unit_wedge({&A, &B}).max_abs() > 1e-12))
    throw std::domain_error("join: the outer product is zero; the entities share a point or are dependent");
  return J;
}

Multivector sphere_of(const Multivector& X, Form form) {
  const Decomposition d = decompose(X, form);
  if (d.kind != Kind::circle && d.kind != Kind::imaginary_circle && d.kind != Kind::point_pair &&
      d.kind != Kind::imaginary_point_pair)
    throw std::invalid_argument(std::string("sphere_of: expected a circle or point pair, got a ") + kind_name(d.kind));
  const Multivector D = form == Form::ipns ? to_opns(X) : X;
  // s = z* (z* ^ einf)^-1 (162), equal to z pi^-1 (32) since I is central
  const Multivector s = (D * (D ^ basis::einf).inverse()).grade(1);
  return s * (-1.0 / (basis::einf | s).scalar());
}

Meet point_pair_of(const Multivector& s, const Multivector& L, ClassifyTolerance tol) {
  expect_kind(s, Kind::sphere, Kind::imaginary_sphere, "point_pair_of", "s");
  expect_kind(L, Kind::line, Kind::line, "point_pair_of", "L");
  return meet(s, L, tol);  // eq (34): PP = s ^ L
}

double point_distance(const Multivector& A, const Multivector& B) {
  const double wa = -(basis::einf | A).scalar(), wb = -(basis::einf | B).scalar();
  if (wa == 0.0 || wb == 0.0) throw std::invalid_argument("point_distance: expected conformal points (einf . X != 0)");
  const double d2 = -2.0 * scalar_product(A, B) / (wa * wb);
  return std::sqrt(std::max(0.0, d2));
}

double point_plane_distance(const Eigen::Vector3d& x, const Multivector& pi) {
  const Decomposition d = expect_kind(pi, Kind::plane, Kind::plane, "point_plane_distance", "pi");
  return d.normal.dot(x) - d.distance;
}

double point_line_distance(const Eigen::Vector3d& x, const Multivector& L) {
  const Decomposition d = expect_kind(L, Kind::line, Kind::line, "point_line_distance", "L");
  return (x - d.location).cross(d.direction).norm();
}

double point_sphere_distance(const Eigen::Vector3d& x, const Multivector& s) {
  const Decomposition d = expect_kind(s, Kind::sphere, Kind::point, "point_sphere_distance", "s");
  return (x - d.center).norm() - d.radius;
}

Eigen::Vector3d support_point(const Multivector& flat) {
  const Decomposition d = expect_kind(flat, Kind::line, Kind::plane, "support_point", "flat");
  return d.location;
}

Eigen::Vector3d directed_distance(const Multivector& flat, const Eigen::Vector3d& x) {
  const Decomposition d = expect_kind(flat, Kind::line, Kind::plane, "directed_distance", "flat");
  if (d.kind == Kind::plane) return (d.normal.dot(x) - d.distance) * d.normal;
  const Eigen::Vector3d r = x - d.location;
  return r - r.dot(d.direction) * d.direction;
}

LineClosestPoints closest_points(const Eigen::Vector3d& p1, const Eigen::Vector3d& u1, const Eigen::Vector3d& p2,
                                 const Eigen::Vector3d& u2) {
  if (!p1.allFinite() || !u1.allFinite() || !p2.allFinite() || !u2.allFinite())
    throw std::invalid_argument("closest_points: input is not finite");
  if (!(u1.norm() > 0) || !(u2.norm() > 0)) throw std::invalid_argument("closest_points: a direction is zero");
  const Eigen::Vector3d a = u1.normalized(), b = u2.normalized();
  const LineParameters k = closest_point_parameters(p1, a, p2, b);  // sin^2 of the angle < 1e-12: parallel
  LineClosestPoints r;
  if (k.parallel) {
    r.parallel = true;
    r.p1 = p1 - p1.dot(a) * a;             // support point of the first line
    r.p2 = p2 + (r.p1 - p2).dot(b) * b;    // its foot on the second
  } else {
    r.p1 = p1 + k.s * a;
    r.p2 = p2 + k.t * b;
  }
  r.distance = (r.p1 - r.p2).norm();
  return r;
}

LineClosestPoints closest_points(const Multivector& L1, const Multivector& L2) {
  const Decomposition a = expect_kind(L1, Kind::line, Kind::line, "closest_points", "L1");
  const Decomposition b = expect_kind(L2, Kind::line, Kind::line, "closest_points", "L2");
  return closest_points(a.location, a.direction, b.location, b.direction);
}

}  // namespace cgakin
