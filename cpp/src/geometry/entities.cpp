// Construction of the paper's entities (Table I); see entities.hpp.
#include "cgakin/geometry/entities.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cgakin {
namespace {

std::string vec_str(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return s.str();
}

void check_finite(const Eigen::Vector3d& v, const char* fn, const char* what) {
  if (!v.allFinite()) throw std::invalid_argument(std::string(fn) + ": " + what + " is not finite: " + vec_str(v));
}
void check_finite(double v, const char* fn, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(fn) + ": " + what + " is not finite: " + std::to_string(v));
}

Eigen::Vector3d unit(const Eigen::Vector3d& v, const char* fn, const char* what) {
  check_finite(v, fn, what);
  const double n = v.norm();
  if (!(n > 0.0)) throw std::invalid_argument(std::string(fn) + ": " + what + " must be non-zero, got " + vec_str(v));
  return v / n;
}

void check_distinct(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const char* fn) {
  check_finite(a, fn, "a");
  check_finite(b, fn, "b");
  const double scale = std::max(a.norm(), b.norm());
  if (!((b - a).norm() > 1e-12 * scale)) throw std::invalid_argument(std::string(fn) + ": the points coincide: " + vec_str(a) + " and " + vec_str(b));
}

/// Collinearity test of three points: triangle area against the squared spread.
void check_not_collinear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const char* fn) {
  check_finite(a, fn, "a");
  check_finite(b, fn, "b");
  check_finite(c, fn, "c");
  const double spread = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()});
  const double area2 = (b - a).cross(c - a).norm();
  if (!(area2 > 1e-10 * spread * spread))
    throw std::invalid_argument(std::string(fn) + ": the points " + vec_str(a) + ", " + vec_str(b) + ", " + vec_str(c) +
                                " are collinear or coincide; expected three points spanning a triangle");
}

}  // namespace

Multivector euclidean_vector(const Eigen::Vector3d& x) {
  Multivector v;
  v[blade::e1] = x[0];
  v[blade::e2] = x[1];
  v[blade::e3] = x[2];
  return v;
}

Multivector point(const Eigen::Vector3d& x) {
  check_finite(x, "point", "x");
  return up(x);
}

Multivector sphere_r2(const Eigen::Vector3d& center, double radius2) {
  check_finite(center, "sphere", "center");
  check_finite(radius2, "sphere", "squared radius");
  return up(center) - (0.5 * radius2) * basis::einf;  // eq (15)
}

Multivector sphere(const Eigen::Vector3d& center, double radius) {
  check_finite(radius, "sphere", "radius");
  if (radius < 0.0) throw std::invalid_argument("sphere: radius must be >= 0, got " + std::to_string(radius));
  return sphere_r2(center, radius * radius);
}

Multivector plane(const Eigen::Vector3d& normal, double distance) {
  const Eigen::Vector3d n = unit(normal, "plane", "normal");
  check_finite(distance, "plane", "distance");
  return euclidean_vector(n) + distance * basis::einf;
}

Multivector plane_at(const Eigen::Vector3d& p, const Eigen::Vector3d& normal) {
  check_finite(p, "plane_at", "p");
  const Eigen::Vector3d n = unit(normal, "plane_at", "normal");
  return euclidean_vector(n) + n.dot(p) * basis::einf;
}

Multivector line(const Eigen::Vector3d& p, const Eigen::Vector3d& direction) {
  check_finite(p, "line", "p");
  const Eigen::Vector3d u = unit(direction, "line", "direction");
  const Eigen::Vector3d m = p.cross(u);  // Plucker moment
  Multivector L;
  // direction part u I_E: e3 I_E = e12, e2 I_E = -e13, e1 I_E = e23
  L[blade::e1 | blade::e2] = u[2];
  L[blade::e1 | blade::e3] = -u[1];
  L[blade::e2 | blade::e3] = u[0];
  // moment part m ^ einf = m_i e_i ^ einf (stored blades)
  const int e[3] = {blade::e1, blade::e2, blade::e3};
  for (int i = 0; i < 3; ++i) L[e[i] | blade::einf] = m[i];
  return L;
}

Multivector circle_r2(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double radius2) {
  check_finite(center, "circle", "center");
  check_finite(radius2, "circle", "squared radius");
  return sphere_r2(center, radius2) ^ plane_at(center, unit(normal, "circle", "normal"));  // eq (75)
}

Multivector circle(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double radius) {
  check_finite(radius, "circle", "radius");
  if (radius < 0.0) throw std::invalid_argument("circle: radius must be >= 0, got " + std::to_string(radius));
  return circle_r2(center, normal, radius * radius);
}

Multivector point_pair(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return to_ipns(point_pair_through(a, b));
}

Multivector sphere_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                           const Eigen::Vector3d& d) {
  const char* fn = "sphere_through";
  check_finite(a, fn, "a");
  check_finite(b, fn, "b");
  check_finite(c, fn, "c");
  check_finite(d, fn, "d");
  const double spread = std::max({(b - a).norm(), (c - a).norm(), (d - a).norm(), (c - b).norm(), (d - b).norm(), (d - c).norm()});
  Eigen::Matrix3d T;
  T << b - a, c - a, d - a;
  if (!(std::abs(T.determinant()) > 1e-10 * spread * spread * spread))
    throw std::invalid_argument(std::string(fn) + ": the points " + vec_str(a) + ", " + vec_str(b) + ", " + vec_str(c) + ", " +
                                vec_str(d) + " are coplanar; expected four points spanning a tetrahedron");
  return up(a) ^ up(b) ^ up(c) ^ up(d);  // eq (21)
}

Multivector plane_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  check_not_collinear(a, b, c, "plane_through");
  return up(a) ^ up(b) ^ up(c) ^ basis::einf;  // eq (22)
}

Multivector circle_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  check_not_collinear(a, b, c, "circle_through");
  return up(a) ^ up(b) ^ up(c);  // eq (26)
}

Multivector line_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  check_distinct(a, b, "line_through");
  return up(a) ^ up(b) ^ basis::einf;  // eq (27)
}

Multivector point_pair_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  check_distinct(a, b, "point_pair_through");
  return up(a) ^ up(b);
}

}  // namespace cgakin
