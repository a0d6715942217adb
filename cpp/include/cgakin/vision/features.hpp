// Corner detection with OpenCV (paper section 10.1: key corners found in each
// image, then triangulated): Shi-Tomasi corners and chessboard corners, both
// refined to sub-pixel accuracy with cv::cornerSubPix.
#pragma once

#include <vector>

#include <opencv2/core.hpp>
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

struct CornerOptions {  ///< settings of detect_corners
  int max_corners = 100;         ///< at most this many (strongest first)
  double quality = 0.01;         ///< relative to the strongest corner's response
  double min_distance = 10.0;    ///< pixels between corners
  int block_size = 3;            ///< Shi-Tomasi window
  int subpix_window = 5;         ///< half-size of the cornerSubPix window; 0 disables refinement
};

/// Shi-Tomasi corners (cv::goodFeaturesToTrack) refined by cv::cornerSubPix.
/// `image`: CV_8UC1 or CV_8UC3 (BGR, converted to grey).  Returns (u, v) pixels.
/// Throws std::invalid_argument for an empty image or another type.
[[nodiscard]] std::vector<cv::Point2d> detect_corners(const cv::Mat& image, const CornerOptions& options = {});
/// The same corners as float pixels into `out` (cleared, then filled): the form of the
/// closed loops, which keep `out` from frame to frame (no allocation once its capacity
/// suffices, besides OpenCV's own working memory).  Throws as detect_corners.
void detect_corners(const cv::Mat& image, const CornerOptions& options, std::vector<cv::Point2f>& out);

struct ChessboardCorners {  ///< the result of find_chessboard
  bool found = false;               ///< false: no board of that size in the image (not an error)
  std::vector<cv::Point2d> corners; ///< rows x cols inner corners, row-major as OpenCV orders them
};

/// Inner corners of a chessboard with `pattern` = (columns, rows) inner
/// corners, e.g. (9, 6): cv::findChessboardCorners (adaptive threshold +
/// normalize) then cv::cornerSubPix with half-window `subpix_window` (30
/// iterations or 0.01 px).  The default 11 is the setting of OpenCV's
/// stereo_calib sample (it reproduces OpenCV's figures, docs/design.md section 5);
/// on boards whose squares are ~25 px, 7 fits a square better and measures
/// the board more accurately.  Throws std::invalid_argument for an empty
/// image, another type, a pattern smaller than 2x2 or subpix_window < 1.
[[nodiscard]] ChessboardCorners find_chessboard(const cv::Mat& image, cv::Size pattern, int subpix_window = 11);

/// Grey view of an 8-bit image (no copy for CV_8UC1; BGR converted).
[[nodiscard]] cv::Mat to_grey(const cv::Mat& image, const char* who);

}  // namespace cgakin
