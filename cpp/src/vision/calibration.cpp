// Stereo calibration through OpenCV's chessboard pipeline.
#include "cgakin/vision/calibration.hpp"

#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cgakin/vision/features.hpp"

namespace cgakin {

std::vector<cv::Point3d> chessboard_points(cv::Size board, double square) {
  std::vector<cv::Point3d> p;
  p.reserve(static_cast<std::size_t>(board.area()));
  for (int r = 0; r < board.height; ++r)
    for (int c = 0; c < board.width; ++c) p.emplace_back(c * square, r * square, 0.0);
  return p;
}

cv::Mat read_image(const std::string& path, bool grey) {
  cv::Mat m = cv::imread(path, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (m.empty()) throw std::invalid_argument("read_image: cannot read an image from '" + path + "'");
  return m;
}

StereoCalibration calibrate_stereo(const std::vector<cv::Mat>& left, const std::vector<cv::Mat>& right,
                                   const CalibrationOptions& o) {
  if (left.size() != right.size())
    throw std::invalid_argument("calibrate_stereo: " + std::to_string(left.size()) + " left images but " +
                                std::to_string(right.size()) + " right images");
  if (left.empty()) throw std::invalid_argument("calibrate_stereo: no images");
  if (o.board.width < 2 || o.board.height < 2 || !(o.square > 0))
    throw std::invalid_argument("calibrate_stereo: expected a board of at least 2x2 inner corners and square > 0");
  const cv::Size size = left[0].size();
  for (std::size_t i = 0; i < left.size(); ++i)
    if (left[i].size() != size || right[i].size() != size)
      throw std::invalid_argument("calibrate_stereo: pair " + std::to_string(i) + " is not " +
                                  std::to_string(size.width) + "x" + std::to_string(size.height) +
                                  " like the first image");

  StereoCalibration out;
  std::vector<std::vector<cv::Point2f>> img_l, img_r;
  for (std::size_t i = 0; i < left.size(); ++i) {
    const ChessboardCorners a = find_chessboard(left[i], o.board, o.subpix_window);
    const ChessboardCorners b = a.found ? find_chessboard(right[i], o.board, o.subpix_window) : ChessboardCorners{};
    if (!a.found || !b.found) {
      out.rejected.push_back(static_cast<int>(i));
      continue;
    }
    out.used.push_back(static_cast<int>(i));
    out.corners_left.push_back(a.corners);
    out.corners_right.push_back(b.corners);
    img_l.emplace_back(a.corners.begin(), a.corners.end());
    img_r.emplace_back(b.corners.begin(), b.corners.end());
  }
  if (out.used.size() < 3)
    throw std::domain_error("calibrate_stereo: the " + std::to_string(o.board.width) + "x" +
                            std::to_string(o.board.height) + " board was found in both images of only " +
                            std::to_string(out.used.size()) + " of " + std::to_string(left.size()) +
                            " pairs; at least 3 are needed");

  std::vector<cv::Point3f> board;
  for (const auto& p : chessboard_points(o.board, o.square))
    board.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), 0.f);
  const std::vector<std::vector<cv::Point3f>> obj(img_l.size(), board);

  cv::Mat K1, D1, K2, D2;
  std::vector<cv::Mat> rv, tv;
  out.rms_left = cv::calibrateCamera(obj, img_l, size, K1, D1, rv, tv, o.camera_flags);
  out.rms_right = cv::calibrateCamera(obj, img_r, size, K2, D2, rv, tv, o.camera_flags);
  cv::Mat R, T, E, F, per_view;
  const int flags = o.fix_intrinsic ? cv::CALIB_FIX_INTRINSIC : cv::CALIB_USE_INTRINSIC_GUESS;
  out.rms = cv::stereoCalibrate(obj, img_l, img_r, K1, D1, K2, D2, size, R, T, E, F, per_view, flags);
  per_view.convertTo(per_view, CV_64F);
  for (int i = 0; i < per_view.rows; ++i) out.per_view_errors.emplace_back(per_view.at<double>(i, 0), per_view.at<double>(i, 1));
  auto vec = [](const cv::Mat& m) {
    cv::Mat d;
    m.convertTo(d, CV_64F);
    return std::vector<double>(d.begin<double>(), d.end<double>());
  };
  cv::Mat R64, T64;
  R.convertTo(R64, CV_64F);
  T.convertTo(T64, CV_64F);
  out.rig = StereoRig::from_opencv(cv::Matx33d(K1), vec(D1), cv::Matx33d(K2), vec(D2), cv::Matx33d(R64),
                                   Eigen::Vector3d(T64.at<double>(0), T64.at<double>(1), T64.at<double>(2)), size);
  return out;
}

}  // namespace cgakin
