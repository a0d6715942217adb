// The pose of a known target from its image points: one camera by PnP, a stereo rig by
// triangulation by lines and a rigid fit (the measurement of position-based visual
// servoing, Chaumette & Hutchinson 2006 section IV; paper section 8.1 for the rays).
//
// The result is the motor T of x_cam = R x_obj + t, object -> camera coordinates (for a
// rig: the left camera's).  The camera's own world pose is not used by target_pose; compose
// with it for the object's world pose.
//
// One camera (target_pose): cv::solvePnP with SOLVEPNP_SQPNP (Terzakis & Lourakis 2020:
// the globally optimal pose of n >= 3 points, planar or not, which the iterative method's
// own DLT start cannot give below 6 non-coplanar points) as the closed-form start, then
// cv::solvePnPRefineLM (Levenberg-Marquardt on the reprojection error through OpenCV's
// distortion model).  Four points at least: three have up to four poses.
//
// Stereo (target_pose_stereo): each point is the midpoint of the common perpendicular of
// its two back-projected rays (triangulate, triangulation.hpp); the object points are then
// fitted to them by fit_rigid (Kabsch / Horn: the SVD of the cross-covariance, det +1).
// Three non-collinear points at least.
//
// Degenerate input throws std::invalid_argument naming it: too few points, coincident or
// collinear object points (the second singular value of the centred points below 1e-6 of
// the first: a rotation about their line is free), non-finite values.  A pose that puts a
// point behind a camera (or rays that meet behind it) is returned with status `behind`.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(5, vision);

#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/vision/camera.hpp"
#include "cgakin/vision/stereo_rig.hpp"

namespace cgakin {

/// How a target pose came out.
enum class TargetPoseStatus : std::uint8_t {
  ok = 0,      ///< every point in front of the camera(s)
  behind = 1,  ///< a point is behind a camera at the pose found (a wrong match or a mirror solution)
  failed = 2,  ///< the solver found no pose
};
/// "ok", "behind", "failed".
[[nodiscard]] const char* to_string(TargetPoseStatus s) noexcept;

/// The pose of a target and how well it explains the pixels.
struct TargetPose {
  Motor pose;  ///< object -> camera (left camera for a rig): x_cam = R x_obj + t
  double rms_px = std::numeric_limits<double>::quiet_NaN();  ///< RMS reprojection error (px; both images for a rig)
  double max_px = std::numeric_limits<double>::quiet_NaN();  ///< largest reprojection error of a point (px)
  /// Stereo: the largest gap between a point's two rays (length unit); NaN for one camera.
  double max_gap = std::numeric_limits<double>::quiet_NaN();
  TargetPoseStatus status = TargetPoseStatus::failed;
  [[nodiscard]] bool ok() const noexcept { return status == TargetPoseStatus::ok; }
};

/// The pose of n >= 4 object points (object_xyz: n x 3, the target's frame) seen at the pixels uv
/// (n x 2, distorted as the camera's model) by `camera` (its K and distortion): SQPnP, then
/// Levenberg-Marquardt on the reprojection error.  Throws std::invalid_argument for n < 4,
/// non-finite input, or coincident / collinear object points.
[[nodiscard]] TargetPose target_pose(const Camera& camera, const double* object_xyz, const double* uv, long n);

/// The pose of n >= 3 object points in the left camera of `rig` from their pixels in both images
/// (n x 2 each): triangulation by lines, then the rigid fit of the object points to the
/// triangulated ones.  Throws std::invalid_argument for n < 3, non-finite input, coincident /
/// collinear object points, or a point whose rays are parallel (named).
[[nodiscard]] TargetPose target_pose_stereo(const StereoRig& rig, const double* object_xyz, const double* uv_left,
                                            const double* uv_right, long n);

/// The rigid pose T (4x4) minimising sum |T local_i - world_i|^2 (Kabsch by SVD, det +1).
/// n >= 3 points, not checked (the callers check their layouts once: the hot paths).
[[nodiscard]] Eigen::Matrix4d fit_rigid(const Eigen::Vector3d* local, const Eigen::Vector3d* world, int n) noexcept;

}  // namespace cgakin
