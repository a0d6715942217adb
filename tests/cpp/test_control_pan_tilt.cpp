// The stereo head as the 3-DOF system (9.1) and the exact-linearization
// controller (9.2-9.4): against the PanTilt's own forward kinematics, finite
// differences, Eigen's solves, the Multivector form of (132), and closed loops.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "cgakin/control/pan_tilt_controller.hpp"
#include "cgakin/control/stereo_head.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "test_support.hpp"
#include "test_oracles.hpp"

namespace cgakin {
namespace {

using test::uniform;

Eigen::Vector3d rand3(double s = 1.0) { return {uniform(-s, s), uniform(-s, s), uniform(-s, s)}; }

/// The PanTilt's camera frame (the IK layer's fk): R_wc and origin.
void fk_frame(const PanTilt& pt, const double q[2], Eigen::Matrix3d& R, Eigen::Vector3d& o) {
  double T[16];
  pt.fk(q, T);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = T[4 * r + c];
  o = Eigen::Vector3d(T[3], T[7], T[11]);
}

TEST(ControlHead, ChainAndRigFollowThePanTilt) {
  for (double s : {1.0, 1000.0}) {
    const PanTilt pt(0.3 * s, 0.05 * s);
    const StereoHead head(pt, 0.12 * s);
    for (int it = 0; it < 100; ++it) {
      const double q[2] = {uniform(-3, 3), uniform(-1.5, 1.5)};
      Eigen::Matrix3d R, Rh;
      Eigen::Vector3d o, oh;
      fk_frame(pt, q, R, o);
      head.head_frame(q, Rh, oh);
      EXPECT_LT((R - Rh).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_LT((o - oh).norm(), 1e-14 * s);
      double T[16];
      tip_pose(head.chain(), q, 2, T);  // pan_tilt_chain: the same frame through the kinematics layer
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(T[4 * r + 3], o[r], 1e-14 * s);
      // The rig: both cameras looking along z, centres at -+b/2 along x, x_r = x_l + (-b, 0, 0).
      const StereoRig rig = head.rig(q);
      const Eigen::Vector3d cl = rig.left().center(), cr = rig.right().center();
      EXPECT_LT((Eigen::Vector3d(cl[0], cl[1], cl[2]) - (o - 0.06 * s * R.col(0))).norm(), 1e-13 * s);
      EXPECT_LT((Eigen::Vector3d(cr[0], cr[1], cr[2]) - (o + 0.06 * s * R.col(0))).norm(), 1e-13 * s);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(rig.left().R()(r, c), R(c, r), 1e-14);
      const Eigen::Vector3d T_rel = rig.relative_translation();
      EXPECT_NEAR(T_rel[0], -0.12 * s, 1e-13 * s);
      EXPECT_NEAR(T_rel[1], 0, 1e-13 * s);
      EXPECT_NEAR(T_rel[2], 0, 1e-13 * s);
      // (128): the fixation point is on the optical axis at the depth.
      const double d = uniform(0.2, 3) * s;
      EXPECT_LT((head.fixation_point(q, d) - (o + d * R.col(2))).norm(), 1e-13 * s);
    }
  }
}

TEST(ControlHead, HomePointIsThePapersXpInOurFrame) {
  // (128): x_p = d3 e1 + (d1 + d2) e2 in the paper's frame is (0, h + d2, d3) here.
  const StereoHead head(PanTilt(0.3, 0.05));
  const double q[2] = {0, 0};
  const Eigen::Vector3d xp = head.fixation_point(q, 0.8);
  EXPECT_NEAR(xp[0], 0.0, 1e-15);
  EXPECT_NEAR(xp[1], 0.35, 1e-15);
  EXPECT_NEAR(xp[2], 0.8, 1e-15);
}

TEST(ControlHead, FixationJacobianMatchesFiniteDifferences) {
  // (129), (134)-(136): the columns j_i = x'_p . L'_i against central differences of (128).
  for (double s : {1.0, 1000.0}) {
    const StereoHead head(PanTilt(0.3 * s, 0.05 * s), 0.12 * s);
    for (int it = 0; it < 100; ++it) {
      const double q[3] = {uniform(-3, 3), uniform(-1.5, 1.5), uniform(0.1, 3) * s};
      Eigen::Vector3d xp;
      Eigen::Matrix3d J;
      head.fixation_jacobian(q, xp, J);
      for (int j = 0; j < 3; ++j) {
        const double h = j == 2 ? 1e-6 * s : 1e-6;
        double qa[3] = {q[0], q[1], q[2]}, qb[3] = {q[0], q[1], q[2]};
        qa[j] += h, qb[j] -= h;
        const Eigen::Vector3d fd = (head.fixation_point(qa, qa[2]) - head.fixation_point(qb, qb[2])) / (2 * h);
        EXPECT_LT((J.col(j) - fd).norm(), 1e-7 * J.cwiseAbs().maxCoeff()) << j;
      }
      // j3 is the optical axis (the prismatic joint along it), unit
      Eigen::Matrix3d R;
      Eigen::Vector3d o;
      fk_frame(head.pan_tilt(), q, R, o);
      EXPECT_LT((J.col(2) - R.col(2)).norm(), 1e-14);
    }
  }
}

TEST(ControlPanTilt, ErrorOfEq132AsPrintedHasTheWrongSign) {
  // (x'_p ^ x_t) . e_inf with the inner product of a bivector and a vector (right contraction,
  // Hestenes' for grade 2 . grade 1) is x_t - x'_p; e_inf . (x'_p ^ x_t) = x'_p - x_t.
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector3d xp = rand3(), xt = rand3();
    const Multivector P = up(xp[0], xp[1], xp[2]), T = up(xt[0], xt[1], xt[2]);
    const Multivector printed = right_contraction(P ^ T, basis::einf);
    const Multivector used = basis::einf | (P ^ T);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(printed[1 << k], xt[k] - xp[k], 1e-14);
      EXPECT_NEAR(used[1 << k], xp[k] - xt[k], 1e-14);
    }
  }
  // One Euler step with V = -k (x_t - x'_p) moves away from the target; ours moves towards it.
  const StereoHead head;
  PanTiltControllerOptions o;
  o.gain = 1.0;
  const PanTiltController ctl(head, o);
  const double q[3] = {0.2, 0.1, 1.0};
  const Eigen::Vector3d target(0.4, 0.3, 1.2);
  const ControlResult r = ctl.step(q, &target, 0.01);
  Eigen::Vector3d xp;
  Eigen::Matrix3d J;
  head.fixation_jacobian(q, xp, J);
  const Eigen::Vector3d U_printed = cgakin::test::lu_solve(J, -1.0 * (target - xp));
  const double q1[3] = {q[0] + 0.01 * r.rates[0], q[1] + 0.01 * r.rates[1], q[2] + 0.01 * r.rates[2]};
  const double q2[3] = {q[0] + 0.01 * U_printed[0], q[1] + 0.01 * U_printed[1], q[2] + 0.01 * U_printed[2]};
  const double e0 = (xp - target).norm();
  EXPECT_LT((head.fixation_point(q1, q1[2]) - target).norm(), e0);
  EXPECT_GT((head.fixation_point(q2, q2[2]) - target).norm(), e0);
}

TEST(ControlPanTilt, StepEqualsEigenInverse) {
  // U = J^-1 (-k e) by Cramer in wedges (137) against Eigen's LU, at random configurations
  // away from the singularity, metres and millimetres.
  for (double s : {1.0, 1000.0}) {
    const StereoHead head(PanTilt(0.3 * s, 0.05 * s), 0.12 * s);
    PanTiltControllerOptions o;
    o.gain = 1.7;
    o.max_rate = {1e9, 1e9, 1e12};
    o.min_depth = 0.0;
    const PanTiltController ctl(head, o);
    int compared = 0;
    for (int it = 0; it < 500; ++it) {
      const double q[3] = {uniform(-3, 3), uniform(-1.5, 1.5), uniform(0.5, 3) * s};
      const Eigen::Vector3d target = head.fixation_point(q, q[2]) + rand3(0.3 * s);
      const ControlResult r = ctl.step(q, &target, 1e-9);
      Eigen::Vector3d xp;
      Eigen::Matrix3d J;
      head.fixation_jacobian(q, xp, J);
      EXPECT_LT((r.fixation - xp).norm(), 1e-15 * s);
      EXPECT_LT((r.error - (xp - target)).norm(), 1e-15 * s);
      if (r.status != ControlStatus::tracking) continue;
      ++compared;
      const Eigen::Vector3d ref = cgakin::test::lu_solve(J, -1.7 * (xp - target));
      EXPECT_LT((r.rates - ref).norm(), 1e-12 * ref.norm());
      EXPECT_LT((J * r.rates + 1.7 * r.error).norm(), 1e-12 * r.error.norm() * 1.7);  // xdot'_p = V (131)
    }
    EXPECT_GT(compared, 400);
  }
}

TEST(ControlPanTilt, TwoDofStepEqualsEigenPseudoInverse) {
  const StereoHead head;
  PanTiltControllerOptions o;
  o.max_rate = {1e9, 1e9, 1e9};
  const PanTiltController ctl(head, o);
  int compared = 0;
  for (int it = 0; it < 300; ++it) {
    const double q[2] = {uniform(-3, 3), uniform(-1.2, 1.2)};
    const Eigen::Vector3d target = head.fixation_point(q, uniform(0.5, 3)) + rand3(0.2);
    const ControlResult r = ctl.step2(q, &target, 1e-9);
    if (r.status != ControlStatus::tracking) continue;
    ++compared;
    Eigen::Matrix3d R;
    Eigen::Vector3d o2;
    fk_frame(head.pan_tilt(), q, R, o2);
    const double d = (target - o2).dot(R.col(2));  // the target's depth along the optical axis
    EXPECT_NEAR(r.depth, d, 1e-13);
    const double q3[3] = {q[0], q[1], d};
    Eigen::Vector3d xp;
    Eigen::Matrix3d J;
    head.fixation_jacobian(q3, xp, J);
    const Eigen::Matrix<double, 3, 2> J2 = J.leftCols<2>();
    const Eigen::Vector2d ref = cgakin::test::pinv(J2) * (-2.0 * (xp - target));
    EXPECT_LT((r.rates.head<2>() - ref).norm(), 1e-12 * ref.norm());
    EXPECT_EQ(r.rates[2], 0.0);
  }
  EXPECT_GT(compared, 250);
}

TEST(ControlPanTilt, SingularTargetOnThePanAxisIsDampedAndBounded) {
  // The fixation point near the pan axis (looking almost straight up at a target above the head).
  for (double s : {1.0, 1000.0}) {
    const StereoHead head(PanTilt(0.3 * s, 0.05 * s, {-M_PI, -M_PI / 2}, {M_PI, M_PI / 2}), 0.12 * s);
    PanTiltControllerOptions o;
    o.max_rate = {1e9, 1e9, 1e12};  // to see the damping's own bound
    const PanTiltController ctl(head, o);
    const double lmax = ctl.options().damping;
    EXPECT_NEAR(lmax, 0.15 * 0.35 * s, 1e-12 * s);
    for (int it = 0; it < 200; ++it) {
      // depth d on the axis tilted up by t: x'_p has horizontal distance |d2 sin t + d cos t|... search
      // the tilt that puts x'_p within 1e-3 s of the pan axis, then a target on the axis above.
      const double pan = uniform(-3, 3), d = uniform(0.5, 2) * s;
      // x'_p = p1 + d2 y' + d z with tilt t (up is negative): horizontal offset = d2 sin(t) + d cos(t) along u
      // (sign aside); zero at t = -atan2(d, d2) + pi/2... solve numerically by bisection on [-pi/2, 0].
      double lo = -M_PI / 2, hi = 0;
      auto off = [&](double t) {
        const double q[3] = {pan, t, d};
        const Eigen::Vector3d x = head.fixation_point(q, d);
        return std::cos(pan) * x[2] + std::sin(pan) * x[0];  // along u = (sin pan, 0, cos pan)
      };
      const double flo = off(lo);
      for (int k = 0; k < 80; ++k) {
        const double m = 0.5 * (lo + hi);
        if ((off(m) > 0) == (flo > 0)) lo = m; else hi = m;
      }
      const double tilt = 0.5 * (lo + hi) + uniform(-1e-3, 1e-3);
      const double q[3] = {pan, tilt, d};
      const Eigen::Vector3d target(0, head.fixation_point(q, d)[1] + uniform(0.05, 0.5) * s, 0);
      const ControlResult r = ctl.step(q, &target, 0.01);
      ASSERT_TRUE(r.rates.allFinite());
      EXPECT_EQ(r.status, ControlStatus::singular);
      EXPECT_GT(r.damping, 0.0);
      EXPECT_LT(r.singularity, 2e-3 * s);
      const Eigen::Vector3d V = -ctl.options().gain * r.error;
      const Eigen::Vector3d Us(r.rates[0], r.rates[1], r.rates[2] / head.size());  // the scaled solve
      EXPECT_LE(Us.norm(), V.norm() / (2 * r.damping) * (1 + 1e-9));  // the DLS bound
      // without damping the same configuration would need |U| ~ |V| / h: far larger
      EXPECT_LT(std::abs(r.rates[0]), 0.1 * V.norm() / std::max(r.singularity, 1e-300) + 1e-300);
    }
  }
}

TEST(ControlPanTilt, RateBoundsAndJointLimits) {
  const StereoHead head(PanTilt(0.3, 0.05, {-1.0, -0.5}, {1.0, 0.5}));
  PanTiltControllerOptions o;
  o.max_rate = {0.5, 0.4, 0.3};
  o.gain = 5.0;
  const PanTiltController ctl(head, o);
  PanTiltControllerOptions free = o;
  free.max_rate = {1e9, 1e9, 1e9};
  const PanTiltController unbounded(head, free);
  for (int it = 0; it < 300; ++it) {
    const double q[3] = {uniform(-0.9, 0.9), uniform(-0.45, 0.45), uniform(0.5, 2)};
    const Eigen::Vector3d target = head.fixation_point(q, q[2]) + rand3(0.8);
    const double dt = 0.02;
    const ControlResult r = ctl.step(q, &target, dt), u = unbounded.step(q, &target, dt);
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(r.rates[i]), o.max_rate[i] * (1 + 1e-12));
    EXPECT_GE(q[0] + r.rates[0] * dt, -1.0 - 1e-12);
    EXPECT_LE(q[0] + r.rates[0] * dt, 1.0 + 1e-12);
    EXPECT_GE(q[1] + r.rates[1] * dt, -0.5 - 1e-12);
    EXPECT_LE(q[1] + r.rates[1] * dt, 0.5 + 1e-12);
    if (r.saturated && !r.limited && !u.limited) {
      // scaled together: the direction of the unbounded solve is kept
      EXPECT_LT((r.rates.normalized() - u.rates.normalized()).norm(), 1e-12);
      // a target more than turn_angle off the optical axis is turned towards (test_control_turning.cpp)
      EXPECT_EQ(r.status, r.off_axis > ctl.options().turn_angle ? ControlStatus::turning : ControlStatus::saturated);
    }
    if (!r.saturated && !r.limited && r.damping == 0 && !(r.off_axis > ctl.options().turn_angle))
      EXPECT_EQ(r.status, ControlStatus::tracking);
  }
  // At a limit, pushing outwards: held at the limit; beyond it, only back.
  const double at[3] = {1.0, 0.0, 1.0};
  const Eigen::Vector3d right = head.fixation_point(at, 1.0) + Eigen::Vector3d(0.5, 0, -0.5);
  const ControlResult r = ctl.step(at, &right, 0.01);
  EXPECT_LE(r.rates[0], 0.0);
  EXPECT_TRUE(r.limited);
  const double beyond[3] = {1.2, 0.0, 1.0};
  const ControlResult b = ctl.step(beyond, &right, 0.01);
  EXPECT_LE(b.rates[0], 0.0);
}

