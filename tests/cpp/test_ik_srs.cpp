// The SRS 7R arm's closed-form IK at an arm angle: forward kinematics against the
// kinematics layer's chain of joint motors (eq 58); ik(fk(q), arm_angle(q)) over
// 100 000 random joint vectors (q among the answers, every answer reproducing the pose
// and the arm angle); the arm angle against its definition computed here from rotation
// matrices of Eigen's AngleAxis; the branch count against Gauss-Newton on the pose and the
// arm angle from many random starts; the singular poses; the elbow circle as the meet of
// the two spheres; the arm-angle intervals against a dense scan of the circle.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include <Eigen/Geometry>

#include "cgakin/geometry/decompose.hpp"
#include "cgakin/ik/srs_arm.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "test_ik_6r_support.hpp"
#include "test_oracles.hpp"

namespace cgakin {
namespace {

using test6r::angle_gap;
using test6r::pose_gap;

double q_gap7(const double* a, const double* b) {
  double g = 0;
  for (int i = 0; i < 7; ++i) g = std::max(g, angle_gap(a[i], b[i]));
  return g;
}

// The iiwa 14 R820 and the same arm in millimetres, and an arm with a long forearm.
std::vector<SrsParameters> arms() {
  return {SrsParameters{}, SrsParameters{360.0, 420.0, 400.0, 126.0}, SrsParameters{0.30, 0.35, 0.50, 0.10}};
}

SrsArm unlimited(const SrsParameters& p) {
  std::array<double, 7> lo, hi;
  lo.fill(-M_PI), hi.fill(M_PI);
  return SrsArm(p, lo, hi);
}

// The arm angle by its definition (srs_arm.hpp), from AngleAxis rotations.
double arm_angle_by_definition(const SrsParameters& p, const double q[7]) {
  using Eigen::AngleAxisd;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d R02 = (AngleAxisd(q[0], Z) * AngleAxisd(q[1], Y)).toRotationMatrix();
  const Eigen::Matrix3d R04 = R02 * (AngleAxisd(q[2], Z) * AngleAxisd(q[3], -Y)).toRotationMatrix();
  const Eigen::Vector3d S(0, 0, p.d_bs), E = S + p.d_se * R02 * Z, W = E + p.d_ew * R04 * Z;
  const Eigen::Vector3d u = (W - S).normalized();
  const Eigen::Vector3d C = S + (E - S).dot(u) * u;
  Eigen::Vector3d v = Z - Z.dot(u) * u;
  if (v.norm() < 1e-9) v = X - X.dot(u) * u;
  v.normalize();
  return std::atan2((E - C).dot(u.cross(v)), (E - C).dot(v));
}

TEST(IkSrs, ForwardKinematicsEqualsTheChainOfJointMotors) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const SrsParameters& p : arms()) {
    const SrsArm arm(p);
    const Chain chain = arm.chain();
    for (int n = 0; n < 200; ++n) {
      double q[7], A[16], B[16];
      for (double& x : q) x = u(gen);
      arm.fk(q, A);
      tip_pose(chain, q, 7, B);
      EXPECT_LT(pose_gap(A, B, arm.size()), 1e-13);
      EXPECT_LT(angle_gap(arm.arm_angle(q), arm_angle_by_definition(p, q)), 1e-9);
    }
  }
}

TEST(IkSrs, IkAtTheArmAngleOfQContainsQAndEveryBranchReproducesPoseAndAngle) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const SrsParameters& p : arms()) {
    const SrsArm arm = unlimited(p);
    double worst = 0, worst_psi = 0;
    int missing = 0, eight = 0;
    for (int n = 0; n < 100000; ++n) {
      double q[7], T[16], Ti[16];
      for (double& x : q) x = u(gen);
      arm.fk(q, T);
      const double psi = arm.arm_angle(q);
      SrsResult r;
      arm.ik(T, psi, r);
      bool found = false;
      std::set<unsigned> slots;
      for (int k = 0; k < r.count; ++k) {
        arm.fk(r.q[k].data(), Ti);
        worst = std::max(worst, pose_gap(T, Ti, arm.size()));
        worst_psi = std::max(worst_psi, angle_gap(arm.arm_angle(r.q[k].data()), psi));
        found = found || q_gap7(q, r.q[k].data()) < 1e-6;
        slots.insert(r.branch[k]);
      }
      missing += !found;
      eight += r.count == 8;
      EXPECT_EQ(slots.size(), static_cast<std::size_t>(r.count));
    }
    EXPECT_EQ(missing, 0) << "d_se " << p.d_se;
    EXPECT_LT(worst, 1e-10) << "d_se " << p.d_se;
    EXPECT_LT(worst_psi, 1e-7) << "d_se " << p.d_se;
    EXPECT_GT(eight, 99000);
  }
}

