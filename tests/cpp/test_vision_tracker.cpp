// CentroidTracker (section 9.5): rendered moving markers (ground truth), an
// OpenCV-built reference of the same definition on vtest.avi (both
// weightings), the weighting and the background models on rendered balls in
// front of textured and checkered walls against the true projection, bad input.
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
  // Both weightings; the marker moves ~0.1 m a frame, so the running mean
  // keeps a faint trail of it and the small (7 px) blurred disc has soft edges.
  const StereoRenderer renderer(vtest::sample_like_rig(true));
  for (const CentroidWeighting w : {CentroidWeighting::mask, CentroidWeighting::difference}) {
    CentroidTracker left(10, 25.0, 500.0, w);
    StereoCentroidTracker stereo(renderer.rig(), 10, 25.0, 500.0, w);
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
    const char* name = w == CentroidWeighting::mask ? "mask" : "difference";
    std::printf("%s: worst %.3f px, worst relative 3D %.4f\n", name, worst, worst3d);
    EXPECT_EQ(checked, 40);
    EXPECT_LT(worst, 1.0) << name << ": worst centroid error (px)";
    // On small soft-edged targets the difference weights are the better ones
    // (measured here: worst 0.41 px against the mask's 0.67 px).
    EXPECT_LT(worst3d, w == CentroidWeighting::mask ? 0.035 : 0.015) << name << ": worst relative 3D error";
  }
}

