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
//
// A missing file or a missing or malformed key is a std::invalid_argument that
// names the file and the key.
#pragma once

#include <string>

#include "cgakin/vision/stereo_rig.hpp"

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

}  // namespace cgakin