TEST(ControlPanTilt, NoTargetHoldsAndBadInputThrows) {
  const PanTiltController ctl{StereoHead()};
  const double q[3] = {0.1, 0.2, 1.0};
  const ControlResult r = ctl.step(q, nullptr, 0.01);
  EXPECT_EQ(r.status, ControlStatus::no_target);
  EXPECT_EQ(r.rates, Eigen::Vector3d::Zero());
  EXPECT_TRUE(r.fixation.allFinite());
  EXPECT_FALSE(r.error.allFinite());
  EXPECT_EQ(ctl.step2(q, nullptr, 0.01).status, ControlStatus::no_target);
  const Eigen::Vector3d nan_target(NAN, 0, 1), target(0, 0.3, 1);
  EXPECT_THROW((void)ctl.step(q, &nan_target, 0.01), std::invalid_argument);
  const double qn[3] = {0.1, NAN, 1.0};
  EXPECT_THROW((void)ctl.step(qn, &target, 0.01), std::invalid_argument);
  EXPECT_THROW((void)ctl.step(q, &target, 0.0), std::invalid_argument);
  EXPECT_THROW((void)ctl.step(q, &target, NAN), std::invalid_argument);
  EXPECT_THROW((void)ctl.step2(qn, &target, 0.01), std::invalid_argument);
  PanTiltControllerOptions bad;
  bad.gain = -1;
  EXPECT_THROW(PanTiltController(StereoHead(), bad), std::invalid_argument);
  bad = {};
  bad.max_rate[1] = 0;
  EXPECT_THROW(PanTiltController(StereoHead(), bad), std::invalid_argument);
  bad = {};
  bad.min_depth = 2, bad.max_depth = 1;
  EXPECT_THROW(PanTiltController(StereoHead(), bad), std::invalid_argument);
}

