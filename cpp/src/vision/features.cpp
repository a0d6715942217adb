// Corner detection through OpenCV.
#include "cgakin/vision/features.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace cgakin {

cv::Mat to_grey(const cv::Mat& image, const char* who) {
  if (image.empty()) throw std::invalid_argument(std::string(who) + ": empty image");
  if (image.type() == CV_8UC1) return image;
  if (image.type() == CV_8UC3) {
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }
  throw std::invalid_argument(std::string(who) + ": expected an 8-bit grey or BGR image, got OpenCV type " +
                              cv::typeToString(image.type()));
}

void detect_corners(const cv::Mat& image, const CornerOptions& o, std::vector<cv::Point2f>& pts) {
  const cv::Mat grey = to_grey(image, "detect_corners");
  // negated comparisons: a NaN min_distance passed "< 0" and failed OpenCV's assertion instead
  if (o.max_corners < 0 || !(o.quality > 0 && o.quality < 1) || !(o.min_distance >= 0 && std::isfinite(o.min_distance)) ||
      o.block_size < 1 ||
      o.subpix_window < 0)
    throw std::invalid_argument("detect_corners: expected max_corners >= 0, 0 < quality < 1, finite min_distance >= 0, "
                                "block_size >= 1, subpix_window >= 0");
  pts.clear();
  cv::goodFeaturesToTrack(grey, pts, o.max_corners, o.quality, o.min_distance, cv::noArray(), o.block_size);
  if (!pts.empty() && o.subpix_window > 0)
    cv::cornerSubPix(grey, pts, cv::Size(o.subpix_window, o.subpix_window), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-3));
}

std::vector<cv::Point2d> detect_corners(const cv::Mat& image, const CornerOptions& o) {
  std::vector<cv::Point2f> pts;
  detect_corners(image, o, pts);
  return {pts.begin(), pts.end()};
}

ChessboardCorners find_chessboard(const cv::Mat& image, cv::Size pattern, int subpix_window) {
  const cv::Mat grey = to_grey(image, "find_chessboard");
  if (pattern.width < 2 || pattern.height < 2)
    throw std::invalid_argument("find_chessboard: expected at least 2x2 inner corners, got " +
                                std::to_string(pattern.width) + "x" + std::to_string(pattern.height));
  if (subpix_window < 1)
    throw std::invalid_argument("find_chessboard: subpix_window must be >= 1, got " + std::to_string(subpix_window));
  std::vector<cv::Point2f> pts;
  ChessboardCorners out;
  out.found = cv::findChessboardCorners(grey, pattern, pts, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!out.found) return out;
  cv::cornerSubPix(grey, pts, cv::Size(subpix_window, subpix_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
  out.corners.assign(pts.begin(), pts.end());
  return out;
}

}  // namespace cgakin
