// Grasping by circles (section 10, eqs 155-172): the grasping and gripper circles,
// the error motor, the control step and the closed loop in pure geometry.
// Truths: the circumcentre of three points by a linear solve; plane normals by
// cross products; rotations by Rodrigues' formula; incidence of sampled points
// (x . z = 0); the geometry layer's independent decompose(); forward kinematics
// of every IK answer.  Metres and millimetres.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "cgakin/control/error_motor.hpp"
#include "cgakin/control/grasp.hpp"
#include "cgakin/control/grasp_controller.hpp"
#include "cgakin/geometry/decompose.hpp"
#include "cgakin/geometry/entities.hpp"
#include "cgakin/geometry/versors.hpp"
#include "test_support.hpp"
#include "test_oracles.hpp"

namespace {

using namespace cgakin;
using V = Eigen::Vector3d;
using cgakin::test::uniform;

V rand_vec(double s = 1.0) { return V(uniform(-s, s), uniform(-s, s), uniform(-s, s)); }
V rand_unit() { return rand_vec().normalized(); }

// Circumcentre of a triangle: the point of its plane equidistant from the corners (linear solve).
V circumcentre(const V& a, const V& b, const V& c) {
  Eigen::Matrix3d A;
  A.row(0) = (b - a).transpose();
  A.row(1) = (c - a).transpose();
  A.row(2) = (b - a).cross(c - a).transpose();
  const V rhs(0.5 * (b.squaredNorm() - a.squaredNorm()), 0.5 * (c.squaredNorm() - a.squaredNorm()),
              (b - a).cross(c - a).dot(a));
  return cgakin::test::lu_solve(A, rhs);
}

Eigen::Matrix3d rodrigues(const V& k, double th) {
  Eigen::Matrix3d K;
  K << 0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0;
  return Eigen::Matrix3d::Identity() + std::sin(th) * K + (1 - std::cos(th)) * K * K;
}

// A point of the circle (c, n, r) at parameter t, built from an orthonormal frame.
V circle_point(const V& c, const V& n, double r, double t) {
  const V e = n.unitOrthogonal(), f = n.cross(e);
  return c + r * (std::cos(t) * e + std::sin(t) * f);
}

// |x . z| relative to the sizes of x and z: zero for points on z (IPNS incidence).
double incidence(const V& x, const Multivector& z) {
  const Multivector X = up(x);
  return (X | z).max_abs() / (X.max_abs() * z.max_abs());
}

// Rounding of the conformal form grows with the squared coordinates (the einf parts carry
// 1/2 x^2): lengths to about eps s^3, directions to eps s^2, incidences to eps s^4.
double tol_len(double s) { return 1e-10 * s + 3e-14 * s * s * s; }
double tol_dir(double s) { return 1e-10 + 1e-15 * s * s; }
double tol_inc(double) { return 1e-10; }

Arm5 arm_at(double s) { return Arm5(0.125 * s, 0.10 * s, 0.20 * s, 0.15 * s, 0.08 * s); }

class ControlGraspScale : public ::testing::TestWithParam<double> {};

TEST_P(ControlGraspScale, CircleFrameAgreesWithDecomposeAndSampledPoints) {
  const double s = GetParam();
  for (int it = 0; it < 200; ++it) {
    const V c = rand_vec(s), n = rand_unit();
    const double r = uniform(0.01, 1.0) * s;
    const double w = uniform(0.2, 3.0) * (uniform() > 0 ? 1 : -1);
    const Multivector z = w * oriented_circle(c, n, r);  // any weight, either sign
    const CircleFrame f = circle_frame(z);
    const Decomposition d = decompose(z);  // the geometry layer's reading (inverse-based)
    ASSERT_EQ(d.kind, Kind::circle);
    EXPECT_LT((f.center - d.center).norm(), tol_len(s));
    EXPECT_NEAR(f.radius, r, tol_len(s));
    EXPECT_NEAR(f.radius, d.radius, 1e-3 * tol_len(s) * s);  // decompose's inverse loses more in mm
    EXPECT_LT((f.normal - (w > 0 ? n : V(-n))).norm(), tol_dir(s));
    EXPECT_NEAR(std::abs(f.normal.dot(d.normal)), 1.0, tol_dir(s));
    EXPECT_LT((circle_frame(to_opns(z), Form::opns).center - f.center).norm(), tol_len(s));
    for (double t : {0.1, 2.0, 4.0}) EXPECT_LT(incidence(circle_point(f.center, f.normal, f.radius, t), z), tol_inc(s));
  }
  const Multivector z = oriented_circle(V(1, 2, 3) * s, V(0, 0, 1), 0.5 * s);
  EXPECT_GT(circle_frame(z).normal.z(), 0.999);
  EXPECT_LT(circle_frame(-1.0 * z).normal.z(), -0.999);  // the sign of z is the axis orientation
}

TEST_P(ControlGraspScale, GraspingCircleIsTheCircumcircleHalfwayUpToX4) {
  const double s = GetParam();
  for (int it = 0; it < 200; ++it) {
    const V x1 = rand_vec(s), x2 = rand_vec(s), x3 = rand_vec(s);
    const V nb = (x2 - x1).cross(x3 - x1).normalized();
    const double h = (uniform() > 0 ? 1 : -1) * uniform(0.05, 1.0) * s;
    const V x4 = x1 + rand_vec(s) - rand_vec(s).dot(nb) * 0 * nb;  // any point off the plane:
    const V x4p = x4 - (x4 - x1).dot(nb) * nb + h * nb;
    if ((x2 - x1).cross(x3 - x1).norm() < 1e-2 * s * s) continue;
    const GraspingCircle g = grasping_circle(x1, x2, x3, x4p);
    const V cc = circumcentre(x1, x2, x3);
    EXPECT_LT((g.base.center - cc).norm(), tol_len(s));
    EXPECT_NEAR(g.base.radius, (x1 - cc).norm(), tol_len(s));
    EXPECT_NEAR(g.height, std::abs(h), tol_len(s));
    EXPECT_LT((g.target.center - (cc + 0.5 * h * nb)).norm(), tol_len(s));  // halfway up to x4
    EXPECT_NEAR(g.target.radius, g.base.radius, tol_len(s));
    EXPECT_LT(g.target.normal.dot(x4p - g.base.center), 0.0);  // axis from x4 towards the base
    EXPECT_NEAR(std::abs(g.target.normal.dot(nb)), 1.0, tol_dir(s));
    for (const V& x : {x1, x2, x3}) EXPECT_LT(incidence(x, g.z_b), tol_inc(s));
  }
}

TEST(ControlGrasp, Eq157AsPrintedMovesTheCircleAwayFromX4) {
  const V x1(0.3, 0, 0), x2(0, 0, 0.3), x3(-0.2, 0, -0.1), x4(0.1, 0.2, 0.05);
  const GraspingCircle g = grasping_circle(x1, x2, x3, x4);
  const double h = (g.pi_b | up(x4)).scalar();  // pi_b . x4, signed height over the unit plane
  const Multivector printed = 1.0 + 0.25 * h * (g.pi_b * basis::einf);  // (157) as printed
  const CircleFrame moved = circle_frame(apply(printed, g.z_b));
  const V cc = circumcentre(x1, x2, x3);
  EXPECT_NEAR(moved.center.y(), cc.y() - 0.1, 1e-12);      // down, away from x4 (y = 0.2)
  EXPECT_NEAR(g.target.center.y(), cc.y() + 0.1, 1e-12);   // corrected: halfway up
  EXPECT_THROW((void)grasping_circle(x1, x2, x3, V(0.5, 0, 0.5)), std::invalid_argument);  // x4 in the base plane
  EXPECT_THROW((void)grasping_circle(x1, x1 + V(1, 0, 0), x1 + V(2, 0, 0), x4), std::invalid_argument);  // collinear
}

TEST_P(ControlGraspScale, GripperCircleThroughTrackedPoints) {
  const double s = GetParam();
  for (int it = 0; it < 200; ++it) {
    const V p = rand_vec(s), a = p + rand_vec(0.1 * s), b = p + rand_vec(0.1 * s);
    if ((a - p).cross(b - p).norm() < 1e-4 * s * s) continue;
    const double rho = uniform(0.01, 0.1) * s;
    const GripperCircle g = gripper_circle(p, a, b, rho);
    const V n = (a - p).cross(b - p).normalized();
    EXPECT_LT((g.frame.center - p).norm(), tol_len(s));  // centre p_h (the text says p_t)
    EXPECT_NEAR(g.frame.radius, rho, tol_len(s));
    EXPECT_NEAR(g.frame.normal.dot(n), 1.0, tol_dir(s));
    for (double t : {0.3, 1.7, 5.0}) EXPECT_LT(incidence(circle_point(p, n, rho, t), g.z_h), tol_inc(s));
    EXPECT_GT(incidence(p + 2 * rho * n.unitOrthogonal(), g.z_h), 1e-8);
    // (160) as printed: pi_h is OPNS, and S_h ^ pi_h* vanishes.
    EXPECT_LT((g.S_h ^ g.pi_h_opns).max_abs(), 1e-12 * s * s * s * s);
  }
  EXPECT_THROW((void)gripper_circle(V(0, 0, 0), V(1, 0, 0), V(2, 0, 0), 0.1), std::invalid_argument);
  EXPECT_THROW((void)gripper_circle(V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), 0.0), std::invalid_argument);
}

