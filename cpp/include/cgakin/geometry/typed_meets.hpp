// Typed meets: the intersections of spheres, planes, lines and circles that the
// closed-form IK evaluates in its hot path, in closed form on Euclidean
// parameters instead of 32-coefficient Multivectors.
//
// Paper: eqs (24)-(25), (34), (75)-(76), (80), (82), (85), (97), (116).  Each
// function is the generic meet of incidence.hpp (the outer product of the IPNS
// entities) followed by decompose.hpp, written out:
//   point_pair_of_line_and_sphere     P = l ^ S          (34, 76)
//   circle_of_sphere_and_plane        z = S ^ pi         (25, 75, 80, 97)
//   point_pair_of_circle_and_plane    P = z ^ pi         (82; z_t met with pi_1)
//   point_pair_of_spheres_in_plane    P = S1 ^ S2 ^ pi   (85, 116) for spheres
//                                     centred in pi, in pi's own 2-D coordinates
// and each is tested against meet()/decompose() of the geometry layer
// (tests/cpp/test_geometry_typed_meets.cpp).  Inline on purpose: the IK calls
// them a few times per solve, and a call each showed in bench_ik.
//
// Real / tangent / empty follow the sign of the squared half chord h^2 of the
// pair, with an absolute tolerance `h2_tol` in squared length units given by
// the caller (a tangent within it is reported as one point, h = 0).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(2, geometry);

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace cgakin {

/// Two points a, b of a real pair (count 2), the touching point of a tangent
/// (count 1, a == b), or nothing (count 0: imaginary pair, or no defined meet).
struct PointPairPoints {
  int count = 0;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
};

/// P = l ^ S (34, 76): the line through p with unit direction u met with the sphere
/// of centre c and radius r.  a = p + s_+ u, b = p + s_- u with s_+ >= s_- (a lies
/// farther along u).  An imaginary pair (count 0) leaves a = b = its centre.
[[nodiscard]] inline PointPairPoints point_pair_of_line_and_sphere(const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                                                                   const Eigen::Vector3d& c, double r,
                                                                   double h2_tol = 0.0) noexcept {
  PointPairPoints P;
  const Eigen::Vector3d pc = p - c;
  const double b = pc.dot(u), h2 = b * b - (pc.squaredNorm() - r * r);  // |p + s u - c|^2 = r^2
  P.a = P.b = p - b * u;  // an imaginary pair keeps its centre, the foot of c on the line
  if (h2 < -h2_tol) return P;
  const double h = h2 > h2_tol ? std::sqrt(h2) : 0.0;
  P.count = h > 0.0 ? 2 : 1;
  P.a = p + (-b + h) * u;
  P.b = p + (-b - h) * u;
  return P;
}

/// A circle by its Euclidean parameters: centre, unit normal of its carrier plane,
/// signed squared radius (negative: imaginary circle).
struct CircleParams {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double radius2 = 0.0;
};

/// z = S ^ pi (25, 75, 80, 97): the sphere (c, r) met with the plane n . x = d (n unit).
[[nodiscard]] inline CircleParams circle_of_sphere_and_plane(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& n,
                                                             double d) noexcept {
  const double off = d - n.dot(c);  // signed distance of the plane from the centre
  return {c + off * n, n, r * r - off * off};
}

/// P = z ^ pi (82): the circle z met with the plane v . x = d (v unit).  The carrier
/// planes meet in the line through m with direction n x v, m the point of that line
/// nearest the centre; a = m + h (n x v)/|n x v|, b = m - h (n x v)/|n x v|.  An
/// imaginary pair (count 0) leaves a = b = m, its centre.  Parallel planes
/// (|n x v| = 0) give count 0 and a = b = 0.
[[nodiscard]] inline PointPairPoints point_pair_of_circle_and_plane(const CircleParams& z, const Eigen::Vector3d& v,
                                                                    double d, double h2_tol = 0.0) noexcept {
  PointPairPoints P;
  const Eigen::Vector3d dir = z.normal.cross(v);
  const double s2 = dir.squaredNorm();
  if (!(s2 > 0.0)) return P;
  const double cn = v.dot(z.normal), beta = (d - v.dot(z.centre)) / (1.0 - cn * cn);
  const Eigen::Vector3d m = z.centre + beta * v - beta * cn * z.normal;  // in both carrier planes
  const double h2 = z.radius2 - (z.centre - m).squaredNorm();
  P.a = P.b = m;  // an imaginary pair keeps its centre, the point of the line nearest the circle
  if (h2 < -h2_tol) return P;
  const double h = h2 > h2_tol ? std::sqrt(h2) : 0.0, inv = 1.0 / std::sqrt(s2);
  P.count = h > 0.0 ? 2 : 1;
  P.a = m + h * dir * inv;
  P.b = m - h * dir * inv;
  return P;
}

/// P = S1 ^ S2 ^ pi (85, 116) for two spheres centred in the plane pi, in pi's own
/// coordinates (s, y): the circles |x - c1| = r1 and |x - c2| = r2 of pi.  The chord's
/// midpoint m lies at distance `a` from c1 along the unit e = (c2 - c1)/D, the points
/// at m -+ h (-e_y, e_x): point a to the left of c1 -> c2.
struct PlanarPointPair {
  int count = 0;         ///< 0 (imaginary or concentric), 1 (tangent, h = 0), 2
  double D = 0.0;        ///< |c2 - c1|
  double a = 0.0;        ///< distance from c1 to the chord's midpoint, along e
  double h = 0.0;        ///< half chord
  double ex = 0.0, ey = 0.0;  ///< e
  double ms = 0.0, my = 0.0;  ///< the chord's midpoint
  [[nodiscard]] double as() const noexcept { return ms - h * ey; }
  [[nodiscard]] double ay() const noexcept { return my + h * ex; }
  [[nodiscard]] double bs() const noexcept { return ms + h * ey; }
  [[nodiscard]] double by() const noexcept { return my - h * ex; }
};

/// See PlanarPointPair; h2_tol is absolute (squared length).
[[nodiscard]] inline PlanarPointPair point_pair_of_spheres_in_plane(double c1s, double c1y, double r1, double c2s,
                                                                    double c2y, double r2, double h2_tol = 0.0) noexcept {
  PlanarPointPair P;
  const double ds = c2s - c1s, dy = c2y - c1y;
  const double D2 = ds * ds + dy * dy;
  if (D2 <= 0.0) return P;  // concentric: no point pair (or a whole circle when r1 == r2)
  P.D = std::sqrt(D2);
  const double invD = 1.0 / P.D;
  P.a = 0.5 * (r1 * r1 - r2 * r2 + D2) * invD;
  const double h2 = r1 * r1 - P.a * P.a;
  if (h2 < -h2_tol) return P;
  P.h = h2 > h2_tol ? std::sqrt(h2) : 0.0;
  P.count = P.h > 0.0 ? 2 : 1;
  P.ex = ds * invD;
  P.ey = dy * invD;
  P.ms = c1s + P.a * P.ex;
  P.my = c1y + P.a * P.ey;
  return P;
}

}  // namespace cgakin
