// The pan-tilt head and the IK layer's entity helpers.
// Truths: the optical axis of fk(ik(x)) passes through x; analytic constructions
// of a line through a sphere and of a circle of a sphere and a plane.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cgakin/ik/pan_tilt.hpp"
#include "cgakin/ik/spheres.hpp"
#include "test_support.hpp"

namespace {

using namespace cgakin;
constexpr double kPi = 3.14159265358979323846;

/// distance of x from the optical axis of pose T, and its depth along the axis
void axis_distance(const double T[16], const double x[3], double& dist, double& depth) {
  const double d[3] = {x[0] - T[3], x[1] - T[7], x[2] - T[11]}, z[3] = {T[2], T[6], T[10]};
  depth = d[0] * z[0] + d[1] * z[1] + d[2] * z[2];
  const double r[3] = {d[0] - depth * z[0], d[1] - depth * z[1], d[2] - depth * z[2]};
  dist = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
}

TEST(IkPanTilt, HomeFrameAndSense) {
  const PanTilt head(0.3, 0.05);
  double T[16];
  const double q0[2] = {0, 0};
  head.fk(q0, T);
  const double expect[16] = {-1, 0, 0, 0, 0, -1, 0, 0.35, 0, 0, 1, 0, 0, 0, 0, 1};
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(T[i], expect[i], 1e-15) << i;
  const double q1[2] = {kPi / 2, 0};  // pan +90 deg about +y: looks along +x
  head.fk(q1, T);
  EXPECT_NEAR(T[2], 1, 1e-15);
  const double q2[2] = {0, 0.3};  // positive tilt looks down
  head.fk(q2, T);
  EXPECT_NEAR(T[6], -std::sin(0.3), 1e-15);
}

TEST(IkPanTilt, OpticalAxisPassesThroughRandomTargets) {
  const PanTilt head(0.3, 0.05);
  PanTiltResult r;
  for (int i = 0; i < 20000; ++i) {
    const double x[3] = {test::uniform(-3, 3), test::uniform(-2, 3), test::uniform(-3, 3)};
    head.ik(x, r);
    if (std::hypot(x[0], x[1] - 0.3, x[2]) <= 0.05) {
      EXPECT_EQ(r.reach, Reach::unreachable);
      continue;
    }
    ASSERT_EQ(r.count, 2);
    EXPECT_EQ(r.reach, Reach::circle);
    for (int k = 0; k < 2; ++k) {
      double T[16], dist, depth;
      head.fk(r.q[k].data(), T);
      axis_distance(T, x, dist, depth);
      ASSERT_LT(dist, 1e-9) << i;
      ASSERT_GT(depth, 0.0);
    }
    EXPECT_GT(std::abs(ik_entities::wrap_angle(r.q[0][0] - r.q[1][0])), 3.0);  // the back branch turns round
  }
}

TEST(IkPanTilt, RoundTripContainsTheOriginalAngles) {
  const PanTilt head(0.2, 0.08);
  PanTiltResult r;
  for (int i = 0; i < 5000; ++i) {
    const double q[2] = {test::uniform(-kPi, kPi), test::uniform(-kPi / 2, kPi / 2)};
    double T[16];
    head.fk(q, T);
    const double depth = test::uniform(0.1, 3.0);
    const double x[3] = {T[3] + depth * T[2], T[7] + depth * T[6], T[11] + depth * T[10]};
    head.ik(x, r);
    bool found = false;
    for (int k = 0; k < r.count; ++k)
      found = found || (std::abs(ik_entities::wrap_angle(r.q[k][0] - q[0])) < 1e-9 &&
                        std::abs(ik_entities::wrap_angle(r.q[k][1] - q[1])) < 1e-9);
    ASSERT_TRUE(found) << i;
  }
}

TEST(IkPanTilt, EntitiesAgreeAndTiltIsTheAngleOfL2) {
  const PanTilt head(0.3, 0.05);
  PanTiltResult r;
  for (int i = 0; i < 300; ++i) {
    const double x[3] = {test::uniform(-2, 2), test::uniform(-1, 2), test::uniform(-2, 2)};
    head.ik(x, r);
    for (int k = 0; k < r.count; ++k) {
      const PanTiltEntities E = head.entities(x, r.branch[k]);
      double T[16];
      head.fk(r.q[k].data(), T);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(E.p2[c], T[4 * c + 3], 1e-9);
      // (118) with l_2 (not the printed l_1): the unsigned angle between l_2* and l_y*
      const Multivector ly = up(0, 0, 0) ^ up(0, 1, 0) ^ basis::einf;
      const double c = scalar_product(E.l_2s, ly) / (E.l_2s.norm() * ly.norm());
      EXPECT_NEAR(std::acos(std::max(-1.0, std::min(1.0, c))), std::abs(r.q[k][1]), 1e-7);
    }
  }
}

TEST(IkPanTilt, DegenerateAndBadTargets) {
  const PanTilt head(0.3, 0.05);
  PanTiltResult r;
  const double inside[3] = {0.01, 0.31, 0.0};
  head.ik(inside, r);
  EXPECT_EQ(r.reach, Reach::unreachable);
  EXPECT_EQ(r.count, 0);
  const double above[3] = {0, 1.0, 0};
  head.ik(above, r);
  EXPECT_EQ(r.reach, Reach::singular_base_axis);
  ASSERT_EQ(r.count, 2);
  for (int k = 0; k < 2; ++k) {
    double T[16], dist, depth;
    head.fk(r.q[k].data(), T);
    axis_distance(T, above, dist, depth);
    EXPECT_LT(dist, 1e-12);
    EXPECT_GT(depth, 0);
  }
  const double bad[3] = {NAN, 0, 0};
  EXPECT_THROW(head.ik(bad, r), std::invalid_argument);
  EXPECT_THROW(PanTilt(0.3, -0.1), std::invalid_argument);
}

// ---------------------------------------------------------------- entity helpers
TEST(IkSpheres, PointPairOfALineAndASphere) {
  using namespace ik_entities;
  for (int i = 0; i < 200; ++i) {
    const double c[3] = {test::uniform(), test::uniform(), test::uniform()}, r = test::uniform(0.1, 2);
    const double p[3] = {test::uniform(), test::uniform(), test::uniform()};
    double d[3] = {test::uniform(), test::uniform(), test::uniform()};
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& v : d) v /= n;
    // analytic: |p + s d - c| = r
    const double pc[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    const double b = pc[0] * d[0] + pc[1] * d[1] + pc[2] * d[2];
    const double disc = b * b - (pc[0] * pc[0] + pc[1] * pc[1] + pc[2] * pc[2] - r * r);
    double a[3], bb[3];
    const PairKind kind = point_pair_points(line(p, d) ^ sphere(c, r), a, bb);
    if (disc < -1e-9) {
      EXPECT_EQ(kind, PairKind::imaginary);
      continue;
    }
    if (disc < 1e-9) continue;
    ASSERT_EQ(kind, PairKind::real);
    const double s1 = -b + std::sqrt(disc), s2 = -b - std::sqrt(disc);
    double x1[3], x2[3];
    for (int k = 0; k < 3; ++k) {
      x1[k] = p[k] + s1 * d[k];
      x2[k] = p[k] + s2 * d[k];
    }
    const bool order = std::abs(a[0] - x1[0]) + std::abs(a[1] - x1[1]) + std::abs(a[2] - x1[2]) < 1e-8;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a[k], order ? x1[k] : x2[k], 1e-9);
      EXPECT_NEAR(bb[k], order ? x2[k] : x1[k], 1e-9);
    }
  }
  // a tangent line touches at the foot of the perpendicular
  const double c[3] = {0, 0, 0}, p[3] = {1, 0, 0.5}, d[3] = {0, 0, 1};
  double a[3], b[3];
  EXPECT_EQ(point_pair_points(line(p, d) ^ sphere(c, 1.0), a, b), PairKind::tangent);
  EXPECT_NEAR(a[0], 1, 1e-12);
  EXPECT_NEAR(a[1], 0, 1e-12);
  EXPECT_NEAR(a[2], 0, 1e-12);
}