TEST_P(ControlGraspScale, ErrorMotorAgainstRodrigues) {
  const double s = GetParam();
  for (int it = 0; it < 300; ++it) {
    const V ch = rand_vec(s), ct = rand_vec(s), nh = rand_unit(), nt = rand_unit();
    const double rh = uniform(0.02, 0.2) * s, rt = uniform(0.02, 0.2) * s;
    const Multivector zh = oriented_circle(ch, nh, rh), zt = oriented_circle(ct, nt, rt);
    const ErrorMotor e = error_motor(zh, zt);
    ASSERT_EQ(e.axes, AxisRelation::general);
    const double theta = std::acos(std::clamp(nh.dot(nt), -1.0, 1.0));
    EXPECT_NEAR(e.angle, theta, tol_dir(s));
    EXPECT_NEAR(e.distance, (ct - ch).norm(), tol_len(s));
    EXPECT_LT((e.translation_direction - (ct - ch).normalized()).norm(), tol_dir(s));
    const Eigen::Matrix3d R = rodrigues(e.rotation_direction, e.angle);
    EXPECT_LT((R * nh - nt).norm(), tol_dir(s));                // +theta about l_r turns n_h onto n_t
    EXPECT_NEAR(e.rotation_direction.dot(nh), 0.0, tol_dir(s));
    // The motor moves every point x of space as x -> R (x - c_h) + c_t.
    for (int j = 0; j < 3; ++j) {
      const V x = rand_vec(s);
      double y[3];
      apply_point(e.motor, x.data(), y);
      EXPECT_LT((V(y[0], y[1], y[2]) - (R * (x - ch) + ct)).norm(), tol_len(s));
    }
    // ... hence z_h onto the circle of centre c_t, axis n_t (radius r_h), checked by incidence.
    const Multivector moved = apply(e.motor.to_multivector(), zh);
    for (double t : {0.2, 2.2, 4.4}) EXPECT_LT(incidence(circle_point(ct, nt, rh, t), moved), tol_inc(s));
  }
}

