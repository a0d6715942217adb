// VisualServo against independent truths: the SE(3) exponential in closed form (Rodrigues), finite
// differences of projected features after forward kinematics, the paper's visual Jacobian (113), closed
// loops that reach the desired pose.  ViSP itself is the oracle in tests/visp/.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cgakin/control/visual_jacobian.hpp"
#include "cgakin/control/visual_servo.hpp"
#include "cgakin/kinematics/dh.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"

using namespace cgakin;
using Vec6 = Eigen::Matrix<double, 6, 1>;

namespace {

Chain ur5(double scale = 1.0, double limit = 2 * M_PI) {
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0}, d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double al[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  std::vector<DHRow> rows;
  for (int i = 0; i < 6; ++i) {
    DHRow r;
    r.a = scale * a[i], r.d = scale * d[i], r.alpha = al[i], r.lower = -limit, r.upper = limit;
    rows.push_back(r);
  }
  return chain_from_dh(rows);
}

// x_cam = R x + t as a motor, from roll-pitch-yaw and a translation.
Motor pose(double rx, double ry, double rz, double tx, double ty, double tz) {
  return kin::motor_from_rpy_xyz(Eigen::Vector3d(rx, ry, rz), Eigen::Vector3d(tx, ty, tz));
}

// Closed-form SE(3) exponential of the twist (v, w) for unit time: R by Rodrigues, t = V v.
void se3_exp(const Vec6& xi, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  const Eigen::Vector3d v = xi.head<3>(), w = xi.tail<3>();
  const double th = w.norm();
  Eigen::Matrix3d W;
  W << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  const double A = std::sin(th) / th, B = (1 - std::cos(th)) / (th * th), C = (th - std::sin(th)) / (th * th * th);
  R = Eigen::Matrix3d::Identity() + A * W + B * W * W;
  t = (Eigen::Matrix3d::Identity() + B * W + C * W * W) * v;
}

// The normalized image points of world points seen by the world -> camera motor C.
std::vector<double> project(const Motor& C, const std::vector<Eigen::Vector3d>& X, std::vector<double>* Z = nullptr) {
  std::vector<double> s;
  if (Z) Z->clear();
  for (const auto& x : X) {
    const Eigen::Vector3d c = apply_point(C, x);
    s.push_back(c[0] / c[2]);
    s.push_back(c[1] / c[2]);
    if (Z) Z->push_back(c[2]);
  }
  return s;
}

std::vector<Eigen::Vector3d> square(double half, const Eigen::Vector3d& centre) {
  return {centre + Eigen::Vector3d(-half, -half, 0), centre + Eigen::Vector3d(half, -half, 0),
          centre + Eigen::Vector3d(half, half, 0), centre + Eigen::Vector3d(-half, half, 0)};
}

}  // namespace

TEST(VisualServoTwist, MotorOfTwistIsTheClosedFormExponential) {
  std::mt19937_64 gen(7);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    Vec6 xi;
    for (int i = 0; i < 6; ++i) xi[i] = N(gen);
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    se3_exp(xi, R, t);
    const Motor M = twist_motor(xi);
    const Eigen::Vector3d x(N(gen), N(gen), N(gen));
    EXPECT_LT((apply_point(M, x) - (R * x + t)).norm(), 1e-12 * (1 + x.norm() + t.norm()));
    if (xi.tail<3>().norm() < M_PI) {
      EXPECT_LT((motor_twist(M) - xi).norm(), 1e-11) << k;
      Motor minus = M;  // the same motion: the same (shortest) screw
      for (double& c : minus.c) c = -c;
      EXPECT_LT((motor_twist(minus) - xi).norm(), 1e-11) << k;
    }
  }
}

TEST(VisualServoFree, InteractionPredictsTheFeatureMotion) {
  // s(t + h) - s(t) = h L v for the camera moved by exp(v h): the camera twist is in the camera frame.
  const Motor C = pose(0.1, -0.2, 0.3, 0.05, -0.02, 1.2);
  const auto X = square(0.1, Eigen::Vector3d(0.02, 0.01, 0.0));
  std::vector<double> Z, Zd;
  const auto s = project(C, X, &Z);
  const auto sd = project(pose(0, 0, 0, 0, 0, 0.8), X, &Zd);
  const VisualServo servo = VisualServo::free_camera();
  VisualServoData data = servo.make_data(4);
  servo.ibvs(nullptr, 0, s.data(), Z.data(), sd.data(), Zd.data(), 4, nullptr, nullptr, 0.01, data);
  ASSERT_EQ(data.status, ServoStatus::tracking);
  const Vec6 v = data.rates;
  const double h = 1e-6;
  // camera pose after h: wMc <- wMc exp(v h), so C <- exp(-v h) C
  const auto s2 = project(twist_motor(-h * v) * C, X);
  for (int r = 0; r < 8; ++r) {
    const double fd = (s2[r] - s[r]) / h, pred = data.interaction.row(r).dot(v);
    EXPECT_NEAR(fd, pred, 1e-5 * (1 + std::abs(pred))) << r;
  }
}

