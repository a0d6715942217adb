// Shared pieces of the ViSP oracle tests (tests/visp): conversions between cgakin's motors
// and ViSP's homogeneous matrices, the UR5 and the iiwa by their standard DH tables with their forward
// kinematics and Jacobian written out with plain 4x4 matrices (independent of cgakin's
// motors), and the tasks' targets.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpVelocityTwistMatrix.h>

#include "cgakin/geometry/versors.hpp"
#include "cgakin/kinematics/dh.hpp"

namespace visptest {

inline vpHomogeneousMatrix to_vp(const Eigen::Matrix4d& T) {
  vpHomogeneousMatrix M;
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) M[r][c] = T(r, c);
  return M;
}
inline vpHomogeneousMatrix to_vp(const cgakin::Motor& M) { return to_vp(cgakin::motor_to_matrix(M)); }
inline Eigen::Matrix4d to_eigen(const vpHomogeneousMatrix& M) {
  Eigen::Matrix4d T;
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) T(r, c) = M[r][c];
  return T;
}
inline cgakin::Motor to_motor(const vpHomogeneousMatrix& M) { return cgakin::matrix_to_motor(to_eigen(M)); }
inline Eigen::MatrixXd to_eigen(const vpMatrix& A) {
  Eigen::MatrixXd B(A.getRows(), A.getCols());
  for (unsigned r = 0; r < A.getRows(); ++r)
    for (unsigned c = 0; c < A.getCols(); ++c) B(r, c) = A[r][c];
  return B;
}
inline vpMatrix to_vp(const Eigen::MatrixXd& A) {
  vpMatrix B(static_cast<unsigned>(A.rows()), static_cast<unsigned>(A.cols()));
  for (unsigned r = 0; r < B.getRows(); ++r)
    for (unsigned c = 0; c < B.getCols(); ++c) B[r][c] = A(r, c);
  return B;
}
/// x in scientific notation (for RecordProperty).
inline std::string sci(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", x);
  return b;
}
/// The largest |a_i - b_i| of two 4x4 poses.
inline double pose_diff(const vpHomogeneousMatrix& A, const vpHomogeneousMatrix& B) {
  return (to_eigen(A) - to_eigen(B)).cwiseAbs().maxCoeff();
}

// ---------------------------------------------------------------- the UR5 by DH
/// The UR5's standard DH table (Universal Robots' published parameters, metres).
struct Dh {
  double a, alpha, d;
};
inline const std::vector<Dh>& ur5_dh() {
  static const std::vector<Dh> t{{0, M_PI / 2, 0.089159}, {-0.425, 0, 0}, {-0.39225, 0, 0},
                                 {0, M_PI / 2, 0.10915}, {0, -M_PI / 2, 0.09465}, {0, 0, 0.0823}};
  return t;
}
/// The KUKA LBR iiwa 14's standard DH table (7R, redundant: a 6-row task leaves one degree free).
inline const std::vector<Dh>& iiwa_dh() {
  static const std::vector<Dh> t{{0, -M_PI / 2, 0.36}, {0, M_PI / 2, 0}, {0, M_PI / 2, 0.42}, {0, -M_PI / 2, 0},
                                 {0, -M_PI / 2, 0.4},  {0, M_PI / 2, 0}, {0, 0, 0.126}};
  return t;
}
/// cgakin's chain from a table.
inline cgakin::Chain dh_chain(const std::vector<Dh>& table) {
  std::vector<cgakin::DHRow> rows;
  for (const Dh& r : table) {
    cgakin::DHRow d;
    d.a = r.a, d.alpha = r.alpha, d.d = r.d;
    rows.push_back(d);
  }
  return cgakin::chain_from_dh(rows);
}
inline cgakin::Chain ur5_chain() { return dh_chain(ur5_dh()); }
/// A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i) written out.
inline Eigen::Matrix4d dh_link(const Dh& p, double q) {
  const double cq = std::cos(q), sq = std::sin(q), ca = std::cos(p.alpha), sa = std::sin(p.alpha);
  Eigen::Matrix4d A;
  A << cq, -sq * ca, sq * sa, p.a * cq, sq, cq * ca, -cq * sa, p.a * sq, 0, sa, ca, p.d, 0, 0, 0, 1;
  return A;
}
/// fMe: the tip (the last frame) in the base frame at q.
inline Eigen::Matrix4d dh_fk(const std::vector<Dh>& table, const double* q) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (std::size_t i = 0; i < table.size(); ++i) T = T * dh_link(table[i], q[i]);
  return T;
}
inline Eigen::Matrix4d ur5_fk(const double* q) { return dh_fk(ur5_dh(), q); }
/// eJe (6 x n): the tip's twist (v of its origin, w) in the tip frame per joint rate, from the
/// classical cross products on the DH frames: joint i turns about z_{i-1} through o_{i-1}.
inline vpMatrix dh_eJe(const std::vector<Dh>& table, const double* q) {
  const int n = int(table.size());
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  std::vector<Eigen::Matrix4d> F{T};
  for (int i = 0; i < n; ++i) F.push_back(T = T * dh_link(table[std::size_t(i)], q[i]));
  const Eigen::Vector3d pe = T.topRightCorner<3, 1>();
  Eigen::MatrixXd fJe(6, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d z = F[std::size_t(i)].block<3, 1>(0, 2), o = F[std::size_t(i)].topRightCorner<3, 1>();
    fJe.block<3, 1>(0, i) = z.cross(pe - o);
    fJe.block<3, 1>(3, i) = z;
  }
  const Eigen::Matrix3d eRf = T.topLeftCorner<3, 3>().transpose();
  Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Zero();
  B.topLeftCorner<3, 3>() = eRf, B.bottomRightCorner<3, 3>() = eRf;
  return to_vp(Eigen::MatrixXd(B * fJe));
}
inline vpMatrix ur5_eJe(const double* q) { return dh_eJe(ur5_dh(), q); }

/// The four dots of the tasks: a square of side 2 s in the target's z = 0 plane (ViSP's
/// tutorial-ibvs-4pts target for s = 0.1).
inline std::vector<Eigen::Vector3d> square(double s) {
  return {{-s, -s, 0}, {s, -s, 0}, {s, s, 0}, {-s, s, 0}};
}

}  // namespace visptest