TEST_P(ControlGraspScale, ConstructionOfEqs162To169AgreesWithEuclidean) {
  const double s = GetParam();
  for (int it = 0; it < 100; ++it) {
    const V ch = rand_vec(s), ct = rand_vec(s), nh = rand_unit(), nt = rand_unit();
    const Multivector zh = oriented_circle(ch, nh, 0.05 * s), zt = oriented_circle(ct, nt, 0.07 * s);
    const ErrorMotorConstruction k = error_motor_construction(zh, zt);
    EXPECT_LT((decompose(k.s_h).center - ch).norm(), tol_len(s));          // (162)
    EXPECT_LT((decompose(k.s_t).center - ct).norm(), tol_len(s));          // (163)
    EXPECT_NEAR(k.d, (ct - ch).norm(), tol_len(s));                       // (164) d = |l_T*|
    const Decomposition lT = decompose(k.l_T_opns, Form::opns);
    EXPECT_NEAR(std::abs(lT.direction.dot((ct - ch).normalized())), 1.0, 1e-9);
    const Decomposition lh = decompose(k.l_h_opns, Form::opns), lt = decompose(k.l_t_opns, Form::opns);
    ASSERT_EQ(lh.kind, Kind::line);                                     // (165) with the IPNS circle
    EXPECT_NEAR(std::abs(lh.direction.dot(nh)), 1.0, 1e-9);
    EXPECT_LT((lh.location - ch).cross(nh).norm(), tol_len(s));          // through c_h
    EXPECT_NEAR(std::abs(lt.direction.dot(nt)), 1.0, 1e-9);             // (166)
    const Decomposition pth = decompose(k.pi_th_opns, Form::opns);      // (167)
    ASSERT_EQ(pth.kind, Kind::plane);
    EXPECT_NEAR(std::abs(pth.normal.dot(nh.cross(nt).normalized())), 1.0, 1e-9);
    EXPECT_NEAR(pth.normal.dot(ct) - pth.distance, 0.0, tol_len(s));     // contains l_t
    const Decomposition lr = decompose(k.l_r_opns, Form::opns);         // (168)
    EXPECT_NEAR(std::abs(lr.direction.dot(nh.cross(nt).normalized())), 1.0, 1e-9);
    EXPECT_LT((lr.location - ch).cross(lr.direction).norm(), tol_len(s));  // through c_h
    EXPECT_NEAR(k.cos_theta, nh.dot(nt), 1e-9);                         // (169)
    // (165) with the starred circle gives the carrier plane, not the axis.
    EXPECT_EQ(classify(to_opns(zh) ^ basis::einf, Form::opns), Kind::plane);
  }
}