// The same definition written with OpenCV's array operations: background = mean
// of the last n frames (CV_64F), weights |I - mean| where above threshold,
// centroid by cv::moments.
struct Reference {
  int n;
  double thr, min_mass;
  bool mask = false;  // centroid of the mask (weight 1) instead of the |I - mean| weights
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
      const cv::Moments m = cv::moments(this->mask ? cv::Mat(mask / 255) : w);
      out.mass = cv::sum(w)[0];
      out.pixels = cv::countNonZero(mask);
      if (m.m00 > 0 && out.mass >= min_mass) {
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
  CentroidTracker tracker(10, 20.0, 2000.0, CentroidWeighting::difference),
      colour(10, 20.0, 2000.0, CentroidWeighting::difference), masked(10, 20.0, 2000.0);
  Reference ref{10, 20.0, 2000.0, false, {}, {}}, ref_mask{10, 20.0, 2000.0, true, {}, {}};
  cv::Mat bgr, grey, first;
  int frames = 0, found = 0;
  double worst = 0, worst_mask = 0;
  while (cap.read(bgr)) {
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    if (first.empty()) first = grey.clone();
    const Centroid c = tracker.update(grey);
    const Centroid k = colour.update(bgr);  // BGR converted inside, the same weights as cvtColor
    const Centroid cm = masked.update(grey);
    if (frames < 250) {  // the (slow) references on the first 250 frames
      const Centroid r = ref.update(grey), rm = ref_mask.update(grey);
      ASSERT_EQ(cm.found, rm.found) << "frame " << frames;
      EXPECT_EQ(cm.pixels, rm.pixels);
      EXPECT_NEAR(cm.mass, r.mass, 1e-6 * (1 + r.mass));  // the mass does not depend on the weighting
      if (cm.found) worst_mask = std::max(worst_mask, std::max(std::abs(cm.u - rm.u), std::abs(cm.v - rm.v)));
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
  EXPECT_LT(worst_mask, 1e-9);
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
  EXPECT_THROW(CentroidTracker(10, 20.0, 0.0, CentroidWeighting::mask, CentroidBackground::level, 256.0),
               std::invalid_argument);
  EXPECT_THROW(CentroidTracker(10, 20.0, 0.0, CentroidWeighting::mask, CentroidBackground::level, std::nan("")),
               std::invalid_argument);
  EXPECT_THROW(CentroidTracker(10, 20.0, 0.0, static_cast<CentroidWeighting>(7)), std::invalid_argument);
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
  EXPECT_EQ(t.weighting(), CentroidWeighting::mask);  // the default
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

TEST(VisionTracker, MaskAndDifferenceWeightsOfAnUnevenBlobAreExact) {
  // Background 10; a frame with two blocks: 4 pixels of 110 at columns 2-3,
  // row 5 and 6 (difference 100) and 4 pixels of 40 at columns 12-13 (difference
  // 30).  Mask: the mean column of the 8 pixels, (2.5 + 12.5) / 2 = 7.5.
  // Difference: (400 * 2.5 + 120 * 12.5) / 520.
  cv::Mat bg(10, 20, CV_8UC1, cv::Scalar(10)), f = bg.clone();
  f(cv::Rect(2, 5, 2, 2)).setTo(110);
  f(cv::Rect(12, 5, 2, 2)).setTo(40);
  for (const bool mask : {true, false}) {
    CentroidTracker t(3, 20.0, 100.0, mask ? CentroidWeighting::mask : CentroidWeighting::difference);
    for (int i = 0; i < 3; ++i) t.update(bg);
    const Centroid c = t.update(f);
    ASSERT_TRUE(c.found);
    EXPECT_DOUBLE_EQ(c.mass, 520.0);
    EXPECT_EQ(c.pixels, 8);
    EXPECT_DOUBLE_EQ(c.u, mask ? 7.5 : (400 * 2.5 + 120 * 12.5) / 520.0);
    EXPECT_DOUBLE_EQ(c.v, 5.5);
  }
  // The level background: only pixels brighter than level + threshold, I_k = I - level.
  for (const bool mask : {true, false}) {
    CentroidTracker t(1, 20.0, 100.0, mask ? CentroidWeighting::mask : CentroidWeighting::difference,
                      CentroidBackground::level, 25.0);
    const Centroid c = t.update(f);  // no background needed: the first frame counts
    ASSERT_TRUE(c.found);
    EXPECT_EQ(c.pixels, 4);  // 110 > 25 + 20; 40 and 10 are not
    EXPECT_DOUBLE_EQ(c.mass, 4 * 85.0);
    EXPECT_DOUBLE_EQ(c.u, 2.5);
    EXPECT_DOUBLE_EQ(c.v, 5.5);
    EXPECT_FALSE(t.update(bg).found);
    EXPECT_EQ(t.frames_in_background(), 0);
    EXPECT_DOUBLE_EQ(t.background().at<double>(3, 4), 25.0);
  }
}

// A bright ball 1 m in front of a textured wall with dark checker squares,
// two parallel cameras 12 cm apart (640x480, f = 500 px): rendered images and
// the true projection of the ball's centre.
struct BallScene {
  StereoRenderer renderer{StereoRig(Camera(cv::Matx33d(500, 0, 319.5, 0, 500, 239.5, 0, 0, 1), {}, cv::Matx33d::eye(),
                                           Eigen::Vector3d(0.06, 0, 0), cv::Size(640, 480)),
                                    Camera(cv::Matx33d(500, 0, 319.5, 0, 500, 239.5, 0, 0, 1), {}, cv::Matx33d::eye(),
                                           Eigen::Vector3d(-0.06, 0, 0), cv::Size(640, 480)))};
  Scene scene(const Eigen::Vector3d* ball, bool checker) const {
    Scene s;
    s.background.origin = {-3, -2.4, 2.0};
    s.background.axis_u = {6, 0, 0};
    s.background.axis_v = {0, 4.8, 0};
    s.background.seed = 3;
    if (checker)
      for (int i = -10; i < 10; ++i)
        for (int j = -8; j < 8; ++j)
          if ((i + j) % 2 == 0) s.boxes.push_back({{0.1 * i + 0.05, 0.1 * j + 0.05, 1.99}, {0.05, 0.05, 0.002},
                                                   cv::Matx33d::eye(), cv::Scalar::all(40)});
    if (ball) s.balls.push_back({*ball, 0.03, cv::Scalar::all(235)});
    return s;
  }
};

// Frames of 20 ball positions (and 10 frames of the wall alone before them)
// for one wall, rendered once for every tracker option.
struct BallFrames {
  std::vector<cv::Mat> background, frames;
  std::vector<cv::Vec2d> truth;  // the ball centre's projection in the left image
};
BallFrames ball_frames(bool checker) {
  const BallScene bs;
  RenderOptions o;
  o.blur_sigma = 0.5;
  o.noise_sigma = 1.0;
  BallFrames out;
  for (int j = 0; j < 10; ++j) {
    o.seed = 1000 + 2 * j;
    out.background.push_back(bs.renderer.render(bs.scene(nullptr, checker), o).left);
  }
  cv::RNG rng(7);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p(rng.uniform(-0.25, 0.25), rng.uniform(-0.2, 0.2), rng.uniform(0.8, 1.2));
    o.seed = 100 + 2 * i;
    const StereoFrame f = bs.renderer.render(bs.scene(&p, checker), o);
    out.frames.push_back(f.left);
    out.truth.push_back(f.truth.uv_left.back());
  }
  return out;
}

// Mean and worst distance (px) of the left centroid from the ball centre's
// projection, each ball seen against a clean background of 10 frames of the
// wall alone (the case of the weighting's definition).
std::pair<double, double> ball_error(const BallFrames& bf, CentroidWeighting w, CentroidBackground b) {
  double sum = 0, worst = 0;
  for (std::size_t i = 0; i < bf.frames.size(); ++i) {
    CentroidTracker t(10, 25.0, 300.0, w, b, 170.0);
    if (b == CentroidBackground::running_mean)
      for (const cv::Mat& g : bf.background) t.update(g);
    const Centroid c = t.update(bf.frames[i]);
    if (!c.found) return {1e9, 1e9};
    const double e = std::hypot(c.u - bf.truth[i][0], c.v - bf.truth[i][1]);
    sum += e;
    worst = std::max(worst, e);
  }
  return {sum / static_cast<double>(bf.frames.size()), worst};
}

TEST(VisionTracker, MaskWeightingIsCloserToTheBallCentreOnTexturedWalls) {
  // The |I - mean| weights vary with the wall's texture behind the ball and
  // pull the centroid toward it; the mask's do not (the default is chosen by
  // this measurement).  The projected ball is an ellipse whose centroid is
  // off the centre's projection by up to ~0.15 px here, within the bounds.
  for (const bool checker : {false, true}) {
    const BallFrames bf = ball_frames(checker);
    const auto mask = ball_error(bf, CentroidWeighting::mask, CentroidBackground::running_mean);
    const auto diff = ball_error(bf, CentroidWeighting::difference, CentroidBackground::running_mean);
    EXPECT_LT(mask.first, 0.2) << "checker " << checker;
    EXPECT_LT(mask.second, 0.4) << "checker " << checker;
    EXPECT_GT(diff.first, 2 * mask.first) << "checker " << checker;
    // Segmented by intensity (level 170, threshold 25): either weighting within 0.2 px on average.
    const auto lm = ball_error(bf, CentroidWeighting::mask, CentroidBackground::level);
    const auto ld = ball_error(bf, CentroidWeighting::difference, CentroidBackground::level);
    std::printf("checker %d: mean/worst px: mean+mask %.3f/%.3f mean+difference %.3f/%.3f level+mask %.3f/%.3f "
                "level+difference %.3f/%.3f\n", checker, mask.first, mask.second, diff.first, diff.second, lm.first,
                lm.second, ld.first, ld.second);
    EXPECT_LT(lm.first, 0.2) << "checker " << checker;
    EXPECT_LT(ld.first, 0.2) << "checker " << checker;
    EXPECT_LT(std::max(lm.second, ld.second), 0.4) << "checker " << checker;
  }
}

TEST(VisionTracker, LevelBackgroundTracksAStillBallFromAMovingCamera) {
  // The cameras pan while the ball stands still: the running mean, reset at
  // every move as in section 9.5, never sees the ball (the first frame after a
  // reset is background); the level background finds it in every frame.
  BallScene bs;
  const Eigen::Vector3d p(0.05, -0.03, 1.0);
  const Scene scene = bs.scene(&p, true);
  CentroidTracker level(10, 25.0, 300.0, CentroidWeighting::mask, CentroidBackground::level, 170.0);
  CentroidTracker mean(10, 25.0, 300.0);
  RenderOptions o;
  o.blur_sigma = 0.5;
  o.noise_sigma = 1.0;
  double worst = 0;
  for (int k = 0; k < 12; ++k) {
    const double a = 0.02 * k;  // pan about the vertical axis through the rig's centre
    const cv::Matx33d R(std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a));
    const StereoRig rig = bs.renderer.rig().with_pose(R, Eigen::Vector3d(0.06, 0, 0));
    o.seed = 10 + 2 * k;
    const StereoFrame f = StereoRenderer(rig).render(scene, o);
    mean.reset();
    EXPECT_FALSE(mean.update(f.left).found);
    const Centroid c = level.update(f.left);
    ASSERT_TRUE(c.found) << "frame " << k;
    worst = std::max(worst, std::hypot(c.u - f.truth.uv_left.back()[0], c.v - f.truth.uv_left.back()[1]));
  }
  EXPECT_LT(worst, 0.4);  // up to 0.2 rad off-axis: the ball's elliptic image adds ~0.2 px
}

}  // namespace
}  // namespace cgakin