// Gauss-Newton on the 7 equations (pose error of the translation / size and the rotation,
// arm angle - psi), Jacobian by central differences, least squares on the stacked 7 rows.
bool newton7(const SrsArm& arm, const double T[16], double psi, double q[7]) {
  auto residual = [&](const double* x, Eigen::Matrix<double, 13, 1>& f) {
    double A[16];
    arm.fk(x, A);
    for (int i = 0; i < 12; ++i) f[i] = (A[i] - T[i]) / ((i % 4 == 3) ? arm.size() : 1.0);
    f[12] = std::remainder(arm_angle_by_definition(arm.parameters(), x) - psi, 2 * M_PI);
  };
  Eigen::Matrix<double, 13, 1> f, fp, fm;
  for (int it = 0; it < 60; ++it) {
    residual(q, f);
    if (f.norm() < 1e-12) return true;
    Eigen::Matrix<double, 13, 7> J;
    for (int j = 0; j < 7; ++j) {
      double qp[7], qm[7];
      std::copy(q, q + 7, qp), std::copy(q, q + 7, qm);
      qp[j] += 1e-7, qm[j] -= 1e-7;
      residual(qp, fp), residual(qm, fm);
      J.col(j) = (fp - fm) / 2e-7;
    }
    const Eigen::Matrix<double, 7, 1> dq = cgakin::test::lstsq(J, -f);
    const double step = std::min(1.0, 0.5 / std::max(1e-300, dq.cwiseAbs().maxCoeff()));
    for (int j = 0; j < 7; ++j) q[j] += step * dq[j];
  }
  residual(q, f);
  return f.norm() < 1e-10;
}

TEST(IkSrs, BranchCountMatchesGaussNewtonOnPoseAndArmAngle) {
  const SrsArm arm = unlimited(SrsParameters{});
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int n = 0; n < 4; ++n) {
    double q[7], T[16];
    for (double& x : q) x = u(gen);
    arm.fk(q, T);
    const double psi = u(gen);  // any arm angle, not that of q
    SrsResult r;
    arm.ik(T, psi, r);
    ASSERT_EQ(r.reach, Reach::finite);
    std::set<int> hit;
    int outside = 0;
    for (int s = 0; s < 120; ++s) {
      double q0[7];
      for (double& x : q0) x = u(gen);
      if (!newton7(arm, T, psi, q0)) continue;
      int which = -1;
      for (int k = 0; k < r.count; ++k)
        if (q_gap7(q0, r.q[k].data()) < 1e-6) which = k;
      if (which < 0) ++outside;
      else hit.insert(which);
    }
    EXPECT_EQ(outside, 0) << "pose " << n;
    EXPECT_EQ(static_cast<int>(hit.size()), r.count) << "pose " << n;
  }
}

TEST(IkSrs, ElbowCircleIsTheMeetOfTheShoulderAndWristSpheres) {
  for (const SrsParameters& p : arms()) {
    const SrsArm arm(p);
    const double q[7] = {0.3, 0.7, -0.4, 1.1, 0.2, -0.5, 0.9};
    double T[16];
    arm.fk(q, T);
    const ElbowCircle c = arm.elbow_circle(T);
    const Decomposition d = decompose(arm.elbow_circle_entity(T));
    ASSERT_EQ(d.kind, Kind::circle);
    const double L = arm.size();
    EXPECT_LT((d.center - c.centre).norm(), 1e-12 * L);
    EXPECT_NEAR(d.radius, c.radius, 1e-12 * L);
    EXPECT_LT(d.normal.cross(c.normal).norm(), 1e-12);
    // The elbow of q lies on it: |E - S| = d_se, |W - E| = d_ew by construction of fk.
    SrsResult r;
    arm.ik(T, arm.arm_angle(q), r);
    EXPECT_EQ(r.count, 8);
  }
}

