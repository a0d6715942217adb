// The three rotation problems of the spherical-wrist 6R solver (private to the ik layer),
// in the paper's entities: a point turning about an axis sweeps a circle; where that circle
// meets a sphere (a point pair, eq 34 style) or a plane, or where two such circles meet,
// are the angles.  (They are the subproblems of Paden and Kahan, 1986, as EAIK and ik-geo
// name them.)  Axes are unit directions through a point; angles turn right-handedly.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cgakin/numeric/angles.hpp"

namespace cgakin::subproblem {

using Vec3 = Eigen::Vector3d;

/// The part of v normal to the unit w.
inline Vec3 normal_part(const Vec3& v, const Vec3& w) noexcept { return v - w.dot(v) * w; }

/// Rodrigues: v turned about the unit w by the angle of cosine c and sine s.
inline Vec3 turn_cs(const Vec3& w, double c, double s, const Vec3& v) noexcept {
  return c * v + s * w.cross(v) + (1 - c) * w.dot(v) * w;
}

/// Rodrigues: v turned by theta about the unit w.
inline Vec3 turn(const Vec3& w, double theta, const Vec3& v) noexcept {
  return turn_cs(w, std::cos(theta), std::sin(theta), v);
}

/// The rotation matrix about the unit w by the angle of cosine c and sine s (no trig: the
/// subproblems below give both with each angle).
inline Eigen::Matrix3d rotation_cs(const Vec3& w, double c, double s) noexcept {
  Eigen::Matrix3d K;
  K << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return c * Eigen::Matrix3d::Identity() + s * K + (1 - c) * (w * w.transpose());
}

/// The angle about w that takes the normal part of u to that of v (the circle of u's point
/// met with the half-plane of v's).  `degenerate` when either lies on the axis (any angle).
inline double angle_about(const Vec3& w, const Vec3& u, const Vec3& v, bool& degenerate, double tiny,
                          double* c = nullptr, double* s = nullptr) noexcept {
  const Vec3 a = normal_part(u, w), b = normal_part(v, w);
  degenerate = a.norm() <= tiny || b.norm() <= tiny;
  const double y = w.dot(a.cross(b)), x = a.dot(b), r = std::sqrt(x * x + y * y);  // lengths^2: no overflow
  if (c) *c = r > 0 ? x / r : 1.0, *s = r > 0 ? y / r : 0.0;
  return numeric::fast_atan2(y, x);
}

/// Up to two angles.
struct Angles {
  int n = 0;
  std::array<double, 2> t{};
  std::array<double, 2> c{}, s{};  ///< cos and sin of each angle
  bool tangent = false;  ///< the two roots coincide (returned once)
};

/// The angles theta about the axis (w through c) at which the turned point p lies at the
/// distance d from the point x: the circle of p met with the sphere (x, d), cut by the plane
/// of the circle.  Real roots within a rounding slack; `tangent` when they coincide.
inline Angles circle_meets_sphere(const Vec3& w, const Vec3& c, const Vec3& p, const Vec3& x, double d,
                                  double slack) noexcept {
  Angles r;
  const Vec3 u = normal_part(p - c, w), v = normal_part(x - c, w);
  const double h = w.dot(p - x), d2 = d * d - h * h;  // the distance within the circle's plane
  const double nu = u.norm(), nv = v.norm();
  if (!(nu > 0) || !(nv > 0)) return r;  // p on the axis, or x on it: no single answer
  const double y0 = w.dot(u.cross(v)), x0 = u.dot(v), r0 = std::sqrt(x0 * x0 + y0 * y0);
  const double t0 = numeric::fast_atan2(y0, x0), c0 = x0 / r0, s0 = y0 / r0;
  const double cg = (nu * nu + nv * nv - d2) / (2 * nu * nv);
  if (std::abs(cg) > 1 + slack) return r;
  if (1 - std::abs(cg) <= slack) {
    const double sign = cg > 0 ? 1.0 : -1.0;
    r.n = 1, r.t[0] = t0 + (cg > 0 ? 0.0 : M_PI), r.c[0] = sign * c0, r.s[0] = sign * s0, r.tangent = true;
    return r;
  }
  const double g = std::acos(cg), sg = std::sqrt((1 - cg) * (1 + cg));
  r.n = 2, r.t = {t0 + g, t0 - g};
  r.c = {c0 * cg - s0 * sg, c0 * cg + s0 * sg}, r.s = {s0 * cg + c0 * sg, s0 * cg - c0 * sg};
  return r;
}

/// Angles (t1, t2) turning u first by t2 about w2, then by t1 about w1, onto v (both axes
/// through the origin, not parallel): the two circles (cones) of the turned u meet in up to
/// two points c = alpha w1 + beta w2 +- gamma w1 x w2.  `free1` when v lies on w1 (t1 free).
struct TwoAngles {
  int n = 0;
  std::array<std::array<double, 2>, 2> t{};  ///< (t1, t2) per root
  std::array<std::array<double, 2>, 2> c{}, s{};  ///< their cos and sin
  bool tangent = false, free1 = false, free2 = false;
};

inline TwoAngles two_circles(const Vec3& w1, const Vec3& w2, const Vec3& u, const Vec3& v, double slack,
                             double tiny) noexcept {
  TwoAngles r;
  const double k = w1.dot(w2), den = k * k - 1;
  const double alpha = (k * w2.dot(u) - w1.dot(v)) / den, beta = (k * w1.dot(v) - w2.dot(u)) / den;
  const Vec3 x = w1.cross(w2);
  const double g2 = (u.squaredNorm() - alpha * alpha - beta * beta - 2 * alpha * beta * k) / x.squaredNorm();
  const double scale = std::max(u.squaredNorm(), 1e-300);
  if (g2 < -slack * scale) return r;
  const bool one = g2 <= slack * scale;
  const double g = one ? 0.0 : std::sqrt(g2);
  for (int s = 0; s < (one ? 1 : 2); ++s) {
    const Vec3 c = alpha * w1 + beta * w2 + (s ? -g : g) * x;
    bool d1 = false, d2 = false;
    r.t[s][1] = angle_about(w2, u, c, d2, tiny, &r.c[s][1], &r.s[s][1]);
    r.t[s][0] = angle_about(w1, c, v, d1, tiny, &r.c[s][0], &r.s[s][0]);
    r.free1 = r.free1 || d1;
    r.free2 = r.free2 || d2;
  }
  r.n = one ? 1 : 2;
  r.tangent = one;
  return r;
}

/// The angles theta about w at which h . turn(w, theta, u) = d: the circle of u met with a
/// plane normal to h (a sin + b cos + c = 0).
inline Angles circle_meets_plane(const Vec3& w, const Vec3& u, const Vec3& h, double d, double slack) noexcept {
  Angles r;
  // h . (cos u + sin w x u + (1 - cos) (w.u) w) = d
  const double a = h.dot(w.cross(u)), b = h.dot(u) - w.dot(u) * h.dot(w), c = w.dot(u) * h.dot(w) - d;
  const double rr = std::hypot(a, b);
  if (!(rr > 0)) return r;
  const double s = -c / rr;
  if (std::abs(s) > 1 + slack) return r;
  const double phi = numeric::fast_atan2(b, a), cp = a / rr, sp = b / rr;
  if (1 - std::abs(s) <= slack) {  // t = +-pi/2 - phi
    const double sg = s > 0 ? 1.0 : -1.0;
    r.n = 1, r.t[0] = sg * M_PI / 2 - phi, r.c[0] = sg * sp, r.s[0] = sg * cp, r.tangent = true;
    return r;
  }
  // t = g - phi and pi - g - phi with sin g = s, cos g = +-k
  const double g = std::asin(s), k = std::sqrt((1 - s) * (1 + s));
  r.n = 2, r.t = {g - phi, M_PI - g - phi};
  r.c = {k * cp + s * sp, -k * cp + s * sp}, r.s = {s * cp - k * sp, s * cp + k * sp};
  return r;
}

}  // namespace cgakin::subproblem
