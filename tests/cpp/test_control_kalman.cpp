// The constant-velocity Kalman filter (cgakin/control/kalman.hpp) against
// independent truths: the steady-state gains of the continuous white-noise-
// acceleration model in closed form (from its Riccati relations, derived below), a
// dense Eigen Kalman filter (2 x 2 matrices F, Q, H), the two-point start's
// covariance derived by hand, noise-free constant-velocity targets, and the
// chi-square mean of the normalized innovation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "cgakin/control/kalman.hpp"
#include "test_support.hpp"

namespace cgakin {
namespace {

using test::uniform;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The steady-state (alpha, beta) of the CV filter with Q = q [T^3/3 T^2/2; T^2/2 T]
/// in closed form.  With the prior P, alpha = p11 / s, beta = T p12 / s, s = p11 + r^2,
/// the algebraic Riccati equation P = F (I - K H) P F^T + Q reduces (by hand, entry by
/// entry) to
///   beta^2 / (1 - alpha) = lambda^2 = q T^3 / r^2            (the 22 entry)
///   alpha^2 - 2 beta + alpha beta + beta^2 / 6 = 0           (the 11 and 12 entries)
/// -- the continuous-model analogue of Kalata's tracking-index relations.  With
/// u = sqrt(1 - alpha), beta = lambda u, the second is the palindromic quartic
///   u^4 - lambda u^3 + (lambda^2 / 6 - 2) u^2 - lambda u + 1 = 0,
/// which w = u + 1/u turns into w^2 - lambda w + lambda^2 / 6 - 4 = 0: the stable root
///   w = (lambda + sqrt(lambda^2 / 3 + 16)) / 2,  u = (w - sqrt(w^2 - 4)) / 2 (u < 1),
/// alpha = 1 - u^2, beta = lambda u (beta -> 3 - sqrt 3 as lambda -> inf).
void steady_gains(double lambda, double& alpha, double& beta) {
  const double w = 0.5 * (lambda + std::sqrt(lambda * lambda / 3.0 + 16.0));
  const double u = 0.5 * (w - std::sqrt(w * w - 4.0));
  alpha = 1.0 - u * u;
  beta = lambda * u;
}

TEST(ControlKalman, SteadyStateGainsMatchTheRiccatiRelations) {
  // lambda = sqrt(q T^3) / r from 0.02 (heavy smoothing) to 500 (nearly raw), in metres
  // and millimetres (q scales by 1e6, r by 1e3: the same lambda, the same gains).
  for (const double scale : {1.0, 1000.0}) {
    for (const double lambda : {0.02, 0.2, 1.0, 5.0, 50.0, 500.0}) {
      const double T = 0.04, r = 0.002 * scale, q = (lambda * r) * (lambda * r) / (T * T * T);
      ConstantVelocityKalman kf(3, q, r);
      Eigen::VectorXd z(3);
      for (int k = 0; k < 4000; ++k) {
        z << std::sin(0.1 * k), 1.0, -2.0 * k;  // the covariance does not depend on the data
        kf.step(T, &z);
      }
      kf.predict(T);
      double alpha, beta;
      steady_gains(lambda, alpha, beta);
      // the closed form solves both relations
      EXPECT_NEAR(beta * beta / (1 - alpha), lambda * lambda, 1e-9 * lambda * lambda);
      EXPECT_NEAR(alpha * alpha - 2 * beta + alpha * beta + beta * beta / 6, 0.0, 1e-12);
      for (int i = 0; i < 3; ++i) {
        const Eigen::Matrix2d P = kf.covariance(i);
        const double s = P(0, 0) + r * r;
        EXPECT_NEAR(P(0, 0) / s, alpha, 1e-9) << "lambda " << lambda;
        EXPECT_NEAR(T * P(0, 1) / s, beta, 1e-9) << "lambda " << lambda;
      }
    }
  }
  // The limit lambda -> inf (measurements without noise): alpha -> 1, beta -> 3 - sqrt(3).
  double a, b;
  steady_gains(1e5, a, b);
  EXPECT_NEAR(b, 3.0 - std::sqrt(3.0), 1e-4);
}

/// A dense Kalman filter with Eigen matrices, one dimension: the truth for the
/// filter's scalar recursions.
struct DenseKalman {
  Eigen::Vector2d x;
  Eigen::Matrix2d P;
  double q, r;
  void predict(double T) {
    Eigen::Matrix2d F;
    F << 1, T, 0, 1;
    Eigen::Matrix2d Q;
    Q << T * T * T / 3, T * T / 2, T * T / 2, T;
    x = F * x;
    P = F * P * F.transpose() + q * Q;
  }
  void update(double z) {
    const Eigen::RowVector2d H(1, 0);
    const double S = (H * P * H.transpose())(0, 0) + r * r;
    const Eigen::Vector2d K = P * H.transpose() / S;
    x += K * (z - x[0]);
    // Joseph form: a different formula from the filter's
    const Eigen::Matrix2d A = Eigen::Matrix2d::Identity() - K * H;
    P = A * P * A.transpose() + r * r * K * K.transpose();
  }
};

TEST(ControlKalman, EstimateAndCovarianceEqualADenseKalmanFilter) {
  // Per-dimension q and r, random steps, 30 % missing measurements, a finite initial
  // velocity std (the ordinary filter from the first measurement).
  const int m = 4;
  Eigen::VectorXd q(m), r(m);
  q << 0.5, 3.0, 0.0, 40.0;
  r << 0.01, 0.003, 0.05, 0.2;
  const double s0 = 2.0;
  ConstantVelocityKalman kf(q, r, s0);
  std::vector<DenseKalman> dense(m);
  Eigen::VectorXd z(m);
  for (int i = 0; i < m; ++i) z[i] = uniform(-1, 1);
  kf.update(z);
  for (int i = 0; i < m; ++i) {
    dense[i] = {Eigen::Vector2d(z[i], 0.0), Eigen::Vector2d(r[i] * r[i], s0 * s0).asDiagonal(), q[i], r[i]};
  }
  for (int k = 0; k < 300; ++k) {
    const double T = uniform(0.005, 0.1);
    const bool seen = uniform(0, 1) > 0.3;
    for (int i = 0; i < m; ++i) z[i] = std::sin(0.3 * k + i) + uniform(-r[i], r[i]);
    kf.step(T, seen ? &z : nullptr);
    for (int i = 0; i < m; ++i) {
      dense[i].predict(T);
      if (seen) dense[i].update(z[i]);
      const Eigen::Matrix2d P = kf.covariance(i);
      EXPECT_NEAR(kf.position()[i], dense[i].x[0], 1e-11 * (1 + std::abs(dense[i].x[0])));
      EXPECT_NEAR(kf.velocity()[i], dense[i].x[1], 1e-10 * (1 + std::abs(dense[i].x[1])));
      EXPECT_LE((P - dense[i].P).norm(), 1e-10 * dense[i].P.norm()) << "step " << k << " dim " << i;
    }
  }
}

TEST(ControlKalman, TwoPointStartIsTheLimitOfAnUnknownVelocity) {
  // The diffuse start: x = z2, v = (z2 - z1) / D and the covariance of the header
  // comment, derived by hand; against the dense filter from a velocity std of 1e3
  // (relative difference of order r^2 / (s0 D)^2), in m and mm.
  for (const double scale : {1.0, 1000.0}) {
    const double q = 2.0 * scale * scale, r = 0.004 * scale, D1 = 0.03, D2 = 0.05;
    ConstantVelocityKalman kf(1, q, r);
    Eigen::VectorXd z1(1), z2(1);
    z1 << 0.2 * scale;
    z2 << 0.23 * scale;
    kf.update(z1);
    EXPECT_EQ(kf.stage(), 1);
    EXPECT_EQ(kf.velocity()[0], 0.0);
    kf.predict(D1);
    kf.predict(D2);  // two time updates: D = D1 + D2
    EXPECT_TRUE(std::isnan(kf.nis(z2)));
    kf.update(z2);
    EXPECT_EQ(kf.stage(), 2);
    const double D = D1 + D2;
    EXPECT_NEAR(kf.position()[0], z2[0], 1e-15 * scale);
    EXPECT_NEAR(kf.velocity()[0], (z2[0] - z1[0]) / D, 1e-12 * scale);
    const Eigen::Matrix2d P = kf.covariance(0);
    EXPECT_NEAR(P(0, 0), r * r, 1e-15 * r * r);
    EXPECT_NEAR(P(0, 1), r * r / D, 1e-13 * r * r / D);
    EXPECT_NEAR(P(1, 1), (2 * r * r + q * D * D * D / 3) / (D * D), 1e-13 * P(1, 1));
    DenseKalman d{Eigen::Vector2d(z1[0], 0), Eigen::Vector2d(r * r, 1e6 * scale * scale).asDiagonal(), q, r};
    d.predict(D1);
    d.predict(D2);
    d.update(z2[0]);
    EXPECT_NEAR(kf.velocity()[0], d.x[1], 1e-6 * std::abs(d.x[1]));
    EXPECT_LE((P - d.P).norm(), 1e-6 * P.norm());
  }
}

TEST(ControlKalman, RepeatedFirstMeasurementsAverage) {
  // Two measurements at the same time before the velocity is known: their mean, variance r^2 / 2;
  // then the two-point start with p1 = r^2 / 2.
  const double r = 0.1, q = 1.0, D = 0.1;
  ConstantVelocityKalman kf(1, q, r);
  Eigen::VectorXd a(1), b(1), c(1);
  a << 1.0;
  b << 1.2;
  c << 2.0;
  kf.update(a);
  kf.update(b);
  EXPECT_NEAR(kf.position()[0], 1.1, 1e-15);
  EXPECT_NEAR(kf.covariance(0)(0, 0), r * r / 2, 1e-17);
  kf.step(D, &c);
  EXPECT_NEAR(kf.velocity()[0], (2.0 - 1.1) / D, 1e-12);
  EXPECT_NEAR(kf.covariance(0)(1, 1), (1.5 * r * r + q * D * D * D / 3) / (D * D), 1e-12);
}

TEST(ControlKalman, ConstantVelocityTargetIsEstimatedExactly) {
  // Noise-free samples of x0 + v t: the two-point start is exact at once and stays so
  // (the filter is linear and unbiased); from v = 0 with a finite velocity std the error
  // decays to nothing, at any process noise q >= 0.
  const Eigen::Vector3d x0(0.1, -0.3, 1.2), v(0.25, -0.1, 0.05);
  for (const double q : {0.0, 0.1, 10.0}) {
    ConstantVelocityKalman diffuse(3, q, 0.002), ordinary(3, q, 0.002, 1.0);
    double t = 0.0;
    Eigen::VectorXd z = x0;
    diffuse.update(z);
    ordinary.update(z);
    for (int k = 0; k < 3000; ++k) {
      const double T = 0.02 + 0.02 * (k % 3);
      t += T;
      z = x0 + v * t;
      diffuse.step(T, &z);
      ordinary.step(T, &z);
      EXPECT_LE((diffuse.position() - z).norm(), 1e-12);
      EXPECT_LE((diffuse.velocity() - v).norm(), 1e-10);
    }
    EXPECT_LE((ordinary.position() - z).norm(), 1e-10) << "q " << q;
    EXPECT_LE((ordinary.velocity() - v).norm(), 1e-8) << "q " << q;
    // a lost measurement: predict only, along the straight line
    ordinary.step(0.5, nullptr);
    EXPECT_LE((ordinary.position() - (x0 + v * (t + 0.5))).norm(), 1e-8);
  }
}

TEST(ControlKalman, PredictOnlyGrowsTheCovarianceAsTheModel) {
  // With no measurement, P(T) = F P F^T + Q: the velocity variance grows by q T exactly,
  // and two half steps equal one whole step (the exact discretization).
  ConstantVelocityKalman a(1, 3.0, 0.01, 0.5), b(1, 3.0, 0.01, 0.5);
  Eigen::VectorXd z(1);
  z << 0.0;
  a.update(z);
  b.update(z);
  const Eigen::Matrix2d P0 = a.covariance(0);
  a.step(0.2, nullptr);
  b.predict(0.1);
  b.predict(0.1);
  EXPECT_NEAR(a.covariance(0)(1, 1), P0(1, 1) + 3.0 * 0.2, 1e-14);
  EXPECT_LE((a.covariance(0) - b.covariance(0)).norm(), 1e-14);
}

TEST(ControlKalman, NormalizedInnovationIsChiSquare) {
  // A target that follows the model (white acceleration of density q, sampled exactly) and
  // Gaussian measurement noise r: the NIS of m = 2 dimensions has mean 2; a target
  // accelerating at 200 r / T^2 that the model does not expect makes it large.
  std::mt19937_64 g(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double q = 1.5, r = 0.01, T = 0.04;
  ConstantVelocityKalman kf(2, q, r);
  Eigen::Vector2d x(0, 0), v(0.3, -0.2);
  // exact sampling of the white-noise acceleration: the Cholesky factor of Q
  Eigen::Matrix2d Q;
  Q << T * T * T / 3, T * T / 2, T * T / 2, T;
  const Eigen::Matrix2d L = Eigen::LLT<Eigen::Matrix2d>(q * Q).matrixL();
  double sum = 0.0;
  int count = 0;
  Eigen::VectorXd z(2);
  for (int k = 0; k < 20000; ++k) {
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d w = L * Eigen::Vector2d(n01(g), n01(g));
      x[i] += T * v[i] + w[0];
      v[i] += w[1];
      z[i] = x[i] + r * n01(g);
    }
    if (k == 0)
      kf.update(z);
    else
      kf.step(T, &z);
    if (k > 20) {
      sum += kf.last_nis();
      ++count;
    }
  }
  EXPECT_NEAR(sum / count, 2.0, 0.06);  // standard error of the mean about 2 / sqrt(20000) * ~3 (correlated)
  // gating: a jump the model does not expect
  kf.predict(T);
  z = kf.position();
  z[0] += 200 * r;
  EXPECT_GT(kf.nis(z), 1000.0);
  EXPECT_NEAR(kf.nis(kf.position()), 0.0, 1e-20);
}

TEST(ControlKalman, ResetForgetsAndStateRestores) {
  ConstantVelocityKalman kf(2, 1.0, 0.01);
  Eigen::VectorXd z(2);
  z << 1, 2;
  kf.update(z);
  z << 1.1, 2.2;
  kf.step(0.1, &z);
  const ConstantVelocityKalmanState s = kf.state();
  ConstantVelocityKalman other(2, 1.0, 0.01);
  other.set_state(s);
  z << 1.2, 2.3;
  kf.step(0.1, &z);
  other.step(0.1, &z);
  EXPECT_EQ(kf.position(), other.position());
  EXPECT_EQ(kf.velocity(), other.velocity());
  EXPECT_EQ(kf.covariance(1), other.covariance(1));
  kf.reset();
  EXPECT_EQ(kf.stage(), 0);
  EXPECT_TRUE(std::isnan(kf.position()[0]));
  EXPECT_EQ(kf.velocity()[1], 0.0);
  kf.predict(1.0);  // nothing to predict
  EXPECT_EQ(kf.stage(), 0);
}

TEST(ControlKalman, BadInputThrowsAndLeavesTheState) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ConstantVelocityKalman(0, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(3, -1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(3, nan, 0.1), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(3, kInf, 0.1), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(3, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(3, 1.0, -0.1), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(3, 1.0, kInf), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(3, 1.0, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(3, 1.0, 0.1, nan), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(Eigen::VectorXd::Ones(2), Eigen::VectorXd::Ones(3)), std::invalid_argument);
  EXPECT_THROW(ConstantVelocityKalman(Eigen::VectorXd(0), Eigen::VectorXd(0)), std::invalid_argument);
  ConstantVelocityKalman kf(3, 1.0, 0.1);
  Eigen::VectorXd z = Eigen::Vector3d(1, 2, 3);
  kf.update(z);
  kf.step(0.1, &z);
  const ConstantVelocityKalmanState before = kf.state();
  Eigen::VectorXd bad = z;
  bad[1] = nan;
  Eigen::VectorXd short_z(2);
  short_z << 1, 2;
  EXPECT_THROW(kf.update(bad), std::invalid_argument);
  EXPECT_THROW(kf.step(0.1, &bad), std::invalid_argument);
  EXPECT_THROW(kf.update(short_z), std::invalid_argument);
  EXPECT_THROW((void)kf.nis(short_z), std::invalid_argument);
  EXPECT_THROW(kf.predict(0.0), std::invalid_argument);
  EXPECT_THROW(kf.predict(-0.1), std::invalid_argument);
  EXPECT_THROW(kf.predict(nan), std::invalid_argument);
  EXPECT_THROW(kf.step(kInf, &z), std::invalid_argument);
  EXPECT_THROW((void)kf.covariance(3), std::invalid_argument);
  EXPECT_THROW((void)kf.covariance(-1), std::invalid_argument);
  const ConstantVelocityKalmanState after = kf.state();
  EXPECT_EQ(before.x, after.x);
  EXPECT_EQ(before.v, after.v);
  EXPECT_EQ(before.p11, after.p11);
  ConstantVelocityKalmanState wrong = before;
  wrong.stage = 3;
  EXPECT_THROW(kf.set_state(wrong), std::invalid_argument);
  wrong = before;
  wrong.x.resize(2);
  EXPECT_THROW(kf.set_state(wrong), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
