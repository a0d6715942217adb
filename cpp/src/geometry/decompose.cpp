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

constexpr int e1 = blade::e1, e2 = blade::e2, e3 = blade::e3, eo = blade::e0, ei = blade::einf;

Eigen::Vector3d euclid(const Multivector& v) { return {v[e1], v[e2], v[e3]}; }

/// Null-basis coefficients of a vector v = alpha e0 + v_E + beta einf.
void null_coords(const Multivector& v, double& alpha, double& beta) {
  // stored directly (null basis)
  alpha = v[eo];
  beta = v[ei];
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
  // u ^ E = -u ^ e0 ^ einf
  u = {-D[e1 | eo | ei], -D[e2 | eo | ei], -D[e3 | eo | ei]};
  // (p ^ u) ^ einf = sum_ij (p^u)_ij e_ij ^ einf;  m = p x u
  m = {D[e2 | e3 | ei], -D[e1 | e3 | ei], D[e1 | e2 | ei]};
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
        d.direction = {D[e1 | ei], D[e2 | ei], D[e3 | ei]};
      } else {
        d.direction = {D[e2 | e3 | ei], -D[e1 | e3 | ei], D[e1 | e2 | ei]};
      }
      d.weight = d.direction.norm();
      if (d.weight > 0) d.direction /= d.weight;
      return finish(d);
    }
    if (grade == 2) {
      // flat point D = w (x ^ einf - E) = w (x ^ einf + e0 ^ einf): x_i = D[e_i ^ einf] / D[e0 ^ einf]
      d.kind = Kind::flat_point;
      d.weight = D[eo | ei];
      d.location = Eigen::Vector3d(D[e1 | ei], D[e2 | ei], D[e3 | ei]) / d.weight;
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
  if ((sigma - s1).max_abs() > std::max(1e-8, tol.flat * 1e3) * s1.max_abs()) {  // 1e-8 at the default tolerance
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

/// The weight of a blade of kind k read from its unscaled OPNS form D (or IPNS vector for
/// gd 1 / 4): the same coefficients read_vector and read_direct normalize by.
double weight_of(Kind k, const Multivector& D, int gd) {
  if (gd == 1 || gd == 4) {
    const Multivector v = gd == 4 ? D.undual() : D;
    double alpha, beta;
    null_coords(v, alpha, beta);
    if (k == Kind::infinity) return beta;
    if (k == Kind::plane) return euclid(v).norm();
    return alpha;
  }
  Eigen::Vector3d u, m;
  switch (k) {
    case Kind::free:
      return gd == 2 ? Eigen::Vector3d(D[e1 | ei], D[e2 | ei], D[e3 | ei]).norm()
                     : Eigen::Vector3d(D[e2 | e3 | ei], -D[e1 | e3 | ei], D[e1 | e2 | ei]).norm();
    case Kind::flat_point: return D[eo | ei];
    case Kind::line: line_coords(D, u, m); return u.norm();
    case Kind::unknown: case Kind::zero: return 0.0;
    default: break;  // rounds and tangents: the weight of the carrier flat
  }
  const Multivector carrier = D ^ basis::einf;
  if (gd == 3) return euclid(carrier.undual()).norm();
  line_coords(carrier, u, m);
  return u.norm();
}

/// Lengths of a decomposition read at 1/l of the scale, back to the scale.
void scale_back(Decomposition& d, double l) {
  d.center *= l;
  d.radius *= l;
  d.radius2 *= l * l;
  d.distance *= l;
  d.moment *= l;
  d.location *= l;
  d.points[0] *= l;
  d.points[1] *= l;
}

int bit_count(int b) { return (b & 1) + ((b >> 1) & 1) + ((b >> 2) & 1); }

}  // namespace

double entity_length_scale(const Multivector& X) noexcept {
  // A coefficient defines a class only if it is meaningful: above the rounding of the
  // blade's largest coefficient (the noise of the products that made the blade).  So
  // rounding-level coefficients (a line through the origin built with a 1e-17 offset)
  // give no length scale, while small exact ones (a sphere of radius 1e-6) do.  Each
  // stored coefficient has its own dimension (null basis), none is shared.
  constexpr double meaningful = 16.0 * 2.220446049250313e-16;
  const double floor = meaningful * X.max_abs();
  double M[6] = {0, 0, 0, 0, 0, 0};
  auto count = [&](int k, double v) {
    if (std::abs(v) > floor) M[k] = std::max(M[k], std::abs(v));
  };
  for (int B = 0; B < 8; ++B) {  // the Euclidean part of the blade
    const int j = bit_count(B);
    count(j, X[B]);
    count(j, X[B | eo]);
    count(j + 2, X[B | ei]);
    count(j + 2, X[B | eo | ei]);
  }
  int k0 = 0;
  while (k0 < 6 && !(M[k0] > 0.0)) ++k0;
  if (k0 == 6) return 0.0;
  double l = 0.0;
  for (int k = k0 + 1; k < 6; ++k)
    if (M[k] > 0.0) l = std::max(l, std::pow(M[k] / M[k0], 1.0 / (k - k0)));
  return std::isfinite(l) ? l : 0.0;
}

Multivector scale_lengths(const Multivector& X, double s) noexcept {
  Multivector Y = X;
  for (int B = 0; B < 8; ++B) {
    const int j = bit_count(B);
    const double lo = std::pow(s, j), hi = lo * s * s;
    Y[B] = X[B] * lo;
    Y[B | eo] = X[B | eo] * lo;
    Y[B | ei] = X[B | ei] * hi;
    Y[B | eo | ei] = X[B | eo | ei] * hi;
  }
  return Y;
}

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
  // Scale-free classification: the blade dilated to unit length scale and unit size
  // (docs/design.md: verdicts independent of the unit), its lengths scaled back after.
  const Multivector Xg = X.grade(g) * (1.0 / scale);
  const double l0 = entity_length_scale(Xg), l = l0 > 0.0 ? l0 : 1.0;
  Multivector Y = scale_lengths(Xg, 1.0 / l);
  Y = Y * (1.0 / Y.max_abs());
  const Multivector D = form == Form::ipns ? to_opns(Y) : Y;
  const int gd = form == Form::ipns ? 5 - g : g;
  Decomposition r;
  if (gd == 4) r = read_vector(D.undual(), tol);
  else if (gd == 1) r = read_vector(D, tol);  // a grade-4 IPNS blade read through its dual vector (eq 29)
  else r = read_direct(D, gd, tol);
  scale_back(r, l);
  r.weight = weight_of(r.kind, form == Form::ipns ? to_opns(X.grade(g)) : X.grade(g), gd);
  return r;
}

}  // namespace cgakin
