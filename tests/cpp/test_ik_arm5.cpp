// The 5-DOF arm: FK conventions, IK round trip, branches, reachability, bad input.
// Truths: an independent Rodrigues implementation of the documented joint
// conventions; forward kinematics of every IK answer; dense FK sampling plus a
// local least-squares search for reachability.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <stdexcept>

#include "cgakin/ik/arm5.hpp"
#include "cgakin/numeric/angles.hpp"
#include "test_support.hpp"

namespace {

using namespace cgakin;
using V3 = std::array<double, 3>;
constexpr double kPi = 3.14159265358979323846;

template <class T>
Eigen::Vector3d v3(const T& p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

/// Arm5::joint_points into plain arrays.
void joint_points_of(const Arm5& arm, const double* q, double p0[3], double p1[3], double p2[3], double pt[3]) {
  const Arm5Points P = arm.joint_points(q);
  for (int i = 0; i < 3; ++i) p0[i] = P.p0[i], p1[i] = P.p1[i], p2[i] = P.p2[i], pt[i] = P.pt[i];
}

V3 cross(const V3& a, const V3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 add(const V3& a, const V3& b, double s = 1.0) { return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]}; }
V3 rodrigues(const V3& v, const V3& k, double th) {  // rotate v about the unit axis k by th
  const V3 kv = cross(k, v);
  const double kd = dot(k, v);
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = v[i] * std::cos(th) + kv[i] * std::sin(th) + k[i] * kd * (1 - std::cos(th));
  return r;
}

/// The documented conventions of arm5.hpp, written out with plain rotations.
void reference_fk(const Arm5& arm, const double q[5], double pose[16]) {
  const V3 e2{0, 1, 0};
  const V3 u{std::cos(q[0]), 0, -std::sin(q[0])}, w0{-std::sin(q[0]), 0, -std::cos(q[0])};
  const V3 p0 = add(V3{0, arm.h(), 0}, u, arm.r0());
  const V3 a1 = add(V3{0, 0, 0}, add(V3{0, std::cos(q[1]), 0}, u, std::sin(q[1])));
  const V3 p1 = add(p0, a1, arm.d1());
  const V3 f = add(V3{0, std::cos(q[1] + q[2]), 0}, u, std::sin(q[1] + q[2]));
  const V3 p2 = add(p1, f, arm.d2());
  const V3 w = rodrigues(w0, f, q[3]);
  const V3 t = add(V3{f[0] * std::cos(q[4]), f[1] * std::cos(q[4]), f[2] * std::cos(q[4])}, cross(w, f), std::sin(q[4]));
  const V3 pt = add(p2, t, arm.d3());
  const V3 x = cross(w, t);
  (void)e2;
  for (int r = 0; r < 3; ++r) {
    pose[4 * r] = x[r];
    pose[4 * r + 1] = w[r];
    pose[4 * r + 2] = t[r];
    pose[4 * r + 3] = pt[r];
  }
  pose[12] = pose[13] = pose[14] = 0;
  pose[15] = 1;
}

std::array<double, 5> random_q(const Arm5& arm) {
  std::array<double, 5> q;
  for (int j = 0; j < 5; ++j) q[j] = test::uniform(arm.lower()[j], arm.upper()[j]);
  return q;
}

bool same_angles(const std::array<double, 5>& a, const std::array<double, 5>& b, double tol) {
  for (int j = 0; j < 5; ++j)
    if (std::abs(numeric::wrap_angle(a[j] - b[j])) > tol) return false;
  return true;
}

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

/// FK of q reaches p_t, its tool axis is +-l_t (sign), and optionally the gripper plane.
void expect_reaches(const Arm5& arm, const std::array<double, 5>& q, const double pt[3], const double lt[3], double lt_sign,
                    const double* normal, double tol) {
  double T[16];
  arm.fk(q.data(), T);
  for (int r = 0; r < 3; ++r) {
    ASSERT_NEAR(T[4 * r + 3], pt[r], tol);
    if (lt) ASSERT_NEAR(T[4 * r + 2], lt_sign * lt[r], tol);
  }
  if (normal) {  // gripper plane: x column = +- normal
    const double c = T[0] * normal[0] + T[4] * normal[1] + T[8] * normal[2];
    ASSERT_NEAR(std::abs(c), 1.0, tol);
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
