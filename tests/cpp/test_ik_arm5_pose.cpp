// The 5-DOF arm: FK conventions, IK round trip, branches, the position + gripper
// plane case, entities, bad input.
// Truths: an independent Rodrigues implementation of the documented joint
// conventions; forward kinematics of every IK answer.
#include "test_ik_arm5_support.hpp"

namespace {

using namespace cgakin;

TEST(IkArm5, HomePoseIsTheDocumentedOne) {
  const Arm5 arm;
  EXPECT_NEAR(arm.r0(), std::sqrt(0.125 * 0.125 - 0.1 * 0.1), 1e-15);
  const double q[5] = {0, 0, 0, 0, 0};
  double T[16];
  arm.fk(q, T);
  const double H = arm.h() + arm.d1() + arm.d2() + arm.d3();
  const double expect[16] = {1, 0, 0, arm.r0(), 0, 0, 1, H, 0, -1, 0, 0, 0, 0, 0, 1};
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(T[i], expect[i], 1e-15) << i;
  // base +90 deg about +y takes +x to -z (right-hand rule)
  const double q1[5] = {kPi / 2, 0, 0, 0, 0};
  arm.fk(q1, T);
  EXPECT_NEAR(T[3], 0, 1e-15);
  EXPECT_NEAR(T[11], -arm.r0(), 1e-15);
  // shoulder +90 deg lays the straight arm horizontal, away from the base axis
  const double q2[5] = {0, kPi / 2, 0, 0, 0};
  arm.fk(q2, T);
  EXPECT_NEAR(T[3], arm.r0() + arm.d1() + arm.d2() + arm.d3(), 1e-15);
  EXPECT_NEAR(T[7], arm.h(), 1e-15);
}

TEST(IkArm5, MotorFkMatchesReferenceRotations) {
  const Arm5 arm(0.3, 0.2, 0.5, 0.4, 0.15);
  for (int i = 0; i < 2000; ++i) {
    std::array<double, 5> q;
    for (double& v : q) v = test::uniform(-kPi, kPi);
    double A[16], B[16];
    arm.fk(q.data(), A);
    reference_fk(arm, q.data(), B);
    for (int k = 0; k < 16; ++k) ASSERT_NEAR(A[k], B[k], 1e-13) << k;
  }
}

TEST(IkArm5, RoundTrip100kPoses) {
  const Arm5 arm;
  Arm5Result all, matched;
  int found = 0, n_all = 0;
  for (int i = 0; i < 100000; ++i) {
    const auto q = random_q(arm);
    double T[16];
    arm.fk(q.data(), T);
    const double pt[3] = {T[3], T[7], T[11]}, z[3] = {T[2], T[6], T[10]}, x[3] = {T[0], T[4], T[8]};
    arm.ik_pose(T, all, /*match_plane=*/false);
    arm.ik_pose(T, matched, /*match_plane=*/true);
    ASSERT_GE(matched.count, 1) << i;
    ASSERT_NE(matched.reach, Reach::unreachable);
    n_all += all.count;
    bool contains = false;
    for (int k = 0; k < all.count; ++k) {
      expect_reaches(arm, all.q[k], pt, z, 1.0, nullptr, 1e-9);
      EXPECT_FALSE(all.branch[k] & arm5_branch::wrist_far);
    }
    for (int k = 0; k < matched.count; ++k) {
      expect_reaches(arm, matched.q[k], pt, z, 1.0, x, 1e-9);
      contains = contains || same_angles(matched.q[k], q, 1e-6);
      ASSERT_TRUE(matched.within_limits[k] || !same_angles(matched.q[k], q, 1e-6));
    }
    if (contains) ++found;
    else ADD_FAILURE() << "original q not among the branches, sample " << i;
    if (HasFailure()) break;
  }
  EXPECT_EQ(found, 100000);
  EXPECT_GT(n_all, 4 * 100000);  // most poses have several direction branches
}

TEST(IkArm5, PositionAndGripperPlaneThe5DofCase) {
  // (96)-(101): p_t and pi_t only; the tool direction in pi_t is free.  100 000 random
  // joint vectors (fixed seed): every answer reaches p_t with the gripper plane pi_t,
  // and the original joint vector is among the answers.
  const Arm5 arm;
  Arm5Result r;
  std::mt19937_64 g(20070101);
  int found = 0, total = 0;
  const int N = 100000;
  for (int i = 0; i < N; ++i) {
    std::array<double, 5> q;
    for (int j = 0; j < 5; ++j) q[j] = std::uniform_real_distribution<double>(arm.lower()[j], arm.upper()[j])(g);
    double T[16];
    arm.fk(q.data(), T);
    const double pt[3] = {T[3], T[7], T[11]}, n[3] = {T[0], T[4], T[8]};
    arm.ik_position_plane(v3(pt), v3(n), r);
    total += r.count;
    bool contains = false;
    for (int k = 0; k < r.count; ++k) {
      expect_reaches(arm, r.q[k], pt, nullptr, 1.0, n, 1e-9);  // position and gripper plane
      contains = contains || same_angles(r.q[k], q, 1e-6);
    }
    if (!contains) std::printf("[ plane case miss: q = %.17g %.17g %.17g %.17g %.17g ]\n", q[0], q[1], q[2], q[3], q[4]);
    found += contains;
    if (HasFailure()) break;
  }
  // Measured: 0 misses here and for three other seeds of 100 000 each.
  EXPECT_EQ(found, N) << "original q recovered in " << found << " of " << N;
  std::printf("[ 5-DOF plane case: original q recovered in %d of %d poses ]\n", found, N);
  EXPECT_GT(total, 2 * N);
}

TEST(IkArm5, PositionAndGripperPlaneNearStraightElbowAndBaseAxis) {
  // Poses that earlier versions missed: near-straight elbows at the edge of reach, p2
  // within millimetres (down to 35 um) of l_y, and theta_4 ~ 0 / pi (clusters of up
  // to four roots within 3e-4 rad, below the rounding floor of the product F).
  const Arm5 arm;
  const std::array<double, 5> Q[] = {
      {0.29065047440105696, 0.94061982387329657, -0.0034614242478427926, 2.9364209042327385, -0.05989140511891744},
      {-3.0587048481909114, 0.17659883825079548, -0.0035444092836489638, -0.068902214563157926, 0.21206844136453507},
      {1.6587278148318783, -0.55889315537630613, 0.7824965951534617, -0.11391710155273715, 0.11707471435509254},
      {-0.96279309497939725, -0.22006115182994712, 0.00063766704337853142, 2.481215141080523, 0.70491423159461597},
      {0.52527140582472676, -1.4462248022163802, 0.32646258810020568, -3.1414748230278251, -0.3679618916070555},
      {-0.99681642456677899, 0.3800456314381051, -1.8832039265534934, 0.0093937964260031315, -2.2568532805927086},
      {1.6242293600069306, -0.3081943914027383, 0.22341972586991865, 0.91475772696087798, -0.11978325687617941},
      {-2.841626451335014, -0.77895599553994177, 1.2103942215188024, 3.1381670801466273, -2.335075433650518},
      {-0.7874882710152703, 0.19444368078125426, -2.1121748725546077, 0.00059857459988878106, -0.37681508071356412},
      {1.8306792014029236, 0.29982667465004753, -2.3351303002327954, -0.34749112964320306, 2.1206704255349984},
      {-2.1092207830321574, -1.3698807240249102, 2.312118845910887, -0.04574426020987106, -0.69524162916359422},
      {-0.49782183937919144, 0.19043693509981488, -1.887114846082115, 3.1413399525197239, 1.2452636826390415},
      {-1.2282303323119166, -0.70678125099423872, 1.3404818960625047, 0.00040169665984940482, 1.0198605072550941}};
  Arm5Result r;
  for (const auto& q : Q) {
    double T[16];
    arm.fk(q.data(), T);
    const double pt[3] = {T[3], T[7], T[11]}, n[3] = {T[0], T[4], T[8]};
    arm.ik_position_plane(v3(pt), v3(n), r);
    bool contains = false;
    for (int k = 0; k < r.count; ++k) {
      expect_reaches(arm, r.q[k], pt, nullptr, 1.0, n, 1e-9);
      contains = contains || same_angles(r.q[k], q, 1e-6);
    }
    EXPECT_TRUE(contains) << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << " " << q[4];
  }
}

TEST(IkArm5, AllSixteenBranchesOfALineAreDistinctAndValid) {
  const Arm5 arm;
  const double pt[3] = {0.02, 0.35, 0.01}, lt[3] = {0.3, -1.0, 0.2};
  const double n = std::sqrt(0.09 + 1 + 0.04), t[3] = {lt[0] / n, lt[1] / n, lt[2] / n};
  Arm5Result r;
  arm.ik_direction(v3(pt), v3(lt), r, true);
  ASSERT_EQ(r.count, 16);
  std::set<unsigned> labels;
  for (int k = 0; k < r.count; ++k) {
    labels.insert(r.branch[k]);
    const double sign = (r.branch[k] & arm5_branch::wrist_far) ? -1.0 : 1.0;
    expect_reaches(arm, r.q[k], pt, t, sign, nullptr, 1e-9);
    for (int j = 0; j < k; ++j) EXPECT_FALSE(same_angles(r.q[k], r.q[j], 1e-6)) << k << " " << j;
  }
  EXPECT_EQ(labels.size(), 16u);
  EXPECT_EQ(arm5_label(r.branch[0]), "front/up/near/+");
}

TEST(IkArm5, EntitiesAgreeWithTheClosedForm) {
  const Arm5 arm;
  for (int i = 0; i < 200; ++i) {
    const auto q = random_q(arm);
    double p0[3], p1[3], p2[3], pt[3], T[16];
    joint_points_of(arm, q.data(), p0, p1, p2, pt);
    arm.fk(q.data(), T);
    const double lt[3] = {T[2], T[6], T[10]};
    Arm5Result r;
    arm.ik_direction(v3(pt), v3(lt), r, false);
    for (int k = 0; k < r.count; ++k) {
      if (r.branch[k] & arm5_branch::wrist_neg) continue;
      double a0[3], a1[3], a2[3], at[3];
      joint_points_of(arm, r.q[k].data(), a0, a1, a2, at);
      const Arm5Entities E = arm.entities(v3(pt), v3(lt), r.branch[k]);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(E.p0[c], a0[c], 1e-9);
        EXPECT_NEAR(E.p1[c], a1[c], 1e-7);  // P_n1 splits a nearly tangent pair for a near-straight elbow
        EXPECT_NEAR(E.p2[c], a2[c], 1e-12);
      }
      // the meets contain what they should: p2 on S_t and on l_t; p0 on z_0 and pi_1
      const Multivector P2 = up(E.p2[0], E.p2[1], E.p2[2]), P0 = up(E.p0[0], E.p0[1], E.p0[2]);
      EXPECT_NEAR(scalar_product(P2, E.S_t), 0, 1e-12);
      EXPECT_LT((P2 | E.l_t).max_abs(), 1e-12);
      EXPECT_LT((P0 | E.z_0).max_abs(), 1e-12);
      EXPECT_NEAR(scalar_product(P0, E.pi_1), 0, 1e-12);
      // (86): p_t lies on pi_3*, (88)-(90) lines through their points
      EXPECT_LT((up(pt[0], pt[1], pt[2]) ^ E.pi_3s).max_abs(), 1e-10);
      EXPECT_LT((P0 ^ E.l_1s).max_abs(), 1e-12);
    }
    if (HasFailure()) break;
  }
}

