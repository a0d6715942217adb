// Hand-eye calibration by motors: the linear solution from the screw axes as lines
// (JMIV 2000; Daniilidis 1999), the verdicts on degenerate motion sets, and the
// Levenberg-Marquardt refinement of the pose residuals.
#include "cgakin/vision/hand_eye.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/geometry/versors.hpp"
#include "hand_eye_detail.hpp"

namespace cgakin {

using namespace hand_eye_detail;

const char* hand_eye_status_name(HandEyeStatus s) noexcept {
  switch (s) {
    case HandEyeStatus::ok: return "ok";
    case HandEyeStatus::too_few_poses: return "too_few_poses";
    case HandEyeStatus::no_rotation: return "no_rotation";
    case HandEyeStatus::parallel_axes: return "parallel_axes";
  }
  return "unknown";
}

void check_rigid_pose(const Eigen::Matrix4d& T, const std::string& what) {
  if (!T.allFinite()) throw std::invalid_argument(what + ": expected a finite 4x4 rigid pose, got NaN or infinity");
  const double last = (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  if (last > 1e-9)
    throw std::invalid_argument(what + ": expected the last row (0, 0, 0, 1) of a rigid pose, off by " +
                                std::to_string(last));
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orth <= 1e-6) || !(R.determinant() > 0))
    throw std::invalid_argument(what + ": expected a rotation block (R^T R = I within 1e-6, det +1), got |R^T R - I| = " +
                                std::to_string(orth) + ", det R = " + std::to_string(R.determinant()));
}

