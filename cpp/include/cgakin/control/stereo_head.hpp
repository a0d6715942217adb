// The stereo head as the paper's 3-DOF system (section 9.1, eqs 125-129).
//
// A PanTilt (cgakin/ik/pan_tilt.hpp: world y up, pan about +y through the
// origin, tilt about the pan-rotated +x through p1 = (0, h, 0), cameras'
// centre p2 = p1 + d2 e2 at home, home optical axis +e3) carrying two
// identical cameras at -+baseline/2 along the head camera's x axis ("right"),
// both looking along the optical axis (a parallel rig: x_r = x_l + (-b, 0, 0),
// OpenCV's stereo convention).
//
// The paper's joints and home point in this frame:
//   L1 (125) the pan axis, the y axis (the paper's -e31, up to orientation);
//   L2 (126) the tilt axis through p1 along +x (the paper's e12 + d1 e1 einf,
//        an axis along e3 at height d1: the paper's e3 is our e1);
//   L3 (127) the virtual prismatic depth joint, the line at infinity e3 ^ einf
//        along the home optical axis (the paper's e1 einf: its optical axis e1
//        is our e3);
//   x_p (128) the home point d3 e1 + (d1 + d2) e2 of the paper is our
//        (d1 + d2) e2 + d3 e3 = p2 + d3 e3 with d1 = h; here the depth joint q3
//        carries d3 (q3 = 0 is the cameras' centre p2), so
//        x'_p(q) = M1 M2 M3(q3) p2 ~M3 ~M2 ~M1  with M_i = exp(-q_i/2 L_i)  (128)
//        is the point at depth q3 on the current optical axis;
//   (129) the state equation xdot'_p = (x'_p . L'_1, x'_p . L'_2, x'_p . L'_3) u,
//        the columns j_i (134-136) computed by fixation_jacobian().
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <Eigen/Core>

#include "cgakin/ik/pan_tilt.hpp"
#include "cgakin/kinematics/chain.hpp"
#include "cgakin/vision/camera.hpp"
#include "cgakin/vision/stereo_rig.hpp"

namespace cgakin {

/// The head's kinematic chain (pan, tilt) built from PanTilt::joint_lines():
/// revolute joints "pan" and "tilt" with the PanTilt's limits, the home tip the
/// head camera frame of PanTilt::fk at q = 0 (origin p2, x right, y down,
/// z the optical axis).  The one place the control layer builds it (to be
/// replaced by PanTilt::chain() when the IK layer provides it).
[[nodiscard]] Chain pan_tilt_chain(const PanTilt& head);

/// The 3-DOF chain of section 9.1: the joints of `head_chain` followed by the
/// virtual prismatic depth joint L3 along the home optical axis (127), tip the
/// same home frame, so the tip's origin is x'_p (128) for q = (pan, tilt, depth).
/// `optical_axis` is the home optical axis (unit, world).
[[nodiscard]] Chain fixation_chain(const Chain& head_chain, const Eigen::Vector3d& optical_axis);

/// The pan-tilt head with two identical cameras, as the 3-DOF system of section 9.1
/// (see the header comment): its chains, rigs, fixation point and Jacobians at q.
class StereoHead {
 public:
  /// The default camera: 640 x 480, fx = fy = 600 px, principal point at the
  /// image centre (319.5, 239.5), no distortion.
  [[nodiscard]] static Camera default_camera();
  /// camera: intrinsics, distortion and image size of both cameras (its pose is
  /// ignored).  Throws std::invalid_argument for a non-finite baseline or one <= 0
  /// (zero: both cameras in one place, nothing can be triangulated).
  explicit StereoHead(PanTilt pan_tilt = PanTilt(), double baseline = 0.12, const Camera& camera = default_camera());

  /// The pan-tilt mechanism.
  [[nodiscard]] const PanTilt& pan_tilt() const noexcept { return pan_tilt_; }
  /// Distance between the two optical centres (length).
  [[nodiscard]] double baseline() const noexcept { return baseline_; }
  /// The intrinsic camera (identity pose).
  [[nodiscard]] const Camera& camera() const noexcept { return camera_; }
  /// (pan, tilt) chain, tip = head camera frame.
  [[nodiscard]] const Chain& chain() const noexcept { return chain_; }
  /// (pan, tilt, depth) chain of section 9.1, tip origin = x'_p.
  [[nodiscard]] const Chain& fixation_chain() const noexcept { return fixation_; }
  /// The cameras' centre p2 at home.
  [[nodiscard]] Eigen::Vector3d home_center() const noexcept { return p2_; }
  /// A size of the head, |h| + d2 (the scale of the controller's defaults).
  [[nodiscard]] double size() const noexcept;

  /// Head camera frame at q = (pan, tilt): R_wc (columns x right, y down, z the
  /// optical axis, world) and its origin (the cameras' centre).  q unchecked.
  void head_frame(const double q[2], Eigen::Matrix3d& R_wc, Eigen::Vector3d& origin) const noexcept;
  /// The two cameras at q.  Throws std::invalid_argument for a non-finite q.
  [[nodiscard]] StereoRig rig(const double q[2]) const;
  /// The point at `depth` on the optical axis (eq 128).  Throws for non-finite input.
  [[nodiscard]] Eigen::Vector3d fixation_point(const double q[2], double depth) const;
  /// Eye-in-hand visual Jacobian of the fixed world point x at q (eq 113): rows
  /// (u_left, v_left, u_right, v_right) in pixels, columns (pan, tilt).
  /// Throws std::invalid_argument for non-finite input, std::domain_error if x is
  /// in a focal plane.
  [[nodiscard]] Eigen::Matrix<double, 4, 2> visual_jacobian(const double q[2], const Eigen::Vector3d& x) const;
  /// Section 9.1-9.3 at q = (pan, tilt, depth): the fixation point x'_p (128) and
  /// the columns j_i = x'_p . L'_i (134-136) of J (129).  q unchecked; allocation-free.
  void fixation_jacobian(const double q[3], Eigen::Vector3d& xp, Eigen::Matrix3d& J) const noexcept;

 private:
  PanTilt pan_tilt_;
  double baseline_;
  Camera camera_;
  Chain chain_, fixation_;
  Eigen::Vector3d p2_;
};

}  // namespace cgakin
