// Tests of the geometry layer against analytic geometry (docs/design.md section 4).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/geometry/decompose.hpp"
#include "cgakin/geometry/entities.hpp"
#include "cgakin/geometry/incidence.hpp"
#include "cgakin/geometry/versors.hpp"
#include "test_support.hpp"
#include "test_oracles.hpp"

namespace cgakin {
namespace {

using Eigen::Vector3d;
using test::uniform;

Vector3d rvec(double s = 2.0) { return {uniform(-s, s), uniform(-s, s), uniform(-s, s)}; }
Vector3d runit() { return rvec(1.0).normalized(); }

void expect_vec(const Vector3d& a, const Vector3d& b, double tol) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "a = " << a.transpose() << "\nb = " << b.transpose();
}

/// a = lambda b for some lambda; returns lambda (checks proportionality).
double proportional(const Multivector& a, const Multivector& b, double tol) {
  int k = 0;
  for (int i = 0; i < 32; ++i)
    if (std::abs(b[i]) > std::abs(b[k])) k = i;
  const double lambda = a[k] / b[k];
  for (int i = 0; i < 32; ++i) EXPECT_NEAR(a[i], lambda * b[i], tol * a.max_abs()) << blade_name(i);
  return lambda;
}

// ------------------------------------------------------------ sign conventions (Table I)
TEST(GeometryConventions, DualOfParameterFormsMatchesPointForms) {
  for (int t = 0; t < 20; ++t) {
    const Vector3d p = rvec(), u = runit();
    // dual(line(p, u)) == p ^ (p + u) ^ einf exactly (eqs 27-28)
    test::expect_close(to_opns(line(p, u)), line_through(p, p + u), 1e-12);
    // plane: positive multiple of a ^ b ^ c ^ einf when n ~ (b - a) x (c - a)
    const Vector3d a = rvec(), b = rvec(), c = rvec();
    const Vector3d n = (b - a).cross(c - a);
    EXPECT_GT(proportional(to_opns(plane_at(a, n)), plane_through(a, b, c), 1e-10), 0.0);
    // circle: positive multiple of a ^ b ^ c for the counter-clockwise circle about n
    const Multivector zs = circle_through(a, b, c);
    const Decomposition z = decompose(zs, Form::opns);
    EXPECT_GT(proportional(to_opns(circle(z.center, n, z.radius)), zs, 1e-9), 0.0);
    // IPNS <-> OPNS round trip
    test::expect_close(to_ipns(to_opns(zs)), zs, 1e-14);
    // a point lies on its entities in the right form: x . X = 0 (IPNS), x ^ X* = 0 (OPNS)
    const Multivector s = sphere(c, 1.3);
    const Vector3d on = c + 1.3 * runit();
    EXPECT_NEAR((up(on) | s).max_abs(), 0.0, 1e-12);
    EXPECT_NEAR((up(on) ^ to_opns(s)).max_abs(), 0.0, 1e-11);
    EXPECT_NEAR((up(p + 0.7 * u) | line(p, u)).max_abs(), 0.0, 1e-12);
  }
}

// Table I prints the plane through a, b, c as pi = n I_E - d einf with
// n = (a - b) ^ (a - c) and d = (a ^ b ^ c) I_E.  Built literally, that is the
// plane through -a, -b, -c (the sign of d einf is flipped); n I_E + d einf is
// the plane through a, b, c, the IPNS form of plane_through (eq 22).
TEST(GeometryConventions, TableIPlaneNeedsThePlusSign) {
  const Multivector IE = basis::e1 * basis::e2 * basis::e3;
  for (int t = 0; t < 20; ++t) {
    const Vector3d a = rvec(), b = rvec(), c = rvec();
    const Multivector n = (euclidean_vector(a) - euclidean_vector(b)) ^ (euclidean_vector(a) - euclidean_vector(c));
    const double d = ((euclidean_vector(a) ^ euclidean_vector(b) ^ euclidean_vector(c)) * IE).scalar();
    const Multivector printed = n * IE - d * basis::einf, fixed = n * IE + d * basis::einf;
    const double size = fixed.max_abs() * (1 + a.squaredNorm() + b.squaredNorm() + c.squaredNorm());
    for (const Vector3d& x : {a, b, c}) {
      EXPECT_NEAR((up(x) | fixed).scalar(), 0.0, 1e-12 * size);
      EXPECT_NEAR((up(Vector3d(-x)) | printed).scalar(), 0.0, 1e-12 * size);
    }
    if (std::abs(d) > 1e-3 * size) EXPECT_GT(std::abs((up(a) | printed).scalar()), 1e-6 * size);
    EXPECT_NE(proportional(fixed, to_ipns(plane_through(a, b, c)), 1e-10), 0.0);
  }
}

// Table I gives the point pair PP = s ^ L grade 2; s1 ^ s2 ^ s3 and s ^ L are
// grade 3 (a vector wedged with a bivector), and so is point_pair(a, b).
TEST(GeometryConventions, PointPairIsGradeThree) {
  for (int t = 0; t < 20; ++t) {
    const Vector3d c = rvec(), u = runit();
    const Multivector s = sphere(c, 1.5), L = line(c + 0.3 * runit(), u);
    const Multivector pp = s ^ L;
    EXPECT_GT(pp.grade(3).max_abs(), 0.0);
    EXPECT_NEAR((pp - pp.grade(3)).max_abs(), 0.0, 1e-15 * pp.max_abs());
    const Multivector s3 = sphere(rvec(), 1.0) ^ sphere(rvec(), 1.2) ^ sphere(rvec(), 0.9);
    EXPECT_NEAR((s3 - s3.grade(3)).max_abs(), 0.0, 1e-15 * s3.max_abs());
    const Multivector P = point_pair(c, c + u);
    EXPECT_NEAR((P - P.grade(3)).max_abs(), 0.0, 1e-15 * P.max_abs());
    EXPECT_EQ(decompose(pp).kind, Kind::point_pair);
  }
}

TEST(GeometryConventions, SphereEq15Properties) {
  const Vector3d c(0.3, -1, 2);
  const Multivector s = sphere(c, 0.8);
  EXPECT_NEAR((s * s).scalar(), 0.64, 1e-14);              // eq (16)
  EXPECT_NEAR((basis::einf | s).scalar(), -1.0, 1e-15);   // eq (17)
  // x . s = -1/2 (|x - c|^2 - r^2) (eq 12)
  const Vector3d x(1, 1, 1);
  EXPECT_NEAR((up(x) | s).scalar(), -0.5 * ((x - c).squaredNorm() - 0.64), 1e-14);
  // plane(e2, h) is pi0 = e2 + h einf of eq (79)
  test::expect_close(plane(Vector3d(0, 3, 0), 0.5), basis::e2 + 0.5 * basis::einf, 0);
}

// ------------------------------------------------------------ constructors against analytic geometry
TEST(GeometryConstruct, CircumsphereOfFourPoints) {
  for (int t = 0; t < 50; ++t) {
    const Vector3d a = rvec(), b = rvec(), c = rvec(), d = rvec();
    Eigen::Matrix3d A;
    A << (b - a).transpose(), (c - a).transpose(), (d - a).transpose();
    const Eigen::Vector3d rhs(0.5 * (b.squaredNorm() - a.squaredNorm()), 0.5 * (c.squaredNorm() - a.squaredNorm()),
                              0.5 * (d.squaredNorm() - a.squaredNorm()));
    if (std::abs(A.determinant()) < 1e-2) continue;
    const Vector3d center = cgakin::test::lu_solve(A, rhs);
    const double radius = (a - center).norm();
    for (const Multivector& X : {sphere_through(a, b, c, d), to_ipns(sphere_through(a, b, c, d))}) {
      const Form f = X.grade(4).max_abs() > 0 ? Form::opns : Form::ipns;
      const Decomposition s = decompose(X, f);
      ASSERT_EQ(s.kind, Kind::sphere);
      EXPECT_EQ(s.family, Family::round);
      expect_vec(s.center, center, 1e-9 * (1 + radius));
      EXPECT_NEAR(s.radius, radius, 1e-9 * (1 + radius));
    }
  }
}

TEST(GeometryConstruct, DecomposeOfConstructIsIdentity) {
  for (int t = 0; t < 100; ++t) {
    const Vector3d c = rvec(), n = runit(), p = rvec(), u = runit();
    const double r = uniform(0.05, 3), d = uniform(-3, 3);
    Decomposition D = decompose(sphere(c, r));
    EXPECT_EQ(D.kind, Kind::sphere);
    expect_vec(D.center, c, 1e-12);
    EXPECT_NEAR(D.radius, r, 1e-12);
    D = decompose(sphere_r2(c, -r * r));
    EXPECT_EQ(D.kind, Kind::imaginary_sphere);
    EXPECT_NEAR(D.radius2, -r * r, 1e-12);
    D = decompose(point(c));
    EXPECT_EQ(D.kind, Kind::point);
    expect_vec(D.center, c, 1e-14);
    D = decompose(plane(3.0 * n, d));
    EXPECT_EQ(D.kind, Kind::plane);
    expect_vec(D.normal, n, 1e-14);
    EXPECT_NEAR(D.distance, d, 1e-14);
    D = decompose(line(p, 2.0 * u));
    EXPECT_EQ(D.kind, Kind::line);
    expect_vec(D.direction, u, 1e-14);
    expect_vec(D.moment, p.cross(u), 1e-13);
    expect_vec(D.location, p - p.dot(u) * u, 1e-13);  // foot of the origin
    D = decompose(circle(c, n, r));
    EXPECT_EQ(D.kind, Kind::circle);
    expect_vec(D.center, c, 1e-11);
    expect_vec(D.normal, n, 1e-12);
    EXPECT_NEAR(D.radius, r, 1e-11);
    EXPECT_NEAR(D.distance, n.dot(c), 1e-11);
    D = decompose(circle_r2(c, n, -r * r));
    EXPECT_EQ(D.kind, Kind::imaginary_circle);
    EXPECT_NEAR(D.radius2, -r * r, 1e-11);
    // point pair: both forms give back (a, b) in order
    const Vector3d a = c, b = c + r * u;
    for (const Decomposition& P : {decompose(point_pair(a, b)), decompose(point_pair_through(a, b), Form::opns)}) {
      EXPECT_EQ(P.kind, Kind::point_pair);
      expect_vec(P.points[0], a, 1e-11);
      expect_vec(P.points[1], b, 1e-11);
      expect_vec(P.direction, u, 1e-12);
    }
    // circle through three points: the circumcircle
    const Vector3d q1 = c + r * Vector3d(n.unitOrthogonal()), q2 = c + r * n.cross(n.unitOrthogonal()),
                   q3 = c - r * Vector3d(n.unitOrthogonal());
    D = decompose(circle_through(q1, q2, q3), Form::opns);
    EXPECT_EQ(D.kind, Kind::circle);
    expect_vec(D.center, c, 1e-11);
    EXPECT_NEAR(D.radius, r, 1e-11);
    expect_vec(D.normal, n, 1e-11);  // q1 -> q2 -> q3 counter-clockwise about n
    D = decompose(plane_through(q1, q2, q3), Form::opns);
    expect_vec(D.normal, n, 1e-11);
    EXPECT_NEAR(D.distance, n.dot(c), 1e-11);
    D = decompose(line_through(p, p + 0.5 * u), Form::opns);
    expect_vec(D.direction, u, 1e-13);
    expect_vec(D.location, p - p.dot(u) * u, 1e-12);
  }
}

TEST(GeometryConstruct, DegenerateInputThrows) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(1, 1, 0);
  EXPECT_THROW((void)sphere_through(a, b, c, d), std::invalid_argument);           // coplanar
  EXPECT_THROW((void)sphere_through(a, b, c, 0.5 * (a + b)), std::invalid_argument);
  EXPECT_THROW((void)circle_through(a, b, 2.0 * b), std::invalid_argument);        // collinear
  EXPECT_THROW((void)plane_through(a, b, 3.0 * b), std::invalid_argument);
  EXPECT_THROW((void)line_through(c, c), std::invalid_argument);                    // coincident
  EXPECT_THROW((void)point_pair_through(c, c), std::invalid_argument);
  EXPECT_THROW((void)plane(Vector3d::Zero(), 1.0), std::invalid_argument);
  EXPECT_THROW((void)line(a, Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW((void)sphere(a, -1.0), std::invalid_argument);
  EXPECT_THROW((void)sphere(Vector3d(NAN, 0, 0), 1.0), std::invalid_argument);
  try {
    (void)sphere_through(a, b, c, d);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos);
  }
}

// ------------------------------------------------------------ meets
TEST(GeometryMeet, SpherePlaneCircleByHand) {
  for (int t = 0; t < 50; ++t) {
    const Vector3d c = rvec(), n = runit();
    const double r = uniform(0.5, 2), h = uniform(-0.9, 0.9) * r;  // plane at signed height h from c
    const Multivector s = sphere(c, r), pi = plane(n, n.dot(c) + h);
    const Meet m = meet(s, pi);  // eq (75)
    ASSERT_EQ(m.verdict, Verdict::real);
    ASSERT_EQ(m.kind, Kind::circle);
    const Decomposition z = decompose(m.blade);
    expect_vec(z.center, c + h * n, 1e-11);
    EXPECT_NEAR(z.radius, std::sqrt(r * r - h * h), 1e-11);
    EXPECT_NEAR(std::abs(z.normal.dot(n)), 1.0, 1e-12);
    // s = z pi^-1 (eq 32): the sphere of the circle, centred on the plane
    const Decomposition so = decompose(sphere_of(m.blade));
    expect_vec(so.center, c + h * n, 1e-11);
    EXPECT_NEAR(so.radius, z.radius, 1e-11);
    // (162) on the OPNS form gives the same sphere
    test::expect_close(sphere_of(to_opns(m.blade), Form::opns), sphere_of(m.blade), 1e-10);
    // a plane beyond the sphere: an imaginary circle, verdict empty
    const Meet far = meet(s, plane(n, n.dot(c) + 1.5 * r));
    EXPECT_EQ(far.verdict, Verdict::empty);
    EXPECT_EQ(far.kind, Kind::imaginary_circle);
    const Decomposition fz = decompose(far.blade);
    EXPECT_NEAR(fz.radius2, r * r - 2.25 * r * r, 1e-10);
    // a tangent plane
    const Meet tan = meet(s, plane(n, n.dot(c) + r));
    EXPECT_EQ(tan.verdict, Verdict::tangent);
    expect_vec(decompose(tan.blade).location, c + r * n, 1e-10);
  }
}

TEST(GeometryMeet, SphereSphereCircle) {
  for (int t = 0; t < 50; ++t) {
    const Vector3d c1 = rvec(), u = runit();
    const double r1 = uniform(0.5, 2), r2 = uniform(0.5, 2), dist = uniform(std::abs(r1 - r2) + 0.05, r1 + r2 - 0.05);
    const Vector3d c2 = c1 + dist * u;
    const Meet m = meet(sphere(c1, r1), sphere(c2, r2));  // eq (24)
    ASSERT_EQ(m.kind, Kind::circle);
    // by hand: the radical plane at x from c1 with x = (d^2 + r1^2 - r2^2) / 2d
    const double x = (dist * dist + r1 * r1 - r2 * r2) / (2 * dist);
    const Decomposition z = decompose(m.blade);
    expect_vec(z.center, c1 + x * u, 1e-10);
    EXPECT_NEAR(z.radius, std::sqrt(r1 * r1 - x * x), 1e-10);
    // apart, tangent, concentric
    EXPECT_EQ(meet(sphere(c1, r1), sphere(c1 + (r1 + r2 + 0.5) * u, r2)).verdict, Verdict::empty);
    const Meet tan = meet(sphere(c1, r1), sphere(c1 + (r1 + r2) * u, r2));
    EXPECT_EQ(tan.verdict, Verdict::tangent);
    expect_vec(decompose(tan.blade).location, c1 + r1 * u, 1e-9);
    EXPECT_EQ(meet(sphere(c1, r1), sphere(c1, r2 + 0.1)).verdict, Verdict::parallel);
    EXPECT_EQ(meet(sphere(c1, r1), sphere(c1, r1)).verdict, Verdict::coincident);
  }
}

TEST(GeometryMeet, LineSpherePointPairByQuadratic) {
  for (int t = 0; t < 50; ++t) {
    const Vector3d c = rvec(), u = runit(), p = c + rvec(0.5);
    const double r = uniform(1.0, 2.0);
    // |p + t u - c|^2 = r^2:  t^2 + 2 t u.(p - c) + |p - c|^2 - r^2 = 0
    const double B = u.dot(p - c), C = (p - c).squaredNorm() - r * r, disc = B * B - C;
    ASSERT_GT(disc, 0);
    const Vector3d x1 = p + (-B - std::sqrt(disc)) * u, x2 = p + (-B + std::sqrt(disc)) * u;
    const Meet m = point_pair_of(sphere(c, r), line(p, u));  // eqs (34), (76)
    ASSERT_EQ(m.kind, Kind::point_pair);
    const Decomposition P = decompose(m.blade);
    const bool same = (P.points[0] - x1).norm() < (P.points[0] - x2).norm();
    expect_vec(P.points[same ? 0 : 1], x1, 1e-10);
    expect_vec(P.points[same ? 1 : 0], x2, 1e-10);
    // a line that misses the sphere, and a tangent line
    const Vector3d w = u.unitOrthogonal();
    const Meet miss = meet(line(c + 1.5 * r * w, u), sphere(c, r));
    EXPECT_EQ(miss.verdict, Verdict::empty);
    EXPECT_EQ(miss.kind, Kind::imaginary_point_pair);
    const Meet tan = meet(line(c + r * w, u), sphere(c, r));
    EXPECT_EQ(tan.verdict, Verdict::tangent);
    expect_vec(decompose(tan.blade).points[0], c + r * w, 1e-9);
  }
}

TEST(GeometryMeet, PlanesLinesAndThreeWay) {
  for (int t = 0; t < 50; ++t) {
    const Vector3d n1 = runit(), n2 = runit();
    const double d1 = uniform(-2, 2), d2 = uniform(-2, 2);
    const Meet m = meet(plane(n1, d1), plane(n2, d2));
    ASSERT_EQ(m.kind, Kind::line);
    const Decomposition L = decompose(m.blade);
    const Vector3d u = n1.cross(n2).normalized();
    EXPECT_NEAR(std::abs(L.direction.dot(u)), 1.0, 1e-12);
    // a point of both planes: the solution of n1.x = d1, n2.x = d2, u.x = 0
    Eigen::Matrix3d A;
    A << n1.transpose(), n2.transpose(), u.transpose();
    expect_vec(L.location, Vector3d(cgakin::test::lu_solve(A, Vector3d(d1, d2, 0))), 1e-10);
    // parallel and coincident planes
    EXPECT_EQ(meet(plane(n1, d1), plane(-2.0 * n1, d2)).verdict, Verdict::parallel);
    EXPECT_EQ(meet(plane(n1, d1), plane(n1, d1)).verdict, Verdict::coincident);
    // circle ^ plane = point pair (82) with the IPNS plane; S1 ^ S2 ^ pi (85, 116)
    const Vector3d c1 = rvec(), c2 = c1 + Vector3d(1.2, 0.3, -0.2);
    const Multivector S1 = sphere(c1, 1.0), S2 = sphere(c2, 0.9), pi = plane_at(0.5 * (c1 + c2), n1);
    const Meet pp = meet(S1, S2, pi);
    ASSERT_EQ(pp.kind, Kind::point_pair) << n1.transpose();
    test::expect_close(meet(meet(S1, S2).blade, pi).blade, pp.blade, 1e-12);
    for (const Vector3d& x : decompose(pp.blade).points) {
      EXPECT_NEAR((x - c1).norm(), 1.0, 1e-10);
      EXPECT_NEAR((x - c2).norm(), 0.9, 1e-10);
      EXPECT_NEAR(point_plane_distance(x, pi), 0.0, 1e-10);
    }
    // eq (82) transcribed literally with the OPNS plane pi1* (81) is not the meet (grade 6: zero);
    // with the plane's IPNS form it is
    const Multivector pis = to_opns(pi), z = meet(S1, S2).blade;
    EXPECT_EQ((z ^ pis).max_abs(), 0.0);
    test::expect_close(meet(z, to_ipns(pis)).blade, pp.blade, 1e-12);
    // line and plane: a flat point
    const Meet fp = meet(line(c1, n2), pi);
    if (std::abs(n1.dot(n2)) > 0.1) {
      ASSERT_EQ(fp.kind, Kind::flat_point);
      const Vector3d x = decompose(fp.blade).location;
      EXPECT_NEAR(point_plane_distance(x, pi), 0.0, 1e-10);
      EXPECT_NEAR(point_line_distance(x, line(c1, n2)), 0.0, 1e-10);
    }
    EXPECT_EQ(meet(line(c1, n1.unitOrthogonal()), plane_at(c1, n1)).verdict, Verdict::coincident);
    EXPECT_EQ(meet(line(c1 + n1, n1.unitOrthogonal()), plane_at(c1, n1)).verdict, Verdict::parallel);
  }
}

TEST(GeometryMeet, LineLineAndClosestPoints) {
  for (int t = 0; t < 50; ++t) {
    const Vector3d p1 = rvec(), u1 = runit(), p2 = rvec(), u2 = runit();
    const LineClosestPoints c = closest_points(line(p1, u1), line(p2, u2));
    ASSERT_FALSE(c.parallel);
    // independent truth: the common perpendicular is orthogonal to both lines, ends on each
    EXPECT_NEAR((c.p1 - c.p2).dot(u1), 0.0, 1e-10);
    EXPECT_NEAR((c.p1 - c.p2).dot(u2), 0.0, 1e-10);
    EXPECT_NEAR(point_line_distance(c.p1, line(p1, u1)), 0.0, 1e-10);
    EXPECT_NEAR(point_line_distance(c.p2, line(p2, u2)), 0.0, 1e-10);
    // the distance is |(p2 - p1) . (u1 x u2)| / |u1 x u2|
    EXPECT_NEAR(c.distance, std::abs((p2 - p1).dot(u1.cross(u2))) / u1.cross(u2).norm(), 1e-10);
    EXPECT_EQ(meet(line(p1, u1), line(p2, u2)).verdict, Verdict::empty);
    // intersecting lines meet in a flat point
    const Meet m = meet(line(p1, u1), line(p1 + 0.7 * u1, u2));
    ASSERT_EQ(m.verdict, Verdict::real);
    expect_vec(decompose(m.blade).location, p1 + 0.7 * u1, 1e-10);
    // parallel lines: reported, finite
    const LineClosestPoints par = closest_points(line(p1, u1), line(p2, -u1));
    EXPECT_TRUE(par.parallel);
    EXPECT_TRUE(par.p1.allFinite() && par.p2.allFinite());
    EXPECT_NEAR(par.distance, point_line_distance(p2, line(p1, u1)), 1e-10);
    EXPECT_EQ(meet(line(p1, u1), line(p2, -u1)).verdict, Verdict::parallel);
    EXPECT_EQ(meet(line(p1, u1), line(p1 + 2 * u1, -u1)).verdict, Verdict::coincident);
  }
}

// ------------------------------------------------------------ distances
TEST(GeometryDistance, AgainstEuclideanFormulas) {
  for (int t = 0; t < 50; ++t) {
    const Vector3d x = rvec(), y = rvec(), c = rvec(), n = runit(), u = runit();
    const double r = uniform(0.1, 2), d = uniform(-2, 2);
    EXPECT_NEAR(point_distance(3.0 * up(x), up(y)), (x - y).norm(), 1e-12);
    EXPECT_NEAR(point_plane_distance(x, plane(n, d)), n.dot(x) - d, 1e-13);
    EXPECT_NEAR(point_line_distance(x, line(c, u)), (x - c).cross(u).norm(), 1e-12);
    EXPECT_NEAR(point_sphere_distance(x, sphere(c, r)), (x - c).norm() - r, 1e-12);
    // directed distance (47): the perpendicular from the flat to x
    const Vector3d dl = directed_distance(line(c, u), x);
    EXPECT_NEAR(dl.dot(u), 0.0, 1e-12);
    EXPECT_NEAR(dl.norm(), (x - c).cross(u).norm(), 1e-12);
    EXPECT_NEAR(point_line_distance(x - dl, line(c, u)), 0.0, 1e-12);
    expect_vec(directed_distance(plane(n, d), x), (n.dot(x) - d) * n, 1e-12);
    expect_vec(support_point(plane(n, d)), d * n, 1e-13);
  }
  EXPECT_THROW((void)point_plane_distance(Vector3d::Zero(), sphere(Vector3d::Zero(), 1)), std::invalid_argument);
}

// ------------------------------------------------------------ versors
Vector3d rodrigues(const Vector3d& u, double th, const Vector3d& x) {
  return x * std::cos(th) + u.cross(x) * std::sin(th) + u * u.dot(x) * (1 - std::cos(th));
}

TEST(GeometryVersor, MotorMatrixAgainstRodrigues) {
  for (int t = 0; t < 50; ++t) {
    const Vector3d p = rvec(), u = runit(), x = rvec();
    const double th = uniform(-6, 6), d = uniform(-2, 2);
    const Motor M = motor(p, u, th);  // eq (57)
    const Eigen::Matrix4d T = motor_to_matrix(M);
    Eigen::Matrix3d Rr;
    Rr << rodrigues(u, th, Vector3d::UnitX()), rodrigues(u, th, Vector3d::UnitY()), rodrigues(u, th, Vector3d::UnitZ());
    EXPECT_NEAR((T.topLeftCorner<3, 3>() - Rr).norm(), 0.0, 1e-12);
    expect_vec(T.topRightCorner<3, 1>(), p - Rr * p, 1e-12);
    // the sandwich moves points like the matrix
    expect_vec(down(apply(M.to_multivector(), up(x))), p + rodrigues(u, th, x - p), 1e-12);
    // round trips
    const Motor back = matrix_to_motor(T);
    const double sgn = back.c[0] * M.c[0] >= 0 ? 1 : -1;
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(back.c[i], sgn * M.c[i], 1e-12);
    EXPECT_NEAR((motor_to_matrix(back) - T).norm(), 0.0, 1e-12);
    // screw (56-57) and its log
    const Motor S = screw(line(p, u), th, d);
    expect_vec(down(apply(S.to_multivector(), up(x))), p + rodrigues(u, th, x - p) + d * u, 1e-11);
    const Screw sc = motor_screw(S);
    double th0 = th - 2 * pi * std::round(th / (2 * pi));  // the least rotation of the motion
    Vector3d u0 = u;
    if (th0 < 0) th0 = -th0, u0 = -u;
    EXPECT_NEAR(sc.angle, th0, 1e-9);
    expect_vec(sc.direction, u0, 1e-9);
    EXPECT_NEAR(sc.translation, d * u.dot(u0), 1e-9);
    EXPECT_NEAR(point_line_distance(sc.point, line(p, u)), 0.0, 1e-9);
    EXPECT_NEAR(sc.pitch, sc.translation / sc.angle, 1e-9);
    // rebuilding the screw from its parameters gives the motor back (up to sign)
    const Motor S2 = screw(sc.axis, sc.angle, sc.translation);
    EXPECT_NEAR((motor_to_matrix(S2) - motor_to_matrix(S)).norm(), 0.0, 1e-9);
  }
  // pure translation, translator (53) and rotor (55)
  const Screw tr = motor_screw(translator(Vector3d(0, 3, 4)));
  EXPECT_EQ(tr.angle, 0.0);
  EXPECT_NEAR(tr.translation, 5.0, 1e-14);
  EXPECT_TRUE(std::isinf(tr.pitch));
  expect_vec(down(apply(translator(Vector3d(1, 2, 3)).to_multivector(), up(Vector3d(1, 1, 1)))), Vector3d(2, 3, 4), 1e-14);
  expect_vec(down(apply(rotor(Vector3d(0, 0, 2), pi / 2).to_multivector(), up(Vector3d(1, 0, 0)))), Vector3d(0, 1, 0), 1e-15);
  Eigen::Matrix4d bad = Eigen::Matrix4d::Identity();
  bad(0, 0) = -1;
  EXPECT_THROW((void)matrix_to_motor(bad), std::invalid_argument);
  bad = Eigen::Matrix4d::Identity();
  bad(3, 0) = 0.5;
  EXPECT_THROW((void)matrix_to_motor(bad), std::invalid_argument);
  // chain product (58)
  const Motor A = motor(rvec(), runit(), 0.7), B = motor(rvec(), runit(), -1.3);
  EXPECT_NEAR((motor_to_matrix(motor_product({A, B})) - motor_to_matrix(A) * motor_to_matrix(B)).norm(), 0.0, 1e-12);
}

TEST(GeometryVersor, DilatorAndReflection) {
  // (119)-(121): a sphere of radius rho about the origin grows to gamma + rho
  const double rho = 0.7, gamma = 0.4;
  const Multivector D = dilator((gamma + rho) / rho);
  const Decomposition s = decompose(apply(D, sphere(Vector3d::Zero(), rho)));
  EXPECT_EQ(s.kind, Kind::sphere);
  EXPECT_NEAR(s.radius, gamma + rho, 1e-14);
  EXPECT_NEAR(s.center.norm(), 0.0, 1e-14);
  // about a centre
  const Vector3d c(1, -2, 0.5), x(0.3, 0.2, 0.1);
  expect_vec(down(apply(dilator(c, 2.5), up(x))), c + 2.5 * (x - c), 1e-13);
  EXPECT_THROW((void)dilator(0.0), std::invalid_argument);
  // reflection of a point in a plane (50)
  const Vector3d n = Vector3d(1, 2, -2) / 3.0;
  expect_vec(down(apply(reflection(plane(3.0 * n, 0.5)), up(x))), x - 2 * (n.dot(x) - 0.5) * n, 1e-14);
  EXPECT_THROW((void)reflection(sphere(c, 1)), std::invalid_argument);
}

/// For each versor, transforming an entity equals building it from the transformed points.
TEST(GeometryVersor, TransformEntityEqualsEntityOfTransformedPoints) {
  for (int t = 0; t < 20; ++t) {
    const Vector3d a = rvec(), b = rvec(), c = rvec(), d = rvec();
    const Vector3d n = runit();
    const double k = uniform(0.3, 3);
    const Vector3d cen = rvec();
    struct Case {
      Multivector V;
      std::function<Vector3d(const Vector3d&)> f;
      bool mirror;
    };
    const Motor M = motor(rvec(), runit(), uniform(-3, 3)), S = screw(line(rvec(), runit()), 1.1, -0.6);
    const Motor R = rotor(runit(), uniform(-3, 3)), T = translator(rvec());
    auto rigid = [](const Motor& m) {
      const Eigen::Matrix4d H = motor_to_matrix(m);
      return [H](const Vector3d& x) { return Vector3d(H.topLeftCorner<3, 3>() * x + H.topRightCorner<3, 1>()); };
    };
    const double off = uniform(-1, 1);
    const std::vector<Case> cases = {
        {T.to_multivector(), rigid(T), false},
        {R.to_multivector(), rigid(R), false},
        {M.to_multivector(), rigid(M), false},
        {S.to_multivector(), rigid(S), false},
        {dilator(cen, k), [=](const Vector3d& x) { return Vector3d(cen + k * (x - cen)); }, false},
        {reflection(plane(n, off)), [=](const Vector3d& x) { return Vector3d(x - 2 * (n.dot(x) - off) * n); }, true},
    };
    for (const Case& cs : cases) {
      const auto f = cs.f;
      const std::vector<std::pair<Multivector, Multivector>> pairs = {
          {up(a), up(f(a))},
          {point_pair_through(a, b), point_pair_through(f(a), f(b))},
          {line_through(a, b), line_through(f(a), f(b))},
          {circle_through(a, b, c), circle_through(f(a), f(b), f(c))},
          {plane_through(a, b, c), plane_through(f(a), f(b), f(c))},
          {sphere_through(a, b, c, d), sphere_through(f(a), f(b), f(c), f(d))},
      };
      for (const auto& [X, Y] : pairs) {
        // OPNS: same blade up to a positive weight (the dilator reweights points)
        EXPECT_GT(proportional(apply(cs.V, X), Y, 1e-8), 0.0);
        // IPNS: the same, with the orientation flip of a mirror
        const double l = proportional(apply(cs.V, to_ipns(X)), to_ipns(Y), 1e-8);
        EXPECT_GT(cs.mirror ? -l : l, 0.0);
      }
    }
  }
}

TEST(GeometryClassify, KindsAndFamilies) {
  EXPECT_EQ(classify(Multivector()), Kind::zero);
  EXPECT_EQ(classify(basis::einf), Kind::infinity);
  EXPECT_EQ(classify(basis::e1 + basis::E), Kind::unknown);
  EXPECT_EQ(decompose(line(Vector3d(1, 2, 3), Vector3d(0, 1, 0))).family, Family::flat);
  EXPECT_EQ(decompose(circle(Vector3d(1, 2, 3), Vector3d(0, 1, 0), 1)).family, Family::round);
  const Decomposition fp = decompose(up(Vector3d(1, 2, 3)) ^ basis::einf, Form::opns);
  EXPECT_EQ(fp.kind, Kind::flat_point);
  expect_vec(fp.location, Vector3d(1, 2, 3), 1e-14);
  const Decomposition fr = decompose(basis::e2 ^ basis::einf, Form::opns);
  EXPECT_EQ(fr.kind, Kind::free);
  EXPECT_EQ(fr.family, Family::free);
  EXPECT_THROW((void)decompose(Multivector(NAN)), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