TEST(ControlGrasp, ErrorMotorDegenerateAxes) {
  const V ch(0.1, 0.2, 0.3), ct(0.3, -0.1, 0.2), n(0, -1, 0);
  // Parallel: (167) vanishes; pure translation.
  ErrorMotor e = error_motor(oriented_circle(ch, n, 0.03), oriented_circle(ct, n, 0.05));
  EXPECT_EQ(e.axes, AxisRelation::parallel);
  EXPECT_LT(error_motor_construction(oriented_circle(ch, n, 0.03), oriented_circle(ct, n, 0.05)).pi_th_opns.max_abs(), 1e-15);
  EXPECT_EQ(e.angle, 0.0);
  const V x(0.5, 0.5, 0.5);
  double y[3];
  apply_point(e.motor, x.data(), y);
  EXPECT_LT((V(y[0], y[1], y[2]) - (x + ct - ch)).norm(), 1e-14);
  // Antiparallel: theta = pi about an axis normal to n_h and to the translation.
  e = error_motor(oriented_circle(ch, n, 0.03), oriented_circle(ct, -n, 0.05));
  EXPECT_EQ(e.axes, AxisRelation::antiparallel);
  EXPECT_NEAR(e.angle, M_PI, 1e-15);
  EXPECT_NEAR(e.rotation_direction.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(e.rotation_direction.dot(ct - ch), 0.0, 1e-15);
  EXPECT_LT((rodrigues(e.rotation_direction, e.angle) * n + n).norm(), 1e-12);
  // Identical circles: no translation axis, no rotation, the identity motion.
  e = error_motor(oriented_circle(ch, n, 0.03), oriented_circle(ch, n, 0.03));
  EXPECT_TRUE(e.centers_coincide);
  EXPECT_EQ(e.axes, AxisRelation::parallel);
  apply_point(e.motor, x.data(), y);
  EXPECT_LT((V(y[0], y[1], y[2]) - x).norm(), 1e-15);
  // Same centre, antiparallel axes: the axis falls back to one normal to n_h.
  e = error_motor(oriented_circle(ch, n, 0.03), oriented_circle(ch, -n, 0.03));
  EXPECT_EQ(e.axes, AxisRelation::antiparallel);
  EXPECT_LT((rodrigues(e.rotation_direction, e.angle) * n + n).norm(), 1e-12);
  // Not circles: a clear error.
  EXPECT_THROW((void)error_motor(line(ch, n), oriented_circle(ct, n, 0.1)), std::invalid_argument);
  EXPECT_THROW((void)error_motor(circle_r2(ch, n, -0.01), oriented_circle(ct, n, 0.1)), std::invalid_argument);
  EXPECT_THROW((void)circle_frame(sphere(ch, 0.1)), std::invalid_argument);
  // A sum of two circles is a bivector but no blade s ^ pi.
  EXPECT_THROW((void)circle_frame(oriented_circle(ch, n, 0.1) + oriented_circle(ct, V(1, 0, 0), 0.2)), std::invalid_argument);
}

// A grasp target in the arm's workspace: a box standing on y = -0.05 s, grasped from above.
GraspingCircle box_target(double s, const V& base_centre) {
  const V c = base_centre * s;
  const double r = 0.03 * s;
  return grasping_circle(c + V(r, 0, 0), c + V(0, 0, r), c + V(-r, 0, 0), c + V(0.01 * s, 0.06 * s, 0.0));
}

TEST_P(ControlGraspScale, ControlStepIsTheIncrementalMotorAndIkHitsIt) {
  const double s = GetParam();
  const Arm5 arm = arm_at(s);
  const GraspController ctl(arm);
  const GraspingCircle g = box_target(s, V(0.24, -0.05, 0.05));
  const std::array<double, 5> q0{0.3, 0.2, 0.9, 0.1, 0.6};
  const GripperCircle zh = ctl.gripper_circle_at(q0, 0.03 * s);
  const GraspStep st = ctl.step(zh.z_h, g.z_t, q0);
  ASSERT_EQ(st.status, GraspStatus::moving);
  const ErrorMotor& e = st.error;
  // (170)-(172) against Rodrigues: the axis turns by Delta theta, the centre moves by Delta d.
  EXPECT_NEAR(st.delta_theta, std::min(0.5 * e.angle, 0.25) / std::pow(2.0, st.halvings), 1e-15);
  EXPECT_NEAR(st.delta_d, std::min(0.5 * e.distance, 0.1 * (arm.d1() + arm.d2() + arm.d3())) / std::pow(2.0, st.halvings), 1e-15 * s);
  EXPECT_LT((st.next.normal - rodrigues(e.rotation_direction, st.delta_theta) * e.axis_h).norm(), tol_dir(s));
  EXPECT_LT((st.next.center - (e.center_h + st.delta_d * e.translation_direction)).norm(), tol_len(s));
  // The new gripper circle is the arm's pose: fk(q) reaches its centre along its axis.
  const Eigen::Matrix4d T = st.pose;
  EXPECT_LT((T.block<3, 1>(0, 3) - st.next.center).norm(), tol_len(s));
  EXPECT_LT((T.block<3, 1>(0, 2) - st.next.normal).norm(), 1e-9);
  EXPECT_LT(st.distance_after, e.distance);
  EXPECT_LT(st.angle_after, e.angle);
}

TEST_P(ControlGraspScale, ClosedLoopConvergesFromRandomStartsWithinStepBound) {
  // N = 24 random starts (seeded by the test name).  Bound: 60 steps (grasp_controller.hpp:
  // 39 without shortened steps); never diverges: the distance and the angle never grow from
  // one step to the next.  Every joint jump above max_joint_step is flagged a reconfiguration.
  const double s = GetParam();
  const Arm5 arm = arm_at(s);
  const GraspController ctl(arm);
  const double rho = 0.03 * s;
  int converged = 0, max_steps = 0;
  for (int it = 0; it < 24; ++it) {
    const GraspingCircle g = box_target(s, V(uniform(0.18, 0.28), uniform(-0.08, 0.02), uniform(-0.1, 0.1)));
    std::array<double, 5> q0;
    for (int i = 0; i < 5; ++i) q0[i] = uniform(-1.0, 1.0) * std::min(1.2, arm.upper()[i]);
    q0[1] = uniform(-0.2, 0.8);
    q0[2] = uniform(0.3, 1.8);
    const GraspRun run = ctl.run(g.z_t, q0, rho, 60);
    ASSERT_EQ(run.status, GraspStatus::converged) << "start " << it << " after " << run.steps.size() << " steps";
    ++converged;
    max_steps = std::max<int>(max_steps, static_cast<int>(run.steps.size()) - 1);
    EXPECT_LE(static_cast<int>(run.steps.size()) - 1, 60);
    std::array<double, 5> prev = q0;
    for (const GraspStep& st : run.steps) {
      double jump = 0;
      for (int i = 0; i < 5; ++i) jump = std::max(jump, std::abs(st.q[i] - prev[i]));
      if (jump > ctl.gains().max_joint_step) EXPECT_TRUE(st.reconfiguration);
      prev = st.q;
    }
    for (std::size_t k = 1; k < run.steps.size(); ++k) {
      EXPECT_LE(run.steps[k].error.distance, run.steps[k - 1].error.distance + tol_len(s));
      EXPECT_LE(run.steps[k].error.angle, run.steps[k - 1].error.angle + 1e-12);
    }
    // Final pose (independent of the controller): fk reaches the grasping circle's centre
    // along its axis.
    double T[16];
    arm.fk(run.q.data(), T);
    EXPECT_LT((V(T[3], T[7], T[11]) - g.target.center).norm(), 1e-6 * (arm.d1() + arm.d2() + arm.d3()) * 1.0001);
    EXPECT_LT((V(T[2], T[6], T[10]) - g.target.normal).norm(), 1.0001e-6);
  }
  EXPECT_EQ(converged, 24);
  RecordProperty("max_steps", max_steps);
}

TEST(ControlGrasp, ClosedLoopFromAntiparallelAxesConverges) {
  // At home the tool points straight up (+e2); the grasping circle's axis points down:
  // theta = pi, (167) degenerate, the axis chosen normal to n_h and the translation.
  const Arm5 arm;
  const GraspController ctl(arm);
  const GraspingCircle g = box_target(1.0, V(0.24, -0.05, 0.05));
  for (const std::array<double, 5>& q0 : {std::array<double, 5>{0, 0, 0, 0, 0}, std::array<double, 5>{0.3, 0, 0, 0, 0}}) {
    const GripperCircle zh = ctl.gripper_circle_at(q0, 0.03);
    ASSERT_EQ(error_motor(zh.z_h, g.z_t).axes, AxisRelation::antiparallel);
    const GraspRun run = ctl.run(g.z_t, q0, 0.03, 60);
    EXPECT_EQ(run.status, GraspStatus::converged);
    double T[16];
    arm.fk(run.q.data(), T);
    EXPECT_LT((V(T[3], T[7], T[11]) - g.target.center).norm(), 1.0001e-6 * (arm.d1() + arm.d2() + arm.d3()));
    EXPECT_LT((V(T[2], T[6], T[10]) - g.target.normal).norm(), 1.0001e-6);
  }
}

TEST(ControlGrasp, ClosedLoopWithNoisyMarkersSettlesAtTheNoiseLevel) {
  // The gripper markers p_h, a, b as a stereo rig would see them: Gaussian noise of
  // sigma = 20 um per coordinate.  12 starts, 60 steps each.  Truth: the gripper circle of
  // the arm's actual fk (no noise) against the grasping circle.  Over the last 20 steps
  // the centre error stays below 3 sigma sqrt(3) and the axis error below 3 sigma sqrt(6) / rho
  // (measured worst: 1.2 sigma sqrt(3) and 1.3 sigma sqrt(6) / rho).
  const Arm5 arm;
  const GraspController ctl(arm);
  const double rho = 0.03, sigma = 2e-5;
  std::normal_distribution<double> noise(0.0, sigma);
  auto& g = cgakin::test::rng();
  for (int it = 0; it < 12; ++it) {
    const GraspingCircle target = box_target(1.0, V(uniform(0.18, 0.28), uniform(-0.08, 0.02), uniform(-0.1, 0.1)));
    std::array<double, 5> q{uniform(-1, 1), uniform(-0.2, 0.8), uniform(0.3, 1.8), uniform(-1, 1), uniform(-1, 1)};
    double worst_d = 0, worst_a = 0;
    for (int k = 0; k < 60; ++k) {
      double T[16];
      arm.fk(q.data(), T);
      const V p(T[3], T[7], T[11]), x(T[0], T[4], T[8]), y(T[1], T[5], T[9]), z(T[2], T[6], T[10]);
      const V n1(noise(g), noise(g), noise(g)), n2(noise(g), noise(g), noise(g)), n3(noise(g), noise(g), noise(g));
      const GripperCircle seen = gripper_circle(p + n1, p + rho * x + n2, p + rho * y + n3, rho);
      const GraspStep st = ctl.step(seen.z_h, target.z_t, q);
      ASSERT_NE(st.status, GraspStatus::unreachable) << "start " << it << " step " << k;
      q = st.q;
      if (k >= 40) {
        arm.fk(q.data(), T);
        worst_d = std::max(worst_d, (V(T[3], T[7], T[11]) - target.target.center).norm());
        worst_a = std::max(worst_a, std::acos(std::clamp(V(T[2], T[6], T[10]).dot(target.target.normal), -1.0, 1.0)));
      }
    }
    EXPECT_LT(worst_d, 3 * sigma * std::sqrt(3.0)) << "start " << it;
    EXPECT_LT(worst_a, 3 * sigma * std::sqrt(6.0) / rho) << "start " << it;
  }
}

TEST(ControlGrasp, ControllerRejectsBadGainsAndReportsUnreachable) {
  const Arm5 arm;
  GraspGains g;
  g.rotation_gain = 1.5;
  EXPECT_THROW(GraspController(arm, g), std::invalid_argument);
  g = GraspGains{};
  g.tol_angle = 0.0;
  EXPECT_THROW(GraspController(arm, g), std::invalid_argument);
  const GraspController ctl(arm);
  const std::array<double, 5> q0{0.3, 0.2, 0.9, 0.1, 0.6};
  const GripperCircle zh = ctl.gripper_circle_at(q0, 0.03);
  // A target 2 m away: the loop moves to the edge of the workspace (shortened steps), then
  // reports unreachable without moving, never converged.
  const Multivector far = oriented_circle(V(2.0, 0.0, 0.0), V(0, -1, 0), 0.03);
  const GraspRun run = ctl.run(far, q0, 0.03, 60);
  ASSERT_EQ(run.status, GraspStatus::unreachable);
  const GraspStep& last = run.steps.back();
  EXPECT_EQ(last.status, GraspStatus::unreachable);
  const std::array<double, 5> before = run.steps.size() > 1 ? run.steps[run.steps.size() - 2].q : q0;
  EXPECT_EQ(last.q, before);  // no motion on an unreachable step
  // Independent check that the next commanded circle is out of reach: even the shortest step
  // (halved max_halvings times) has no IK branch within the limits.
  const ErrorMotor e = last.error;
  const double dd = std::min(0.5 * e.distance, ctl.max_translation_step()) / 64.0;
  const double dth = std::min(0.5 * e.angle, 0.25) / 64.0;
  const V c = e.center_h + dd * e.translation_direction;
  const V n = e.angle > 0 ? V(rodrigues(e.rotation_direction, dth) * e.axis_h) : e.axis_h;
  Arm5Result r;
  arm.ik_direction(c, n, r, false);
  int within = 0;
  for (int k = 0; k < r.count; ++k) within += r.within_limits[k];
  EXPECT_EQ(within, 0);
  // Already there: converged, no motion.
  const GraspStep done = ctl.step(zh.z_h, zh.z_h, q0);
  EXPECT_EQ(done.status, GraspStatus::converged);
  EXPECT_EQ(done.q, q0);
  EXPECT_THROW((void)ctl.step(zh.z_h, zh.z_h, {NAN, 0, 0, 0, 0}), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Scales, ControlGraspScale, ::testing::Values(1.0, 1000.0),
                         [](const auto& info) { return info.param == 1.0 ? "metres" : "millimetres"; });

}  // namespace
