// Image-based visual servoing baseline (ViSP's point feature); see cgakin/control/ibvs.hpp.
#include "cgakin/control/ibvs.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"

namespace cgakin {

void point_interaction_matrix(double x, double y, double Z, double L[12]) noexcept {
  const double iz = 1.0 / Z;
  L[0] = -iz, L[1] = 0.0, L[2] = x * iz, L[3] = x * y, L[4] = -(1.0 + x * x), L[5] = y;
  L[6] = 0.0, L[7] = -iz, L[8] = y * iz, L[9] = 1.0 + y * y, L[10] = -x * y, L[11] = -x;
}

IbvsController::IbvsController(StereoHead head, IbvsOptions options) : head_(std::move(head)), opt_(options) {
  const double fx = head_.camera().K()(0, 0);
  if (std::isnan(opt_.damping)) opt_.damping = 0.1 * fx;
  if (std::isnan(opt_.singular_threshold)) opt_.singular_threshold = opt_.damping;
  if (!std::isfinite(opt_.gain) || !(opt_.gain > 0))
    throw std::invalid_argument("IbvsController: gain must be finite and > 0, got " + std::to_string(opt_.gain));
  for (int i = 0; i < 2; ++i)
    if (std::isnan(opt_.max_rate[i]) || !(opt_.max_rate[i] > 0))
      throw std::invalid_argument("IbvsController: max_rate[" + std::to_string(i) + "] must be > 0");
  if (!std::isfinite(opt_.damping) || opt_.damping < 0 || !std::isfinite(opt_.singular_threshold) ||
      opt_.singular_threshold < 0)
    throw std::invalid_argument("IbvsController: damping and singular_threshold must be finite and >= 0");
}

void IbvsController::feature_jacobian(const double q[2], int camera, const double uv[2], double Z,
                                      double LJ[4]) const noexcept {
  // Moved joint lines and the head frame at q.
  LineBivector lines[2];
  const Chain& chain = head_.chain();
  const LineBivector* L = chain.axes();
  const Motor M = walk_joints(chain, q, [&](std::size_t j, const Motor& before, const Motor&) {
    lines[j] = j == 0 ? L[0] : kin::transform_line(before, L[j]);
  });
  double R[9], o[3];
  kin::motor_rotation(M, R);  // R_wc row-major: columns x right, y down, z optical axis
  motor_translation(M, o);
  const double s = (camera == 0 ? -0.5 : 0.5) * head_.baseline();
  const double c[3] = {o[0] + s * R[0], o[1] + s * R[3], o[2] + s * R[6]};  // optical centre
  // Camera twist of each joint, in the camera frame (R_cw = R_wc^T).
  double twist[6][2];
  for (int j = 0; j < 2; ++j) {
    const Eigen::Vector3d nv = kin::line_direction(lines[j]);
    const double n[3] = {nv[0], nv[1], nv[2]};
    double v[3];
    const double* m = &lines[j].c[3];
    v[0] = n[1] * c[2] - n[2] * c[1] + m[0];
    v[1] = n[2] * c[0] - n[0] * c[2] + m[1];
    v[2] = n[0] * c[1] - n[1] * c[0] + m[2];
    for (int r = 0; r < 3; ++r) {
      twist[r][j] = R[r] * v[0] + R[3 + r] * v[1] + R[6 + r] * v[2];
      twist[3 + r][j] = R[r] * n[0] + R[3 + r] * n[1] + R[6 + r] * n[2];
    }
  }
  const cv::Matx33d& K = head_.camera().K();
  const double fx = K(0, 0), sk = K(0, 1), fy = K(1, 1), cx = K(0, 2), cy = K(1, 2);
  const double y = (uv[1] - cy) / fy, x = (uv[0] - cx - sk * y) / fx;
  double Lm[12];
  point_interaction_matrix(x, y, Z, Lm);
  for (int j = 0; j < 2; ++j) {
    double ax = 0, ay = 0;
    for (int k = 0; k < 6; ++k) ax += Lm[k] * twist[k][j], ay += Lm[6 + k] * twist[k][j];
    LJ[j] = fx * ax + sk * ay;  // pixels: [fx s; 0 fy] L J
    LJ[2 + j] = fy * ay;
  }
}

void IbvsController::desired_features(double depth, double uvd_left[2], double uvd_right[2]) const noexcept {
  // The point o + depth z seen from the centres o -+ (b/2) x: camera coordinates (+-b/2, 0, depth).
  const cv::Matx33d& K = head_.camera().K();
  const double du = K(0, 0) * 0.5 * head_.baseline() / depth;
  uvd_left[0] = K(0, 2) + du, uvd_left[1] = K(1, 2);
  uvd_right[0] = K(0, 2) - du, uvd_right[1] = K(1, 2);
}

IbvsResult IbvsController::step(const double q[2], const double* uv_left, const double* uv_right,
                                const double uvd_left[2], const double uvd_right[2], const double depth[2],
                                double dt) const {
  auto finite = [](const double* v, int n, const char* what) {
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(v[i])) throw std::invalid_argument(std::string("IbvsController.step: ") + what + " contains NaN or infinity");
  };
  finite(q, 2, "q");
  if (uv_left) finite(uv_left, 2, "uv_left");
  if (uv_right) finite(uv_right, 2, "uv_right");
  if (uvd_left) finite(uvd_left, 2, "uv_desired_left");
  if (uvd_right) finite(uvd_right, 2, "uv_desired_right");
  finite(depth, 2, "depth");
  if (!(depth[0] > 0) || !(depth[1] > 0))
    throw std::invalid_argument("IbvsController.step: depth must be > 0 in both cameras");
  double dl[2], dr[2];
  desired_features(0.5 * (depth[0] + depth[1]), dl, dr);
  if (!uvd_left) uvd_left = dl;
  if (!uvd_right) uvd_right = dr;
  if (!std::isfinite(dt) || !(dt > 0)) throw std::invalid_argument("IbvsController.step: dt must be finite and > 0");
  IbvsResult r;
  const double* uv[2] = {uv_left, uv_right};
  const double* uvd[2] = {uvd_left, uvd_right};
  // Columns c1, c2 of the stacked L J and the right-hand side (L J)^T e.
  double g11 = 0, g12 = 0, g22 = 0, b1 = 0, b2 = 0;
  for (int k = 0; k < 2; ++k) {
    if (!uv[k]) continue;
    double LJ[4];
    feature_jacobian(q, k, uv[k], depth[k], LJ);
    const double e0 = uv[k][0] - uvd[k][0], e1 = uv[k][1] - uvd[k][1];
    r.error[2 * k] = e0, r.error[2 * k + 1] = e1;
    g11 += LJ[0] * LJ[0] + LJ[2] * LJ[2];
    g22 += LJ[1] * LJ[1] + LJ[3] * LJ[3];
    g12 += LJ[0] * LJ[1] + LJ[2] * LJ[3];
    b1 += LJ[0] * e0 + LJ[2] * e1;
    b2 += LJ[1] * e0 + LJ[3] * e1;
    ++r.cameras;
  }
  if (r.cameras == 0) return r;  // no target: hold
  const double area2 = std::max(0.0, g11 * g22 - g12 * g12);  // |c1 ^ c2|^2 (Gram, eq 141-144)
  r.singularity = g22 > 0 ? std::sqrt(area2 / g22) : 0.0;
  r.damping = damping_of(r.singularity, opt_.damping, opt_.singular_threshold);
  const double l2 = r.damping * r.damping;
  const double d = area2 + l2 * (g11 + g22) + l2 * l2;
  if (d > 0) {
    // qdot = -lambda (L J)^+ e, (L J)^+ = (G + l2 I)^-1 (L J)^T
    r.rates[0] = -opt_.gain * ((g22 + l2) * b1 - g12 * b2) / d;
    r.rates[1] = -opt_.gain * ((g11 + l2) * b2 - g12 * b1) / d;
  }
  const auto& lo = head_.pan_tilt().lower();
  const auto& hi = head_.pan_tilt().upper();
  limit_rates(q, 2, dt, opt_.max_rate.data(), lo.data(), hi.data(), r.rates.data(), r.saturated, r.limited);
  if (r.damping > 0 || !(d > 0))
    r.status = ControlStatus::singular;
  else if (r.saturated || r.limited)
    r.status = ControlStatus::saturated;
  else
    r.status = ControlStatus::tracking;
  return r;
}

}  // namespace cgakin
