// Targets far off the optical axis (cgakin/control/pan_tilt_controller.hpp, "Targets far
// off the optical axis"): behind the head the linearized law alone would not turn; the
// controller turns by the pan-tilt IK and hands over to the linearized law.  The truth is
// geometric: at the end the target lies on the optical axis (its distance from the axis
// line) at the fixation depth, from starts over the whole sphere of directions.
#include <gtest/gtest.h>

#include <cmath>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/control/pan_tilt_controller.hpp"
#include "test_support.hpp"

namespace cgakin {
namespace {

using test::uniform;

// Distance of x from the optical axis at (pan, tilt), and its depth along it.
void axis_distance(const StereoHead& head, const double q[2], const Eigen::Vector3d& x, double& off, double& depth) {
  Eigen::Matrix3d R;
  Eigen::Vector3d o;
  head.head_frame(q, R, o);
  depth = (x - o).dot(R.col(2));
  off = (x - o - depth * R.col(2)).norm();
}

// Euler steps of the law until fixation: returns the steps taken (or -1) and the statuses seen.
int run_to_fixation(const PanTiltController& c, double* q, int n, const Eigen::Vector3d& target, double tol,
                    bool& turned, int max_steps = 2000) {
  const double dt = 0.02;
  turned = false;
  for (int k = 0; k < max_steps; ++k) {
    const ControlResult r = n == 3 ? c.step(q, &target, dt) : c.step2(q, &target, dt);
    EXPECT_TRUE(r.rates.allFinite());
    EXPECT_NE(r.status, ControlStatus::no_direction);
    turned = turned || r.status == ControlStatus::turning;
    for (int i = 0; i < n; ++i) q[i] += r.rates[i] * dt;
    double off, depth;
    axis_distance(c.head(), q, target, off, depth);
    const bool depth_ok = n == 2 || std::abs(depth - q[2]) <= tol;
    if (off <= tol && depth > 0 && depth_ok && r.status != ControlStatus::turning) return k + 1;
  }
  return -1;
}

TEST(ControlTurning, TargetStraightBehindTurnsThenFixates) {
  // The case of a new user: q = 0, the target (0, 0.35, -1) behind the cameras.
  const StereoHead head;
  const PanTiltController c(head, PanTiltControllerOptions{});
  const Eigen::Vector3d target(0, 0.35, -1);
  double q0[3] = {0, 0, 1.0};
  const ControlResult first = c.step(q0, &target, 0.02);
  EXPECT_EQ(first.status, ControlStatus::turning);
  EXPECT_NEAR(first.off_axis, pi, 1e-9);
  EXPECT_NEAR(std::abs(first.rates[0]), 3.0, 1e-12);  // the pan at its rate bound
  for (int n : {3, 2}) {
    double q[3] = {0, 0, 1.0};
    bool turned = false;
    const int steps = run_to_fixation(c, q, n, target, 1e-6 * head.size(), turned);
    EXPECT_GT(steps, 0) << n << "-DOF law";
    EXPECT_LE(steps, 400) << n << "-DOF law";
    EXPECT_TRUE(turned);
    EXPECT_NEAR(std::abs(q[0]), pi, 1e-3) << "the head faces -z";
  }
}

TEST(ControlTurning, FixatesFromEveryDirectionInMetresAndMillimetres) {
  for (double scale : {1.0, 1000.0}) {
    const StereoHead head(PanTilt(0.30 * scale, 0.05 * scale), 0.12 * scale);
    PanTiltControllerOptions o;
    o.gain = 5.0;
    o.max_rate = {3.0, 3.0, std::numeric_limits<double>::infinity()};
    const PanTiltController c(head, o);
    int turned_runs = 0;
    for (int it = 0; it < 50; ++it) {
      // A target 0.6..3 m away at an azimuth up to 178 deg from the start's, elevation within
      // +-60 deg of the horizon (the pan axis itself is the documented singular direction).
      // The limits are pan [-pi, pi], tilt [-pi/2, pi/2]: starts with |pan| <= 0.25 and
      // |tilt| <= 0.6 never need to cross them (the linearized law, whose shorter way can
      // lead over a limit, stops at the limit there: status saturated, limited).
      const double az = uniform(-2.85, 2.85), el = uniform(-pi / 3, pi / 3), dist = uniform(0.6, 3.0) * scale;
      const Eigen::Vector3d target =
          Eigen::Vector3d(0, (0.30 + 0.05) * scale, 0) +
          dist * Eigen::Vector3d(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
      for (int n : {3, 2}) {
        double q[3] = {uniform(-0.25, 0.25), uniform(-0.6, 0.6), uniform(0.5, 2.0) * scale};
        const Eigen::Vector3d start(q[0], q[1], q[2]);
        bool turned = false;
        const int steps = run_to_fixation(c, q, n, target, 1e-6 * head.size(), turned);
        EXPECT_GT(steps, 0) << "scale " << scale << ", " << n << "-DOF, target " << target.transpose() << ", from "
                            << start.transpose() << ", at " << q[0] << " " << q[1] << " " << q[2];
        EXPECT_LE(steps, 400) << "scale " << scale << ", " << n << "-DOF: " << steps << " steps";
        turned_runs += turned;
      }
    }
    EXPECT_GE(turned_runs, 10) << "the sample must include targets far off the axis";
  }
}

TEST(ControlTurning, NoDirectionAtTheCentreOrInsideTheTiltSphere) {
  const StereoHead head;
  const PanTiltController c(head, PanTiltControllerOptions{});
  const double q[3] = {0.4, -0.3, 1.0};
  const Eigen::Vector3d centre = head.fixation_point(q, 0.0);
  for (const Eigen::Vector3d& t : {centre, Eigen::Vector3d(0, 0.30, 0.02)}) {
    const ControlResult r3 = c.step(q, &t, 0.02), r2 = c.step2(q, &t, 0.02);
    EXPECT_EQ(r3.status, ControlStatus::no_direction);
    EXPECT_EQ(r2.status, ControlStatus::no_direction);
    EXPECT_EQ(r3.rates, Eigen::Vector3d::Zero());
    EXPECT_EQ(r2.rates, Eigen::Vector3d::Zero());
  }
}

TEST(ControlTurning, TurnAngleBoundsAndTheLinearizedLawInFront) {
  const StereoHead head;
  PanTiltControllerOptions o;
  for (double bad : {0.0, -1.0, 3.2, std::nan("")}) {
    o.turn_angle = bad;
    EXPECT_THROW(PanTiltController(head, o), std::invalid_argument) << bad;
  }
  // In front (here 0.5 rad off the axis) the law is the linearized one, as before.
  const PanTiltController c(head, PanTiltControllerOptions{});
  const double q[3] = {0, 0, 1.0};
  const Eigen::Vector3d t = head.fixation_point(q, 0.0) + Eigen::Vector3d(std::sin(0.5), 0, std::cos(0.5));
  const ControlResult r = c.step(q, &t, 0.02);
  EXPECT_NEAR(r.off_axis, 0.5, 1e-12);
  EXPECT_NE(r.status, ControlStatus::turning);
}

}  // namespace
}  // namespace cgakin
