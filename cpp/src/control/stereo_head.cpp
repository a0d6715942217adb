// The stereo head as the 3-DOF system of section 9.1; see cgakin/control/stereo_head.hpp.
#include "cgakin/control/stereo_head.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/control/visual_jacobian.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"

namespace cgakin {

namespace {

void check_finite(const double* v, int n, const char* what) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string(what) + " contains NaN or infinity (entry " + std::to_string(i) + ")");
}

}  // namespace

Chain pan_tilt_chain(const PanTilt& head) {
  // The ik layer's own chain of the head (PanTilt::chain(): pan, tilt, the home
  // camera frame of PanTilt::fk(0) as the tip).
  return head.chain();
}

Chain fixation_chain(const Chain& head_chain, const Eigen::Vector3d& optical_axis) {
  std::vector<Joint> joints = head_chain.joints();
  Joint depth;
  depth.name = "depth";
  depth.type = JointType::prismatic;
  depth.axis = kin::line_at_infinity(optical_axis);  // L3 = e3 ^ einf at home (127)
  depth.home_frame = head_chain.home_tip();
  joints.push_back(depth);
  return Chain(std::move(joints), head_chain.home_tip(), head_chain.base_name(), "fixation_point");
}

Camera StereoHead::default_camera() {
  return Camera(cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1), {}, cv::Matx33d::eye(), Eigen::Vector3d(0, 0, 0),
                cv::Size(640, 480));
}

StereoHead::StereoHead(PanTilt pan_tilt, double baseline, const Camera& camera)
    : pan_tilt_(pan_tilt),
      baseline_(baseline),
      camera_(camera.with_pose(cv::Matx33d::eye(), Eigen::Vector3d(0, 0, 0))),
      chain_(pan_tilt_chain(pan_tilt_)),
      fixation_(cgakin::fixation_chain(chain_, Eigen::Vector3d(0, 0, 1))),
      p2_(0.0, pan_tilt.h() + pan_tilt.d2(), 0.0) {
  // Zero baseline: both cameras in one place, whose rays never meet -- nothing could be
  // triangulated (section 8.1) and the depth of the fixation point is unobservable.
  if (!std::isfinite(baseline) || !(baseline > 0))
    throw std::invalid_argument("StereoHead: baseline must be a finite length > 0 (two distinct cameras), got " +
                                std::to_string(baseline));
}

double StereoHead::size() const noexcept {
  const double s = std::abs(pan_tilt_.h()) + pan_tilt_.d2();
  return s > 0 ? s : 1.0;
}

void StereoHead::head_frame(const double q[2], Eigen::Matrix3d& R_wc, Eigen::Vector3d& origin) const noexcept {
  const Motor M = tip_motor_unchecked(chain_, q);
  double R[9], t[3];
  kin::motor_rotation(M, R);
  motor_translation(M, t);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_wc(r, c) = R[3 * r + c];
  origin = Eigen::Vector3d(t[0], t[1], t[2]);
}

StereoRig StereoHead::rig(const double q[2]) const {
  check_finite(q, 2, "StereoHead.rig: q");
  Eigen::Matrix3d Rwc;
  Eigen::Vector3d o;
  head_frame(q, Rwc, o);
  cv::Matx33d Rcw;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Rcw(r, c) = Rwc(c, r);
  const Eigen::Vector3d x = Rwc.col(0);
  const Eigen::Vector3d cl = o - 0.5 * baseline_ * x, cr = o + 0.5 * baseline_ * x;
  const Eigen::Matrix3d Rcw_e = Rwc.transpose();
  const Eigen::Vector3d tl = -(Rcw_e * cl), tr = -(Rcw_e * cr);
  return StereoRig(camera_.with_pose(Rcw, tl), camera_.with_pose(Rcw, tr));
}

Eigen::Vector3d StereoHead::fixation_point(const double q[2], double depth) const {
  check_finite(q, 2, "StereoHead.fixation_point: q");
  if (!std::isfinite(depth)) throw std::invalid_argument("StereoHead.fixation_point: depth must be finite");
  const double q3[3] = {q[0], q[1], depth};
  Eigen::Vector3d xp;
  Eigen::Matrix3d J;
  fixation_jacobian(q3, xp, J);
  return xp;
}

Eigen::Matrix<double, 4, 2> StereoHead::visual_jacobian(const double q[2], const Eigen::Vector3d& x) const {
  check_finite(q, 2, "StereoHead.visual_jacobian: q");
  if (!x.allFinite()) throw std::invalid_argument("StereoHead.visual_jacobian: the point contains NaN or infinity");
  // The moved joint lines L'_1 = L_1, L'_2 = M_1 L_2 ~M_1 (eq 71).
  LineBivector lines[2];
  const LineBivector* L = chain_.axes();
  (void)walk_joints(chain_, q, [&](std::size_t j, const Motor& before, const Motor&) {
    lines[j] = j == 0 ? L[0] : kin::transform_line(before, L[j]);
  });
  const StereoRig r = rig(q);
  Eigen::Matrix<double, 4, 2> J;
  const Camera* cams[2] = {&r.left(), &r.right()};
  for (int k = 0; k < 2; ++k) {
    double P[12], Jk[4];
    projection_rows(*cams[k], P);
    if (!cgakin::visual_jacobian(P, lines, 2, x.data(), VisualCase::eye_in_hand, Jk))
      throw std::domain_error(std::string("StereoHead.visual_jacobian: ") + (k ? "right" : "left") + " camera: " +
                              no_image_reason(P, x.data()));
    J(2 * k, 0) = Jk[0], J(2 * k, 1) = Jk[1], J(2 * k + 1, 0) = Jk[2], J(2 * k + 1, 1) = Jk[3];
  }
  return J;
}

void StereoHead::fixation_jacobian(const double q[3], Eigen::Vector3d& xp, Eigen::Matrix3d& J) const noexcept {
  LineBivector lines[3];
  const LineBivector* L = fixation_.axes();
  const Motor tip = walk_joints(fixation_, q, [&](std::size_t j, const Motor& before, const Motor&) {
    lines[j] = j == 0 ? L[0] : kin::transform_line(before, L[j]);  // L'_i (134-136)
  });
  double t[3];
  motor_translation(tip, t);  // x'_p (128)
  xp = Eigen::Vector3d(t[0], t[1], t[2]);
  for (int j = 0; j < 3; ++j) J.col(j) = point_velocity(lines[j], xp);  // j_i = x'_p . L'_i
}

}  // namespace cgakin
