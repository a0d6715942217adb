// The ortho-parallel spherical-wrist 6R arm's closed-form IK: its forward
// kinematics against the kinematics layer's chain of joint motors (eq 58),
// ik(fk(q)) over 100 000 random joint vectors per arm (q among the answers, every
// answer reproducing the pose), the branch count against damped least squares
// from many random starts, and the singular and boundary poses.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "cgakin/geometry/versors.hpp"
#include "cgakin/ik/opw_arm.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/numerical_ik.hpp"
#include "test_ik_6r_support.hpp"

namespace cgakin {
namespace {

using test6r::check_answers;
using test6r::pose_gap;
using test6r::q_gap;

// KUKA KR 6 R700 sixx and ABB IRB 2400/10 (the opw_kinematics package's tables), a
// lateral offset b (Staubli-like), and the KUKA in millimetres.
std::vector<OpwParameters> arms() {
  return {OpwParameters{0.025, -0.035, 0.0, 0.400, 0.315, 0.365, 0.080},
          OpwParameters{0.100, -0.135, 0.0, 0.615, 0.705, 0.755, 0.085},
          OpwParameters{0.050, 0.020, 0.070, 0.450, 0.400, 0.420, 0.090},
          OpwParameters{25.0, -35.0, 0.0, 400.0, 315.0, 365.0, 80.0}};
}

TEST(IkOpw, ForwardKinematicsEqualsTheChainOfJointMotors) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const OpwParameters& p : arms()) {
    const OpwArm arm(p);
    const Chain chain = arm.chain();
    for (int n = 0; n < 200; ++n) {
      double q[6], A[16], B[16];
      for (double& x : q) x = u(gen);
      arm.fk(q, A);
      tip_pose(chain, q, 6, B);
      EXPECT_LT(pose_gap(A, B, arm.size()), 1e-13);
    }
  }
}

TEST(IkOpw, IkOfFkContainsQAndEveryBranchReproducesThePose) {
  std::mt19937_64 gen(7);
  for (const OpwParameters& p : arms()) {
    const test6r::RoundTrip t = test6r::round_trip<OpwArm, OpwResult>(OpwArm(p), 100000, gen);
    EXPECT_EQ(t.missing, 0) << "c1 " << p.c1;
    EXPECT_LT(t.worst, 1e-10) << "c1 " << p.c1;
    EXPECT_EQ(t.shared_slot, 0);
    EXPECT_GT(t.eight, 50000);
  }
}

TEST(IkOpw, BranchCountMatchesNewtonFromManyStarts) {
  for (const OpwParameters& p : {arms()[0], arms()[2]}) {
    const OpwArm arm(p);
    const Chain chain = arm.chain();
    std::mt19937_64 gen(11);
    std::uniform_real_distribution<double> u(-M_PI, M_PI);
    for (int n = 0; n < 8; ++n) {
      double q[6], T[16];
      for (double& x : q) x = u(gen);
      arm.fk(q, T);
      OpwResult r;
      arm.ik(T, r);
      int outside = 0;
      const int hits = test6r::newton_hits(chain, T, r, 300, gen, outside);
      EXPECT_EQ(outside, 0) << "Newton solutions outside the closed form's set, pose " << n;
      EXPECT_EQ(hits, r.count) << "pose " << n;
    }
  }
}

TEST(IkOpw, SingularAndBoundaryPosesHaveTheirVerdictAndExactAnswers) {
  for (const double s : {1.0, 1e3}) {
    OpwParameters p = arms()[0];
    p.a1 *= s, p.a2 *= s, p.c1 *= s, p.c2 *= s, p.c3 *= s, p.c4 *= s;
    const OpwArm arm(p);
    double worst = 0, T[16];
    bool found = false;
    OpwResult r;
    // Wrist singular: q5 = 0, axes 4 and 6 coincide (q4 free; the representative 0).
    const double qw[6] = {0.4, -0.6, 0.9, 0.7, 0.0, -0.3};
    arm.fk(qw, T);
    arm.ik(T, r);
    EXPECT_EQ(r.reach, Reach::singular);
    EXPECT_EQ(r.reason, ReachReason::wrist_axes_coincide);
    check_answers(arm, qw, r, worst, found);
    EXPECT_LT(worst, 1e-10);
    int free_branches = 0;  // the branches of that arm configuration: q5 = 0 or pi, the representative q4 = 0
    for (int k = 0; k < r.count; ++k)
      if (std::abs(std::sin(r.q[k][4])) < 1e-12) {
        EXPECT_EQ(r.q[k][3], 0.0);
        ++free_branches;
      }
    EXPECT_GE(free_branches, 1);
    // Shoulder singular: the wrist centre on axis 1 (b = 0): q1 free (the representative 0).
    // q3 puts the wrist centre over the base: a1 + c2 sin q2 + a2 cos q23 + c3 sin q23 = 0.
    const double q2 = -0.3;
    double lo = -3.0, hi = 0.0;  // bisect q3 for the horizontal offset x(q3) = 0
    auto xof = [&](double q3) {
      return p.a1 + p.c2 * std::sin(q2) + p.a2 * std::cos(q2 + q3) + p.c3 * std::sin(q2 + q3);
    };
    for (int i = 0; i < 200; ++i) ((xof(lo) < 0) == (xof(0.5 * (lo + hi)) < 0) ? lo : hi) = 0.5 * (lo + hi);
    const double qa[6] = {0.0, q2, 0.5 * (lo + hi), 0.3, 0.8, 0.2};
    arm.fk(qa, T);
    arm.ik(T, r);
    EXPECT_EQ(r.reach, Reach::singular);
    EXPECT_EQ(r.reason, ReachReason::wrist_centre_on_base_axis);
    check_answers(arm, qa, r, worst, found);
    EXPECT_TRUE(found);
    EXPECT_LT(worst, 1e-10);
    // Fully stretched: the elbow spheres touch.
    const double ka = std::atan2(p.a2, p.c3);  // q3 = -atan2(a2, c3): the forearm in line with the upper arm
    const double qs[6] = {0.2, 0.5, -ka, 0.3, 0.6, 0.1};
    arm.fk(qs, T);
    arm.ik(T, r);
    EXPECT_EQ(r.reach, Reach::tangent);
    EXPECT_EQ(r.reason, ReachReason::arm_stretched);
    check_answers(arm, qs, r, worst, found);
    EXPECT_TRUE(found);
    EXPECT_LT(worst, 1e-10);
    // Out of reach.
    double far[16] = {1, 0, 0, 3.0 * s, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    arm.ik(far, r);
    EXPECT_EQ(r.reach, Reach::unreachable);
    EXPECT_EQ(r.reason, ReachReason::elbow_beyond_reach);
    far[5] = -1.0;
    EXPECT_THROW(arm.ik(far, r), std::invalid_argument);
  }
  // The lateral offset: a wrist centre inside the cylinder |b| is unreachable.
  const OpwArm off(arms()[2]);
  const double inside[16] = {1, 0, 0, 0.01, 0, 1, 0, 0, 0, 0, 1, 0.9, 0, 0, 0, 1};
  OpwResult r;
  off.ik(inside, r);
  EXPECT_EQ(r.reach, Reach::unreachable);
  EXPECT_EQ(r.reason, ReachReason::wrist_inside_shoulder_cylinder);
  EXPECT_THROW(OpwArm(OpwParameters{0, 0, 0, 0.4, 0.0, 0.3, 0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