namespace {

using V8 = Eigen::Matrix<double, 8, 1>;

// The rotation angle in [0, pi] and unit axis of a unit motor: its rotor is the quaternion
// (w, -c23, c13, -c12) = (cos(angle/2), sin(angle/2) axis) (motor.hpp, apply_point).
double motor_turn(const Motor& m, Eigen::Vector3d& axis) {
  const Eigen::Vector3d q(-m.c[3], m.c[2], -m.c[1]);
  const double s = q.norm();
  axis = s > 0 ? Eigen::Vector3d((m.c[0] >= 0 ? 1.0 : -1.0) * q / s) : Eigen::Vector3d::UnitZ();
  return 2.0 * std::atan2(s, std::abs(m.c[0]));
}

// M with scalar part >= 0 (M and -M are one motion; A = X B ~X needs the sign of B's scalar
// part to be A's: the scalar part, cos(angle/2), is invariant under X) and lengths / scale.
Motor prepared(const Motor& m, double scale) {
  Motor r = m;
  const double sign = m.c[0] < 0 ? -1.0 : 1.0;
  for (int k = 0; k < 8; ++k) r.c[k] *= sign * (k >= 4 ? 1.0 / scale : 1.0);
  return r;
}

// The six bivector rows of L_A M - M L_B as a linear map of M's 8 coefficients, with L_A, L_B
// the bivector parts of A and B: their screw axes as lines, times sin(angle/2), with the pitch
// term d/2 cos(angle/2) along the axis (Daniilidis 1999's vector parts a, a').  L_A = M L_B ~M
// holds for the motor of X (JMIV 2000: motors carry lines into lines), so M ~M = 1 gives
// L_A M = M L_B.  The scalar and e123inf rows are dropped, as Daniilidis drops them.
Eigen::Matrix<double, 6, 8> congruence_rows(const Motor& a, const Motor& b) {
  Motor la = a, lb = b;
  la.c[0] = la.c[7] = lb.c[0] = lb.c[7] = 0.0;
  Eigen::Matrix<double, 6, 8> S;
  for (int k = 0; k < 8; ++k) {
    Motor e;
    e.c.fill(0.0);
    e.c[k] = 1.0;
    const Motor p = la * e, q = e * lb;
    for (int row = 0; row < 6; ++row) S(row, k) = p.c[row + 1] - q.c[row + 1];
  }
  return S;
}

// The rigidity form: rigid(x, x) is Motor::rigidity_defect, zero for a rigid motor
// (Daniilidis's q.q' = 0); rotor(x, x) is the rotor norm (q.q = 1).
double rigid(const V8& x, const V8& y) {
  return 0.5 * (x[0] * y[7] + x[7] * y[0] - x[1] * y[6] - x[6] * y[1] + x[2] * y[5] + x[5] * y[2] - x[3] * y[4] -
                x[4] * y[3]);
}
double rotor(const V8& x, const V8& y) { return x.head<4>().dot(y.head<4>()); }

// The motor in the null space span{u1, u2}: x = cos(phi) u1 + sin(phi) u2 with rigid(x, x) = 0,
// i.e. (a + c)/2 + (a - c)/2 cos 2phi + b sin 2phi = 0 (a, b, c = rigid(u1,u1), rigid(u1,u2),
// rigid(u2,u2)); of its two roots the one with the larger rotor norm (Daniilidis 1999 picks
// the larger of its two quadratic's values the same way), scaled to a unit rotor.
V8 null_space_motor(const V8& u1, const V8& u2) {
  const double a = rigid(u1, u1), b = rigid(u1, u2), c = rigid(u2, u2);
  const double amp = std::hypot(0.5 * (a - c), b), delta = std::atan2(b, 0.5 * (a - c));
  const double off = amp > 0 ? std::acos(std::clamp(-0.5 * (a + c) / amp, -1.0, 1.0)) : 0.0;
  V8 best = u1;
  double best_n = -1;
  for (const double two_phi : {delta + off, delta - off}) {
    const V8 x = std::cos(0.5 * two_phi) * u1 + std::sin(0.5 * two_phi) * u2;
    const double n = rotor(x, x);
    if (n > best_n) best_n = n, best = x;
  }
  return best / std::sqrt(best_n);
}

// X from the normal matrix of the stacked congruences of the motions with sign[k] != 0 (B_k
// times sign[k]), lengths divided by `scale`; sets the condition number sigma_1 / sigma_6.
Motor congruence_solve(const std::vector<Motor>& A, const std::vector<Motor>& B, const std::vector<double>& sign,
                       double scale, double& condition) {
  Eigen::Matrix<double, 8, 8> N = Eigen::Matrix<double, 8, 8>::Zero();
  for (std::size_t k = 0; k < A.size(); ++k) {
    if (sign[k] == 0.0) continue;
    Motor b = prepared(B[k], scale);
    for (double& v : b.c) v *= sign[k];
    const auto S = congruence_rows(prepared(A[k], scale), b);
    N.noalias() += S.transpose() * S;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 8, 8>> eig(N);
  const auto& ev = eig.eigenvalues();  // ascending: ev[0], ev[1] span the null space
  condition = std::sqrt(ev[7] / std::max(ev[2], 1e-300));
  const V8 x = null_space_motor(eig.eigenvectors().col(0), eig.eigenvectors().col(1));
  Motor X;
  for (int k = 0; k < 8; ++k) X.c[k] = x[k] * (k >= 4 ? scale : 1.0);
  return normalized(X);
}

// The verdict on the rotation axes (of the robot-side motions A): every motion turning by
// min_angle or more has a known axis; two of them must differ by min_axis_angle.
HandEyeStatus axis_verdict(const std::vector<Motor>& A, const std::vector<Motor>& B, HandEyeResult& out,
                           const HandEyeOptions& o) {
  std::vector<Eigen::Vector3d> axes;
  Eigen::Vector3d ref = Eigen::Vector3d::UnitZ(), u, v;
  double max_turn = 0;
  for (std::size_t k = 0; k < A.size(); ++k) {
    const double turn = 0.5 * (motor_turn(A[k], u) + motor_turn(B[k], v));
    if (turn >= o.min_angle) axes.push_back(u);
    if (turn > max_turn) max_turn = turn, ref = u;
  }
  int big = 0;  // the axis as a line: its sign shown with the largest component positive
  ref.cwiseAbs().maxCoeff(&big);
  if (ref[big] < 0) ref = -ref;
  ref = ref + Eigen::Vector3d::Zero();  // -0 prints as 0
  char buf[400];
  if (axes.empty()) {
    std::snprintf(buf, sizeof buf, "no_rotation: every motion turns by less than min_angle = %.3g rad (the largest "
                  "by %.3g rad), so no rotation axis is known: add motions that rotate the tool about two non-parallel "
                  "axes", o.min_angle, max_turn);
    out.message = buf;
    return HandEyeStatus::no_rotation;
  }
  out.axis_spread = 0;
  for (const auto& w : axes) out.axis_spread = std::max(out.axis_spread, std::acos(std::min(1.0, std::abs(w.dot(ref)))));
  if (out.axis_spread < o.min_axis_angle) {
    std::snprintf(buf, sizeof buf, "parallel_axes: all %zu rotating motions turn about axes parallel to (%.3f, %.3f, "
                  "%.3f) (robot frame) within %.3g rad, so X's translation along that axis is unknown: add a motion "
                  "that rotates about an axis at least min_axis_angle = %.3g rad away from it", axes.size(), ref[0],
                  ref[1], ref[2], out.axis_spread, o.min_axis_angle);
    out.message = buf;
    return HandEyeStatus::parallel_axes;
  }
  return HandEyeStatus::ok;
}

}  // namespace

HandEyeStatus hand_eye_motors(const std::vector<Motor>& A, const std::vector<Motor>& B, HandEyeResult& out,
                              const HandEyeOptions& o) {
  if (A.size() != B.size())
    throw std::invalid_argument("hand_eye_motors: expected as many motions B as A, got " + std::to_string(A.size()) +
                                " and " + std::to_string(B.size()));
  for (std::size_t k = 0; k < A.size(); ++k)
    if (!A[k].is_unit(1e-9) || !B[k].is_unit(1e-9))
      throw std::invalid_argument("hand_eye_motors: motion " + std::to_string(k) + " is not a pair of unit rigid motors");
  out.motions = static_cast<int>(A.size());
  out.status = HandEyeStatus::too_few_poses;
  if (A.size() < 2) {
    out.message = "too_few_poses: " + std::to_string(A.size()) + " motion(s); at least 2 motions (3 poses) about "
                  "non-parallel rotation axes are needed";
    return out.status;
  }
  out.status = axis_verdict(A, B, out, o);
  if (out.status != HandEyeStatus::ok) return out.status;
  // One length scale for the 8 coefficients: the linear system mixes rotor (no unit) and
  // translation (length) parts, so its least squares would depend on the unit otherwise.
  double s2 = 0;
  for (std::size_t k = 0; k < A.size(); ++k)
    s2 += motor_translation(A[k]).squaredNorm() + motor_translation(B[k]).squaredNorm();
  const double scale = s2 > 0 ? std::sqrt(s2 / (2.0 * A.size())) : 1.0;
  // A and -A are one motion; A = X B ~X fixes the sign of B by the invariant scalar part
  // cos(angle/2) (prepared), except near a half turn, where that part is lost in the noise.
  // Those motions wait for a first X, which then gives their sign: the scalar part of
  // A ~(X B ~X) is +1 or -1.
  std::vector<double> sign(A.size(), 1.0);
  bool deferred = false;
  for (std::size_t k = 0; k < A.size(); ++k)
    if (std::min(std::abs(A[k].c[0]), std::abs(B[k].c[0])) < 0.2) sign[k] = 0.0, deferred = true;
  if (std::count(sign.begin(), sign.end(), 1.0) < 2) std::fill(sign.begin(), sign.end(), 1.0), deferred = false;
  Motor X = congruence_solve(A, B, sign, scale, out.condition);
  if (deferred) {
    for (std::size_t k = 0; k < A.size(); ++k) {
      if (sign[k] != 0.0) continue;
      const Motor a = prepared(A[k], 1.0), b = prepared(B[k], 1.0);
      sign[k] = (a * (X * b * X.reverse()).reverse()).c[0] < 0 ? -1.0 : 1.0;
    }
    X = congruence_solve(A, B, sign, scale, out.condition);
  }
  out.X = motor_to_matrix(normalized(X));
  out.message = "ok";
  return out.status;
}

namespace hand_eye_detail {

// The mean of the chain poses Q_i X C_i: Y when X fits (rotations by their chordal mean).
Mat4 chain_mean(const std::vector<Mat4>& Q, const std::vector<Mat4>& C, const Mat4& X) {
  Eigen::Matrix3d Rs = Eigen::Matrix3d::Zero();
  Eigen::Vector3d ts = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < Q.size(); ++i) {
    const Mat4 Yi = Q[i] * X * C[i];
    Rs += Yi.topLeftCorner<3, 3>();
    ts += Yi.topRightCorner<3, 1>();
  }
  Mat4 Y = Mat4::Identity();
  Y.topLeftCorner<3, 3>() = project_rotation(Rs);
  Y.topRightCorner<3, 1>() = ts / static_cast<double>(Q.size());
  return Y;
}

// RMS rotation (rad) and translation of the chain residuals Y^-1 Q_i X C_i, per component
// when per_component (the noise scale of one coordinate), else per pose.
void chain_rms(const std::vector<Mat4>& Q, const std::vector<Mat4>& C, const Mat4& X, const Mat4& Y, double& rot,
               double& trans, bool per_component) {
  const Mat4 Yi = inverse(Y);
  double r2 = 0, t2 = 0;
  for (std::size_t i = 0; i < Q.size(); ++i) {
    const Vec6 r = pose_residual(Yi * Q[i] * X * C[i]);
    r2 += r.head<3>().squaredNorm();
    t2 += r.tail<3>().squaredNorm();
  }
  const double n = static_cast<double>(Q.size()) * (per_component ? 3.0 : 1.0);
  rot = std::sqrt(r2 / n);
  trans = std::sqrt(t2 / n);
}

// Weighted cost sum |W r_i|^2 of the chain.
double chain_cost(const std::vector<Mat4>& Q, const std::vector<Mat4>& C, const Mat4& X, const Mat4& Y, const Mat6& W) {
  const Mat4 Yi = inverse(Y);
  double f = 0;
  for (std::size_t i = 0; i < Q.size(); ++i) f += (W * pose_residual(Yi * Q[i] * X * C[i])).squaredNorm();
  return f;
}

}  // namespace hand_eye_detail

