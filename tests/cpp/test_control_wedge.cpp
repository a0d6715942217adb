// The wedge kernels of the controller (eqs 137-148) against the Multivector
// products and against Eigen's matrix algebra.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "cgakin/control/pan_tilt_controller.hpp"
#include "cgakin/control/wedge.hpp"
#include "test_support.hpp"
#include "test_oracles.hpp"

namespace cgakin {
namespace {

using test::uniform;

Eigen::Vector3d rand3(double s = 1.0) { return {uniform(-s, s), uniform(-s, s), uniform(-s, s)}; }
Multivector mv(const Eigen::Vector3d& v) { return v[0] * basis::e1 + v[1] * basis::e2 + v[2] * basis::e3; }
constexpr int e12 = 3, e13 = 5, e23 = 6, e123 = 7;

double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / std::max(1e-300, b.norm()); }

TEST(ControlWedge, KernelsEqualMultivectorProducts) {
  for (int it = 0; it < 200; ++it) {
    const Eigen::Vector3d a = rand3(), b = rand3(), c = rand3();
    const Multivector A = mv(a), B = mv(b), C = mv(c);
    const Multivector ab = A ^ B, abc = A ^ B ^ C;
    const Bivector3 w = wedge(a, b);
    EXPECT_NEAR(w.e12, ab[e12], 1e-15);
    EXPECT_NEAR(w.e13, ab[e13], 1e-15);
    EXPECT_NEAR(w.e23, ab[e23], 1e-15);
    EXPECT_NEAR(wedge(a, b, c), abc[e123], 1e-14);
    EXPECT_NEAR(wedge(a, b, c), (Eigen::Matrix3d() << a, b, c).finished().determinant(), 1e-14);  // (137) det(J) I_e
    const Multivector cab = C | ab;  // left contraction
    const Eigen::Vector3d k = contract(c, w);
    EXPECT_NEAR(k[0], cab[1], 1e-15);
    EXPECT_NEAR(k[1], cab[2], 1e-15);
    EXPECT_NEAR(k[2], cab[4], 1e-15);
    const Multivector bc = B ^ C;
    EXPECT_NEAR(dot(w, wedge(b, c)), -scalar_product(ab, bc), 1e-14);  // A . B = -<A B>
    EXPECT_NEAR(w.norm2(), -scalar_product(ab, ab), 1e-14);
  }
}

TEST(ControlWedge, CramerEqualsEigenSolve) {
  // (137) against Eigen's LU on random (and badly scaled) columns.
  for (int it = 0; it < 1000; ++it) {
    const double s = it % 2 ? 1.0 : 1e-3;  // metres and millimetres-as-metres columns
    const Eigen::Vector3d j1 = rand3(s), j2 = rand3(s), j3 = rand3(1.0), V = rand3(s);
    Eigen::Matrix3d J;
    J << j1, j2, j3;
    const Eigen::Vector3d U = cramer_solve(j1, j2, j3, V, wedge(j1, j2, j3));
    const Eigen::Vector3d ref = cgakin::test::lu_solve(J, V);
    const Eigen::VectorXd svJ = cgakin::test::singular_values(J);
    const double cond = svJ(0) / svJ(2);
    EXPECT_LT(rel(U, ref), 1e-15 * cond * 20 + 1e-13) << "cond " << cond;
    if (cond < 100) EXPECT_LT(rel(U, ref), 1e-12);
  }
}

TEST(ControlWedge, TrivectorQuotientIsCramer) {
  // (137) read literally: u_1 = <(j1^j2^j3)^-1 (V^j2^j3)> with the Multivector inverse.
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector3d j1 = rand3(), j2 = rand3(), j3 = rand3(), V = rand3();
    const Multivector T = mv(j1) ^ mv(j2) ^ mv(j3);
    const Multivector Ti = T.inverse();
    const Eigen::Vector3d lit(scalar_product(Ti, mv(V) ^ mv(j2) ^ mv(j3)), scalar_product(Ti, mv(j1) ^ mv(V) ^ mv(j3)),
                              scalar_product(Ti, mv(j1) ^ mv(j2) ^ mv(V)));
    const Eigen::Vector3d U = cramer_solve(j1, j2, j3, V, wedge(j1, j2, j3));
    EXPECT_LT(rel(U, lit), 1e-11);
  }
}

TEST(ControlWedge, PseudoInverseEqualsEigen) {
  // (139)-(148): the wedge forms against (J^T J)^-1 J^T and the SVD pseudo-inverse.
  for (int it = 0; it < 1000; ++it) {
    const double s = it % 2 ? 1.0 : 1e-3;
    const Eigen::Vector3d j1 = rand3(s), j2 = rand3(s), V = rand3(s);
    Eigen::Matrix<double, 3, 2> J;
    J << j1, j2;
    const Eigen::Matrix<double, 2, 3> Jp = cgakin::test::pinv(J);
    Eigen::Vector3d r1, r2;
    pinv2_rows(j1, j2, r1, r2);
    const Eigen::VectorXd sv = cgakin::test::singular_values(J);
    const double cond = sv(0) / sv(1);
    const double tol = cond < 100 ? 1e-12 : 1e-15 * cond * cond * 20;
    EXPECT_LT(rel(r1, Jp.row(0).transpose()), tol);
    EXPECT_LT(rel(r2, Jp.row(1).transpose()), tol);
    EXPECT_LT(rel(pinv2_apply(j1, j2, V), Jp * V), tol);  // (148)
    // (141)-(144): det(J^T J) = |j1 ^ j2|^2
    EXPECT_NEAR(wedge(j1, j2).norm2(), (J.transpose() * J).determinant(), 1e-12 * s * s * s * s);
  }
}

