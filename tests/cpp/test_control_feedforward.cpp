// The feed-forward of the target's velocity on PanTiltController
// (V = xdot_t - k e, cgakin/control/pan_tilt_controller.hpp): against finite
// differences of the fixation point, Eigen's solves, and the closed-form error
// of the 3-DOF loop integrated by RK4 (e(t) = e(0) exp(-k t) for any target whose
// velocity is fed forward; without it the lag -v (1 - exp(-k t)) / k); and the
// filter of cgakin/control/kalman.hpp in the loop.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>

#include "cgakin/control/kalman.hpp"
#include "cgakin/control/pan_tilt_controller.hpp"
#include "cgakin/control/stereo_head.hpp"
#include "test_support.hpp"

namespace cgakin {
namespace {

using test::uniform;

Eigen::Vector3d rand3(double s = 1.0) { return {uniform(-s, s), uniform(-s, s), uniform(-s, s)}; }

PanTiltControllerOptions unbounded(double gain) {
  PanTiltControllerOptions o;
  o.gain = gain;
  o.max_rate = {1e9, 1e9, 1e12};
  return o;
}

TEST(ControlFeedForward, FixationPointMovesAtVByFiniteDifferences) {
  // x'_p(q + h U) - x'_p(q - h U) over 2h is xdot'_p = J U (129), which the law makes
  // V = xdot_t - k e (131 with the feed-forward), so edot = -k e; metres and millimetres.
  for (const double s : {1.0, 1000.0}) {
    const StereoHead head(PanTilt(0.3 * s, 0.05 * s), 0.12 * s);
    const double k = 3.0;
    const PanTiltController ctl(head, unbounded(k));
    int compared = 0;
    for (int it = 0; it < 300; ++it) {
      const double q[3] = {uniform(-2, 2), uniform(-1.2, 1.2), uniform(0.6, 2.5) * s};
      const Eigen::Vector3d target = head.fixation_point(q, q[2]) + rand3(0.2 * s), v = rand3(0.5 * s);
      const ControlResult r = ctl.step(q, &target, 1e-9, &v);
      if (r.status != ControlStatus::tracking) continue;
      ++compared;
      const double h = 1e-6;
      double qp[3], qm[3];
      for (int i = 0; i < 3; ++i) qp[i] = q[i] + h * r.rates[i], qm[i] = q[i] - h * r.rates[i];
      const Eigen::Vector3d xdot = (head.fixation_point(qp, qp[2]) - head.fixation_point(qm, qm[2])) / (2 * h);
      const Eigen::Vector3d V = v - k * r.error;
      EXPECT_LT((xdot - V).norm(), 1e-6 * V.norm()) << "start " << it;
      // the feed-forward adds J^-1 xdot_t to the rates of the feedback law alone
      const ControlResult fb = ctl.step(q, &target, 1e-9);
      Eigen::Vector3d xp;
      Eigen::Matrix3d J;
      head.fixation_jacobian(q, xp, J);
      EXPECT_LT((r.rates - fb.rates - J.fullPivLu().solve(v)).norm(), 1e-9 * (1 + r.rates.norm()));
    }
    EXPECT_GT(compared, 250);
  }
}

TEST(ControlFeedForward, TwoDofStepIsThePseudoInverseOfTheSameV) {
  const StereoHead head;
  const PanTiltController ctl(head, unbounded(2.0));
  int compared = 0;
  for (int it = 0; it < 300; ++it) {
    const double q[2] = {uniform(-2.5, 2.5), uniform(-1.2, 1.2)};
    const Eigen::Vector3d target = head.fixation_point(q, uniform(0.5, 3)) + rand3(0.2), v = rand3(0.4);
    const ControlResult r = ctl.step2(q, &target, 1e-9, &v);
    if (r.status != ControlStatus::tracking) continue;
    ++compared;
    const double q3[3] = {q[0], q[1], r.depth};
    Eigen::Vector3d xp;
    Eigen::Matrix3d J;
    head.fixation_jacobian(q3, xp, J);
    const Eigen::Matrix<double, 3, 2> J2 = J.leftCols<2>();
    const Eigen::Vector2d ref = J2.completeOrthogonalDecomposition().pseudoInverse() * (v - 2.0 * (xp - target));
    EXPECT_LT((r.rates.head<2>() - ref).norm(), 1e-12 * (1 + ref.norm()));
  }
  EXPECT_GT(compared, 250);
}

TEST(ControlFeedForward, NoVelocityIsTheFeedbackLawAndBadVelocityThrows) {
  const StereoHead head;
  const PanTiltController ctl(head);
  const double q[3] = {0.1, -0.2, 1.0};
  const Eigen::Vector3d t = head.fixation_point(q, 1.0) + Eigen::Vector3d(0.05, 0.02, -0.1), zero(0, 0, 0);
  EXPECT_EQ(ctl.step(q, &t, 0.01).rates, ctl.step(q, &t, 0.01, &zero).rates);
  EXPECT_EQ(ctl.step(q, &t, 0.01).rates, ctl.step(q, &t, 0.01, nullptr).rates);
  EXPECT_EQ(ctl.step2(q, &t, 0.01).rates, ctl.step2(q, &t, 0.01, &zero).rates);
  const Eigen::Vector3d bad(0, std::nan(""), 0);
  EXPECT_THROW((void)ctl.step(q, &t, 0.01, &bad), std::invalid_argument);
  EXPECT_THROW((void)ctl.step2(q, &t, 0.01, &bad), std::invalid_argument);
  // a lost target holds whatever the velocity
  const Eigen::Vector3d v(0.3, 0, 0);
  const ControlResult r = ctl.step(q, nullptr, 0.01, &v);
  EXPECT_EQ(r.status, ControlStatus::no_target);
  EXPECT_EQ(r.rates, Eigen::Vector3d::Zero());
}

using Path = std::function<void(double, Eigen::Vector3d&, Eigen::Vector3d&)>;

/// RK4 on qdot = U(q, t) over [0, T] (step h) with the target path(t) -> (x, v); returns
/// the largest |e(t) - expected(t)| at the steps, e = x'_p - x_t.
double rk4_max_deviation(const PanTiltController& ctl, double q[3], const Path& path, bool feed_forward, double T,
                         double h, const std::function<Eigen::Vector3d(double)>& expected) {
  const StereoHead& head = ctl.head();
  const auto f = [&](const double* qq, double t) {
    Eigen::Vector3d x, v;
    path(t, x, v);
    return ctl.step(qq, &x, 1e-9, feed_forward ? &v : nullptr).rates;
  };
  double worst = 0.0;
  for (double t = 0.0; t < T - 1e-12; t += h) {
    double q2[3], q3[3], q4[3];
    const Eigen::Vector3d k1 = f(q, t);
    for (int i = 0; i < 3; ++i) q2[i] = q[i] + 0.5 * h * k1[i];
    const Eigen::Vector3d k2 = f(q2, t + 0.5 * h);
    for (int i = 0; i < 3; ++i) q3[i] = q[i] + 0.5 * h * k2[i];
    const Eigen::Vector3d k3 = f(q3, t + 0.5 * h);
    for (int i = 0; i < 3; ++i) q4[i] = q[i] + h * k3[i];
    const Eigen::Vector3d k4 = f(q4, t + h);
    for (int i = 0; i < 3; ++i) q[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    Eigen::Vector3d x, v;
    path(t + h, x, v);
    worst = std::max(worst, (head.fixation_point(q, q[2]) - x - expected(t + h)).norm());
  }
  return worst;
}

TEST(ControlFeedForward, ThreeDofErrorDecaysAsExpMinusKtOnMovingTargets) {
  // A target at constant velocity and one on a circle, from several starts, metres and
  // millimetres.  With the velocity fed forward edot = -k e: e(t) = e(0) exp(-k t), zero
  // steady error.  Without it, at constant velocity v: e(t) = e(0) exp(-k t) - v (1 - exp(-k t)) / k,
  // the lag v / k of a proportional law.
  const double k = 4.0, T = 2.0, h = 0.002;
  for (const double s : {1.0, 1000.0}) {
    const StereoHead head(PanTilt(0.3 * s, 0.05 * s), 0.12 * s);
    const PanTiltController ctl(head, unbounded(k));
    for (int it = 0; it < 4; ++it) {
      const double q0[3] = {uniform(-0.5, 0.5), uniform(-0.3, 0.3), uniform(1.0, 1.5) * s};
      const Eigen::Vector3d x0 = head.fixation_point(q0, q0[2]) + rand3(0.05 * s);
      const Eigen::Vector3d v = rand3(0.15 * s);
      const Eigen::Vector3d e0 = head.fixation_point(q0, q0[2]) - x0;
      const Path line = [&](double t, Eigen::Vector3d& x, Eigen::Vector3d& xd) { x = x0 + v * t, xd = v; };
      double q[3] = {q0[0], q0[1], q0[2]};
      const double dev_ff = rk4_max_deviation(ctl, q, line, true, T, h, [&](double t) {
        return Eigen::Vector3d(e0 * std::exp(-k * t));
      });
      EXPECT_LT(dev_ff, 1e-9 * s) << "start " << it;
      EXPECT_LT((head.fixation_point(q, q[2]) - (x0 + v * T)).norm(), e0.norm() * std::exp(-k * T) + 1e-9 * s);
      double qb[3] = {q0[0], q0[1], q0[2]};
      const double dev_fb = rk4_max_deviation(ctl, qb, line, false, T, h, [&](double t) {
        return Eigen::Vector3d(e0 * std::exp(-k * t) - v * (1 - std::exp(-k * t)) / k);
      });
      EXPECT_LT(dev_fb, 1e-9 * s) << "start " << it;
      // a circle of radius 0.1 s at 1 turn per 3 s about the start, in a tilted plane
      const Eigen::Vector3d c = x0, u = Eigen::Vector3d(1, 0.2, 0).normalized(), w = Eigen::Vector3d(0, 1, 0.3).normalized();
      const double om = 2 * M_PI / 3, R = 0.1 * s;
      const Path circle = [&](double t, Eigen::Vector3d& x, Eigen::Vector3d& xd) {
        x = c + R * (std::cos(om * t) * u + std::sin(om * t) * w);
        xd = R * om * (-std::sin(om * t) * u + std::cos(om * t) * w);
      };
      const Eigen::Vector3d ec0 = head.fixation_point(q0, q0[2]) - (c + R * u);
      double qc[3] = {q0[0], q0[1], q0[2]};
      const double dev_c = rk4_max_deviation(ctl, qc, circle, true, T, h, [&](double t) {
        return Eigen::Vector3d(ec0 * std::exp(-k * t));
      });
      EXPECT_LT(dev_c, 1e-8 * s) << "start " << it;
    }
  }
}

TEST(ControlFeedForward, EulerLoopWithTheKalmanVelocityFollowsALineExactly) {
  // The discrete loop of a servo: measure the target (noise-free) at t_k, filter, step,
  // q += U dt.  The filter's velocity of a target at constant velocity is exact from the
  // second frame on, so e_{k+1} = (1 - k dt) e_k + O(dt^2 |U|^2) (the Euler step of the
  // joints): the error falls far below the proportional law's lag |v| / k.
  const StereoHead head;
  const double k = 8.0, dt = 0.04;
  const PanTiltController ctl(head, unbounded(k));
  const Eigen::Vector3d x0(0.1, 0.4, 1.2), v(-0.2, 0.05, 0.0);
  double err[2];
  for (int ff = 0; ff < 2; ++ff) {
    ConstantVelocityKalman kf(3, 0.5, 0.001);
    double q[3] = {0.0, 0.0, 1.2};
    for (int n = 0; n < 100; ++n) {
      const Eigen::VectorXd z = x0 + v * (n * dt);
      if (n == 0)
        kf.update(z);
      else
        kf.step(dt, &z);
      const Eigen::Vector3d x = z, vel = kf.velocity();
      const ControlResult r = ctl.step(q, &x, dt, ff ? &vel : nullptr);
      err[ff] = r.error.norm();
      for (int i = 0; i < 3; ++i) q[i] += r.rates[i] * dt;
    }
  }
  EXPECT_NEAR(err[0], v.norm() / k, 0.1 * v.norm() / k);  // the lag of the feedback law alone
  EXPECT_LT(err[1], 0.02 * v.norm() / k);
}

}  // namespace
}  // namespace cgakin
