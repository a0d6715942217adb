// The 5-DOF arm: the section 8.1 reachability verdicts.
// Truths: dense FK sampling plus a local least-squares search for reachability;
// forward kinematics of every IK answer.
#include "test_ik_arm5_support.hpp"

namespace {

using namespace cgakin;

// ---------------------------------------------------------------- reachability
struct Sampler {
  const Arm5& arm;
  std::vector<std::array<double, 2>> meridian;  // (rho, y) of sampled tool points
  explicit Sampler(const Arm5& a, int n) : arm(a) {
    std::mt19937_64 g(7);
    std::uniform_real_distribution<double> U(-kPi, kPi);
    meridian.reserve(n);
    for (int i = 0; i < n; ++i) {
      const double q[5] = {0, U(g), U(g), U(g), U(g)};
      double p0[3], p1[3], p2[3], pt[3];
      joint_points_of(arm, q, p0, p1, p2, pt);
      meridian.push_back({std::hypot(pt[0], pt[2]), pt[1]});
    }
  }
  /// distance of x from the sampled workspace (base turning freely)
  double sampled_distance(const double x[3]) const {
    const double rho = std::hypot(x[0], x[2]);
    double best = 1e300;
    for (auto& m : meridian) best = std::min(best, std::hypot(m[0] - rho, m[1] - x[1]));
    return best;
  }
  /// refine: damped least squares on |fk(q) - x| from the best of many starts
  double refined_distance(const double x[3]) const {
    std::mt19937_64 g(11);
    std::uniform_real_distribution<double> U(-kPi, kPi);
    double best = 1e300;
    for (int s = 0; s < 40; ++s) {
      double q[5] = {U(g), U(g), U(g), U(g), U(g)};
      double lambda = 1e-2;
      auto err = [&](const double* qq, double e[3]) {
        double a[3], b[3], c[3], p[3];
        joint_points_of(arm, qq, a, b, c, p);
        for (int i = 0; i < 3; ++i) e[i] = p[i] - x[i];
        return std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      };
      double e[3];
      double cur = err(q, e);
      for (int it = 0; it < 300; ++it) {
        double J[3][5];
        for (int j = 0; j < 5; ++j) {
          double qp[5];
          std::copy(q, q + 5, qp);
          qp[j] += 1e-7;
          double ep[3];
          err(qp, ep);
          for (int i = 0; i < 3; ++i) J[i][j] = (ep[i] - e[i]) / 1e-7;
        }
        // dq = -J^T (J J^T + lambda I)^-1 e
        double A[3][3];
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) {
            A[i][k] = (i == k) ? lambda : 0.0;
            for (int j = 0; j < 5; ++j) A[i][k] += J[i][j] * J[k][j];
          }
        const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                           A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
        double y[3];
        for (int c = 0; c < 3; ++c) {  // Cramer
          double M[3][3];
          for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) M[i][k] = (k == c) ? e[i] : A[i][k];
          y[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                  M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
        }
        double qn[5];
        for (int j = 0; j < 5; ++j) qn[j] = q[j] - (J[0][j] * y[0] + J[1][j] * y[1] + J[2][j] * y[2]);
        double en[3];
        const double nn = err(qn, en);
        if (nn < cur) {
          std::copy(qn, qn + 5, q);
          std::copy(en, en + 3, e);
          cur = nn;
          lambda = std::max(lambda * 0.3, 1e-12);
        } else {
          lambda *= 4;
        }
      }
      best = std::min(best, cur);
    }
    return best;
  }
};

TEST(IkArm5, ReachabilityVerdictsAgreeWithSampledForwardKinematics) {
  const Arm5 arm;
  const Sampler S(arm, 400000);
  const double ro = arm.d1() + arm.d2(), ri = std::abs(arm.d1() - arm.d2()), d3 = arm.d3();
  const double r0 = arm.r0(), h = arm.h();
  // Targets along rays from the front shoulder p0 in the xy-plane (theta_1 = 0):
  // at distance ro + d3 from p0 the target is on the outer tangent.
  int checked_unreachable = 0, checked_reachable = 0, checked_tangent = 0;
  for (double ang : {0.3, 0.9, 1.4, 2.0}) {
    const double dir[2] = {std::sin(ang), std::cos(ang)};
    for (double dist : {0.5 * ri, ro + d3 - 0.05, ro + d3, ro + d3 + 0.01, ro + d3 + 0.2}) {
      const double x[3] = {r0 + dist * dir[0], h + dist * dir[1], 0.0};
      ReachReason why;
      const Reach v = arm.reachability(v3(x), &why);
      Arm5Result r;
      arm.ik_position(v3(x), r);
      if (v == Reach::unreachable) {
        EXPECT_EQ(r.count, 0);
        const double ds = S.sampled_distance(x), dr = S.refined_distance(x);
        EXPECT_GT(ds, 1e-3) << "dist " << dist;
        EXPECT_GT(dr, 1e-4) << "dist " << dist;
        if (std::abs(dist - (ro + d3 + 0.01)) < 1e-12) EXPECT_NEAR(dr, 0.01, 1e-6);  // truly 1 cm out
        ++checked_unreachable;
      } else {
        ASSERT_GT(r.count, 0) << reach_name(v);
        for (int k = 0; k < r.count; ++k) expect_reaches(arm, r.q[k], x, nullptr, 1, nullptr, 1e-9);
        EXPECT_LT(S.sampled_distance(x), 0.02);
        ++checked_reachable;
        if (v == Reach::tangent) ++checked_tangent;
      }
      if (dist == ro + d3) EXPECT_EQ(v, Reach::tangent) << "ang " << ang;
      if (dist > ro + d3) EXPECT_EQ(v, Reach::unreachable);
      if (dist == ro + d3 - 0.05) EXPECT_EQ(v, Reach::circle);
    }
  }
  EXPECT_EQ(checked_tangent, 4);
  EXPECT_GT(checked_unreachable, 7);
  EXPECT_GT(checked_reachable, 7);
}

