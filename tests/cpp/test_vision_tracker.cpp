// CentroidTracker (section 9.5): rendered moving markers (ground truth), an
// OpenCV-built reference of the same definition on vtest.avi, bad input.
#include <gtest/gtest.h>

#include <deque>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cgakin/vision/centroid_tracker.hpp"
#include "cgakin/vision/renderer.hpp"
#include "cgakin/vision/stereo_tracker.hpp"
#include "test_vision_support.hpp"

namespace cgakin {
namespace {

// A marker moving on a circle in front of a textured plane, seen by a sample-like rig.
Eigen::Vector3d marker_at(int k) { return {0.25 * std::cos(0.35 * k), 0.15 * std::sin(0.35 * k), 1.5 + 0.1 * std::sin(0.2 * k)}; }

TEST(VisionTracker, FollowsARenderedMarkerToBelowOnePixel) {
  const StereoRenderer renderer(vtest::sample_like_rig(true));
  CentroidTracker left(10, 25.0, 500.0);
  StereoCentroidTracker stereo(renderer.rig(), 10, 25.0, 500.0);
  Scene scene;
  RenderOptions opt;
  opt.noise_sigma = 2.0;
  opt.blur_sigma = 0.7;
  int checked = 0;
  double worst = 0, worst3d = 0;
  for (int k = -12; k < 40; ++k) {
    scene.markers.clear();
    if (k >= 0) scene.markers.push_back({marker_at(k), 7.0, cv::Scalar::all(255)});
    opt.seed = 100 + 2 * (k + 12);
    const StereoFrame f = renderer.render(scene, opt);
    const Centroid c = left.update(f.left);
    const StereoTrack s = stereo.update(f.left, f.right);
    if (k < 0) {
      // Static textured scene with sensor noise: no target.
      if (k > -12) EXPECT_FALSE(c.found) << "frame " << k << " mass " << c.mass;
      continue;
    }
    ASSERT_TRUE(c.found) << "frame " << k;
    worst = std::max(worst, std::hypot(c.u - f.truth.uv_left[0][0], c.v - f.truth.uv_left[0][1]));
    ASSERT_TRUE(s.found);
    worst3d = std::max(worst3d, (s.point - f.truth.points[0]).norm() / f.truth.points[0].norm());
    ++checked;
  }
  EXPECT_EQ(checked, 40);
  EXPECT_LT(worst, 1.0) << "worst centroid error (px)";
  EXPECT_LT(worst3d, 0.02) << "worst relative 3D error";
}

// The same definition written with OpenCV's array operations: background = mean
// of the last n frames (CV_64F), weights |I - mean| where above threshold,
// centroid by cv::moments.
struct Reference {
  int n;
  double thr, min_mass;
  std::deque<cv::Mat> frames;
  cv::Mat sum;
  Centroid update(const cv::Mat& grey) {
    cv::Mat f;
    grey.convertTo(f, CV_64F);
    Centroid out;
    if (!frames.empty()) {
      cv::Mat mean = sum / static_cast<double>(frames.size()), diff, mask, w;
      cv::absdiff(f, mean, diff);
      cv::compare(diff, thr, mask, cv::CMP_GT);
      w = cv::Mat::zeros(diff.size(), CV_64F);
      diff.copyTo(w, mask);
      const cv::Moments m = cv::moments(w);
      out.mass = m.m00;
      out.pixels = cv::countNonZero(mask);
      if (m.m00 > 0 && m.m00 >= min_mass) {
        out.found = true;
        out.u = m.m10 / m.m00;
        out.v = m.m01 / m.m00;
      }
    }
    if (sum.empty()) sum = cv::Mat::zeros(f.size(), CV_64F);
    sum += f;
    frames.push_back(f);
    if (static_cast<int>(frames.size()) > n) {
      sum -= frames.front();
      frames.pop_front();
    }
    return out;
  }
};

TEST(VisionTracker, VtestAviMatchesTheOpenCVReferenceOnEveryFrame) {
  CGAKIN_REQUIRE_SAMPLES();
  cv::VideoCapture cap(vtest::samples_dir() + "/vtest.avi");
  ASSERT_TRUE(cap.isOpened());
  CentroidTracker tracker(10, 20.0, 2000.0), colour(10, 20.0, 2000.0);
  Reference ref{10, 20.0, 2000.0, {}, {}};
  cv::Mat bgr, grey, first;
  int frames = 0, found = 0;
  double worst = 0;
  while (cap.read(bgr)) {
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    if (first.empty()) first = grey.clone();
    const Centroid c = tracker.update(grey);
    const Centroid k = colour.update(bgr);  // BGR converted inside, the same weights as cvtColor
    if (frames < 250) {  // the (slow) reference on the first 250 frames
      const Centroid r = ref.update(grey);
      ASSERT_EQ(c.found, r.found) << "frame " << frames;
      EXPECT_EQ(c.pixels, r.pixels);
      EXPECT_NEAR(c.mass, r.mass, 1e-6 * (1 + r.mass));
      if (c.found) worst = std::max(worst, std::max(std::abs(c.u - r.u), std::abs(c.v - r.v)));
    }
    found += c.found;
    EXPECT_EQ(k.found, c.found);
    if (k.found && c.found) EXPECT_LT(std::hypot(k.u - c.u, k.v - c.v), 0.05);
    ++frames;
  }
  EXPECT_EQ(frames, 795);
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(found, frames - 20) << "people walk in every frame of vtest.avi";
  // A static scene (the first frame again and again): no target.
  tracker.reset();
  EXPECT_EQ(tracker.frames_in_background(), 0);
  for (int i = 0; i < 15; ++i) EXPECT_FALSE(tracker.update(first).found);
}

TEST(VisionTracker, BadInputIsRejected) {
  EXPECT_THROW(CentroidTracker(0), std::invalid_argument);
  EXPECT_THROW(CentroidTracker(256), std::invalid_argument);
  EXPECT_THROW(CentroidTracker(10, -1.0), std::invalid_argument);
  EXPECT_THROW(CentroidTracker(10, 20.0, std::nan("")), std::invalid_argument);
  CentroidTracker t;
  EXPECT_THROW(t.update(cv::Mat(48, 64, CV_16UC1)), std::invalid_argument);
  EXPECT_THROW(t.update(cv::Mat(48, 64, CV_8UC2)), std::invalid_argument);
  EXPECT_FALSE(t.update(cv::Mat(48, 64, CV_8UC1, cv::Scalar(0))).found);  // the first frame: background only
  EXPECT_THROW(t.update(cv::Mat(40, 64, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  t.reset();
  EXPECT_NO_THROW(t.update(cv::Mat(40, 64, CV_8UC1, cv::Scalar(0))));
}

TEST(VisionTracker, BlobCentroidAndMassAreExact) {
  // Background 10, then a 5x3 block of 110 at columns 20-24, rows 7-9: the
  // difference is 100 on 15 pixels, centroid (22, 8).
  CentroidTracker t(4, 20.0, 100.0);
  cv::Mat bg(30, 40, CV_8UC1, cv::Scalar(10));
  for (int i = 0; i < 4; ++i) t.update(bg);
  cv::Mat f = bg.clone();
  f(cv::Rect(20, 7, 5, 3)).setTo(110);
  const Centroid c = t.update(f);
  ASSERT_TRUE(c.found);
  EXPECT_DOUBLE_EQ(c.u, 22.0);
  EXPECT_DOUBLE_EQ(c.v, 8.0);
  EXPECT_DOUBLE_EQ(c.mass, 1500.0);
  EXPECT_EQ(c.pixels, 15);
  // Below min_mass: no target.
  CentroidTracker strict(4, 20.0, 1501.0);
  for (int i = 0; i < 4; ++i) strict.update(bg);
  EXPECT_FALSE(strict.update(f).found);
  // The background is the mean of the last 4 frames (eq 150): 10, 10, 10, f.
  const cv::Mat b = t.background();
  EXPECT_DOUBLE_EQ(b.at<double>(8, 22), (3 * 10 + 110) / 4.0);
  EXPECT_DOUBLE_EQ(b.at<double>(0, 0), 10.0);
}

}  // namespace
}  // namespace cgakin
