// Stereo calibration from chessboard pairs: cv::findChessboardCorners +
// cv::cornerSubPix + cv::calibrateCamera (each camera) + cv::stereoCalibrate
// with CALIB_FIX_INTRINSIC (docs/design.md section 5: OpenCV's own figures on the
// sample pairs are RMS 0.496 px and a baseline of 83.6 mm for pairs 01-09).
#pragma once

#include <string>
#include <vector>

#include "cgakin/vision/stereo_rig.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

struct CalibrationOptions {  ///< settings of calibrate_stereo
  cv::Size board{9, 6};           ///< inner corners (columns, rows)
  double square = 0.025;          ///< square side in metres
  int camera_flags = 0;           ///< cv::calibrateCamera flags (0: k1 k2 p1 p2 k3)
  bool fix_intrinsic = true;      ///< stereoCalibrate with CALIB_FIX_INTRINSIC (else CALIB_USE_INTRINSIC_GUESS)
  int subpix_window = 11;         ///< cornerSubPix half-window (see find_chessboard)
};

struct StereoCalibration {  ///< the result of calibrate_stereo
  StereoRig rig;                  ///< world frame = left camera
  double rms = 0;                 ///< stereoCalibrate RMS reprojection error (px, both images)
  double rms_left = 0, rms_right = 0;  ///< calibrateCamera RMS of each camera (px)
  std::vector<int> used;          ///< input pairs with the board found in both images
  std::vector<int> rejected;      ///< input pairs where it was not (reported, not an error)
  std::vector<cv::Vec2d> per_view_errors;  ///< stereoCalibrate's RMS per used pair (left, right), px
  std::vector<std::vector<cv::Point2d>> corners_left, corners_right;  ///< per used pair
};

/// Object points of the board: (col * square, row * square, 0), row-major like the corners.
[[nodiscard]] std::vector<cv::Point3d> chessboard_points(cv::Size board, double square);

/// Calibrate a stereo rig from image pairs (CV_8UC1 or CV_8UC3, all the same size).
/// Throws std::invalid_argument for mismatched lists, sizes or bad options, and
/// std::domain_error if fewer than 3 pairs show the whole board in both images.
[[nodiscard]] StereoCalibration calibrate_stereo(const std::vector<cv::Mat>& left, const std::vector<cv::Mat>& right,
                                                 const CalibrationOptions& options = {});

/// cv::imread with a clear error: throws std::invalid_argument if the file is missing or not an image.
[[nodiscard]] cv::Mat read_image(const std::string& path, bool grey = true);

}  // namespace cgakin
