// StereoRig: two cameras and their relative pose (cv::stereoCalibrate's R, T).
#include "cgakin/vision/stereo_rig.hpp"

namespace cgakin {

StereoRig StereoRig::from_opencv(const cv::Matx33d& M1, const std::vector<double>& D1, const cv::Matx33d& M2,
                                 const std::vector<double>& D2, const cv::Matx33d& R, const Eigen::Vector3d& T,
                                 cv::Size image_size) {
  return StereoRig(Camera(M1, D1, cv::Matx33d::eye(), Eigen::Vector3d::Zero(), image_size),
                   Camera(M2, D2, R, T, image_size));
}

StereoRig StereoRig::with_pose(const cv::Matx33d& R_l, const Eigen::Vector3d& t_l) const {
  const cv::Matx33d R = relative_rotation();
  const Eigen::Vector3d T = relative_translation();
  // x_r = R (R_l x + t_l) + T
  return StereoRig(left_.with_pose(R_l, t_l), right_.with_pose(R * R_l, matx_mul(R, t_l) + T));
}

}  // namespace cgakin
