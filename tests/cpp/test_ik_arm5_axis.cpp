// The 5-DOF arm: targets on and near the base axis l_y (theta_1 free or
// ill-conditioned), wrist on the axis with a tilted tool.
// Truths: forward kinematics of every IK answer (joint vectors whose FK puts the
// wrist on l_y must be among the branches) and an independent scan over theta_1.
#include "test_ik_arm5_support.hpp"

namespace {

using namespace cgakin;

// theta_1 free (p_t on l_y, request symmetric about l_y): verdict singular_base_axis /
// theta1_free, every branch of the representative theta_1 = 0, each verified by FK, and
// the family claim checked by rotating theta_1 by random angles.
void expect_family_member(const Arm5& arm, const std::array<double, 5>& q, const double pt[3], const double* lt, double lt_sign,
                          bool vertical_normal, std::mt19937& rng) {
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  for (int rep = 0; rep < 4; ++rep) {
    std::array<double, 5> qr = q;
    if (rep) qr[0] += ang(rng);
    double T[16];
    arm.fk(qr.data(), T);
    for (int r = 0; r < 3; ++r) {
      ASSERT_NEAR(T[4 * r + 3], pt[r], 1e-9);
      if (lt) ASSERT_NEAR(T[4 * r + 2], lt_sign * lt[r], 1e-9);
    }
    if (vertical_normal) ASSERT_LT(std::hypot(T[0], T[8]), 1e-9);  // gripper normal (x column) along l_y
  }
}

TEST(IkArm5, BaseAxisFamilyReturnsOneRepresentative) {
  const Arm5 arm;
  std::mt19937 rng(7);
  const double up[3] = {0, 1, 0}, down[3] = {0, -1, 0};
  int n_plane = 0, n_dir = 0;
  for (double y : {0.25, 0.3, 0.35, 0.4, 0.45}) {
    const double pt[3] = {0, y, 0};
    Arm5Result r;
    for (const double* n : {up, down}) {  // position + horizontal gripper plane
      arm.ik_position_plane(v3(pt), v3(n), r);
      if (r.count == 0) continue;
      ++n_plane;
      EXPECT_EQ(r.reach, Reach::singular_base_axis);
      EXPECT_EQ(r.reason, ReachReason::theta1_free);
      EXPECT_LT(r.count, Arm5Result::max_solutions);
      EXPECT_NE(std::string(reach_reason_text(r.reason)).find("theta_1 = 0"), std::string::npos);
      std::set<unsigned> labels;
      for (int k = 0; k < r.count; ++k) {
        EXPECT_EQ(r.q[k][0], 0.0);
        labels.insert(r.branch[k]);
        expect_family_member(arm, r.q[k], pt, nullptr, 1, true, rng);
      }
      EXPECT_EQ(labels.size(), static_cast<size_t>(r.count));
      // completeness at theta_1 = 0: p2 = (+-d3, y, 0), each with both elbows and both wrist signs
      // (rotating the back branches of p2 = (d3, y, 0) covers p2 = (-d3, y, 0)); count the
      // existing ones independently from the triangle inequality in the xy-plane.
      int expect = 0;
      for (double s : {arm.d3(), -arm.d3()}) {
        const double D = std::hypot(s - arm.r0(), y - arm.h());
        if (D <= arm.d1() + arm.d2() && D >= std::abs(arm.d1() - arm.d2())) expect += 4;
      }
      EXPECT_EQ(r.count, expect) << "y = " << y;
    }
    for (const double* lt : {up, down}) {  // tool direction along l_y
      arm.ik_direction(v3(pt), v3(lt), r, true);
      if (r.count == 0) continue;
      ++n_dir;
      EXPECT_EQ(r.reach, Reach::singular_base_axis);
      EXPECT_EQ(r.reason, ReachReason::theta1_free);
      for (int k = 0; k < r.count; ++k) {
        EXPECT_EQ(r.q[k][0], 0.0);
        expect_family_member(arm, r.q[k], pt, lt, (r.branch[k] & arm5_branch::wrist_far) ? -1.0 : 1.0, false, rng);
      }
      double T[16] = {0, 0, lt[0], pt[0], 1, 0, lt[1], pt[1], 0, 1, lt[2], pt[2], 0, 0, 0, 1};
      Arm5Result rp, rn;
      arm.ik_pose(T, rp, false);
      arm.ik_direction(v3(pt), v3(lt), rn, false);
      EXPECT_EQ(rp.reach, rn.reach);
      EXPECT_EQ(rp.count, rn.count);
      if (rn.count) EXPECT_EQ(rp.reach, Reach::singular_base_axis);
      for (int k = 0; k < rp.count; ++k) expect_family_member(arm, rp.q[k], pt, lt, 1.0, false, rng);
    }
    arm.ik_position(v3(pt), r);
    if (r.count) {
      EXPECT_EQ(r.reach, Reach::singular_base_axis);
      EXPECT_EQ(r.reason, ReachReason::theta1_free);
      for (int k = 0; k < r.count; ++k) expect_family_member(arm, r.q[k], pt, nullptr, 1, false, rng);
    }
  }
  EXPECT_GE(n_plane, 5);
  EXPECT_GE(n_dir, 5);
  // inside the documented band (1e-9 relative) the target is snapped onto l_y
  const double tiny[3] = {1e-12, 0.4, -1e-12}, tilt[3] = {1e-12, 1, 0};
  EXPECT_TRUE(arm.theta1_free(v3(tiny), v3(tilt)));
  Arm5Result r;
  arm.ik_position_plane(v3(tiny), v3(tilt), r);
  EXPECT_EQ(r.reason, ReachReason::theta1_free);
}

TEST(IkArm5, NearBaseAxisTargetsKeepTheirFullAnswer) {
  const Arm5 arm;
  const double up[3] = {0, 1, 0};
  for (double y : {0.3, 0.4}) {
    for (double d : {1e-6, 1e-5, 1e-4, 1e-3}) {
      const double pt[3] = {0.6 * d, y, 0.8 * d};
      EXPECT_FALSE(arm.theta1_free(v3(pt), v3(up)));
      Arm5Result r;
      ReachReason why;
      const Reach want = arm.reachability(v3(pt), &why);
      arm.ik_position_plane(v3(pt), v3(up), r);
      EXPECT_EQ(r.reach, want) << d;
      EXPECT_GT(r.count, 0);
      EXPECT_LT(r.count, Arm5Result::max_solutions);  // not a truncated sample
      for (int k = 0; k < r.count; ++k) expect_reaches(arm, r.q[k], pt, nullptr, 1, up, 1e-9);
      Arm5Result on_axis;
      const double pa[3] = {0, y, 0};
      arm.ik_direction(v3(pa), v3(up), on_axis, true);
      arm.ik_direction(v3(pt), v3(up), r, true);
      EXPECT_EQ(r.reach, want);
      // off the axis front and back are distinct orbits again: twice the representative's branches
      EXPECT_EQ(r.count, 2 * on_axis.count) << d;
      for (int k = 0; k < r.count; ++k) expect_reaches(arm, r.q[k], pt, up, (r.branch[k] & arm5_branch::wrist_far) ? -1.0 : 1.0, nullptr, 1e-9);
    }
    // a genuine near-axis pose from FK: its own joint vector must be among the answers
    const double pt0[3] = {0, y, 0};
    Arm5Result r0;
    arm.ik_position_plane(v3(pt0), v3(up), r0);
    ASSERT_GT(r0.count, 0);
    for (double eps : {3e-6, 3e-5, 3e-4, 3e-3}) {
      std::array<double, 5> q = r0.q[0];
      q[0] = 0.7;
      q[1] += eps;
      double T[16];
      arm.fk(q.data(), T);
      const double pt[3] = {T[3], T[7], T[11]}, n[3] = {T[0], T[4], T[8]};
      Arm5Result r;
      arm.ik_position_plane(v3(pt), v3(n), r);
      EXPECT_NE(r.reach, Reach::singular_base_axis);
      EXPECT_LT(r.count, Arm5Result::max_solutions);
      double best = 1e9;
      for (int k = 0; k < r.count; ++k) {
        double dmax = 0;
        for (int c = 0; c < 5; ++c) dmax = std::max(dmax, std::abs(std::remainder(r.q[k][c] - q[c], 2 * kPi)));
        best = std::min(best, dmax);
        expect_reaches(arm, r.q[k], pt, nullptr, 1, n, 1e-9);
      }
      EXPECT_LT(best, 1e-6) << "y = " << y << " eps = " << eps;
    }
  }
}

// Targets 1e-12 .. 1e-3 m off l_y built by FK from known joint vectors: every branch of the
// on-axis family (n = e2) at theta_1 = 0.7 / -2.1, moved off the axis by q2 += e, q3 -= e
// (normal stays vertical), by q2 += e alone (normal tilted by e) or with q5 += 1e-6 as well.
// The truth is matched to 1e-5 rad, not 1e-6: theta_1 is ill-conditioned there (the FK target's
// rounding, ~1e-17 m, against the offset, times 1 / sin(theta_5) for a tool folded onto the
// forearm; measured up to 6e-6 rad for theta_5 ~ pi - 4e-4), while every branch reaches the
// rounded target itself to <= 3e-13.
TEST(IkArm5, NearAxisPlaneSweepFindsTheTruth) {
  const Arm5 arm;
  const double up[3] = {0, 1, 0};
  int fails = 0, cases = 0;
  for (double y : {0.25, 0.3, 0.35, 0.4}) {
    const double pa[3] = {0, y, 0};
    Arm5Result fam;
    arm.ik_position_plane(v3(pa), v3(up), fam);
    ASSERT_GT(fam.count, 0) << y;
    for (int b = 0; b < fam.count; ++b)
      for (double q1 : {0.7, -2.1})
        for (int mode = 0; mode < 3; ++mode)
          for (int ex = -12; ex <= -3; ++ex) {
            const double off = std::pow(10.0, ex), e = off / arm.d1();
            std::array<double, 5> q = fam.q[b];
            q[0] = q1;
            q[1] += e;
            if (mode != 1) q[2] -= e;
            if (mode == 2) q[4] += 1e-6;
            double T[16];
            arm.fk(q.data(), T);
            const double pt[3] = {T[3], T[7], T[11]}, n[3] = {T[0], T[4], T[8]};
            Arm5Result r;
            arm.ik_position_plane(v3(pt), v3(n), r);
            ++cases;
            double best = 1e9, worst = 0.0;
            for (int k = 0; k < r.count; ++k) {
              double dmax = 0, F[16];
              // theta_1-free band (|p_t| off l_y <= base_axis_tol L): the representative theta_1 = 0
              for (int c = r.reach == Reach::singular_base_axis ? 1 : 0; c < 5; ++c)
                dmax = std::max(dmax, std::abs(std::remainder(r.q[k][c] - q[c], 2 * kPi)));
              best = std::min(best, dmax);
              arm.fk(r.q[k].data(), F);
              for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(F[4 * c + 3] - pt[c]));
              const double cx[3] = {F[4] * n[2] - F[8] * n[1], F[8] * n[0] - F[0] * n[2], F[0] * n[1] - F[4] * n[0]};
              worst = std::max(worst, std::sqrt(cx[0] * cx[0] + cx[1] * cx[1] + cx[2] * cx[2]));
            }
            const bool ok = r.reach != Reach::unreachable && r.count < Arm5Result::max_solutions && best < 1e-5 && worst <= 1e-9;
            if (!ok) {
              ++fails;
              if (fails < 20)
                std::printf("near-axis sweep FAIL y=%g branch=%d q1=%g mode=%d off=%g: reach=%d count=%d best=%g worst=%g\n", y, b,
                            q1, mode, off, static_cast<int>(r.reach), r.count, best, worst);
            }
          }
  }
  std::printf("near-axis sweep: %d of %d cases failed\n", fails, cases);
  EXPECT_EQ(fails, 0);
}