TEST(IkSpheres, CircleOfASphereAndAPlane) {
  using namespace ik_entities;
  for (int i = 0; i < 200; ++i) {
    const double c[3] = {test::uniform(), test::uniform(), test::uniform()}, r = test::uniform(0.5, 2);
    double n[3] = {test::uniform(), test::uniform(), test::uniform()};
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& v : n) v /= nn;
    const double d = test::uniform(-0.4, 0.4) + (n[0] * c[0] + n[1] * c[1] + n[2] * c[2]);
    const double off = d - (n[0] * c[0] + n[1] * c[1] + n[2] * c[2]);  // centre offset along n
    double centre[3];
    const double r2 = circle_centre_radius2(sphere(c, r) ^ plane(n, d), centre);
    EXPECT_NEAR(r2, r * r - off * off, 1e-10);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(centre[k], c[k] + off * n[k], 1e-10);
  }
}

TEST(IkSpheres, JointLineRotatesRightHanded) {
  using namespace ik_entities;
  const double p[3] = {1, 2, 3}, d[3] = {0, 0, 2};
  const Motor M = motor_exp(joint_line(p, d), kPi / 2);
  const double x[3] = {2, 2, 3};  // p + e1 goes to p + e2
  double y[3];
  apply_point(M, x, y);
  EXPECT_NEAR(y[0], 1, 1e-14);
  EXPECT_NEAR(y[1], 3, 1e-14);
  EXPECT_NEAR(y[2], 3, 1e-14);
}

}  // namespace

namespace {
TEST(IkSpheres, FastAtan2MatchesLibm) {
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    double y = cgakin::test::uniform(-1, 1), x = cgakin::test::uniform(-1, 1);
    if (i % 7 == 0) x *= 1e-9;
    if (i % 11 == 0) y *= 1e9;
    worst = std::max(worst, std::abs(cgakin::ik_entities::fast_atan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 1e-15);
  const double edges[][2] = {{0, 1}, {0, -1}, {1, 0}, {-1, 0}, {1, 1}, {-1, -1}, {0.66, 1}, {1, 0.66}, {1e-300, 1}};
  for (auto& e : edges) EXPECT_NEAR(cgakin::ik_entities::fast_atan2(e[0], e[1]), std::atan2(e[0], e[1]), 1e-15);
  EXPECT_EQ(cgakin::ik_entities::fast_atan2(0.0, 0.0), 0.0);
  // the branch-free batch form agrees with libm too
  double y[16], x[16], a[16];
  for (int rep = 0; rep < 2000; ++rep) {
    for (int i = 0; i < 16; ++i) {
      y[i] = cgakin::test::uniform(-1, 1) * (i % 5 == 0 ? 1e-12 : 1.0);
      x[i] = (i == 3) ? 0.0 : cgakin::test::uniform(-1, 1);
    }
    if (rep == 0) y[7] = x[7] = 0.0;
    cgakin::ik_entities::atan2_batch(y, x, a, 16);
    for (int i = 0; i < 16; ++i) ASSERT_NEAR(a[i], (y[i] == 0 && x[i] == 0) ? 0.0 : std::atan2(y[i], x[i]), 1e-15);
  }
}
}  // namespace
