// Reading and writing calibrations in the formats of OpenCV and ROS.
//
// * OpenCV FileStorage (YAML or XML, chosen by the file extension):
//   - a stereo rig with the names OpenCV's stereo_calib sample writes:
//     M1, D1, M2, D2 (intrinsics.yml) and R, T (extrinsics.yml); both may be
//     in one file; image_width / image_height are optional (default 640x480);
//   - a single camera with the names of OpenCV's calibration sample:
//     camera_matrix, distortion_coefficients, image_width, image_height.
// * ROS camera_info YAML (camera_calibration_parsers): image_width,
//   image_height, camera_name, camera_matrix {rows, cols, data},
//   distortion_model, distortion_coefficients {rows, cols, data}, ...;
//   read through cv::FileStorage (its YAML parser reads plain YAML) and written
//   as plain YAML that ROS's parser reads.
// * A ROS stereo pair: two camera_info files with rectification_matrix and
//   projection_matrix (load_ros_stereo / save_ros_stereo).
//
// A missing file or a missing or malformed key is a std::invalid_argument that
// names the file and the key.
#pragma once

#include <string>

#include "cgakin/vision/stereo_rig.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

/// Load a rig from one file holding M1 D1 M2 D2 R T, or from the stereo_calib
/// sample's pair intrinsics.yml (M1 D1 M2 D2) + extrinsics.yml (R T).
[[nodiscard]] StereoRig load_stereo_rig(const std::string& path, const std::string& extrinsics_path = "");
/// Save M1 D1 M2 D2 R T image_width image_height (and the baseline, for reading) into one file.
void save_stereo_rig(const StereoRig& rig, const std::string& path);

/// Load a camera (intrinsics and distortion; identity pose) from an OpenCV
/// calibration file (camera_matrix / distortion_coefficients) or a ROS
/// camera_info YAML (camera_matrix {data} / distortion_coefficients {data}).
[[nodiscard]] Camera load_camera(const std::string& path);
/// Save as an OpenCV FileStorage file (camera_matrix, distortion_coefficients, image size).
void save_camera(const Camera& camera, const std::string& path);
/// Save as ROS camera_info YAML (plumb_bob for 0/4/5 coefficients, rational_polynomial for 8).
void save_camera_ros(const Camera& camera, const std::string& path, const std::string& camera_name = "camera");

/// Load a stereo rig from the two ROS camera_info files of a rectified pair
/// (camera_calibration's stereo output, as image_proc / stereo_image_proc
/// read them): camera_matrix K, distortion_coefficients D (plumb_bob or
/// rational_polynomial), rectification_matrix R_rect (x_rect = R_rect x_cam),
/// projection_matrix P (P_left = K'[I|0], P_right = K'[I|(Tx/fx',0,0)],
/// Tx = -fx' B).  The rectified frames share their orientation, so with
/// d = K_right'^-1 P_right(:,3) - K_left'^-1 P_left(:,3) (= (Tx/fx', 0, 0)):
///   R = R_rect_right^T R_rect_left,   T = R_rect_right^T d   (x_r = R x_l + T).
/// The world frame is the left camera's.  Every calibration key, image_width
/// and image_height are required; different image sizes, a right P with
/// Tx = 0, a non-rotation R_rect, or non-finite values are std::invalid_argument.
[[nodiscard]] StereoRig load_ros_stereo(const std::string& left_yaml, const std::string& right_yaml);
/// Save a rig as the two ROS camera_info files of a rectified pair: R1, R2,
/// P1, P2 from cv::stereoRectify with CALIB_ZERO_DISPARITY and the given alpha
/// (default 0, as ROS camera_calibration: only valid pixels in the rectified
/// images; -1 is OpenCV's automatic scaling).  alpha changes only fx', cx', ...
/// of P, never the R and T that load_ros_stereo recovers.  Only the relative
/// pose is stored (the rig's world placement is not).
void save_ros_stereo(const StereoRig& rig, const std::string& left_yaml, const std::string& right_yaml,
                     double alpha = 0.0, const std::string& left_name = "left", const std::string& right_name = "right");

}  // namespace cgakin