TEST(ControlPanTilt, TheLawIsTheSameInMetresAndMillimetres) {
  // Scaling every length by 1000 (head, depth state, target; damping defaults follow the head's
  // size) leaves the pan and tilt rates and the status unchanged and scales the depth rate.
  const StereoHead m(PanTilt(0.3, 0.05), 0.12), mm(PanTilt(300, 50), 120);
  PanTiltControllerOptions om, omm;
  om.max_rate = omm.max_rate = {2.0, 2.0, std::numeric_limits<double>::infinity()};
  const PanTiltController cm(m, om), cmm(mm, omm);
  for (int it = 0; it < 300; ++it) {
    const double q[3] = {uniform(-3, 3), uniform(-1.55, 1.55), uniform(0.3, 2)};
    const double qmm[3] = {q[0], q[1], 1000 * q[2]};
    const Eigen::Vector3d t = m.fixation_point(q, q[2]) + rand3(0.4);
    const Eigen::Vector3d tmm = 1000 * t;
    const ControlResult a = cm.step(q, &t, 0.01), b = cmm.step(qmm, &tmm, 0.01);
    EXPECT_EQ(a.status, b.status);
    EXPECT_NEAR(a.rates[0], b.rates[0], 1e-9 * (1 + std::abs(a.rates[0])));
    EXPECT_NEAR(a.rates[1], b.rates[1], 1e-9 * (1 + std::abs(a.rates[1])));
    EXPECT_NEAR(1000 * a.rates[2], b.rates[2], 1e-6 * (1 + std::abs(b.rates[2])));
    EXPECT_NEAR(1000 * a.damping, b.damping, 1e-9 * (1 + b.damping));
  }
}

