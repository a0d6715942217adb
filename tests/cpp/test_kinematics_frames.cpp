// Kinematics frames: the line convention (Table I, eq 57, eq 127), the six-
// coordinate line transform (eq 71) and motor <-> matrix conversions, each
// against an independent truth (Rodrigues' formula, the 32-blade sandwich).
#include <cmath>
#include <vector>

#include "cgakin/kinematics/chain.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"
#include "test_support.hpp"

using namespace cgakin;
using namespace cgakin::kin;
using cgakin::test::uniform;

namespace {

void random_unit(double n[3]) {
  double s = 0;
  do {
    for (int i = 0; i < 3; ++i) n[i] = uniform();
    s = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  } while (s < 0.1);
  for (int i = 0; i < 3; ++i) n[i] /= s;
}

/// Rodrigues: rotate v by angle about the unit axis n.
void rodrigues(const double n[3], double angle, const double v[3], double out[3]) {
  const double c = std::cos(angle), s = std::sin(angle);
  const double d = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
  const double x[3] = {n[1] * v[2] - n[2] * v[1], n[2] * v[0] - n[0] * v[2], n[0] * v[1] - n[1] * v[0]};
  for (int i = 0; i < 3; ++i) out[i] = v[i] * c + x[i] * s + n[i] * d * (1 - c);
}

}  // namespace

TEST(KinematicsFrames, RevoluteLineTurnsByPlusQRightHanded) {
  for (int trial = 0; trial < 200; ++trial) {
    double n[3], p[3], x[3];
    random_unit(n);
    for (int i = 0; i < 3; ++i) p[i] = uniform(-2, 2), x[i] = uniform(-2, 2);
    const double q = uniform(-3, 3);
    const LineBivector L = line_bivector(test::v3(p), test::v3(n));
    double got[3], rel[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]}, want[3];
    apply_point(motor_exp(L, q), x, got);
    rodrigues(n, q, rel, want);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i] + p[i], 1e-12);
    // The same through the generic Multivector sandwich of up(x).
    double down_x[3];
    down(apply(motor_exp(L, q).to_multivector(), up(x[0], x[1], x[2])), down_x);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(down_x[i], want[i] + p[i], 1e-11);
  }
}

TEST(KinematicsFrames, LineThroughPointIsTableIForm) {
  // Table I: L = n I_E - einf m I_E ... here built by translating n I_E to p
  // with the generic sandwich, independent of line_bivector's closed form.
  for (int trial = 0; trial < 50; ++trial) {
    double n[3], p[3];
    random_unit(n);
    for (int i = 0; i < 3; ++i) p[i] = uniform(-2, 2);
    const Multivector nv = n[0] * basis::e1 + n[1] * basis::e2 + n[2] * basis::e3;
    const Multivector IE = basis::e1 * basis::e2 * basis::e3;
    const Multivector T = translator(test::v3(p)).to_multivector();
    const Multivector want = apply(T, nv * IE);
    test::expect_close(line_bivector(test::v3(p), test::v3(n)).to_bivector().to_multivector(), want, 1e-12);
  }
}

TEST(KinematicsFrames, PrismaticLineAtInfinityTranslatesByPlusQ) {
  for (int trial = 0; trial < 50; ++trial) {
    double d[3], x[3], got[3];
    random_unit(d);
    for (int i = 0; i < 3; ++i) x[i] = uniform(-2, 2);
    const double q = uniform(-2, 2);
    apply_point(motor_exp(line_at_infinity(test::v3(d)), q), x, got);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], x[i] + q * d[i], 1e-13);
  }
  // eq 127: L3 = e1 einf translates along e1.
  const double e1d[3] = {1, 0, 0};
  test::expect_close(line_at_infinity(test::v3(e1d)).to_bivector().to_multivector(), basis::e1 * basis::einf, 0);
}

TEST(KinematicsFrames, JointMotorClosedFormEqualsExp) {
  for (int trial = 0; trial < 100; ++trial) {
    double n[3], p[3];
    random_unit(n);
    for (int i = 0; i < 3; ++i) p[i] = uniform(-2, 2);
    const double q = uniform(-6, 6);
    const Motor a = joint_motor(line_bivector(test::v3(p), test::v3(n)), false, q), b = motor_exp(line_bivector(test::v3(p), test::v3(n)), q);
    const Motor c = joint_motor(line_at_infinity(test::v3(n)), true, q), d = motor_exp(line_at_infinity(test::v3(n)), q);
    for (int k = 0; k < 8; ++k) { EXPECT_NEAR(a.c[k], b.c[k], 1e-13); EXPECT_NEAR(c.c[k], d.c[k], 1e-13); }
  }
}

