// Classification and decomposition of entities; see decompose.hpp.
#include "cgakin/geometry/decompose.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "cgakin/geometry/entities.hpp"

namespace cgakin {

const char* kind_name(Kind k) noexcept {
  switch (k) {
    case Kind::zero: return "zero";
    case Kind::sphere: return "sphere";
    case Kind::imaginary_sphere: return "imaginary_sphere";
    case Kind::point: return "point";
    case Kind::plane: return "plane";
    case Kind::line: return "line";
    case Kind::circle: return "circle";
    case Kind::imaginary_circle: return "imaginary_circle";
    case Kind::point_pair: return "point_pair";
    case Kind::imaginary_point_pair: return "imaginary_point_pair";
    case Kind::tangent: return "tangent";
    case Kind::flat_point: return "flat_point";
    case Kind::free: return "free";
    case Kind::infinity: return "infinity";
    case Kind::unknown: return "unknown";
  }
  return "unknown";
}

const char* family_name(Family f) noexcept {
  switch (f) {
    case Family::none: return "none";
    case Family::round: return "round";
    case Family::flat: return "flat";
    case Family::tangent: return "tangent";
    case Family::free: return "free";
  }
  return "none";
}

Family family_of(Kind k) noexcept {
  switch (k) {
    case Kind::sphere: case Kind::imaginary_sphere: case Kind::point: case Kind::circle:
    case Kind::imaginary_circle: case Kind::point_pair: case Kind::imaginary_point_pair:
      return Family::round;
    case Kind::plane: case Kind::line: case Kind::flat_point:
      return Family::flat;
    case Kind::tangent:
      return Family::tangent;
    case Kind::free: case Kind::infinity:
      return Family::free;
    default:
      return Family::none;
  }
}

namespace {

constexpr int e1 = blade::e1, e2 = blade::e2, e3 = blade::e3, ep = blade::ep, em = blade::em;

Eigen::Vector3d euclid(const Multivector& v) { return {v[e1], v[e2], v[e3]}; }

/// Null-basis coefficients of a vector v = alpha e0 + v_E + beta einf.
void null_coords(const Multivector& v, double& alpha, double& beta) {
  // e0 = (e- - e+)/2, einf = e- + e+  =>  v+ = beta - alpha/2, v- = beta + alpha/2
  alpha = v[em] - v[ep];
  beta = 0.5 * (v[em] + v[ep]);
}

Decomposition finish(Decomposition d) {
  d.family = family_of(d.kind);
  return d;
}

/// An IPNS vector: sphere, imaginary sphere, point, plane, or einf.
Decomposition read_vector(const Multivector& v, const ClassifyTolerance& tol) {
  Decomposition d;
  double alpha, beta;
  null_coords(v, alpha, beta);
  const Eigen::Vector3d vE = euclid(v);
  const double scale = std::max({vE.norm(), std::abs(alpha), std::abs(beta)});
  if (std::abs(alpha) <= tol.flat * scale) {
    if (vE.norm() <= tol.flat * scale) {
      d.kind = Kind::infinity;
      d.weight = beta;
      return finish(d);
    }
    d.kind = Kind::plane;
    d.weight = vE.norm();
    d.normal = vE / d.weight;
    d.distance = beta / d.weight;  // v = w (n + d einf)
    d.location = d.distance * d.normal;
    return finish(d);
  }
  d.weight = alpha;
  d.center = vE / alpha;
  // s = c + e0 + b einf with b = beta/alpha: s^2 = c^2 - 2 b (eq 15-16)
  d.radius2 = d.center.squaredNorm() - 2.0 * beta / alpha;
  d.radius = std::sqrt(std::abs(d.radius2));
  if (std::abs(d.radius2) <= tol.radius * (1.0 + d.center.squaredNorm())) {
    d.kind = Kind::point;
    d.radius = d.radius2 = 0.0;
    d.location = d.center;
  } else {
    d.kind = d.radius2 > 0 ? Kind::sphere : Kind::imaginary_sphere;
  }
  return finish(d);
}

/// Direction u and moment m of an OPNS line D = w ((p ^ u) ^ einf + u ^ E) (eq 28).
void line_coords(const Multivector& D, Eigen::Vector3d& u, Eigen::Vector3d& m) {
  u = {D[e1 | ep | em], D[e2 | ep | em], D[e3 | ep | em]};
  // (p ^ u) ^ einf = sum_ij (p^u)_ij (e_ij+ + e_ij-);  m = p x u
  m = {D[e2 | e3 | em], -D[e1 | e3 | em], D[e1 | e2 | em]};
}

/// An OPNS round (grade 2 or 3) or flat or free blade.
Decomposition read_direct(const Multivector& D, int grade, const ClassifyTolerance& tol) {
  Decomposition d;
  const double scale = D.max_abs();
  const Multivector carrier = D ^ basis::einf;  // the carrier flat of a round (eq 162's denominator)
  const Multivector inner = basis::einf | D;
  const bool flat = carrier.max_abs() <= tol.flat * scale;
  if (flat) {
    if (inner.max_abs() <= tol.flat * scale) {
      d.kind = Kind::free;
      // grade 2: u ^ einf;  grade 3: B ^ einf (direction of a plane: the normal of B)
      if (grade == 2) {
        d.direction = {D[e1 | ep], D[e2 | ep], D[e3 | ep]};
      } else {
        d.direction = {D[e2 | e3 | ep], -D[e1 | e3 | ep], D[e1 | e2 | ep]};
      }
      d.weight = d.direction.norm();
      if (d.weight > 0) d.direction /= d.weight;
      return finish(d);
    }
    if (grade == 2) {
      // flat point D = w (x ^ einf - E): x_i = D[e_i+] / -D[+-]
      d.kind = Kind::flat_point;
      d.weight = -D[ep | em];
      d.location = Eigen::Vector3d(D[e1 | ep], D[e2 | ep], D[e3 | ep]) / d.weight;
      d.center = d.location;
      return finish(d);
    }
    d.kind = Kind::line;
    Eigen::Vector3d u, m;
    line_coords(D, u, m);
    d.weight = u.norm();
    d.direction = u / d.weight;
    d.moment = m / d.weight;
    d.location = d.direction.cross(d.moment);  // closest point to the origin: u x (p x u)
    return finish(d);
  }
  // a round: sigma = D carrier^-1 (eqs 31-32, 162)
  Multivector sigma;
  try {
    sigma = D * carrier.inverse();
  } catch (const std::domain_error&) {
    d.kind = Kind::unknown;
    return finish(d);
  }
  const Multivector s1 = sigma.grade(1);
  if ((sigma - s1).max_abs() > 1e-8 * s1.max_abs()) {
    d.kind = Kind::unknown;
    return finish(d);
  }
  const Decomposition s = read_vector(s1, tol);
  if (s.kind != Kind::sphere && s.kind != Kind::imaginary_sphere && s.kind != Kind::point) {
    d.kind = Kind::unknown;  // e.g. the meet of two concentric spheres (a "circle at infinity")
    return finish(d);
  }
  d.center = s.center;
  d.radius2 = s.radius2;
  d.radius = s.radius;
  const bool zero_radius = s.kind == Kind::point;
  if (grade == 3) {
    // circle: carrier plane (grade 4) -> IPNS vector
    const Decomposition p = read_vector(carrier.undual(), tol);
    d.normal = p.normal;
    d.distance = p.distance;
    d.weight = p.weight;
    d.kind = zero_radius ? Kind::tangent : (s.radius2 > 0 ? Kind::circle : Kind::imaginary_circle);
    if (zero_radius) d.location = d.center;
  } else {
    Eigen::Vector3d u, m;
    line_coords(carrier, u, m);
    d.weight = u.norm();
    d.direction = u / d.weight;
    d.kind = zero_radius ? Kind::tangent : (s.radius2 > 0 ? Kind::point_pair : Kind::imaginary_point_pair);
    if (zero_radius) {
      d.location = d.center;
      d.points = {d.center, d.center};
    } else if (s.radius2 > 0) {
      d.points = {d.center - d.radius * d.direction, d.center + d.radius * d.direction};
    }
  }
  return finish(d);
}

}  // namespace

Decomposition decompose(const Multivector& X, Form form, ClassifyTolerance tol) {
  if (!X.is_finite()) throw std::invalid_argument("decompose: the blade is not finite: " + X.str());
  Decomposition d;
  const double scale = X.max_abs();
  if (scale == 0.0) {
    d.kind = Kind::zero;
    return finish(d);
  }
  // dominant grade; the others must be negligible
  int g = -1;
  double best = 0.0;
  for (int k = 0; k <= 5; ++k) {
    const double a = X.grade(k).max_abs();
    if (a > best) best = a, g = k;
  }
  if ((X - X.grade(g)).max_abs() > 1e-9 * scale || g == 0 || g == 5) {
    d.kind = Kind::unknown;
    return finish(d);
  }
  const Multivector Y = X.grade(g) * (1.0 / scale);  // scale-free classification
  const Multivector D = form == Form::ipns ? to_opns(Y) : Y;
  const int gd = form == Form::ipns ? 5 - g : g;
  Decomposition r;
  if (gd == 4) r = read_vector(D.undual(), tol);
  else if (gd == 1) r = read_vector(D, tol);  // a grade-4 IPNS blade read through its dual vector (eq 29)
  else r = read_direct(D, gd, tol);
  r.weight *= scale;
  return r;
}

}  // namespace cgakin