TEST(IkArm5, BadInputIsRejected) {
  EXPECT_THROW(Arm5(0.1, 0.05, -0.2, 0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(Arm5(0.1, 0.05, 0.2, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(Arm5(0.05, 0.1, 0.2, 0.1, 0.1), std::invalid_argument);  // d0 < h
  EXPECT_THROW(Arm5(NAN, 0.1, 0.2, 0.1, 0.1), std::invalid_argument);
  const Arm5 arm;
  Arm5Result r;
  const double nan_pt[3] = {NAN, 0, 0}, pt[3] = {0.2, 0.2, 0}, zero[3] = {0, 0, 0}, lt[3] = {0, 1, 0};
  EXPECT_THROW(arm.ik_direction(v3(nan_pt), v3(lt), r), std::invalid_argument);
  EXPECT_THROW(arm.ik_direction(v3(pt), v3(zero), r), std::invalid_argument);
  EXPECT_THROW(arm.ik_position(v3(nan_pt), r), std::invalid_argument);
  double T[16] = {0, 0, 1, 0.2, 0, 0, 0, 0.3, 0, 0, 0, 0, 0, 0, 0, 1};  // zero x column: no gripper plane
  EXPECT_THROW(arm.ik_pose(T, r, true), std::invalid_argument);
}

}  // namespace
