// The typed meets of geometry/typed_meets.hpp against the generic meet / decompose of
// the geometry layer (the outer product of the IPNS entities, then decompose) and
// against closed-form Euclidean constructions.  Scales: entities of ~1 m and ~1 cm in
// metres against both truths; the same in millimetres (~1000) against the closed forms
// only: there the generic decompose no longer classifies reliably (its conformal einf
// coefficients reach ~1e6 and its relative 1e-8 grade test fails), see kTooLargeForGeneric.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "cgakin/geometry/decompose.hpp"
#include "cgakin/geometry/entities.hpp"
#include "cgakin/geometry/incidence.hpp"
#include "cgakin/geometry/typed_meets.hpp"
#include "test_support.hpp"

namespace cgakin {
namespace {

using Eigen::Vector3d;
using test::uniform;

Vector3d rvec(double s) { return {uniform(-s, s), uniform(-s, s), uniform(-s, s)}; }
Vector3d runit() { return rvec(1.0).normalized(); }

// Scales in use (m, cm in m, mm); above kTooLargeForGeneric only the closed forms are checked.
constexpr double kScales[] = {1.0, 0.01, 1000.0};
constexpr double kTooLargeForGeneric = 10.0;

// The two points of the generic meet, in either order, equal {a, b} within tol.
void expect_same_pair(const Decomposition& d, const Vector3d& a, const Vector3d& b, double tol) {
  const bool order = (d.points[0] - a).norm() < (d.points[0] - b).norm();
  EXPECT_NEAR((d.points[order ? 0 : 1] - a).norm(), 0.0, tol);
  EXPECT_NEAR((d.points[order ? 1 : 0] - b).norm(), 0.0, tol);
}

TEST(GeometryTypedMeets, PointPairOfALineAndASphereIsTheMeet) {
  for (double L : kScales) {
    int real = 0, empty = 0;
    for (int i = 0; i < 300; ++i) {
      const Vector3d c = rvec(L), p = rvec(L), u = runit();
      const double r = uniform(0.1, 2.0) * L;
      const PointPairPoints P = point_pair_of_line_and_sphere(p, u, c, r);
      const bool generic = L < kTooLargeForGeneric;
      const Meet M = generic ? meet(line(p, u), sphere(c, r)) : Meet{};
      // closed form: |p + s u - c| = r
      const double b = (p - c).dot(u), disc = b * b - ((p - c).squaredNorm() - r * r);
      if (std::abs(disc) < 1e-6 * L * L) continue;  // near tangent: classified by tolerance
      if (disc < 0) {
        EXPECT_EQ(P.count, 0) << "L = " << L;
        if (generic) EXPECT_EQ(M.kind, Kind::imaginary_point_pair);
        EXPECT_NEAR((P.a - (p - b * u)).norm(), 0.0, 1e-12 * L);  // the imaginary pair's centre
        ++empty;
        continue;
      }
      ASSERT_EQ(P.count, 2);
      if (generic) {
        ASSERT_EQ(M.kind, Kind::point_pair) << "L = " << L;
        expect_same_pair(decompose(M.blade), P.a, P.b, 1e-9 * L);
      }
      const double s1 = -b + std::sqrt(disc), s2 = -b - std::sqrt(disc);
      EXPECT_NEAR((P.a - (p + s1 * u)).norm(), 0.0, 1e-12 * L);  // a is farther along u
      EXPECT_NEAR((P.b - (p + s2 * u)).norm(), 0.0, 1e-12 * L);
      ++real;
    }
    EXPECT_GT(real, 50);
    EXPECT_GT(empty, 50);
  }
  // a tangent line touches at the foot of the perpendicular (moved from the ik tests)
  const Vector3d c(0, 0, 0), p(1, 0, 0.5), u(0, 0, 1);
  const PointPairPoints P = point_pair_of_line_and_sphere(p, u, c, 1.0, 1e-12);
  EXPECT_EQ(P.count, 1);
  EXPECT_NEAR((P.a - Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
  const Decomposition d = decompose(line(p, u) ^ sphere(c, 1.0));
  EXPECT_EQ(d.kind, Kind::tangent);
  EXPECT_NEAR((d.location - Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(GeometryTypedMeets, CircleOfASphereAndAPlaneIsTheMeet) {
  for (double L : kScales) {
    for (int i = 0; i < 200; ++i) {
      const Vector3d c = rvec(L), n = runit();
      const double r = uniform(0.5, 2.0) * L;
      const double off = uniform(-0.4, 0.4) * L, d = n.dot(c) + off;  // plane offset from the centre
      const CircleParams z = circle_of_sphere_and_plane(c, r, n, d);
      // closed form (moved from the ik tests): centre c + off n, r^2 - off^2
      EXPECT_NEAR(z.radius2, r * r - off * off, 1e-10 * L * L);
      EXPECT_NEAR((z.centre - (c + off * n)).norm(), 0.0, 1e-10 * L);
      if (L >= kTooLargeForGeneric) continue;
      // generic: S ^ pi (75)
      const Decomposition g = decompose(sphere(c, r) ^ plane(n, d));
      ASSERT_EQ(g.kind, Kind::circle) << "L = " << L;
      EXPECT_NEAR((g.center - z.centre).norm(), 0.0, 1e-9 * L);
      EXPECT_NEAR(g.radius2, z.radius2, 1e-9 * L * L);
      EXPECT_NEAR(std::abs(g.normal.dot(z.normal)), 1.0, 1e-12);
    }
  }
}

TEST(GeometryTypedMeets, PointPairOfACircleAndAPlaneIsTheMeet) {
  for (double L : kScales) {
    int real = 0, empty = 0;
    for (int i = 0; i < 300; ++i) {
      const Vector3d c = rvec(L), n = runit(), v = runit();
      const double r = uniform(0.5, 2.0) * L, d = v.dot(c) + uniform(-1.5, 1.5) * L;
      const CircleParams z{c, n, r * r};
      const PointPairPoints P = point_pair_of_circle_and_plane(z, v, d);
      if (std::abs(n.cross(v).norm()) < 1e-3) continue;
      // closed form of the verdict: the distance of the centre from the carrier line
      const Vector3d e = n.cross(v).normalized(), w = e.cross(n);  // w in the circle's plane, across the line
      const double dist = (d - v.dot(c)) / v.dot(w);               // c + dist w lies on both planes
      if (std::abs(std::abs(dist) - r) < 1e-6 * L) continue;       // near tangent
      if (std::abs(dist) > r) {
        EXPECT_EQ(P.count, 0) << "L = " << L;
        if (L < kTooLargeForGeneric) EXPECT_EQ(meet(circle(c, n, r), plane(v, d)).kind, Kind::imaginary_point_pair);
        ++empty;
        continue;
      }
      ASSERT_EQ(P.count, 2);
      if (L < kTooLargeForGeneric) {
        const Meet M = meet(circle(c, n, r), plane(v, d));
        ASSERT_EQ(M.kind, Kind::point_pair) << "L = " << L;
        expect_same_pair(decompose(M.blade), P.a, P.b, 1e-8 * L);
      }
      // closed form: both points on the circle and on the plane
      for (const Vector3d& x : {P.a, P.b}) {
        EXPECT_NEAR((x - c).norm(), r, 1e-9 * L);
        EXPECT_NEAR(n.dot(x - c), 0.0, 1e-9 * L);
        EXPECT_NEAR(v.dot(x), d, 1e-9 * L);
      }
      ++real;
    }
    EXPECT_GT(real, 50);
    EXPECT_GT(empty, 20);
  }
}

TEST(GeometryTypedMeets, PointPairOfSpheresInAPlaneIsTheMeet) {
  // S1 ^ S2 ^ pi (85) with the centres in the plane pi: e_s, e_y span pi.
  for (double L : kScales) {
    int real = 0, empty = 0;
    for (int i = 0; i < 300; ++i) {
      const Vector3d es = runit(), ey = es.cross(runit()).normalized(), o = rvec(L);
      const double c1s = uniform(-L, L), c1y = uniform(-L, L), c2s = uniform(-L, L), c2y = uniform(-L, L);
      const double r1 = uniform(0.2, 1.5) * L, r2 = uniform(0.2, 1.5) * L;
      const Vector3d C1 = o + c1s * es + c1y * ey, C2 = o + c2s * es + c2y * ey;
      const PlanarPointPair P = point_pair_of_spheres_in_plane(c1s, c1y, r1, c2s, c2y, r2);
      // closed form of the verdict: |r1 - r2| < D < r1 + r2
      const double D = std::hypot(c2s - c1s, c2y - c1y);
      if (std::abs(D - r1 - r2) < 1e-6 * L || std::abs(D - std::abs(r1 - r2)) < 1e-6 * L) continue;  // near tangent
      const bool generic = L < kTooLargeForGeneric;
      const Meet M = generic ? meet(sphere(C1, r1), sphere(C2, r2), plane_at(o, es.cross(ey))) : Meet{};
      if (D > r1 + r2 || D < std::abs(r1 - r2)) {
        EXPECT_EQ(P.count, 0) << "L = " << L;
        if (generic) EXPECT_EQ(M.kind, Kind::imaginary_point_pair);
        ++empty;
        continue;
      }
      ASSERT_EQ(P.count, 2);
      const Vector3d a = o + P.as() * es + P.ay() * ey, b = o + P.bs() * es + P.by() * ey;
      if (generic) {
        ASSERT_EQ(M.kind, Kind::point_pair) << "L = " << L;
        expect_same_pair(decompose(M.blade), a, b, 1e-8 * L);
      }
      EXPECT_NEAR((a - C1).norm(), r1, 1e-10 * L);
      EXPECT_NEAR((a - C2).norm(), r2, 1e-10 * L);
      // point a lies to the left of c1 -> c2 in (s, y)
      EXPECT_GT((c2s - c1s) * (P.ay() - c1y) - (c2y - c1y) * (P.as() - c1s), 0.0);
      ++real;
    }
    EXPECT_GT(real, 50);
    EXPECT_GT(empty, 50);
  }
  // a tangent within the tolerance is one point; concentric circles give none
  const PlanarPointPair T = point_pair_of_spheres_in_plane(0, 0, 1, 2, 0, 1, 1e-12);
  EXPECT_EQ(T.count, 1);
  EXPECT_NEAR(T.as(), 1.0, 1e-15);
  EXPECT_NEAR(T.ay(), 0.0, 1e-15);
  EXPECT_EQ(point_pair_of_spheres_in_plane(0, 0, 1, 0, 0, 1).count, 0);
}

}  // namespace
}  // namespace cgakin