namespace {

// Levenberg-Marquardt on X exp(dx), Y exp(dy).  E_i = Y^-1 Q_i X C_i moves as
// E_i exp(Ad(C_i^-1) dx) and E_i exp(-Ad(E_i^-1) dy); the residual (log R_E, t_E) moves by
// (omega, R_E v) for E exp(omega, v) to first order.  Returns the iterations.
int lm_chain(const std::vector<Mat4>& Q, const std::vector<Mat4>& C, Mat4& X, Mat4& Y, const Mat6& W,
             int max_iterations) {
  double f = chain_cost(Q, C, X, Y, W), lambda = 1e-3;
  int it = 0;
  for (; it < max_iterations; ++it) {
    Eigen::Matrix<double, 12, 12> H = Eigen::Matrix<double, 12, 12>::Zero();
    Eigen::Matrix<double, 12, 1> g = Eigen::Matrix<double, 12, 1>::Zero();
    const Mat4 Yi = inverse(Y);
    for (std::size_t i = 0; i < Q.size(); ++i) {
      const Mat4 E = Yi * Q[i] * X * C[i];
      Mat6 Dr = Mat6::Identity();
      Dr.bottomRightCorner<3, 3>() = E.topLeftCorner<3, 3>();
      Dr = W * Dr;
      Eigen::Matrix<double, 6, 12> J;
      J.leftCols<6>() = Dr * adjoint(inverse(C[i]));
      J.rightCols<6>() = -Dr * adjoint(inverse(E));
      const Vec6 r = W * pose_residual(E);
      H.noalias() += J.transpose() * J;
      g.noalias() += J.transpose() * r;
    }
    bool accepted = false;
    double fn = f;
    while (!accepted && lambda < 1e10) {
      const Eigen::Matrix<double, 12, 1> d = lm_step(H, g, lambda);
      const Mat4 Xn = right_update(X, d.head<6>()), Yn = right_update(Y, d.tail<6>());
      fn = chain_cost(Q, C, Xn, Yn, W);
      if (fn <= f) X = Xn, Y = Yn, accepted = true, lambda = std::max(lambda * 0.1, 1e-12);
      else lambda *= 10.0;
    }
    if (!accepted) break;
    const bool done = f - fn <= 1e-15 * f;
    f = fn;
    if (done) break;
  }
  return it + 1;
}

}  // namespace

