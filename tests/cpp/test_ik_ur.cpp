// The UR-type 6R arm's closed-form IK: its forward kinematics against the
// kinematics layer's chain (joint motors, eq 58), ik(fk(q)) over 100 000 random
// joint vectors per arm (the generating q among the answers, every answer
// reproducing the pose), the branch count against damped least squares from
// many random starts, and the singular and boundary poses with their verdicts.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "cgakin/geometry/versors.hpp"
#include "cgakin/ik/ur_arm.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/numerical_ik.hpp"
#include "test_ik_6r_support.hpp"

namespace cgakin {
namespace {

UrParameters scaled(UrParameters p, double s) {
  p.d1 *= s, p.a2 *= s, p.a3 *= s, p.d4 *= s, p.d5 *= s, p.d6 *= s;
  return p;
}

using test6r::check_answers;
using test6r::pose_gap;
using test6r::q_gap;

TEST(IkUr, ForwardKinematicsEqualsTheChainOfJointMotors) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const UrParameters& p : {UrArm::ur3(), UrArm::ur5(), UrArm::ur10e(), scaled(UrArm::ur5(), 1e3)}) {
    const UrArm arm(p);
    const Chain chain = arm.chain();
    ASSERT_EQ(chain.dof(), 6u);
    for (int n = 0; n < 200; ++n) {
      double q[6], A[16], B[16];
      for (double& x : q) x = u(gen);
      arm.fk(q, A);
      tip_pose(chain, q, 6, B);
      EXPECT_LT(pose_gap(A, B, arm.size()), 1e-13);
    }
  }
}

// 100 000 random joint vectors per arm (UR3, UR5, UR10, UR5e, and the UR5 in mm):
// the generating q is among the answers, every answer reproduces the pose to 1e-10
// (translation relative to the arm's size), each branch in its own slot.  (Not every
// pose has eight: a (shoulder, wrist) pair whose elbow spheres do not meet has none;
// the count is checked against Newton below and against EAIK and ik-geo in Python.)
TEST(IkUr, IkOfFkContainsQAndEveryBranchReproducesThePose) {
  std::mt19937_64 gen(7);
  for (const UrParameters& p : {UrArm::ur3(), UrArm::ur5(), UrArm::ur10(), UrArm::ur5e(), scaled(UrArm::ur5(), 1e3)}) {
    const test6r::RoundTrip t = test6r::round_trip<UrArm, UrResult>(UrArm(p), 100000, gen);
    EXPECT_EQ(t.missing, 0) << "d1 " << p.d1;
    EXPECT_LT(t.worst, 1e-10) << "d1 " << p.d1;
    EXPECT_GT(t.generic, 99000);
    EXPECT_EQ(t.shared_slot, 0);
    EXPECT_GT(t.eight, 50000);
  }
}

// An independent count: damped least squares from 300 random starts on 12 poses
// (of 8, 6, 4 or 2 branches) finds no solution outside the closed form's set, and
// finds every one of its branches.
TEST(IkUr, BranchCountMatchesNewtonFromManyStarts) {
  const UrArm arm(UrArm::ur5());
  const Chain chain = arm.chain();
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::set<int> counts;
  for (int n = 0; n < 12; ++n) {
    double q[6], T[16];
    for (double& x : q) x = u(gen);
    arm.fk(q, T);
    UrResult r;
    arm.ik(T, r);
    counts.insert(r.count);
    int outside = 0;
    const int hits = test6r::newton_hits(chain, T, r, 300, gen, outside);
    EXPECT_EQ(outside, 0) << "Newton solutions outside the closed form's set, pose " << n;
    EXPECT_EQ(hits, r.count) << "pose " << n;
  }
  EXPECT_GE(counts.size(), 2u);  // the sample has poses of different counts
}

TEST(IkUr, SingularAndBoundaryPosesHaveTheirVerdictAndExactAnswers) {
  for (const double s : {1.0, 1e-3}) {
    const UrArm arm(scaled(UrArm::ur5(), s));
    const UrParameters& p = arm.parameters();
    double worst = 0;
    bool found = false;
    UrResult r;
    double T[16];
    // Wrist singular: q5 = 0, axis 6 parallel to axes 2-4: q6 free (the representative 0).
    const double qw[6] = {0.4, -1.1, 1.3, 0.2, 0.0, 0.9};
    arm.fk(qw, T);
    arm.ik(T, r);
    EXPECT_EQ(r.reach, Reach::singular);
    EXPECT_EQ(r.reason, ReachReason::wrist_free_theta6);
    EXPECT_GT(r.count, 0);
    check_answers(arm, qw, r, worst, found);
    EXPECT_LT(worst, 1e-10);
    int free_branches = 0;  // the branches of the singular shoulder: q5 = 0, the representative q6 = 0
    for (int k = 0; k < r.count; ++k)
      if (std::abs(std::sin(r.q[k][4])) < 1e-12) {
        EXPECT_EQ(r.q[k][5], 0.0);
        ++free_branches;
      }
    EXPECT_GE(free_branches, 1);
    // Fully stretched: q3 = 0 (the elbow spheres touch).
    const double qs[6] = {0.4, -1.1, 0.0, 0.2, 0.7, 0.9};
    arm.fk(qs, T);
    arm.ik(T, r);
    EXPECT_EQ(r.reach, Reach::tangent);
    EXPECT_EQ(r.reason, ReachReason::arm_stretched);
    check_answers(arm, qs, r, worst, found);
    EXPECT_TRUE(found);
    EXPECT_LT(worst, 1e-10);
    // The wrist point on the shoulder cylinder (r = d4): the two shoulders coincide.
    const double q2 = -1.2708, q3 = -0.5;
    const double x = p.a2 * std::cos(q2) + p.a3 * std::cos(q2 + q3);  // p5's radial offset is x + d5 sin(q234)
    const double q4 = std::asin(-x / p.d5) - q2 - q3;
    const double qt[6] = {0.3, q2, q3, q4, 0.7, 0.2};
    arm.fk(qt, T);
    arm.ik(T, r);
    EXPECT_EQ(r.reach, Reach::tangent);
    EXPECT_EQ(r.reason, ReachReason::touches_shoulder_cylinder);
    EXPECT_EQ(r.count, 4);
    check_answers(arm, qt, r, worst, found);
    EXPECT_TRUE(found);
    EXPECT_LT(worst, 1e-10);
    // Out of reach, and the wrist point inside the shoulder cylinder.
    double far[16] = {1, 0, 0, 2.0 * s, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    arm.ik(far, r);
    EXPECT_EQ(r.reach, Reach::unreachable);
    EXPECT_EQ(r.reason, ReachReason::elbow_beyond_reach);
    EXPECT_EQ(r.count, 0);
    double axis[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.5 * s, 0, 0, 0, 1};
    arm.ik(axis, r);
    EXPECT_EQ(r.reach, Reach::unreachable);
    EXPECT_EQ(r.reason, ReachReason::wrist_inside_shoulder_cylinder);
    // Not a pose.
    far[0] = 2.0;
    EXPECT_THROW(arm.ik(far, r), std::invalid_argument);
    far[0] = NAN;
    EXPECT_THROW(arm.ik(far, r), std::invalid_argument);
  }
  EXPECT_THROW(UrArm(UrParameters{0.1, 0.0, -0.4, 0.1, 0.1, 0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
