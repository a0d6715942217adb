// StereoRenderer: determinism, ground truth consistent with the pixels drawn.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "cgakin/vision/renderer.hpp"
#include "test_vision_support.hpp"

namespace cgakin {
namespace {

Scene demo_scene() {
  Scene s;
  s.boxes.push_back({Eigen::Vector3d(-0.15, 0.05, 1.2), Eigen::Vector3d(0.06, 0.04, 0.05), vtest::rodrigues(0.3, 0.5, 0.1)});
  s.balls.push_back({Eigen::Vector3d(0.15, -0.05, 1.4), 0.05});
  s.discs.push_back({Eigen::Vector3d(0.0, 0.12, 1.1), Eigen::Vector3d(0.2, -0.3, -1.0), 0.04});
  s.markers.push_back({Eigen::Vector3d(0.05, -0.1, 1.0), 4.0});
  return s;
}

TEST(VisionRenderer, DeterministicGivenTheSeed) {
  const StereoRenderer r(vtest::sample_like_rig(true));
  RenderOptions o;
  o.noise_sigma = 3;
  o.blur_sigma = 1;
  o.seed = 5;
  o.color = true;
  const StereoFrame a = r.render(demo_scene(), o), b = r.render(demo_scene(), o);
  EXPECT_EQ(a.left.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0.0);
  o.seed = 6;
  const StereoFrame c = r.render(demo_scene(), o);
  EXPECT_GT(cv::norm(a.left, c.left, cv::NORM_INF), 0.0);
  EXPECT_THROW((void)r.render(demo_scene(), RenderOptions{false, -1.0}), std::invalid_argument);
}

TEST(VisionRenderer, MarkerIsDrawnAtItsGroundTruthPixel) {
  for (bool distortion : {false, true}) {
    const StereoRenderer r(vtest::sample_like_rig(distortion));
    // A plain background, so that the difference has the same weight all over the marker.
    Scene with = demo_scene();
    with.background.enabled = false;
    Scene without = with;
    without.markers.clear();
    const StereoFrame a = r.render(with), b = r.render(without);
    ASSERT_EQ(a.truth.kind[0], GroundTruth::marker);
    ASSERT_TRUE(a.truth.visible_left[0] && a.truth.visible_right[0]);
    for (int eye = 0; eye < 2; ++eye) {
      cv::Mat d;
      cv::absdiff(eye ? a.right : a.left, eye ? b.right : b.left, d);
      const cv::Moments m = cv::moments(d);
      const cv::Vec2d uv = eye ? a.truth.uv_right[0] : a.truth.uv_left[0];
      EXPECT_NEAR(m.m10 / m.m00, uv[0], distortion ? 0.1 : 0.06) << "eye " << eye;  // cv::circle: 1/16-px centre, AA rim
      EXPECT_NEAR(m.m01 / m.m00, uv[1], distortion ? 0.1 : 0.06);  // cv::circle: 1/16-px centre, AA rim
    }
  }
}

TEST(VisionRenderer, GroundTruthPixelsAreTheCamerasProjections) {
  const StereoRenderer r(vtest::sample_like_rig(true));
  const Scene s = demo_scene();
  const StereoFrame f = r.render(s);
  ASSERT_EQ(f.truth.points.size(), 1u + 8u + 1u + 1u);
  for (std::size_t i = 0; i < f.truth.points.size(); ++i) {
    double uv[2];
    r.rig().right().project(f.truth.points[i].data(), 1, uv);
    EXPECT_NEAR(f.truth.uv_right[i][0], uv[0], 1e-12);
    EXPECT_NEAR(f.truth.uv_right[i][1], uv[1], 1e-12);
  }
  EXPECT_EQ(f.truth.points[9], s.balls[0].center);
  // The ball is drawn where it projects: its centre pixel has the ball's grey level.
  const cv::Vec2d c = f.truth.uv_left[9];
  const int grey = (1868 * 60 + 9617 * 200 + 4899 * 60 + 8192) >> 14;
  EXPECT_NEAR(f.left.at<uchar>(cvRound(c[1]), cvRound(c[0])), grey, 2);
}

}  // namespace
}  // namespace cgakin