namespace hand_eye_detail {

void refine_chain(const std::vector<Mat4>& Q, const std::vector<Mat4>& C, HandEyeResult& r, int max_iterations) {
  double scale = 0;
  for (const auto& c : C) scale += c.topRightCorner<3, 1>().squaredNorm();
  scale = std::sqrt(scale / static_cast<double>(C.size()));
  // The residuals whitened by their own covariance, estimated from them and estimated again
  // after each pass (iteratively reweighted least squares): first per block (rotation,
  // translation), then the full 6 x 6, whose rotation-translation terms carry the lever arm by
  // which rotation noise at one end of the chain moves the other end.
  double sr, st;
  chain_rms(Q, C, r.X, r.Y, sr, st, true);
  Mat6 W = Mat6::Identity();
  W.topLeftCorner<3, 3>() /= std::max(sr, 1e-12);
  W.bottomRightCorner<3, 3>() /= std::max(st, 1e-12 * std::max(scale, 1e-300));
  r.iterations = lm_chain(Q, C, r.X, r.Y, W, max_iterations);
  for (int round = 0; round < 2; ++round) {
    const Mat4 Yi = inverse(r.Y);
    Mat6 S = Mat6::Zero();
    for (std::size_t i = 0; i < Q.size(); ++i) {
      const Vec6 e = W * pose_residual(Yi * Q[i] * r.X * C[i]);  // in the current whitened units
      S.noalias() += e * e.transpose();
    }
    S /= static_cast<double>(Q.size());
    // Exact data (whitened residuals far below 1): nothing to reweight, and the inverse of a
    // vanishing covariance would overflow the weights.
    if (!(S.trace() > 1e-12)) break;
    // shrunk towards its diagonal (by 0.4): N residual vectors estimate its 21 numbers
    S = 0.6 * S + 0.4 * Mat6(S.diagonal().asDiagonal());
    S.diagonal().array() += 1e-9 * S.trace();
    const Eigen::LLT<Mat6> llt(S);
    if (llt.info() != Eigen::Success) break;
    W = Mat6(llt.matrixL().solve(Mat6::Identity())) * W;
    r.iterations = lm_chain(Q, C, r.X, r.Y, W, max_iterations);
  }
  chain_rms(Q, C, r.X, r.Y, r.rotation_rms, r.translation_rms);
}

std::vector<Mat4> chain_robot_side(const std::vector<Eigen::Matrix4d>& robot, HandEyeSetup setup) {
  std::vector<Mat4> Q(robot.size());
  for (std::size_t i = 0; i < robot.size(); ++i) {
    check_rigid_pose(robot[i], "robot[" + std::to_string(i) + "]");
    Q[i] = setup == HandEyeSetup::eye_in_hand ? robot[i] : inverse(robot[i]);
  }
  return Q;
}

}  // namespace hand_eye_detail