TEST(ControlWedge, Eq147SecondEqualityHasTheWrongSign) {
  // (147) prints J^+ = (j2 . (j2^j1) ; j1 . (j1^j2)) / |j1^j2|^2 = (j2 . (j2^j1)^-1 ; j1 . (j1^j2)^-1).
  // With the Multivector inverse the printed second form is -J^+; (j1^j2)^-1 in row 1 and
  // (j2^j1)^-1 in row 2 give J^+ (docs/paper-errata.md, (147)).
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector3d j1 = rand3(), j2 = rand3();
    Eigen::Matrix<double, 3, 2> J;
    J << j1, j2;
    const Eigen::Matrix<double, 2, 3> Jp = cgakin::test::pinv(J);
    const Multivector A = mv(j1), B = mv(j2);
    const Multivector first1 = (B | (B ^ A)) * (1.0 / wedge(j1, j2).norm2());
    const Multivector printed1 = B | (B ^ A).inverse(), printed2 = A | (A ^ B).inverse();
    const Multivector fixed1 = B | (A ^ B).inverse(), fixed2 = A | (B ^ A).inverse();
    for (int k = 0; k < 3; ++k) {
      const int idx = 1 << k;
      EXPECT_NEAR(first1[idx], Jp(0, k), 1e-12);     // first equality holds (145)
      EXPECT_NEAR(printed1[idx], -Jp(0, k), 1e-12);  // printed second equality: -J^+
      EXPECT_NEAR(printed2[idx], -Jp(1, k), 1e-12);
      EXPECT_NEAR(fixed1[idx], Jp(0, k), 1e-12);
      EXPECT_NEAR(fixed2[idx], Jp(1, k), 1e-12);
    }
    // (148) with the scalar product of bivectors: u = <(j1^j2)^-1 (V^j2)>, <(j1^j2)^-1 (j1^V)>.
    const Eigen::Vector3d V = rand3();
    const Multivector Bi = (A ^ B).inverse();
    const Eigen::Vector2d lit(scalar_product(Bi, mv(V) ^ B), scalar_product(Bi, A ^ mv(V)));
    EXPECT_LT(rel(lit, Jp * V), 1e-11);
  }
}

TEST(ControlWedge, DampedSolvesEqualEigenDampedLeastSquares) {
  for (int it = 0; it < 300; ++it) {
    const Eigen::Vector3d j1 = rand3(0.05), j2 = rand3(), j3 = rand3(), V = rand3();
    const double lmax = 0.1, h0 = 0.2;
    double h, lam;
    const Eigen::Vector3d U = damped_solve3(j1, j2, j3, V, lmax, h0, h, lam);
    Eigen::Matrix3d J;
    J << j1, j2, j3;
    // h: the distance of j1 from span(j2, j3)
    const Eigen::Vector3d nrm = j2.cross(j3).normalized();
    EXPECT_NEAR(h, std::abs(j1.dot(nrm)), 1e-14);
    EXPECT_NEAR(lam, h < h0 ? lmax * std::sqrt(1 - (h / h0) * (h / h0)) : 0.0, 1e-15);
    const Eigen::Vector3d ref = cgakin::test::ldlt_solve(J.transpose() * J + lam * lam * Eigen::Matrix3d::Identity(), J.transpose() * V);
    EXPECT_LT(rel(U, ref), 1e-10);
    if (lam > 0) EXPECT_LE(U.norm(), V.norm() / (2 * lam) * (1 + 1e-12));  // the DLS bound
    Eigen::Matrix<double, 3, 2> J2;
    J2 << j1, j2;
    const Eigen::Vector2d U2 = damped_solve2(j1, j2, V, lmax, h0, h, lam);
    EXPECT_NEAR(h, wedge(j1, j2).norm2() > 0 ? std::sqrt(wedge(j1, j2).norm2()) / j2.norm() : 0.0, 1e-14);
    const Eigen::Vector2d ref2 =
        cgakin::test::ldlt_solve(J2.transpose() * J2 + lam * lam * Eigen::Matrix2d::Identity(), J2.transpose() * V);
    EXPECT_LT(rel(U2, ref2), 1e-10);
    if (lam > 0) EXPECT_LE(U2.norm(), V.norm() / (2 * lam) * (1 + 1e-12));
  }
}

TEST(ControlWedge, ExactlySingularHoldsWithoutNaN) {
  const Eigen::Vector3d j1(0, 0, 0), j2(0, 1, 0), j3(0, 0, 1), V(1, 1, 1);
  double h, lam;
  const Eigen::Vector3d U = damped_solve3(j1, j2, j3, V, 0.0, 0.0, h, lam);  // no damping at all
  EXPECT_TRUE(U.allFinite());
  EXPECT_EQ(h, 0.0);
  const Eigen::Vector3d Ud = damped_solve3(j1, j2, j3, V, 0.1, 0.1, h, lam);
  EXPECT_TRUE(Ud.allFinite());
  EXPECT_EQ(Ud[0], 0.0);  // no pan motion can help: zero, not a blow-up
  EXPECT_NEAR(lam, 0.1, 1e-15);
}

}  // namespace
}  // namespace cgakin
