// The classical baseline: image-based visual servoing of the stereo head with
// ViSP's point feature (Chaumette & Hutchinson 2006; vpFeaturePoint).
//
// Features s = (u_l, v_l, u_r, v_r) (pixels), desired s*, e = s - s*.  The
// interaction matrix of a normalized image point (x, y) at depth Z for the
// camera twist (v, omega) in the camera frame is
//   L = [ -1/Z   0   x/Z   x y   -(1 + x^2)   y ]
//       [  0   -1/Z  y/Z  1 + y^2   -x y     -x ],
// times the 2x2 intrinsic block [fx s; 0 fy] for pixels.  The camera twist of
// joint j of the head is (R_cw (n'_j x c + m'_j), R_cw n'_j) from its moved
// axis line L'_j = (n'_j, m'_j) (eq 71) and the optical centre c.  The law is
//   qdot = -lambda (L J)^+ e
// with (L J) the stacked 2k x 2 matrix of the k cameras that see the target,
// its pseudo-inverse damped as in the pan-tilt controller (h = |c1 ^ c2| / |c2|
// of its columns, in px/rad), then the same rate bounds and joint limits.
// Pixels are those of the distortion-free camera (undistorted).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <array>
#include <limits>

#include <Eigen/Core>

#include "cgakin/control/pan_tilt_controller.hpp"
#include "cgakin/control/stereo_head.hpp"

namespace cgakin {

/// ViSP's vpFeaturePoint interaction matrix at (x, y, Z): 2 x 6 row-major,
/// columns (v_x, v_y, v_z, w_x, w_y, w_z) of the camera twist in the camera frame.
void point_interaction_matrix(double x, double y, double Z, double L[12]) noexcept;

/// Gains, rate bounds and damping of IbvsController.
struct IbvsOptions {
  double gain = 1.0;                        ///< lambda of the law (1/s), > 0
  std::array<double, 2> max_rate{3.0, 3.0};  ///< |pan rate|, |tilt rate| bounds (rad/s), > 0
  /// lambda_max of the damping (px/rad); NaN: 0.1 fx.  0 disables it.
  double damping = std::numeric_limits<double>::quiet_NaN();
  /// h0 (px/rad) below which it acts; NaN: equal to the damping.
  double singular_threshold = std::numeric_limits<double>::quiet_NaN();
};

/// One IbvsController step.
struct IbvsResult {
  Eigen::Vector2d rates = Eigen::Vector2d::Zero();  ///< (pan, tilt) rates
  /// e = s - s* (u_l, v_l, u_r, v_r), NaN for a camera without a measurement.
  Eigen::Vector4d error = Eigen::Vector4d::Constant(std::numeric_limits<double>::quiet_NaN());
  ControlStatus status = ControlStatus::no_target;
  int cameras = 0;  ///< cameras used (0, 1 or 2)
  double singularity = std::numeric_limits<double>::quiet_NaN();  ///< h (px/rad)
  double damping = 0.0;  ///< lambda used (0: the undamped pseudo-inverse)
  bool saturated = false, limited = false;  ///< a max_rate bound scaled the rates / a joint limit clipped one
};

/// Point-feature image-based visual servoing of the pan-tilt head (ViSP's vpFeaturePoint):
/// qdot = -gain (L J)^+ (s - s*), the baseline of the controllers of section 9.
class IbvsController {
 public:
  /// Throws std::invalid_argument for bad options (as PanTiltController).
  explicit IbvsController(StereoHead head, IbvsOptions options = {});
  /// The head being steered.
  [[nodiscard]] const StereoHead& head() const noexcept { return head_; }
  /// The options with the defaults resolved.
  [[nodiscard]] const IbvsOptions& options() const noexcept { return opt_; }

  /// The interaction matrix times the head Jacobian for one camera (0 left, 1
  /// right) at q, for the pixel uv at depth Z (2 x 2, row-major: rows u, v,
  /// columns pan, tilt).  q, uv unchecked.
  void feature_jacobian(const double q[2], int camera, const double uv[2], double Z, double LJ[4]) const noexcept;

  /// The default desired features: the (distortion-free) pixels of the fixation
  /// point at `depth` on the optical axis, (cx +- fx b / (2 depth), cy) in the
  /// left / right camera, whatever q.
  void desired_features(double depth, double uvd_left[2], double uvd_right[2]) const noexcept;

  /// One step at q = (pan, tilt): uv_left / uv_right the measured pixels (nullptr:
  /// not seen), uvd_* the desired pixels (nullptr: desired_features at the mean
  /// of the two depths), depth[2] the point's depth in each
  /// camera, dt the step (for the joint limits).  Throws std::invalid_argument
  /// for non-finite input, depth <= 0 or dt <= 0.
  [[nodiscard]] IbvsResult step(const double q[2], const double* uv_left, const double* uv_right,
                                const double uvd_left[2], const double uvd_right[2], const double depth[2],
                                double dt) const;

 private:
  StereoHead head_;
  IbvsOptions opt_;
};

}  // namespace cgakin