HandEyeResult hand_eye(const std::vector<Eigen::Matrix4d>& robot, const std::vector<Eigen::Matrix4d>& camera,
                       HandEyeSetup setup, const HandEyeOptions& o) {
  if (!(o.min_angle >= 0 && o.min_angle < pi) || !(o.min_axis_angle >= 0 && o.min_axis_angle < pi / 2) ||
      o.max_iterations < 0)
    throw std::invalid_argument("hand_eye: expected 0 <= min_angle < pi, 0 <= min_axis_angle < pi/2 and "
                                "max_iterations >= 0");
  if (robot.size() != camera.size())
    throw std::invalid_argument("hand_eye: expected as many camera poses as robot poses, got " +
                                std::to_string(robot.size()) + " robot and " + std::to_string(camera.size()) + " camera");
  const std::vector<Mat4> Q = chain_robot_side(robot, setup);
  for (std::size_t i = 0; i < camera.size(); ++i) check_rigid_pose(camera[i], "camera[" + std::to_string(i) + "]");
  // Every pair of views i < j is a motion: A = Q_j^-1 Q_i, B = C_j C_i^-1 with A X = X B.
  std::vector<Motor> Qm(Q.size()), Cm(Q.size()), A, B;
  for (std::size_t i = 0; i < Q.size(); ++i) Qm[i] = matrix_to_motor(Q[i]), Cm[i] = matrix_to_motor(camera[i]);
  for (std::size_t i = 0; i < Q.size(); ++i)
    for (std::size_t j = i + 1; j < Q.size(); ++j) {
      A.push_back(normalized(Qm[j].reverse() * Qm[i]));
      B.push_back(normalized(Cm[j] * Cm[i].reverse()));
    }
  HandEyeResult r;
  if (hand_eye_motors(A, B, r, o) != HandEyeStatus::ok) {
    r.X = Mat4::Identity();
    return r;
  }
  r.X_linear = r.X;
  r.Y = chain_mean(Q, camera, r.X);
  if (o.refine) refine_chain(Q, camera, r, o.max_iterations);
  else chain_rms(Q, camera, r.X, r.Y, r.rotation_rms, r.translation_rms);
  return r;
}

HandEyeResult robot_world_hand_eye(const std::vector<Eigen::Matrix4d>& robot, const std::vector<Eigen::Matrix4d>& camera,
                                   const HandEyeOptions& options) {
  return hand_eye(robot, camera, HandEyeSetup::eye_in_hand, options);
}

}  // namespace cgakin
