// The spherical-wrist 6R solver on random arms of both kinds (a shoulder point, a planar
// elbow) with axes at random, not right, angles, in metres and millimetres: ik(fk(q))
// holds q for 5 000 random q per arm and every answer reproduces the pose (the chain's fk,
// the kinematics layer's product of joint motors); the branch count against damped least
// squares from many starts; the PUMA 560 (DH) and KUKA KR 6 shapes; the reasons for chains
// of other kinds; the verdicts.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include <Eigen/Geometry>

#include "cgakin/geometry/versors.hpp"
#include "cgakin/ik/opw_arm.hpp"
#include "cgakin/ik/spherical_wrist.hpp"
#include "cgakin/ik/ur_arm.hpp"
#include "cgakin/kinematics/dh.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "test_ik_6r_support.hpp"

namespace cgakin {
namespace {

using test6r::pose_gap;
using test6r::q_gap;
using Vec3 = Eigen::Vector3d;

Vec3 unit(std::mt19937_64& g) {
  std::normal_distribution<double> N(0, 1);
  return Vec3(N(g), N(g), N(g)).normalized();
}

// A random arm: axes 1 and 2 meeting (point) or axes 2 and 3 parallel (planar), a wrist of
// three random directions through a random point, a random tool; lengths scaled by s.
Chain random_arm(std::mt19937_64& g, bool point, double s) {
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  auto pt = [&]() -> Vec3 { return Vec3(U(g), U(g), U(g)) * s; };
  const Vec3 p1 = pt(), n1 = unit(g);
  const Vec3 p2 = point ? Vec3(p1 + 0.3 * s * n1) : pt(), n2 = unit(g);
  const Vec3 p3 = pt(), n3 = point ? unit(g) : n2;
  const Vec3 W = pt() + Vec3(0, 0, 0.5 * s);
  const std::vector<LineBivector> L = {line_bivector(p1, n1), line_bivector(p2, n2), line_bivector(p3, n3),
                                       line_bivector(W, unit(g)), line_bivector(W, unit(g)), line_bivector(W, unit(g))};
  const Eigen::Quaterniond r(Eigen::AngleAxisd(3 * U(g), unit(g)));
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = r.toRotationMatrix();
  M.topRightCorner<3, 1>() = W + pt() * 0.3;
  return chain_from_lines(L, matrix_to_motor(M));
}

TEST(IkSphericalWrist, RandomArmsOfBothKindsRoundTrip) {
  std::mt19937_64 g(21);
  std::uniform_real_distribution<double> U(-M_PI, M_PI);
  for (int a = 0; a < 16; ++a) {
    const bool point = a % 2 == 0;
    const double s = a % 4 < 2 ? 1.0 : 1000.0;
    const SphericalWristArm arm(random_arm(g, point, s));
    ASSERT_EQ(arm.shoulder(), point ? SphericalWristArm::Shoulder::point : SphericalWristArm::Shoulder::planar_elbow);
    int missing = 0;
    double worst = 0;
    for (int n = 0; n < 5000; ++n) {
      double q[6], T[16], Ti[16];
      for (double& x : q) x = U(g);
      arm.fk(q, T);
      SwResult r;
      arm.ik(T, r);
      bool found = false;
      for (int k = 0; k < r.count; ++k) {
        arm.fk(r.q[k].data(), Ti);
        worst = std::max(worst, pose_gap(T, Ti, arm.size()));
        found = found || q_gap(q, r.q[k].data()) < 1e-6;
      }
      missing += !found;
    }
    EXPECT_EQ(missing, 0) << "arm " << a;
    EXPECT_LT(worst, 1e-9) << "arm " << a;
  }
}

TEST(IkSphericalWrist, BranchCountMatchesNewtonFromManyStarts) {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> U(-M_PI, M_PI);
  for (int a = 0; a < 2; ++a) {
    const SphericalWristArm arm(random_arm(g, a == 0, 1.0));
    for (int n = 0; n < 3; ++n) {
      double q[6], T[16];
      for (double& x : q) x = U(g);
      arm.fk(q, T);
      SwResult r;
      arm.ik(T, r);
      int outside = 0;
      const int hits = test6r::newton_hits(arm.chain(), T, r, 300, g, outside);
      EXPECT_EQ(outside, 0) << "arm " << a << " pose " << n;
      EXPECT_EQ(hits, r.count) << "arm " << a << " pose " << n;
    }
  }
}

TEST(IkSphericalWrist, PumaAndKukaShapesAndOtherKindsWithReasons) {
  // PUMA 560 (Craig's DH: a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318): axes 1, 2 meet.
  const Chain puma = chain_from_dh({{0, 0, 0, 0}, {0, -M_PI / 2, 0, 0}, {0.4318, 0, 0.15005, 0},
                                    {0.0203, -M_PI / 2, 0.4318, 0}, {0, M_PI / 2, 0, 0}, {0, -M_PI / 2, 0, 0}},
                                   DHConvention::modified);
  EXPECT_EQ(SphericalWristArm::why_not(puma), "");
  EXPECT_EQ(SphericalWristArm(puma).shoulder(), SphericalWristArm::Shoulder::point);
  // The KUKA KR 6 (OPW): axes 1 and 2 skew by a1, axes 2 and 3 parallel.
  const OpwArm kr6;
  const SphericalWristArm kuka(kr6.chain());
  EXPECT_EQ(kuka.shoulder(), SphericalWristArm::Shoulder::planar_elbow);
  const double q[6] = {0.3, -0.5, 0.8, 1.1, -0.6, 0.4};
  double T[16], Ti[16];
  kr6.fk(q, T);
  SwResult r;
  kuka.ik(T, r);
  OpwResult ro;
  kr6.ik(T, ro);
  EXPECT_EQ(r.count, ro.count);  // the same eight branches as the OPW solver's
  for (int k = 0; k < r.count; ++k) {
    kuka.fk(r.q[k].data(), Ti);
    EXPECT_LT(pose_gap(T, Ti, kuka.size()), 1e-10);
    double best = 1e9;
    for (int m = 0; m < ro.count; ++m) best = std::min(best, q_gap(r.q[k].data(), ro.q[m].data()));
    EXPECT_LT(best, 1e-9);
  }
  // A UR5 has no spherical wrist.
  EXPECT_NE(SphericalWristArm::why_not(UrArm(UrArm::ur5()).chain()).find("axis 6 misses"), std::string::npos);
  EXPECT_THROW(SphericalWristArm(UrArm(UrArm::ur5()).chain()), std::invalid_argument);
}

TEST(IkSphericalWrist, VerdictsUnreachableSingularAndBadPoses) {
  const OpwArm kr6;
  const SphericalWristArm arm(kr6.chain());
  double T[16] = {1, 0, 0, 5.0, 0, 1, 0, 0, 0, 0, 1, 0.3, 0, 0, 0, 1};
  SwResult r;
  arm.ik(T, r);
  EXPECT_EQ(r.reach, Reach::unreachable);
  EXPECT_EQ(r.reason, ReachReason::sw_position_unreachable);
  const double q[6] = {0.3, -0.5, 0.8, 1.1, 0.0, 0.4};  // q5 = 0: axes 4 and 6 in line
  arm.fk(q, T);
  arm.ik(T, r);
  EXPECT_EQ(r.reach, Reach::singular);
  EXPECT_EQ(r.reason, ReachReason::wrist_axes_coincide);
  double Ti[16];
  for (int k = 0; k < r.count; ++k) {
    arm.fk(r.q[k].data(), Ti);
    EXPECT_LT(pose_gap(T, Ti, arm.size()), 1e-10);
  }
  double scaled[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0.5, 0, 0, 0, 1};
  EXPECT_THROW(arm.ik(scaled, r), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
