// Real images: OpenCV's sample stereo pairs (9x6 inner corners, 25 mm squares).
// Calibrate on pairs 01-09 (docs/design.md section 5), triangulate the corners of
// pairs 11-14 and check the board's geometry (neighbouring-corner spacing
// against 25 mm, planarity) against OpenCV's own figures and against
// cv::triangulatePoints on the same corners in the same run.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "cgakin/vision/calibration.hpp"
#include "cgakin/vision/features.hpp"
#include "cgakin/vision/triangulation.hpp"
#include "test_vision_support.hpp"

namespace cgakin {
namespace {

const std::vector<std::string> calib_ids = {"01", "02", "03", "04", "05", "06", "07", "08", "09"};
const std::vector<std::string> test_ids = {"11", "12", "13", "14"};
const cv::Size board(9, 6);
constexpr double square = 0.025;

cv::Mat image(const std::string& side, const std::string& id) {
  return read_image(vtest::samples_dir() + "/" + side + id + ".jpg");
}

StereoCalibration calibrate(int subpix_window) {
  std::vector<cv::Mat> l, r;
  for (const auto& id : calib_ids) {
    l.push_back(image("left", id));
    r.push_back(image("right", id));
  }
  CalibrationOptions o{board, square};
  o.subpix_window = subpix_window;
  return calibrate_stereo(l, r, o);
}
// Calibrate once per test binary: OpenCV's sample settings, and the window fitted to the squares.
const StereoCalibration& calibration() {
  static const StereoCalibration c = calibrate(11);
  return c;
}
const StereoCalibration& calibration_fitted() {
  static const StereoCalibration c = calibrate(7);
  return c;
}

struct BoardGeometry {
  double spacing_error = 0;  // mean |neighbour distance - 25 mm| (m)
  double planarity = 0;      // RMS distance from the best-fit plane (m)
};

BoardGeometry geometry(const std::vector<cv::Vec3d>& X) {
  BoardGeometry g;
  int count = 0;
  for (int r = 0; r < board.height; ++r)
    for (int c = 0; c < board.width; ++c) {
      const int i = r * board.width + c;
      if (c + 1 < board.width) g.spacing_error += std::abs(cv::norm(X[i + 1] - X[i]) - square), ++count;
      if (r + 1 < board.height) g.spacing_error += std::abs(cv::norm(X[i + board.width] - X[i]) - square), ++count;
    }
  g.spacing_error /= count;
  cv::Vec3d mean(0, 0, 0);
  for (const auto& x : X) mean += x;
  mean *= 1.0 / X.size();
  cv::Mat A(static_cast<int>(X.size()), 3, CV_64F);
  for (std::size_t i = 0; i < X.size(); ++i)
    for (int k = 0; k < 3; ++k) A.at<double>(static_cast<int>(i), k) = X[i][k] - mean[k];
  cv::Mat w, u, vt;
  cv::SVD::compute(A, w, u, vt);
  g.planarity = w.at<double>(2) / std::sqrt(static_cast<double>(X.size()));
  return g;
}

TEST(VisionReal, StereoCalibrationMatchesOpenCVFigures) {
  CGAKIN_REQUIRE_SAMPLES();
  const StereoCalibration& c = calibration();
  EXPECT_EQ(c.used.size(), calib_ids.size());
  EXPECT_TRUE(c.rejected.empty());
  RecordProperty("stereo_rms_px", std::to_string(c.rms));
  RecordProperty("baseline_mm", std::to_string(1e3 * c.rig.baseline()));
  // docs/design.md section 5: RMS 0.496 px, baseline 83.6 mm.
  EXPECT_LE(c.rms, 0.4965) << "stereo RMS " << c.rms;
  EXPECT_NEAR(c.rig.baseline(), 0.0836, 0.0005);
  EXPECT_LT(c.rms_left, 0.6);  // sanity: single-camera fits of a sub-pixel quality
  EXPECT_LT(c.rms_right, 0.6);
  ASSERT_EQ(c.per_view_errors.size(), calib_ids.size());
  // The overall RMS is the quadratic mean of the per-view errors (equal corner counts).
  double s = 0;
  for (const auto& e : c.per_view_errors) s += e[0] * e[0] + e[1] * e[1];
  EXPECT_NEAR(std::sqrt(s / (2 * c.per_view_errors.size())), c.rms, 1e-6);
}

// Mean spacing error and planarity of the test boards, ours and OpenCV's DLT.
struct Figures {
  double ours = 0, theirs = 0, flat_ours = 0, flat_theirs = 0;
};

Figures board_figures(const StereoRig& rig, int subpix_window) {
  Figures f;
  int boards = 0;
  for (const auto& id : test_ids) {
    const ChessboardCorners a = find_chessboard(image("left", id), board, subpix_window),
                            b = find_chessboard(image("right", id), board, subpix_window);
    if (!a.found || !b.found) continue;
    ++boards;
    const long n = static_cast<long>(a.corners.size());
    std::vector<double> xyz(3 * n), gap(n);
    std::vector<TriangulationStatus> st(n);
    triangulate(rig, &a.corners[0].x, &b.corners[0].x, n, xyz.data(), gap.data(), st.data());
    std::vector<cv::Vec3d> X;
    for (long i = 0; i < n; ++i) {
      EXPECT_EQ(st[i], TriangulationStatus::ok);
      EXPECT_LT(gap[i], 2e-3);  // the rays miss by well under 2 mm
      X.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    }
    // OpenCV's pipeline on the same corners: undistortPoints + triangulatePoints (DLT).
    std::vector<cv::Point2d> ul, ur;
    cv::undistortPoints(a.corners, ul, cv::Mat(rig.left().K()), cv::Mat(rig.left().distortion()));
    cv::undistortPoints(b.corners, ur, cv::Mat(rig.right().K()), cv::Mat(rig.right().distortion()));
    cv::Matx34d P1 = cv::Matx34d::eye(), P2;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) P2(i, j) = rig.relative_rotation()(i, j);
      P2(i, 3) = rig.relative_translation()[i];
    }
    cv::Mat X4;
    cv::triangulatePoints(cv::Mat(P1), cv::Mat(P2), ul, ur, X4);
    std::vector<cv::Vec3d> Y;
    for (int i = 0; i < X4.cols; ++i)
      Y.emplace_back(X4.at<double>(0, i) / X4.at<double>(3, i), X4.at<double>(1, i) / X4.at<double>(3, i),
                     X4.at<double>(2, i) / X4.at<double>(3, i));
    const BoardGeometry g = geometry(X), h = geometry(Y);
    f.ours += g.spacing_error / test_ids.size();
    f.theirs += h.spacing_error / test_ids.size();
    f.flat_ours += g.planarity / test_ids.size();
    f.flat_theirs += h.planarity / test_ids.size();
  }
  EXPECT_EQ(boards, 4) << "the board should be found in all four test pairs";
  return f;
}