// p_t on l_y with a vertical tool: p2 lies on l_y and theta_1 must put the gripper-plane
// normal (x column) into pi_1.
TEST(IkArm5, PoseOnAxisVerticalToolFollowsTheXColumn) {
  const Arm5 arm;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  for (double y : {0.3, 0.45}) {
    for (int i = 0; i < 50; ++i) {
      const double a = i == 0 ? -kPi / 2 : ang(rng);  // i = 0: x = e3
      const double x[3] = {std::cos(a), 0.0, -std::sin(a)};
      for (double zs : {1.0, -1.0}) {
        // columns x, y = z cross x, z
        const double z[3] = {0.0, zs, 0.0};
        const double yv[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
        const double T[16] = {x[0], yv[0], z[0], 0.0, x[1], yv[1], z[1], y, x[2], yv[2], z[2], 0.0, 0, 0, 0, 1};
        Arm5Result r;
        arm.ik_pose(T, r, true);
        if (zs < 0 && r.count == 0) continue;  // tool pointing down may be out of reach
        ASSERT_GT(r.count, 0) << y << " " << a << " " << zs;
        EXPECT_NE(r.reach, Reach::unreachable);
        int exact = 0;  // the gripper plane is unsigned: x = +-n; some branch has the very pose
        for (int k = 0; k < r.count; ++k) {
          double F[16], dpose = 0.0;
          arm.fk(r.q[k].data(), F);
          for (int c : {3, 7, 11, 2, 6, 10}) EXPECT_NEAR(F[c], T[c], 1e-9) << y << " " << a << " " << c;
          EXPECT_NEAR(std::abs(F[0] * x[0] + F[4] * x[1] + F[8] * x[2]), 1.0, 1e-12);
          for (int c = 0; c < 12; ++c) dpose = std::max(dpose, std::abs(F[c] - T[c]));
          exact += dpose <= 1e-9;
        }
        EXPECT_GT(exact, 0) << y << " " << a << " " << zs;
      }
    }
  }
}

// p2 on l_y with a TILTED tool and a gripper plane: theta_1 is not fixed by p2 (81); it must
// put the wrist axis into the gripper plane.  Poses by FK of joint vectors whose wrist point
// lies on l_y (the truth must be among the branches), and constructed poses (p2 on l_y, random
// tilted z, random x perpendicular to z) checked against an independent scan over theta_1.
struct WristOnAxisCase {
  const Arm5 arm;
  std::mt19937 rng{11};
  std::uniform_real_distribution<double> ang{-kPi, kPi}, uni{0.0, 1.0};
  const double r0 = arm.r0(), h = arm.h(), d1 = arm.d1(), d2 = arm.d2(), d3 = arm.d3();
  // meridian elbow points for p2 = (0, y2): circles |x - (r0, h)| = d1, |x - (0, y2)| = d2
  int elbows(double y2, double P[2][2]) const {
    const double ds = -r0, dy = y2 - h, D = std::hypot(ds, dy);
    const double a = 0.5 * (d1 * d1 - d2 * d2 + D * D) / D, hsq = d1 * d1 - a * a;
    if (hsq < 0.0) return 0;
    const double hh = std::sqrt(hsq), ex = ds / D, ey = dy / D;
    for (int sd = 0; sd < 2; ++sd) {
      const double sg = sd ? -1.0 : 1.0;
      P[sd][0] = r0 + a * ex - sg * hh * ey;
      P[sd][1] = h + a * ey + sg * hh * ex;
    }
    return 2;
  }
  int check_branches(const double T[16], const Arm5Result& r, const char* what) const {
    int exact = 0;
    for (int k = 0; k < r.count; ++k) {
      double F[16], dpose = 0.0;
      arm.fk(r.q[k].data(), F);
      for (int c : {3, 7, 11, 2, 6, 10}) EXPECT_NEAR(F[c], T[c], 1e-9) << what << " " << c;
      EXPECT_NEAR(std::abs(F[0] * T[0] + F[4] * T[4] + F[8] * T[8]), 1.0, 1e-9) << what;
      for (int c = 0; c < 12; ++c) dpose = std::max(dpose, std::abs(F[c] - T[c]));
      exact += dpose <= 1e-9;
    }
    return exact;
  }
  void fk_poses(int& fk_cases);
  void constructed(int fk_cases);
};

// FK poses of joint vectors whose wrist point lies on l_y: the truth must be among the branches.
void WristOnAxisCase::fk_poses(int& fk_cases) {
  fk_cases = 0;
  for (int i = 0; i < 400; ++i) {
    const double y2 = h + (d1 + d2) * (2.0 * uni(rng) - 1.0);
    double P[2][2];
    if (!elbows(y2, P)) continue;
    const int sd = i & 1;
    std::array<double, 5> q;
    q[0] = ang(rng);
    q[1] = std::atan2(P[sd][0] - r0, P[sd][1] - h);
    q[2] = numeric::wrap_angle(std::atan2(-P[sd][0], y2 - P[sd][1]) - q[1]);
    q[3] = ang(rng);
    q[4] = (0.2 + 2.0 * uni(rng)) * (uni(rng) < 0.5 ? -1.0 : 1.0);  // tool off the forearm
    double p0[3], p1[3], p2[3], pt[3], T[16];
    joint_points_of(arm, q.data(), p0, p1, p2, pt);
    ASSERT_LT(std::hypot(p2[0], p2[2]), 1e-14) << i;
    arm.fk(q.data(), T);
    if (std::hypot(T[2], T[10]) < 1e-3) continue;  // this test: tilted tools
    ++fk_cases;
    Arm5Result r;
    arm.ik_pose(T, r, true);
    ASSERT_GT(r.count, 0) << "FK pose " << i << " reason " << static_cast<int>(r.reason);
    EXPECT_NE(r.reach, Reach::unreachable);
    EXPECT_GT(check_branches(T, r, "fk"), 0) << i;
    bool found = false;
    for (int k = 0; k < r.count && !found; ++k) found = same_angles(r.q[k], q, 1e-6);
    EXPECT_TRUE(found) << "FK truth missing, pose " << i;
  }
  EXPECT_GT(fk_cases, 300);
}

// Constructed targets; truth: sign changes / zeros of l_2(theta_1) . (z x x) on a grid.
void WristOnAxisCase::constructed(int fk_cases) {
  int reached = 0, refused = 0;
  for (int i = 0; i < 300; ++i) {
    const double y2 = h + (d1 + d2) * (2.0 * uni(rng) - 1.0);
    double P[2][2];
    if (!elbows(y2, P)) continue;
    const double tilt = 0.05 + (kPi - 0.1) * uni(rng), az = ang(rng), ra = ang(rng);
    const V3 z{std::sin(tilt) * std::cos(az), std::cos(tilt), std::sin(tilt) * std::sin(az)};
    V3 e = std::abs(z[1]) < 0.9 ? V3{0, 1, 0} : V3{1, 0, 0};
    V3 a = cross(z, e);
    const double na = std::sqrt(dot(a, a));
    for (double& v : a) v /= na;
    const V3 b = cross(z, a);
    const V3 x = add(V3{a[0] * std::cos(ra), a[1] * std::cos(ra), a[2] * std::cos(ra)}, b, std::sin(ra));
    const V3 yv = cross(z, x);
    const V3 pt = add(V3{0, y2, 0}, z, d3);
    const double T[16] = {x[0], yv[0], z[0], pt[0], x[1], yv[1], z[1], pt[1], x[2], yv[2], z[2], pt[2], 0, 0, 0, 1};
    bool truth = false;
    for (int sd = 0; sd < 2 && !truth; ++sd) {
      const double fs = -P[sd][0], fy = y2 - P[sd][1];
      constexpr int N = 20000;
      double gprev = 0.0;
      for (int j = 0; j <= N && !truth; ++j) {
        const double th = 2.0 * kPi * j / N;
        const V3 f{fs * std::cos(th), fy, -fs * std::sin(th)};
        const double g = dot(f, yv);
        truth = g == 0.0 || (j > 0 && (g < 0.0) != (gprev < 0.0));
        gprev = g;
      }
    }
    Arm5Result r;
    arm.ik_pose(T, r, true);
    if (truth) {
      ++reached;
      ASSERT_GT(r.count, 0) << "constructed " << i << " reason " << static_cast<int>(r.reason);
      EXPECT_NE(r.reach, Reach::unreachable);
      EXPECT_GT(check_branches(T, r, "constructed"), 0) << i;
    } else if (r.count == 0) {
      ++refused;
      EXPECT_EQ(r.reach, Reach::unreachable);
      EXPECT_EQ(r.reason, ReachReason::orientation_not_reachable) << i;
    } else {
      check_branches(T, r, "constructed (grid missed a tangency)");
    }
  }
  EXPECT_GT(reached, 50);
  std::printf("wrist on axis, tilted tool: %d FK poses, %d constructed reached, %d refused (orientation)\n", fk_cases, reached,
              refused);
}

TEST(IkArm5, PoseWristOnAxisTiltedToolSolvesTheta1FromThePlane) {
  WristOnAxisCase C;  // one random stream: the FK poses first, then the constructed targets
  int fk_cases = 0;
  C.fk_poses(fk_cases);
  if (HasFatalFailure()) return;
  C.constructed(fk_cases);
}

TEST(IkArm5, PoseWristJustOffAxisTiltedToolFindsTheFkTruth) {
  // The band just off l_y: FK poses of the on-axis construction above (p2 on l_y, tilted
  // tool), then theta_2 perturbed by e / d1 so that p2 lies ~e off the axis.  There theta_1 =
  // atan2 of p2's tiny horizontal offset is badly conditioned in the normal path.  Required
  // for every offset: a verdict other than unreachable, a branch reproducing the whole pose
  // to 1e-9 (and every branch reaching position, tool axis and plane to 1e-9), and the original
  // joint vector among the branches.  The brief's tolerance was 1e-5 rad, allowing for theta_1
  // limited by rounding as in the atan2 path; the band path of ik_pose (near_axis_pose_rel)
  // takes theta_1 from the plane condition and polishes, measured worst 1.7e-10 rad, so the
  // tolerance here is 1e-8 rad.
  const Arm5 arm;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> ang(-kPi, kPi), uni(0.0, 1.0);
  const double r0 = arm.r0(), h = arm.h(), d1 = arm.d1(), d2 = arm.d2();
  const double offsets[] = {1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4};
  constexpr int n_off = sizeof(offsets) / sizeof(offsets[0]);
  int cases[n_off] = {}, verdict_ok[n_off] = {}, exact_ok[n_off] = {}, truth_ok[n_off] = {};
  double worst_truth[n_off] = {};
  for (int i = 0; i < 160; ++i) {
    const double y2 = h + (d1 + d2) * (2.0 * uni(rng) - 1.0);
    const double ds = -r0, dy = y2 - h, D = std::hypot(ds, dy);
    const double a = 0.5 * (d1 * d1 - d2 * d2 + D * D) / D, hsq = d1 * d1 - a * a;
    if (hsq < 0.0) continue;
    const double hh = std::sqrt(hsq), ex = ds / D, ey = dy / D, sg = (i & 1) ? -1.0 : 1.0;
    const double P[2] = {r0 + a * ex - sg * hh * ey, h + a * ey + sg * hh * ex};
    std::array<double, 5> q0;
    q0[0] = ang(rng);
    q0[1] = std::atan2(P[0] - r0, P[1] - h);
    q0[2] = numeric::wrap_angle(std::atan2(-P[0], y2 - P[1]) - q0[1]);
    q0[3] = ang(rng);
    q0[4] = (0.2 + 2.0 * uni(rng)) * (uni(rng) < 0.5 ? -1.0 : 1.0);
    const double sgn = uni(rng) < 0.5 ? -1.0 : 1.0;
    for (int io = 0; io < n_off; ++io) {
      auto q = q0;
      q[1] += sgn * offsets[io] / d1;
      double p0[3], p1[3], p2[3], pt[3], T[16];
      joint_points_of(arm, q.data(), p0, p1, p2, pt);
      arm.fk(q.data(), T);
      if (std::hypot(T[2], T[10]) < 1e-3) continue;  // tilted tools only
      ++cases[io];
      Arm5Result r;
      arm.ik_pose(T, r, true);
      verdict_ok[io] += r.reach != Reach::unreachable && r.count > 0;
      bool exact = false;
      for (int k = 0; k < r.count; ++k) {
        double F[16], dpose = 0.0;
        arm.fk(r.q[k].data(), F);
        for (int c = 0; c < 12; ++c) dpose = std::max(dpose, std::abs(F[c] - T[c]));
        exact = exact || dpose <= 1e-9;
        // every branch: position, tool axis and gripper plane (x = +-x_T) to 1e-9
        for (int c : {3, 7, 11, 2, 6, 10}) EXPECT_NEAR(F[c], T[c], 1e-9) << i << " offset " << offsets[io];
        EXPECT_NEAR(std::abs(F[0] * T[0] + F[4] * T[4] + F[8] * T[8]), 1.0, 1e-9) << i << " offset " << offsets[io];
      }
      exact_ok[io] += exact;
      double best = INFINITY;
      for (int k = 0; k < r.count; ++k) {
        double d = 0.0;
        for (int j = 0; j < 5; ++j) d = std::max(d, std::abs(numeric::wrap_angle(r.q[k][j] - q[j])));
        best = std::min(best, d);
      }
      truth_ok[io] += best <= 1e-8;
      worst_truth[io] = std::max(worst_truth[io], best);
      EXPECT_NE(r.reach, Reach::unreachable) << "pose " << i << " offset " << offsets[io];
      EXPECT_TRUE(exact) << "pose " << i << " offset " << offsets[io];
      EXPECT_LE(best, 1e-8) << "pose " << i << " offset " << offsets[io];
    }
  }
  std::printf("wrist just off axis (offset: cases, verdict ok, exact branch, truth found, worst truth error)\n");
  for (int io = 0; io < n_off; ++io) {
    std::printf("  %7.0e: %4d %4d %4d %4d  %.1e\n", offsets[io], cases[io], verdict_ok[io], exact_ok[io], truth_ok[io],
                worst_truth[io]);
    EXPECT_GT(cases[io], 140);
  }
}

}  // namespace