TEST(VisualServoFree, EveryInteractionChoiceReachesTheDesiredPose) {
  const auto X = square(0.1, Eigen::Vector3d::Zero());
  const Motor Cd = pose(0, 0, 0, 0, 0, 0.75);
  std::vector<double> Zd;
  const auto sd = project(Cd, X, &Zd);
  for (auto choice : {InteractionChoice::current, InteractionChoice::desired, InteractionChoice::mean}) {
    VisualServoOptions o;
    o.gain = 0.5;
    o.interaction = choice;
    const VisualServo servo = VisualServo::free_camera(o);
    VisualServoData data = servo.make_data(4);
    Motor C = pose(0.17, -0.17, 0.87, 0.15, -0.1, 1.0);
    const double dt = 0.1;
    for (int it = 0; it < 400; ++it) {
      std::vector<double> Z;
      const auto s = project(C, X, &Z);
      servo.ibvs(nullptr, 0, s.data(), Z.data(), sd.data(), Zd.data(), 4, nullptr, nullptr, dt, data);
      C = twist_motor(-dt * Vec6(data.rates)) * C;
    }
    EXPECT_LT(data.error_norm, 1e-8) << to_string(choice);
    // the features fix the pose: the camera is where the desired view was taken
    EXPECT_LT((motor_translation(C * Cd.reverse())).norm(), 1e-6) << to_string(choice);
  }
}

TEST(VisualServoChain, EyeInHandJacobianIsTheFeaturesFiniteDifference) {
  for (double scale : {1.0, 1000.0}) {
    const Chain chain = ur5(scale);
    const Motor cam_in_tip = pose(0.02, -0.03, 0.1, 0.01 * scale, 0.02 * scale, 0.05 * scale);
    const VisualServo servo = VisualServo::eye_in_hand(chain, cam_in_tip);
    const double q[6] = {0.3, -1.2, 1.4, -1.5, -1.4, 0.2};
    const Motor C = servo.camera_pose(q, 6);
    // points 0.4 in front of the camera
    std::vector<Eigen::Vector3d> X;
    const Motor Ci = C.reverse();
    for (auto p : {Eigen::Vector3d(-0.05, -0.04, 0.4), Eigen::Vector3d(0.06, -0.05, 0.45),
                   Eigen::Vector3d(0.05, 0.07, 0.38), Eigen::Vector3d(-0.04, 0.05, 0.42)})
      X.push_back(apply_point(Ci, Eigen::Vector3d(scale * p)));
    std::vector<double> Z;
    const auto s = project(C, X, &Z);
    VisualServoData data = servo.make_data(4);
    servo.ibvs(q, 6, s.data(), Z.data(), s.data(), Z.data(), 4, nullptr, nullptr, 0.01, data);
    const double h = 1e-7;
    for (int j = 0; j < 6; ++j) {
      double qp[6], qm[6];
      std::copy(q, q + 6, qp), std::copy(q, q + 6, qm);
      qp[j] += h, qm[j] -= h;
      const auto sp = project(servo.camera_pose(qp, 6), X), sm = project(servo.camera_pose(qm, 6), X);
      for (int r = 0; r < 8; ++r)
        EXPECT_NEAR((sp[r] - sm[r]) / (2 * h), data.jacobian(r, j), 1e-6 * (1 + std::abs(data.jacobian(r, j))))
            << "scale " << scale << " row " << r << " joint " << j;
    }
    // the same as the paper's visual Jacobian (113) of a camera with K = I
    ChainData cd(chain);
    double R[9];
    kin::motor_rotation(cam_in_tip, R);
    const Camera cam(cv::Matx33d::eye(), {}, cv::Matx33d(R), motor_translation(cam_in_tip));
    for (int i = 0; i < 4; ++i) {
      double J[12];
      visual_jacobian(cam, chain, cd, q, 6, X[i], VisualCase::eye_in_hand, J);
      for (int r = 0; r < 2; ++r)
        for (int j = 0; j < 6; ++j)
          EXPECT_NEAR(J[r * 6 + j], data.jacobian(2 * i + r, j), 1e-9 * (1 + std::abs(J[r * 6 + j])));
    }
  }
}

