// Algebra identities (paper eqs 1-10) and typed kernels against the generic products.
#include <gtest/gtest.h>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "test_support.hpp"

using namespace cgakin;
using cgakin::test::expect_close;
using cgakin::test::random_motor;
using cgakin::test::random_mv;
using cgakin::test::uniform;

TEST(Basis, NullVectorsAndPseudoscalar) {
  using namespace basis;
  expect_close(e0 * e0, Multivector(0.0), 0);            // (7)
  expect_close(einf * einf, Multivector(0.0), 0);        // (7)
  EXPECT_DOUBLE_EQ((einf | e0).scalar(), -1.0);          // (7)
  expect_close(I * I, Multivector(-1.0), 0);
  expect_close(einf ^ e0, E, 1e-15);                     // (8)
  expect_close(ep * em, E, 0);                           // (8)
  expect_close(e1 * e1, Multivector(1.0), 0);            // (2)
  expect_close(ep * ep, Multivector(1.0), 0);            // (3)
  expect_close(em * em, Multivector(-1.0), 0);           // (3)
  expect_close(e1 * e2 + e2 * e1, Multivector(0.0), 0);  // (4)
}

TEST(Products, AssociativeAndDistributive) {
  for (int t = 0; t < 200; ++t) {
    const Multivector a = random_mv(), b = random_mv(), c = random_mv();
    expect_close((a * b) * c, a * (b * c), 1e-12);
    expect_close(a * (b + c), a * b + a * c, 1e-13);
    expect_close((a ^ b) ^ c, a ^ (b ^ c), 1e-12);
  }
}

TEST(Products, VectorIdentities) {
  // For vectors: a b = a|b + a^b, and a|b is symmetric.
  for (int t = 0; t < 100; ++t) {
    const Multivector a = random_mv(2), b = random_mv(2);
    expect_close(a * b, (a | b) + (a ^ b), 1e-14);
    expect_close(a | b, b | a, 1e-15);
    EXPECT_NEAR((a | b).scalar(), scalar_product(a, b), 1e-15);
  }
}

TEST(Points, InnerProductIsMinusHalfSquaredDistance) {
  for (int t = 0; t < 200; ++t) {
    const double x[3] = {uniform(-5, 5), uniform(-5, 5), uniform(-5, 5)};
    const double y[3] = {uniform(-5, 5), uniform(-5, 5), uniform(-5, 5)};
    const Multivector X = up(x[0], x[1], x[2]), Y = up(y[0], y[1], y[2]);
    double d2 = 0;
    for (int i = 0; i < 3; ++i) d2 += (x[i] - y[i]) * (x[i] - y[i]);
    EXPECT_NEAR((X | Y).scalar(), -0.5 * d2, 1e-12 * (1 + d2));
    EXPECT_NEAR((X * X).max_abs(), 0.0, 1e-12 * (1 + d2));  // null
    EXPECT_EQ((X | basis::einf).scalar(), -1.0);  // exact: e0 and einf are stored blades (null basis)
    double back[3];
    down(X, back);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], x[i], 1e-14);
  }
}

TEST(Duality, DualUndualAndTableI) {
  for (int t = 0; t < 50; ++t) {
    const Multivector X = random_mv();
    expect_close(X.dual().undual(), X, 1e-15);
    // duality swaps outer and inner product: (a ^ B)* = a | B*
    const Multivector a = random_mv(2), B = random_mv(4);
    expect_close((a ^ B).dual(), a | B.dual(), 1e-13);
  }
  // Table I: the dual sphere through four points is the sphere s of eq (15).
  const double c[3] = {0.3, -0.2, 0.5}, r = 1.7;
  const Multivector s = up(c[0], c[1], c[2]) - 0.5 * r * r * basis::einf;
  const Multivector p1 = up(c[0] + r, c[1], c[2]), p2 = up(c[0], c[1] + r, c[2]), p3 = up(c[0], c[1], c[2] + r),
                    p4 = up(c[0] - r, c[1], c[2]);
  const Multivector sstar = p1 ^ p2 ^ p3 ^ p4;  // (21)
  const Multivector s_from_star = sstar.undual();  // s* = s I^-1  =>  s = s* I
  // equal up to scale: normalize by -einf . s = 1 (17)
  const Multivector s_norm = s_from_star * (-1.0 / (basis::einf | s_from_star).scalar());
  expect_close(s_norm, s, 1e-12);
  EXPECT_NEAR((s * s).scalar(), r * r, 1e-12);  // (16)
}

TEST(Inverse, VersorsAndGeneral) {
  for (int t = 0; t < 100; ++t) {
    const Multivector X = random_mv();
    expect_close(X * X.inverse(), Multivector(1.0), 1e-9);
    expect_close(X.inverse() * X, Multivector(1.0), 1e-9);
    const Multivector M = random_motor().to_multivector();
    expect_close(M.inverse(), M.reverse(), 1e-12);
  }
  EXPECT_THROW((void)basis::e0.inverse(), std::domain_error);
  EXPECT_THROW((void)up(1, 2, 3).inverse(), std::domain_error);
  EXPECT_THROW((void)Multivector().inverse(), std::domain_error);
  EXPECT_THROW((void)(1.0 + basis::e1).inverse(), std::domain_error);  // (1+e1)(1-e1) = 0
}

TEST(BadInput, NonFiniteCoefficients) {
  double a[32] = {};
  a[7] = std::nan("");
  EXPECT_THROW(Multivector::from_array(a), std::invalid_argument);
  EXPECT_THROW((void)up(0, INFINITY, 0), std::invalid_argument);
  EXPECT_THROW(Multivector::basis_blade(32), std::invalid_argument);
  EXPECT_THROW((void)blade_index("e21"), std::invalid_argument);
  double out[3];
  EXPECT_THROW(down(basis::einf, out), std::domain_error);
  EXPECT_THROW(down(basis::E, out), std::domain_error);
}

