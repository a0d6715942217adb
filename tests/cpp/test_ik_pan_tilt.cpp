// The pan-tilt head.
// Truths: the optical axis of fk(ik(x)) passes through x; the kinematics Chain and
// finite differences of fk; Rodrigues' rotation for the joint lines.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cgakin/ik/pan_tilt.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/numeric/angles.hpp"
#include "test_support.hpp"

namespace {

using namespace cgakin;
constexpr double kPi = 3.14159265358979323846;

template <class T>
Eigen::Vector3d v3(const T& p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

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
    head.ik(v3(x), r);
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
    EXPECT_GT(std::abs(numeric::wrap_angle(r.q[0][0] - r.q[1][0])), 3.0);  // the back branch turns round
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
    head.ik(v3(x), r);
    bool found = false;
    for (int k = 0; k < r.count; ++k)
      found = found || (std::abs(numeric::wrap_angle(r.q[k][0] - q[0])) < 1e-9 &&
                        std::abs(numeric::wrap_angle(r.q[k][1] - q[1])) < 1e-9);
    ASSERT_TRUE(found) << i;
  }
}

TEST(IkPanTilt, EntitiesAgreeAndTiltIsTheAngleOfL2) {
  const PanTilt head(0.3, 0.05);
  PanTiltResult r;
  for (int i = 0; i < 300; ++i) {
    const double x[3] = {test::uniform(-2, 2), test::uniform(-1, 2), test::uniform(-2, 2)};
    head.ik(v3(x), r);
    for (int k = 0; k < r.count; ++k) {
      const PanTiltEntities E = head.entities(v3(x), r.branch[k]);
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
  head.ik(v3(inside), r);
  EXPECT_EQ(r.reach, Reach::unreachable);
  EXPECT_EQ(r.count, 0);
  const double above[3] = {0, 1.0, 0};
  head.ik(v3(above), r);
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
  EXPECT_THROW(head.ik(v3(bad), r), std::invalid_argument);
  EXPECT_THROW(PanTilt(0.3, -0.1), std::invalid_argument);
}

// ---------------------------------------------------------------- joint lines
TEST(IkJointLines, JointLineRotatesRightHanded) {
  // the ik layer's joint lines are kinematics' Table I lines (kin::line_bivector, unit direction)
  const Motor M = motor_exp(kin::line_bivector(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 1)), kPi / 2);
  const double x[3] = {2, 2, 3};  // p + e1 goes to p + e2
  double y[3];
  apply_point(M, x, y);
  EXPECT_NEAR(y[0], 1, 1e-14);
  EXPECT_NEAR(y[1], 3, 1e-14);
  EXPECT_NEAR(y[2], 3, 1e-14);
}

}  // namespace