TEST(VisualServoChain, EyeToHandJacobianIsTheFeaturesFiniteDifference) {
  const Chain chain = ur5();
  const Motor cam = pose(M_PI, 0.0, 0.0, 0.1, 0.2, 1.5);  // looking down at the arm
  const VisualServo servo = VisualServo::eye_to_hand(chain, cam);
  const double q[6] = {0.3, -1.2, 1.4, -1.5, -1.4, 0.2};
  const std::vector<Eigen::Vector3d> Xtip = square(0.05, Eigen::Vector3d(0, 0, 0.02));
  auto world = [&](const double* qq) {
    const Motor T = tip_motor(chain, qq, 6);
    std::vector<Eigen::Vector3d> X;
    for (const auto& p : Xtip) X.push_back(apply_point(T, p));
    return X;
  };
  std::vector<double> Z;
  const auto s = project(cam, world(q), &Z);
  VisualServoData data = servo.make_data(4);
  servo.ibvs(q, 6, s.data(), Z.data(), s.data(), Z.data(), 4, nullptr, nullptr, 0.01, data);
  const double h = 1e-7;
  for (int j = 0; j < 6; ++j) {
    double qp[6], qm[6];
    std::copy(q, q + 6, qp), std::copy(q, q + 6, qm);
    qp[j] += h, qm[j] -= h;
    const auto sp = project(cam, world(qp)), sm = project(cam, world(qm));
    for (int r = 0; r < 8; ++r)
      EXPECT_NEAR((sp[r] - sm[r]) / (2 * h), data.jacobian(r, j), 1e-6 * (1 + std::abs(data.jacobian(r, j))));
  }
}

TEST(VisualServoPbvs, FreeCameraMovesAlongOneScrewToTheGoal) {
  const Motor target_d = pose(0, 0, 0, 0, 0, 0.6);       // object -> desired camera
  const Motor target = pose(0.3, -0.2, 1.0, 0.1, 0.05, 0.9);  // object -> current camera
  const VisualServo servo = VisualServo::free_camera();
  VisualServoData data = servo.make_data(0);
  Motor C = target;  // world = object frame: C is the camera's world -> camera motor
  const double dt = 0.1;
  servo.pbvs(nullptr, 0, C, target_d, nullptr, dt, data);
  const Vec6 xi0 = data.error;
  for (int it = 0; it < 600; ++it) {
    servo.pbvs(nullptr, 0, C, target_d, nullptr, dt, data);
    // the error keeps its screw: xi(t) parallel to xi(0)
    if (data.error_norm > 1e-6 * xi0.norm())
      EXPECT_LT((data.error.normalized() - xi0.normalized()).norm(), 1e-8) << it;
    if (data.error_norm < 1e-12) break;
    C = twist_motor(-dt * Vec6(data.rates)) * C;
  }
  EXPECT_LT((motor_twist(target_d * C.reverse())).norm(), 1e-10);
}

TEST(VisualServoPbvs, EyeInHandJointsReachTheDesiredCameraPose) {
  const Chain chain = ur5();
  const Motor cam_in_tip = pose(0, 0, 0, 0, 0, 0.05);
  const VisualServo servo = VisualServo::eye_in_hand(chain, cam_in_tip);
  double q[6] = {0.3, -1.2, 1.4, -1.5, -1.4, 0.2};
  const double qd[6] = {0.4, -1.1, 1.3, -1.4, -1.5, 0.4};
  const Motor object = pose(0.1, 0.2, 0.3, 0.4, 0.1, 0.2);  // object -> world
  const Motor target_d = servo.camera_pose(qd, 6) * object;
  VisualServoData data = servo.make_data(0);
  const double dt = 0.1;
  for (int it = 0; it < 800; ++it) {
    servo.pbvs(q, 6, servo.camera_pose(q, 6) * object, target_d, nullptr, dt, data);
    for (int j = 0; j < 6; ++j) q[j] += dt * data.rates[j];
  }
  EXPECT_LT(data.error_norm, 1e-10);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(q[j], qd[j], 1e-9);
}