TEST(TypedKernels, MotorProductEqualsGeneric) {
  for (int t = 0; t < 1000; ++t) {
    const Motor a = random_motor(), b = random_motor();
    expect_close((a * b).to_multivector(), a.to_multivector() * b.to_multivector(), 1e-12);
  }
}

TEST(TypedKernels, SandwichesEqualGeneric) {
  for (int t = 0; t < 1000; ++t) {
    const Motor m = random_motor();
    const Multivector M = m.to_multivector(), Mr = M.reverse();
    Vector v;
    for (auto& x : v.c) x = uniform(-3, 3);
    expect_close(apply(m, v).to_multivector(), M * v.to_multivector() * Mr, 1e-11);
    Bivector b;
    for (auto& x : b.c) x = uniform(-3, 3);
    expect_close(apply(m, b).to_multivector(), M * b.to_multivector() * Mr, 1e-11);
    const double x[3] = {uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)};
    double y[3], yref[3];
    apply_point(m, x, y);
    down(M * up(x[0], x[1], x[2]) * Mr, yref);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(y[i], yref[i], 1e-11);
    double yb[3];
    apply_points(m, x, yb, 1);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(yb[i], yref[i], 1e-11);
    // the Eigen form (the API type) is the same kernel
    const Eigen::Vector3d ye = apply_point(m, Eigen::Vector3d(x[0], x[1], x[2]));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(ye[i], yref[i], 1e-11);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(down(M * up(Eigen::Vector3d(x[0], x[1], x[2])) * Mr)[i], yref[i], 1e-15);
  }
}

TEST(ExpLog, MotorExpIsUnitAndRoundTrips) {
  for (int t = 0; t < 1000; ++t) {
    const LineBivector B = cgakin::test::random_screw(t % 2 ? 6.0 : 0.5);
    const Motor M = exp(B);
    // unit motor
    expect_close(M.to_multivector() * M.reverse().to_multivector(), Multivector(1.0), 1e-12);
    // exp(log(M)) == M over the full range of angles
    expect_close(exp(log(M)).to_multivector(), M.to_multivector(), 1e-10);
  }
  // identity, pure translation, half turns, full turns
  LineBivector T;
  T.c = {0, 0, 0, 0.3, -1, 2};
  expect_close(exp(log(exp(T))).to_multivector(), exp(T).to_multivector(), 1e-14);
  Motor minus_one;
  minus_one.c = {-1, 0, 0, 0, 0, 0, 0, 0};
  expect_close(exp(log(minus_one)).to_multivector(), minus_one.to_multivector(), 1e-14);
  Motor minus_T = exp(T);
  for (auto& v : minus_T.c) v = -v;
  expect_close(exp(log(minus_T)).to_multivector(), minus_T.to_multivector(), 1e-13);
  Motor bad;
  bad.c = {2, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_THROW((void)log(bad), std::domain_error);
}

TEST(ExpLog, TranslatorTranslates) {
  // exp(-1/2 t einf) translates points by t (the sign of eq 53's exponential form).
  const Multivector t = 0.4 * basis::e1 - 1.2 * basis::e2 + 2.0 * basis::e3;
  const Multivector T = exp(-0.5 * (t ^ basis::einf));
  double y[3];
  down(T * up(1, 2, 3) * T.reverse(), y);
  EXPECT_NEAR(y[0], 1.4, 1e-14);
  EXPECT_NEAR(y[1], 0.8, 1e-14);
  EXPECT_NEAR(y[2], 5.0, 1e-14);
}

TEST(ExpLog, GenericBivectorExpIsAHomomorphismOnCommutingParts) {
  // exp(a E) exp(b e12) = exp(a E + b e12) (commuting), a dilation by e^(-2a) mixed with a rotation.
  const Multivector D = 0.3 * basis::E, R = 0.7 * Multivector::basis_blade(3);
  expect_close(exp(D + R), exp(D) * exp(R), 1e-13);
  expect_close(exp(D) * exp(-1.0 * D), Multivector(1.0), 1e-13);
  EXPECT_THROW((void)exp(basis::e1), std::domain_error);
}

TEST(TypedKernels, NormalizedRestoresAUnitMotorNearby) {
  for (int t = 0; t < 200; ++t) {
    const Motor m = random_motor();
    Motor drifted = m;
    for (auto& v : drifted.c) v *= 1.0 + 1e-6 * uniform();
    drifted.c[7] += 1e-6 * uniform();
    EXPECT_FALSE(drifted.is_unit(1e-12));
    const Motor n = normalized(drifted);
    expect_close(n.to_multivector() * n.reverse().to_multivector(), Multivector(1.0), 1e-14);
    expect_close(n.to_multivector(), m.to_multivector(), 1e-5);
  }
  Motor zero;
  zero.c.fill(0.0);
  EXPECT_THROW((void)normalized(zero), std::domain_error);
}

TEST(TypedKernels, ApplyRoutesMotorsToTypedKernels) {
  // cgakin::apply on Multivectors equals the explicit generic sandwich, for
  // motors (typed path) and for a motor scaled off unit (generic path).
  for (int t = 0; t < 200; ++t) {
    const Multivector M = random_motor().to_multivector();
    const Multivector X = random_mv(2), L = random_mv(4);
    expect_close(apply(M, X), M * X * M.reverse(), 1e-11);
    expect_close(apply(M, L), M * L * M.reverse(), 1e-11);
    expect_close(apply(2.0 * M, L), M * L * M.reverse(), 1e-11);
  }
}