TEST(VisionReal, TriangulatedBoardsHaveTheirTrueSize) {
  CGAKIN_REQUIRE_SAMPLES();
  const Figures f = board_figures(calibration().rig, 11);
  const double ours = f.ours, theirs = f.theirs, flat_ours = f.flat_ours, flat_theirs = f.flat_theirs;
  const int boards = 1;  // figures are already means over the boards
  RecordProperty("spacing_error_mm", std::to_string(1e3 * ours));
  RecordProperty("spacing_error_dlt_mm", std::to_string(1e3 * theirs));
  // docs/design.md section 5: 0.124 mm (DLT) / 0.123 mm (midpoint) with OpenCV.
  EXPECT_LE(ours, 0.124e-3) << "mean spacing error " << 1e3 * ours << " mm (DLT here: " << 1e3 * theirs << " mm)";
  EXPECT_LE(ours, 1.01 * theirs);
  EXPECT_LT(flat_ours / boards, 0.5e-3) << "board RMS off-plane " << 1e3 * flat_ours / boards << " mm";
  EXPECT_LE(flat_ours, 1.05 * flat_theirs);
}

// A cornerSubPix window that fits the ~25 px squares measures the boards better still.
TEST(VisionReal, FittedSubpixWindowMeasuresBetter) {
  CGAKIN_REQUIRE_SAMPLES();
  const StereoCalibration& c = calibration_fitted();
  const Figures f = board_figures(c.rig, 7);
  RecordProperty("fitted_stereo_rms_px", std::to_string(c.rms));
  RecordProperty("fitted_baseline_mm", std::to_string(1e3 * c.rig.baseline()));
  RecordProperty("fitted_spacing_error_mm", std::to_string(1e3 * f.ours));
  EXPECT_LT(c.rms, 0.3);
  EXPECT_LT(f.ours, 0.124e-3 * 0.95);
  EXPECT_LE(f.ours, 1.01 * f.theirs);
}

TEST(VisionReal, ChessboardNotFoundIsReported) {
  CGAKIN_REQUIRE_SAMPLES();
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
  const ChessboardCorners none = find_chessboard(blank, board);
  EXPECT_FALSE(none.found);
  EXPECT_TRUE(none.corners.empty());
  // The wrong pattern size on a real board: not found either.
  EXPECT_FALSE(find_chessboard(image("left", "01"), cv::Size(10, 7)).found);
  const ChessboardCorners yes = find_chessboard(image("left", "01"), board);
  ASSERT_TRUE(yes.found);
  EXPECT_EQ(yes.corners.size(), 54u);
  // Calibration skips a pair without a board and says which; with too few pairs it refuses.
  std::vector<cv::Mat> l{image("left", "01"), blank, image("left", "02"), image("left", "03")};
  std::vector<cv::Mat> r{image("right", "01"), blank, image("right", "02"), image("right", "03")};
  const StereoCalibration c = calibrate_stereo(l, r);
  EXPECT_EQ(c.rejected, std::vector<int>{1});
  EXPECT_EQ(c.used, (std::vector<int>{0, 2, 3}));
  l.pop_back();
  r.pop_back();
  EXPECT_THROW((void)calibrate_stereo(l, r), std::domain_error);
  EXPECT_THROW((void)calibrate_stereo(l, {blank}), std::invalid_argument);
  EXPECT_THROW((void)read_image(vtest::samples_dir() + "/no_such.jpg"), std::invalid_argument);
}

TEST(VisionReal, ShiTomasiCornersLieOnTheChessboardCorners) {
  CGAKIN_REQUIRE_SAMPLES();
  const cv::Mat img = image("left", "01");
  const ChessboardCorners board_corners = find_chessboard(img, board);
  ASSERT_TRUE(board_corners.found);
  CornerOptions o;
  o.max_corners = 200;
  o.min_distance = 8;
  const auto corners = detect_corners(img, o);
  ASSERT_FALSE(corners.empty());
  // Most board corners have a Shi-Tomasi corner within 0.5 px after sub-pixel refinement.
  int matched = 0;
  for (const auto& b : board_corners.corners) {
    double best = 1e9;
    for (const auto& c : corners) best = std::min(best, std::hypot(c.x - b.x, c.y - b.y));
    matched += best < 0.5;
  }
  EXPECT_GE(matched, 45) << "of 54";
  EXPECT_THROW((void)detect_corners(cv::Mat()), std::invalid_argument);
  EXPECT_THROW((void)detect_corners(cv::Mat(10, 10, CV_32F)), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
