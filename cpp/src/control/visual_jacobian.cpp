// The visual Jacobian (section 7, eqs 102-113); see cgakin/control/visual_jacobian.hpp.
#include "cgakin/control/visual_jacobian.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"

namespace cgakin {

const char* to_string(VisualCase c) noexcept { return c == VisualCase::eye_in_hand ? "eye_in_hand" : "eye_to_hand"; }

VisualCase visual_case_from_string(const std::string& s) {
  if (s == "eye_in_hand") return VisualCase::eye_in_hand;
  if (s == "eye_to_hand") return VisualCase::eye_to_hand;
  throw std::invalid_argument("visual case: expected 'eye_in_hand' or 'eye_to_hand', got '" + s + "'");
}

std::array<Multivector, 2> camera_lines(const Camera& camera) {
  const auto pi = camera.planes();
  return {pi[0] ^ pi[2], pi[1] ^ pi[2]};  // (109), (110)
}

Eigen::Vector2d image_velocity(const Camera& camera, const Multivector& X, const Multivector& Xdot) {
  const auto pi = camera.planes();
  const double m3 = (pi[2] | X).scalar();
  double size = 0;
  for (int k = 0; k < Multivector::size; ++k) size += std::abs(pi[2][k]) * std::abs(X[k]);
  if (!(std::abs(m3) > 1e-12 * size))
    throw std::domain_error("image_velocity: the point lies in the focal plane (pi3 . X = 0)");
  const double kappa = 1.0 / (m3 * m3);
  const Multivector Lx = pi[0] ^ pi[2], Ly = pi[1] ^ pi[2];
  // (108)/(111) with the sign of (107): sdot = -kappa (X . L) . Xdot.
  return {-kappa * ((X | Lx) | Xdot).scalar(), -kappa * ((X | Ly) | Xdot).scalar()};
}

void projection_rows(const Camera& camera, double P[12]) noexcept {
  const cv::Matx34d M = camera.projection_matrix();
  for (int i = 0; i < 12; ++i) P[i] = M.val[i];
}

bool visual_jacobian(const double P[12], const LineBivector* lines, std::size_t n, const double x[3], VisualCase c,
                     double* J) noexcept {
  // m_i = pi_i . X (103).
  const double m1 = P[0] * x[0] + P[1] * x[1] + P[2] * x[2] + P[3];
  const double m2 = P[4] * x[0] + P[5] * x[1] + P[6] * x[2] + P[7];
  const double m3 = P[8] * x[0] + P[9] * x[1] + P[10] * x[2] + P[11];
  const double size = std::abs(P[8] * x[0]) + std::abs(P[9] * x[1]) + std::abs(P[10] * x[2]) + std::abs(P[11]);
  // m3 is the point's depth (K's last row is (0, 0, 1)): in the focal plane or behind the
  // camera the point has no image, and neither has its velocity (as Camera::project).
  if (!(m3 > 1e-12 * size)) return false;
  // -kappa (X . L_x) = kappa (m3 pi1 - m1 pi3): the Euclidean row w_x (eye-to-hand);
  // eye-in-hand flips the sign (113).
  const double k = (c == VisualCase::eye_to_hand ? 1.0 : -1.0) / (m3 * m3);
  const double wx0 = k * (m3 * P[0] - m1 * P[8]), wx1 = k * (m3 * P[1] - m1 * P[9]), wx2 = k * (m3 * P[2] - m1 * P[10]);
  const double wy0 = k * (m3 * P[4] - m2 * P[8]), wy1 = k * (m3 * P[5] - m2 * P[9]), wy2 = k * (m3 * P[6] - m2 * P[10]);
  const Eigen::Vector3d xv(x[0], x[1], x[2]);
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d v = point_velocity(lines[j], xv);  // X . L'_j (72)
    J[j] = wx0 * v[0] + wx1 * v[1] + wx2 * v[2];
    J[n + j] = wy0 * v[0] + wy1 * v[1] + wy2 * v[2];
  }
  return true;
}

std::string no_image_reason(const double P[12], const double x[3]) {
  const double m3 = P[8] * x[0] + P[9] * x[1] + P[10] * x[2] + P[11];
  const double size = std::abs(P[8] * x[0]) + std::abs(P[9] * x[1]) + std::abs(P[10] * x[2]) + std::abs(P[11]);
  if (!(std::abs(m3) > 1e-12 * size)) return "the point lies in the focal plane of the camera (pi3 . X = 0)";
  return "the point is behind the camera (depth pi3 . X = " + std::to_string(m3) + " < 0): it has no image";
}

void visual_jacobian(const Camera& camera, const LineBivector* lines, std::size_t n, const Eigen::Vector3d& x,
                     VisualCase c, double* J) {
  if (!x.allFinite()) throw std::invalid_argument("visual_jacobian: the point contains NaN or infinity");
  double P[12];
  projection_rows(camera, P);
  if (!visual_jacobian(P, lines, n, x.data(), c, J))
    throw std::domain_error("visual_jacobian: " + no_image_reason(P, x.data()));
}

void visual_jacobian_reference(const Camera& camera, const std::vector<Multivector>& lines, const Eigen::Vector3d& x,
                               VisualCase c, double* J) {
  const auto pi = camera.planes();
  const Multivector X = up(x[0], x[1], x[2]);
  const double m3 = (pi[2] | X).scalar();
  if (m3 == 0.0) throw std::domain_error("visual_jacobian_reference: the point lies in the focal plane");
  const double kappa = 1.0 / (m3 * m3);
  const double sign = c == VisualCase::eye_in_hand ? 1.0 : -1.0;  // (113) holds for eye-in-hand
  const Multivector XLx = X | (pi[0] ^ pi[2]), XLy = X | (pi[1] ^ pi[2]);  // X . L_x, X . L_y (109-111)
  const std::size_t n = lines.size();
  for (std::size_t j = 0; j < n; ++j) {
    const Multivector Xdot = X | lines[j];  // X . L'_j (72, 112)
    J[j] = sign * kappa * (XLx | Xdot).scalar();
    J[n + j] = sign * kappa * (XLy | Xdot).scalar();
  }
}

Camera camera_on_tip(const Camera& camera, const Motor& tip) {
  // x_cam = R x_tip + t and x_w = R_t x_tip + t_t give x_cam = R R_t^T (x_w - t_t) + t.
  double Rt[9], tt[3];
  kin::motor_rotation(tip, Rt);
  motor_translation(tip, tt);
  const cv::Matx33d R_t(Rt);
  const cv::Matx33d R = camera.R() * R_t.t();
  const Eigen::Vector3d t = camera.t() - matx_mul(R, Eigen::Vector3d(tt[0], tt[1], tt[2]));
  return camera.with_pose(R, t);
}

void visual_jacobian(const Camera& camera, const Chain& chain, ChainData& data, const double* q, std::size_t nq,
                     const Eigen::Vector3d& x, VisualCase c, double* J) {
  if (!x.allFinite()) throw std::invalid_argument("visual_jacobian: the point contains NaN or infinity");
  if (chain.has_mimic())
    throw std::invalid_argument("visual_jacobian: chains with mimic joints are not supported (one column per axis)");
  forward(chain, data, q, nq);
  if (c == VisualCase::eye_in_hand) {
    visual_jacobian(camera_on_tip(camera, data.tip), data.lines.data(), chain.dof(), x, c, J);
  } else {
    double xw[3];
    apply_point(data.tip, x.data(), xw);
    visual_jacobian(camera, data.lines.data(), chain.dof(), Eigen::Vector3d(xw[0], xw[1], xw[2]), c, J);
  }
}

}  // namespace cgakin