TEST(IkArm5, InnerHoleAndSphereOfSolutions) {
  // d1 - d2 large: a hole of radius 0.25 around p0 that S_t (d3 = 0.05) fits in.
  const Arm5 arm(0.125, 0.1, 0.5, 0.25, 0.05);
  const Sampler S(arm, 200000);
  const double x_hole[3] = {arm.r0() + 0.02, arm.h() + 0.02, 0};  // 0.028 from p0: S_t within the hole
  ReachReason why;
  EXPECT_EQ(arm.reachability(v3(x_hole), &why), Reach::unreachable);
  EXPECT_EQ(why, ReachReason::inside_inner_hole);
  // nearest wrist points: the back shoulder's inner sphere, |x' - p0_back| = 0.25 with x' mirrored
  const double to_back = std::hypot(x_hole[0] + arm.r0(), x_hole[1] - arm.h());
  EXPECT_NEAR(S.refined_distance(x_hole), 0.25 - to_back - arm.d3(), 1e-6);
  // a point near it that only the back shoulder reaches is reachable (and the verdict says so)
  const double x_back[3] = {arm.r0() + 0.05, arm.h() + 0.08, 0};
  EXPECT_EQ(arm.reachability(v3(x_back), &why), Reach::circle);
  EXPECT_LT(S.refined_distance(x_back), 1e-9);
  // inside the shell with room: every tool direction works (Fig. 15a)
  const double x_shell[3] = {arm.r0() + 0.5, arm.h() + 0.1, 0.2};
  EXPECT_EQ(arm.reachability(v3(x_shell), &why), Reach::sphere);
  std::mt19937_64 g(3);
  std::normal_distribution<double> N;
  for (int i = 0; i < 500; ++i) {
    const double lt[3] = {N(g), N(g), N(g)};
    Arm5Result r;
    arm.ik_direction(v3(x_shell), v3(lt), r, false);
    ASSERT_GT(r.count, 0) << i;
  }
  // a 'circle' target has tool directions that fail
  const double x_circle[3] = {arm.r0() + 0.74, arm.h(), 0};
  EXPECT_EQ(arm.reachability(v3(x_circle), &why), Reach::circle);
  int failed = 0;
  for (int i = 0; i < 200; ++i) {
    const double lt[3] = {N(g), N(g), N(g)};
    Arm5Result r;
    arm.ik_direction(v3(x_circle), v3(lt), r, false);
    failed += r.count == 0;
  }
  EXPECT_GT(failed, 0);
}

TEST(IkArm5, BaseAxisTargetsGiveADefaultFamily) {
  const Arm5 arm;
  // p_t on the y-axis: pi_1 of p_t undefined
  const double x[3] = {0, 0.35, 0};
  Arm5Result r;
  arm.ik_position(v3(x), r);
  EXPECT_EQ(r.reach, Reach::singular_base_axis);
  ASSERT_GT(r.count, 0);
  for (int k = 0; k < r.count; ++k) {
    expect_reaches(arm, r.q[k], x, nullptr, 1, nullptr, 1e-9);
    for (double v : r.q[k]) EXPECT_TRUE(std::isfinite(v));
  }
  // p2 on the y-axis (tool horizontal, wrist above the base)
  const double pt[3] = {arm.d3(), 0.3, 0}, lt[3] = {1, 0, 0};
  arm.ik_direction(v3(pt), v3(lt), r, false);
  EXPECT_EQ(r.reach, Reach::singular_base_axis);
  EXPECT_EQ(r.reason, ReachReason::wrist_on_base_axis);
  ASSERT_GT(r.count, 0);
  for (int k = 0; k < r.count; ++k) expect_reaches(arm, r.q[k], pt, lt, 1.0, nullptr, 1e-9);
}

}  // namespace