TEST(IkSrs, SingularAndBoundaryPosesGetTheirVerdicts) {
  const SrsParameters p{};
  const SrsArm arm = unlimited(p);
  double T[16];
  SrsResult r;
  // Stretched straight up: the circle is a point, q3 free.
  const double up[7] = {0, 0, 0, 0, 0, 0.4, 0};
  arm.fk(up, T);
  arm.ik(T, 0.7, r);
  EXPECT_EQ(r.reach, Reach::singular);
  EXPECT_EQ(r.reason, ReachReason::elbow_straight);
  // Elbow on axis 1 (q2 = 0) at a bent arm: axes 1 and 3 coincide.
  const double shoulder[7] = {0, 0, 0.3, 1.0, 0.2, 0.5, 0.1};
  arm.fk(shoulder, T);
  arm.ik(T, arm.arm_angle(shoulder), r);
  EXPECT_EQ(r.reach, Reach::singular);
  EXPECT_EQ(r.reason, ReachReason::shoulder_axes_coincide);
  // The wrist straight (q6 = 0): axes 5 and 7 coincide.
  const double wrist[7] = {0.4, 0.8, -0.3, 1.2, 0.5, 0.0, 0.7};
  arm.fk(wrist, T);
  arm.ik(T, arm.arm_angle(wrist), r);
  EXPECT_EQ(r.reach, Reach::singular);
  EXPECT_EQ(r.reason, ReachReason::wrist_axes_coincide_7);
  for (const auto* q : {up, shoulder, wrist}) {
    double Ti[16];
    arm.fk(q, T);
    arm.ik(T, arm.arm_angle(q), r);
    ASSERT_GT(r.count, 0);
    for (int k = 0; k < r.count; ++k) {
      arm.fk(r.q[k].data(), Ti);
      EXPECT_LT(pose_gap(T, Ti, arm.size()), 1e-10);
    }
  }
  // Beyond reach: the spheres do not meet.
  double far[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, p.d_bs + p.d_se + p.d_ew + p.d_wf + 1e-6, 0, 0, 0, 1};
  arm.ik(far, 0.0, r);
  EXPECT_EQ(r.reach, Reach::unreachable);
  EXPECT_EQ(r.reason, ReachReason::elbow_spheres_apart);
  EXPECT_EQ(r.count, 0);
  EXPECT_THROW(arm.ik(far, NAN, r), std::invalid_argument);
  EXPECT_THROW(arm.arm_angle_intervals(far), std::domain_error);
}

TEST(IkSrs, ArmAngleIntervalsAgreeWithADenseScanOfTheCircle) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const SrsParameters& p : {arms()[0], arms()[1]}) {
    const SrsArm arm(p);  // the iiwa's limits
    for (int n = 0; n < 6; ++n) {
      double q[7], T[16];
      for (int i = 0; i < 7; ++i) q[i] = u(gen) * arm.upper()[i] * 0.9;
      arm.fk(q, T);
      const std::vector<ArmAngleIntervals> iv = arm.arm_angle_intervals(T);
      ASSERT_EQ(iv.size(), 8u);
      int wrong = 0, inside = 0;
      SrsResult r;
      for (int s = 0; s < 4000; ++s) {
        const double psi = -M_PI + (s + 0.5) * 2 * M_PI / 4000;
        arm.ik(T, psi, r);
        for (int b = 0; b < 8; ++b) {
          bool ok = false;
          for (int k = 0; k < r.count; ++k) ok = ok || (r.branch[k] == static_cast<unsigned>(b) && r.within_limits[k]);
          bool in = false, near = false;
          for (const auto& I : iv[b].intervals) {
            in = in || (psi >= I[0] && psi <= I[1]);
            near = near || std::abs(psi - I[0]) < 1e-9 || std::abs(psi - I[1]) < 1e-9;
          }
          wrong += (ok != in) && !near;
          inside += ok;
        }
      }
      EXPECT_EQ(wrong, 0) << "pose " << n;
      EXPECT_GT(inside, 0) << "pose " << n << ": q itself is within the limits";
      // q's own branch holds q's own arm angle.
      arm.ik(T, arm.arm_angle(q), r);
      for (int k = 0; k < r.count; ++k)
        if (q_gap7(q, r.q[k].data()) < 1e-9) {
          bool in = false;
          for (const auto& I : iv[r.branch[k]].intervals) in = in || (arm.arm_angle(q) >= I[0] - 1e-12 && arm.arm_angle(q) <= I[1] + 1e-12);
          EXPECT_TRUE(in) << "pose " << n;
        }
    }
  }
}

TEST(IkSrs, BadInputIsRefused) {
  EXPECT_THROW(SrsArm(SrsParameters{0.36, 0.0, 0.4, 0.1}), std::invalid_argument);
  EXPECT_THROW(SrsArm(SrsParameters{NAN, 0.42, 0.4, 0.1}), std::invalid_argument);
  std::array<double, 7> lo = SrsArm::iiwa_lower(), hi = SrsArm::iiwa_upper();
  lo[3] = 3.0;
  EXPECT_THROW(SrsArm(SrsParameters{}, lo, hi), std::invalid_argument);
  const SrsArm arm;
  double scaled[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0.5, 0, 0, 0, 1};
  SrsResult r;
  EXPECT_THROW(arm.ik(scaled, 0.0, r), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