TEST(KinematicsFrames, TransformLineEqualsSandwich) {
  for (int trial = 0; trial < 200; ++trial) {
    const Motor M = test::random_motor();
    const LineBivector L = test::random_screw();  // any screw, not only lines
    const Bivector want = apply(M, L.to_bivector());
    const Bivector got = transform_line(M, L).to_bivector();
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(got.c[k], want.c[k], 1e-12);
  }
}

TEST(KinematicsFrames, MatrixOfMotorActsLikeSandwich) {
  for (int trial = 0; trial < 200; ++trial) {
    const Motor M = test::random_motor();
    double T[16], x[3], want[3];
    motor_to_matrix(M, T);
    for (int i = 0; i < 3; ++i) x[i] = uniform(-2, 2);
    down(apply(M.to_multivector(), up(x[0], x[1], x[2])), want);
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(T[4 * r] * x[0] + T[4 * r + 1] * x[1] + T[4 * r + 2] * x[2] + T[4 * r + 3], want[r], 1e-11);
    EXPECT_EQ(T[15], 1.0);
    // Round trip, up to the double cover M ~ -M.
    const Motor back = motor_from_matrix(T);
    const double sign = back.c[0] * M.c[0] + back.c[1] * M.c[1] + back.c[2] * M.c[2] + back.c[3] * M.c[3] < 0 ? -1 : 1;
    for (int k = 0; k < 8; ++k) EXPECT_NEAR(sign * back.c[k], M.c[k], 1e-12);
  }
  const double bad[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
  EXPECT_THROW((void)motor_from_matrix(bad), std::invalid_argument);
  const double mirror[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1};
  EXPECT_THROW((void)motor_from_matrix(mirror), std::invalid_argument);
}

TEST(KinematicsFrames, RpyIsZYXFixedAxes) {
  for (int trial = 0; trial < 50; ++trial) {
    const double rpy[3] = {uniform(-3, 3), uniform(-1.5, 1.5), uniform(-3, 3)}, xyz[3] = {uniform(), uniform(), uniform()};
    double T[16];
    motor_to_matrix(motor_from_rpy_xyz(test::v3(rpy), test::v3(xyz)), T);
    const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]), cp = std::cos(rpy[1]), sp = std::sin(rpy[1]),
                 cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
    // Rz(y) Ry(p) Rx(r), written out (URDF spec).
    const double R[9] = {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
                         sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
                         -sp,     cp * sr,                cp * cr};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(T[4 * r + c], R[3 * r + c], 1e-13);
      EXPECT_NEAR(T[4 * r + 3], xyz[r], 1e-13);
    }
  }
}

TEST(KinematicsFrames, PointVelocityIsLeftContractionEq72) {
  // eq (72): dx'/dq = x' . L' -- the Euclidean part of the 32-blade left
  // contraction of up(x) with the line equals n x x + m.
  for (int trial = 0; trial < 100; ++trial) {
    const LineBivector L = test::random_screw();
    double x[3];
    for (int i = 0; i < 3; ++i) x[i] = uniform(-2, 2);
    const Eigen::Vector3d v = point_velocity(L, test::v3(x));
    const Multivector c = up(x[0], x[1], x[2]) | L.to_bivector().to_multivector();
    EXPECT_NEAR(c[blade::e1], v[0], 1e-12);
    EXPECT_NEAR(c[blade::e2], v[1], 1e-12);
    EXPECT_NEAR(c[blade::e3], v[2], 1e-12);
    // and it is the derivative of the motion: central difference of exp(-q/2 L) x.
    const double h = 1e-6;
    double xp[3], xm[3];
    apply_point(motor_exp(L, h), x, xp);
    apply_point(motor_exp(L, -h), x, xm);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR((xp[i] - xm[i]) / (2 * h), v[i], 1e-8);
  }
}

TEST(KinematicsFrames, HalfAngleSincosMatchesLibm) {
  std::vector<double> q;
  for (int i = 0; i < 4000; ++i) q.push_back(uniform(-20, 20));
  for (double v : {0.0, -0.0, 1e-300, 3.14159265358979, 6.28318530717959, -12.566370614359172, 1e5, -3e5, 1e12})
    q.push_back(v);
  std::vector<double> s(q.size()), c(q.size());
  half_angle_sincos(q.data(), q.size(), s.data(), c.data());
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_NEAR(s[i], std::sin(0.5 * q[i]), 4e-16) << q[i];
    EXPECT_NEAR(c[i], std::cos(0.5 * q[i]), 4e-16) << q[i];
  }
}
