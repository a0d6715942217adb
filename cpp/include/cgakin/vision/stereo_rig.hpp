// A stereo rig: two calibrated cameras and their relative pose.
//
// The relative pose follows cv::stereoCalibrate: a point x_l in the left
// camera's frame is x_r = R x_l + T in the right camera's frame.  A rig built
// from (M1, D1, M2, D2, R, T) puts the world frame at the left camera; any
// other placement (e.g. on a pan-tilt head) is a with_pose() away.
#pragma once

#include <vector>

#include "cgakin/vision/camera.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

class StereoRig {  ///< two calibrated cameras, x_r = R x_l + T; world frame = the left camera by default
 public:
  StereoRig() = default;
  /// From two cameras with world poses.
  StereoRig(Camera left, Camera right) : left_(std::move(left)), right_(std::move(right)) {}
  /// OpenCV's stereo parameters; the world frame is the left camera's.
  static StereoRig from_opencv(const cv::Matx33d& M1, const std::vector<double>& D1, const cv::Matx33d& M2,
                               const std::vector<double>& D2, const cv::Matx33d& R, const Eigen::Vector3d& T,
                               cv::Size image_size = cv::Size(640, 480));

  [[nodiscard]] const Camera& left() const noexcept { return left_; }  ///< the left camera
  [[nodiscard]] const Camera& right() const noexcept { return right_; }  ///< the right camera
  /// R with x_r = R x_l + T.
  [[nodiscard]] cv::Matx33d relative_rotation() const noexcept { return right_.R() * left_.R().t(); }
  /// T with x_r = R x_l + T.
  [[nodiscard]] Eigen::Vector3d relative_translation() const noexcept {
    return right_.t() - matx_mul(relative_rotation(), left_.t());
  }
  /// Distance between the optical centres (|T|).
  [[nodiscard]] double baseline() const noexcept { return (right_.center() - left_.center()).norm(); }
  /// The same rig placed so that the left camera has world pose (R_l, t_l)
  /// (x_cam_left = R_l x + t_l); the relative pose is kept.
  [[nodiscard]] StereoRig with_pose(const cv::Matx33d& R_l, const Eigen::Vector3d& t_l) const;

 private:
  Camera left_, right_;
};

}  // namespace cgakin
