// Calibration files: OpenCV FileStorage (stereo_calib names) and ROS camera_info.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "cgakin/vision/calibration_io.hpp"
#include "test_vision_support.hpp"

namespace cgakin {
namespace {

std::string tmp(const std::string& name) { return ::testing::TempDir() + "cgakin_vis_" + name; }

void expect_same(const StereoRig& a, const StereoRig& b) {
  for (int i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(a.left().K().val[i], b.left().K().val[i]);
    EXPECT_DOUBLE_EQ(a.right().K().val[i], b.right().K().val[i]);
    EXPECT_NEAR(a.relative_rotation().val[i], b.relative_rotation().val[i], 1e-15);
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.relative_translation()[i], b.relative_translation()[i], 1e-15);
  EXPECT_EQ(a.left().distortion(), b.left().distortion());
  EXPECT_EQ(a.right().distortion(), b.right().distortion());
}

TEST(VisionIO, RigRoundTripsInYamlAndXml) {
  const StereoRig rig = vtest::sample_like_rig(true);
  for (const char* ext : {".yml", ".xml"}) {
    const std::string p = tmp(std::string("rig") + ext);
    save_stereo_rig(rig, p);
    expect_same(load_stereo_rig(p), rig);
  }
}

// Files written by cv::FileStorage itself, as OpenCV's stereo_calib sample does:
// intrinsics.yml (M1 D1 M2 D2) and extrinsics.yml (R T R1 R2 P1 P2 Q).
TEST(VisionIO, ReadsTheStereoCalibSamplePair) {
  const StereoRig rig = vtest::sample_like_rig(true);
  const std::string pi = tmp("intrinsics.yml"), pe = tmp("extrinsics.yml");
  {
    cv::FileStorage fs(pi, cv::FileStorage::WRITE);
    fs << "M1" << cv::Mat(rig.left().K()) << "D1" << cv::Mat(rig.left().distortion()).t() << "M2"
       << cv::Mat(rig.right().K()) << "D2" << cv::Mat(rig.right().distortion()).t();
    cv::FileStorage fe(pe, cv::FileStorage::WRITE);
    fe << "R" << cv::Mat(rig.relative_rotation()) << "T" << cv::Mat(rig.relative_translation()) << "R1"
       << cv::Mat::eye(3, 3, CV_64F);
  }
  expect_same(load_stereo_rig(pi, pe), rig);
  // R in the intrinsics file is missing: a clear error naming the key.
  try {
    (void)load_stereo_rig(pi);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'R'"), std::string::npos) << e.what();
  }
}

TEST(VisionIO, MissingKeysAndFilesAreClearErrors) {
  const std::string p = tmp("partial.yml");
  {
    cv::FileStorage fs(p, cv::FileStorage::WRITE);
    fs << "M1" << cv::Mat::eye(3, 3, CV_64F);
  }
  try {
    (void)load_stereo_rig(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'M2'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)load_camera(p), std::invalid_argument);
  EXPECT_THROW((void)load_stereo_rig(tmp("does_not_exist.yml")), std::invalid_argument);
  const std::string bad = tmp("bad_shape.yml");
  {
    cv::FileStorage fs(bad, cv::FileStorage::WRITE);
    fs << "camera_matrix" << cv::Mat::eye(2, 2, CV_64F) << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
  }
  EXPECT_THROW((void)load_camera(bad), std::invalid_argument);
}

TEST(VisionIO, ReadsOpenCVsLeftIntrinsics) {
  CGAKIN_REQUIRE_SAMPLES();
  const std::string p = vtest::samples_dir() + "/left_intrinsics.yml";
  const Camera cam = load_camera(p);
  cv::FileStorage fs(p, cv::FileStorage::READ);  // the truth: OpenCV's own reader
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  for (int i = 0; i < 9; ++i) EXPECT_EQ(cam.K().val[i], K.at<double>(i / 3, i % 3));
  ASSERT_EQ(cam.distortion().size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(cam.distortion()[i], D.at<double>(i));
  EXPECT_EQ(cam.image_size(), cv::Size(640, 480));
}

TEST(VisionIO, RosCameraInfo) {
  const Camera cam = load_camera(std::string(CGAKIN_SOURCE_DIR) + "/tests/data/vision/ros_camera_info.yaml");
  EXPECT_DOUBLE_EQ(cam.K()(0, 0), 535.91573396163199);
  EXPECT_DOUBLE_EQ(cam.K()(1, 2), 235.57082909788173);
  EXPECT_DOUBLE_EQ(cam.distortion()[4], 0.23839153080878486);
  const std::string p = tmp("camera_info.yaml");
  save_camera_ros(cam, p, "left");
  const Camera back = load_camera(p);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(back.K().val[i], cam.K().val[i]);
  EXPECT_EQ(back.distortion(), cam.distortion());
  // The written file is plain YAML (no OpenCV "%YAML:1.0" directive), as ROS reads it.
  std::ifstream f(p);
  std::string first;
  std::getline(f, first);
  EXPECT_EQ(first.rfind("image_width:", 0), 0u) << first;
}

}  // namespace
}  // namespace cgakin
