// Rigid-motion helpers shared by the hand-eye solvers (private to the vision layer):
// twists, the adjoint, the chain residual and the Levenberg-Marquardt step.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <vector>

#include "cgakin/vision/hand_eye.hpp"

namespace cgakin::hand_eye_detail {

using Mat4 = Eigen::Matrix4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

inline Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  return W;
}

/// The rotation vector of R (axis times angle, angle in [0, pi]).
inline Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

inline Mat4 inverse(const Mat4& T) {
  Mat4 S = Mat4::Identity();
  S.topLeftCorner<3, 3>() = T.topLeftCorner<3, 3>().transpose();
  S.topRightCorner<3, 1>() = -S.topLeftCorner<3, 3>() * T.topRightCorner<3, 1>();
  return S;
}

/// T exp(eta) for a twist eta = (omega, v): the rotation exactly (Rodrigues), the
/// translation to first order - enough for a Gauss-Newton step, whose Jacobian uses the same.
inline Mat4 right_update(const Mat4& T, const Vec6& eta) {
  Mat4 D = Mat4::Identity();
  const Eigen::Vector3d w = eta.head<3>();
  const double a = w.norm();
  if (a > 0) D.topLeftCorner<3, 3>() = Eigen::AngleAxisd(a, w / a).toRotationMatrix();
  D.topRightCorner<3, 1>() = eta.tail<3>();
  return T * D;
}

/// Ad_T for right-perturbation twists (omega, v): T exp(eta) T^-1 = exp(Ad_T eta).
inline Mat6 adjoint(const Mat4& T) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  Mat6 A = Mat6::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.bottomRightCorner<3, 3>() = R;
  A.bottomLeftCorner<3, 3>() = hat(T.topRightCorner<3, 1>()) * R;
  return A;
}

/// The residual of a chain pose E (identity when X, Y fit): its rotation vector and translation.
inline Vec6 pose_residual(const Mat4& E) {
  Vec6 r;
  r.head<3>() = rotation_log(E.topLeftCorner<3, 3>());
  r.tail<3>() = E.topRightCorner<3, 1>();
  return r;
}

/// The rotation closest to M (Frobenius), by SVD: the chordal mean of rotations summed into M.
inline Eigen::Matrix3d project_rotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

/// One damped normal-equation solve (J^T J + lambda diag(J^T J)) delta = -J^T r
/// (Levenberg-Marquardt with Marquardt's scaling).
inline Eigen::Matrix<double, 12, 1> lm_step(const Eigen::Matrix<double, 12, 12>& H,
                                             const Eigen::Matrix<double, 12, 1>& g, double lambda) {
  Eigen::Matrix<double, 12, 12> D = H;
  for (int k = 0; k < 12; ++k) D(k, k) += lambda * std::max(H(k, k), 1e-30);
  return D.ldlt().solve(-g);
}

/// The mean of the chain poses Q_i X C_i: Y when X fits (hand_eye.cpp).
Mat4 chain_mean(const std::vector<Mat4>& Q, const std::vector<Mat4>& C, const Mat4& X);
/// RMS rotation (rad) and translation of the chain residuals Y^-1 Q_i X C_i (per pose, or
/// per component: the noise of one coordinate).
void chain_rms(const std::vector<Mat4>& Q, const std::vector<Mat4>& C, const Mat4& X, const Mat4& Y, double& rot,
               double& trans, bool per_component = false);
/// Refine r.X, r.Y by Levenberg-Marquardt on the pose residuals; sets the RMS and iterations.
void refine_chain(const std::vector<Mat4>& Q, const std::vector<Mat4>& C, HandEyeResult& r, int max_iterations);
/// Checks the robot poses (naming robot[i]) and returns Q_i: P_i (eye in hand) or P_i^-1.
std::vector<Mat4> chain_robot_side(const std::vector<Eigen::Matrix4d>& robot, HandEyeSetup setup);

}  // namespace cgakin::hand_eye_detail