TEST(VisualServoLimits, StatusesOfLostSaturatedAndLimited) {
  const auto X = square(0.1, Eigen::Vector3d::Zero());
  std::vector<double> Z, Zd;
  const auto s = project(pose(0.1, 0.1, 0.5, 0.1, 0.0, 1.0), X, &Z);
  const auto sd = project(pose(0, 0, 0, 0, 0, 0.75), X, &Zd);
  const unsigned char two[4] = {1, 0, 1, 0};
  VisualServoOptions o;
  o.max_rate = {0.01, 0.01, 0.01, 0.01, 0.01, 0.01};
  const VisualServo servo = VisualServo::free_camera(o);
  VisualServoData data = servo.make_data(4);
  servo.ibvs(nullptr, 0, s.data(), Z.data(), sd.data(), Zd.data(), 4, two, nullptr, 0.1, data);
  EXPECT_EQ(data.status, ServoStatus::lost_features);
  EXPECT_EQ(data.rates.norm(), 0.0);
  EXPECT_TRUE(std::isnan(data.error[2]));
  servo.ibvs(nullptr, 0, s.data(), Z.data(), sd.data(), Zd.data(), 4, nullptr, nullptr, 0.1, data);
  EXPECT_EQ(data.status, ServoStatus::saturated);
  EXPECT_NEAR(data.rates.cwiseAbs().maxCoeff(), 0.01, 1e-15);
  // a joint next to its limit (|q| <= 1) asked to move beyond it stops at the limit
  const Chain chain = ur5(1.0, 1.0);
  const VisualServo arm = VisualServo::eye_in_hand(chain, pose(0, 0, 0, 0, 0, 0.05));
  VisualServoData ad = arm.make_data(0);
  const double q[6] = {0.99, -0.9, 0.8, -0.7, -0.6, 0.2};
  const double qd[6] = {1.3, -0.9, 0.8, -0.7, -0.6, 0.2};
  const Motor object = pose(0.1, 0.2, 0.3, 0.4, 0.1, 0.2);
  arm.pbvs(q, 6, arm.camera_pose(q, 6) * object, arm.camera_pose(qd, 6) * object, nullptr, 1.0, ad);
  EXPECT_TRUE(ad.limited);
  EXPECT_EQ(ad.status, ServoStatus::limited);
  EXPECT_NEAR(q[0] + 1.0 * ad.rates[0], 1.0, 1e-12);
}

TEST(VisualServoLimits, LimitAvoidanceActsInTheNullSpaceOfTheTask) {
  // Two points (4 rows) leave the 6-DOF arm a 2-D null space.
  const Chain chain = ur5();
  VisualServoOptions o;
  o.limit_avoidance_gain = 1.0;
  o.min_points = 2;
  o.limit_avoidance_band = 0.45;  // the band [-2pi + 0.45 * 4pi, 2pi - 0.45 * 4pi] = [-0.63, 0.63]
  const VisualServo servo = VisualServo::eye_in_hand(chain, pose(0, 0, 0, 0, 0, 0.05), o);
  VisualServoOptions o0 = o;
  o0.limit_avoidance_gain = 0.0;
  const VisualServo plain = VisualServo::eye_in_hand(chain, pose(0, 0, 0, 0, 0, 0.05), o0);
  const double q[6] = {2.0, -1.2, 1.4, -1.5, -1.4, 0.2};  // q1 beyond 2pi - 0.45 * 4pi = 0.628
  const Motor C = servo.camera_pose(q, 6), Ci = C.reverse();
  const std::vector<Eigen::Vector3d> X = {apply_point(Ci, Eigen::Vector3d(-0.05, 0.0, 0.4)),
                                          apply_point(Ci, Eigen::Vector3d(0.05, 0.0, 0.4))};
  std::vector<double> Z;
  const auto s = project(C, X, &Z);
  std::vector<double> sd = s;
  sd[0] += 0.01, sd[3] -= 0.01;
  VisualServoData a = servo.make_data(2), b = plain.make_data(2);
  servo.ibvs(q, 6, s.data(), Z.data(), sd.data(), Z.data(), 2, nullptr, nullptr, 0.01, a);
  plain.ibvs(q, 6, s.data(), Z.data(), sd.data(), Z.data(), 2, nullptr, nullptr, 0.01, b);
  // the same feature motion, but joint 1 pushed back into its band
  EXPECT_LT((a.jacobian * a.rates - b.jacobian * b.rates).norm(), 1e-10);
  EXPECT_LT(a.rates[0], b.rates[0]);
}

TEST(VisualServoBadInput, NamesTheValue) {
  VisualServoOptions o;
  o.gain = -1;
  EXPECT_THROW(VisualServo::free_camera(o), std::invalid_argument);
  o = {};
  o.max_rate = {1, 2};
  EXPECT_THROW(VisualServo::free_camera(o), std::invalid_argument);
  const VisualServo servo = VisualServo::free_camera();
  VisualServoData d = servo.make_data(1);
  const double s[2] = {0, 0}, Z[1] = {-1}, Zok[1] = {1};
  EXPECT_THROW(servo.ibvs(nullptr, 0, s, Z, s, Zok, 1, nullptr, nullptr, 0.1, d), std::invalid_argument);
  EXPECT_THROW(servo.ibvs(nullptr, 0, s, Zok, s, Zok, 1, nullptr, nullptr, 0.0, d), std::invalid_argument);
  const double q[1] = {0};
  EXPECT_THROW(servo.ibvs(q, 1, s, Zok, s, Zok, 1, nullptr, nullptr, 0.1, d), std::invalid_argument);
  Motor bad = Motor::identity();
  bad.c[0] = 2.0;
  EXPECT_THROW(VisualServo::eye_in_hand(ur5(), bad), std::invalid_argument);
}