TEST(ControlPanTilt, EulerLoopConvergesFromSeveralStarts) {
  // Joint-space Euler q += U dt on a constant target: |e| below 1e-9 of its start in a
  // number of steps (1 - k dt)^n predicts to within a factor 2, from 50 starts.
  const StereoHead head;
  PanTiltControllerOptions o;
  o.gain = 2.0;
  o.max_rate = {1e9, 1e9, 1e9};
  const PanTiltController ctl(head, o);
  const double dt = 0.01;
  const int n = static_cast<int>(std::ceil(std::log(1e-9) / std::log(1 - o.gain * dt)));  // 1036
  for (int it = 0; it < 50; ++it) {
    double q[3] = {uniform(-1, 1), uniform(-0.6, 0.6), uniform(0.6, 2.0)};
    const Eigen::Vector3d target = head.fixation_point(q, q[2]) + rand3(0.25);
    const double e0 = (head.fixation_point(q, q[2]) - target).norm();
    double e = e0;
    for (int k = 0; k < 2 * n && e > 1e-9 * e0; ++k) {
      const ControlResult r = ctl.step(q, &target, dt);
      for (int i = 0; i < 3; ++i) q[i] += r.rates[i] * dt;
      e = (head.fixation_point(q, q[2]) - target).norm();
    }
    EXPECT_LE(e, 1e-9 * e0) << "start " << it;
  }
}

}  // namespace
}  // namespace cgakin
