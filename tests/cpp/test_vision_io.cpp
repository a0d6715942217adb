// Calibration files: OpenCV FileStorage (stereo_calib names) and ROS camera_info.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <random>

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
    fe << "R" << cv::Mat(rig.relative_rotation()) << "T" << cv::Mat(to_cv(rig.relative_translation())) << "R1"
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

// Fuzz findings (tests/fuzz/regressions/calibration): OpenCV 4.6's XML parser segfaults
// on a text that ends after an attribute's '=', and FileStorage stops at a NUL byte.  Every
// prefix of a valid XML file loads or is a clear error (cuts after `type_id=` crashed), and a
// NUL byte is an error rather than a silently truncated read.
TEST(VisionIO, TruncatedXmlAndNulBytesAreClearErrors) {
  const Camera cam = vtest::sample_like_rig(true).left();
  const std::string p = tmp("whole.xml"), cut = tmp("cut.xml");
  save_camera(cam, p);
  std::ifstream in(p, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_DOUBLE_EQ(load_camera(p).K().val[0], cam.K().val[0]);
  int cuts_after_equals = 0;
  for (std::size_t n = 1; n < text.size(); ++n) {
    std::ofstream(cut, std::ios::binary) << text.substr(0, n);
    try {
      (void)load_camera(cut);
    } catch (const std::invalid_argument& e) {
      if (text[n - 1] == '=') {
        ++cuts_after_equals;
        EXPECT_NE(std::string(e.what()).find("closing tag"), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_GE(cuts_after_equals, 3);  // `<?xml version=` and two `type_id=`
  // The whole file, then a NUL byte and anything: OpenCV alone reads the valid prefix.
  std::ofstream(cut, std::ios::binary) << text << std::string(1, '\0') << "junk";
  try {
    (void)load_camera(cut);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("NUL byte at offset " + std::to_string(text.size())), std::string::npos)
        << e.what();
  }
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
  const Camera cam = load_camera(std::string(test::source_dir()) + "/tests/data/vision/ros_camera_info.yaml");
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


// ---- ROS stereo pair (camera_calibration's output, stereo_image_proc's input) ----

// A camera_info file written here, independently of save_ros_stereo.
void write_camera_info(const std::string& path, cv::Size size, const cv::Matx33d& K, const std::vector<double>& D,
                       const cv::Mat& R_rect, const cv::Mat& P) {
  std::ofstream out(path);
  out << std::setprecision(17) << "image_width: " << size.width << "\nimage_height: " << size.height
      << "\ncamera_name: cam\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [";
  for (int i = 0; i < 9; ++i) out << (i ? ", " : "") << K.val[i];
  out << "]\ndistortion_model: " << (D.size() == 8 ? "rational_polynomial" : "plumb_bob")
      << "\ndistortion_coefficients:\n  rows: 1\n  cols: " << D.size() << "\n  data: [";
  for (std::size_t i = 0; i < D.size(); ++i) out << (i ? ", " : "") << D[i];
  out << "]\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [";
  for (int i = 0; i < 9; ++i) out << (i ? ", " : "") << R_rect.at<double>(i / 3, i % 3);
  out << "]\nprojection_matrix:\n  rows: 3\n  cols: 4\n  data: [";
  for (int i = 0; i < 12; ++i) out << (i ? ", " : "") << P.at<double>(i / 4, i % 4);
  out << "]\n";
}

struct Truth {
  cv::Matx33d K1, K2, R;
  std::vector<double> D1, D2;
  cv::Vec3d T;
  cv::Size size;
};

// Its own generator: drawing from vtest::rng() would shift the random
// stream of the vision tests that run after these.
Truth random_truth(int i) {
  static std::mt19937_64 gen(1729);
  auto uniform = [](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); };
  Truth t;
  t.size = i == 1 ? cv::Size(1280, 720) : cv::Size(640, 480);
  auto K = [&] {
    const double f = uniform(400, 900);
    return cv::Matx33d(f, 0, t.size.width / 2.0 + uniform(-20, 20), 0, f * uniform(0.98, 1.02),
                       t.size.height / 2.0 + uniform(-20, 20), 0, 0, 1);
  };
  auto D = [&](std::size_t n) {
    std::vector<double> d(n);
    for (auto& x : d) x = uniform(-0.05, 0.05);
    return d;
  };
  t.K1 = K();
  t.K2 = K();
  t.D1 = D(i == 2 ? 8 : 5);
  t.D2 = D(i == 2 ? 8 : 5);
  t.R = vtest::rodrigues(uniform(-0.03, 0.03), uniform(-0.03, 0.03), uniform(-0.03, 0.03));
  t.T = cv::Vec3d(-uniform(0.05, 0.3), uniform(-0.005, 0.005), uniform(-0.005, 0.005));
  return t;
}

void expect_recovers(const StereoRig& rig, const Truth& t) {
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(rig.left().K().val[i], t.K1.val[i]);
    EXPECT_EQ(rig.right().K().val[i], t.K2.val[i]);
    EXPECT_NEAR(rig.relative_rotation().val[i], t.R.val[i], 1e-9);
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(rig.relative_translation()[i], t.T[i], 1e-9);
  EXPECT_EQ(rig.left().distortion(), t.D1);
  EXPECT_EQ(rig.right().distortion(), t.D2);
  EXPECT_EQ(rig.left().image_size(), t.size);
  EXPECT_EQ(rig.right().image_size(), t.size);
}

// cv::stereoRectify's R1 R2 P1 P2 written as two camera_info files give back
// the rig's (K, D) exactly and its (R, T) to 1e-9.
TEST(VisionIO, RosStereoPairFromStereoRectify) {
  for (int i = 0; i < 3; ++i) {
    const Truth t = random_truth(i);
    cv::Mat R1, R2, P1, P2, Q;
    cv::stereoRectify(cv::Mat(t.K1), cv::Mat(t.D1), cv::Mat(t.K2), cv::Mat(t.D2), t.size, cv::Mat(t.R),
                      cv::Mat(t.T), R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, i == 0 ? -1.0 : 0.0);
    ASSERT_LT(P2.at<double>(0, 3), 0.0);  // Tx = -fx' B
    EXPECT_NEAR(-P2.at<double>(0, 3) / P2.at<double>(0, 0), cv::norm(t.T), 1e-12);
    const std::string pl = tmp("ros_left" + std::to_string(i) + ".yaml"),
                      pr = tmp("ros_right" + std::to_string(i) + ".yaml");
    write_camera_info(pl, t.size, t.K1, t.D1, R1, P1);
    write_camera_info(pr, t.size, t.K2, t.D2, R2, P2);
    const StereoRig rig = load_ros_stereo(pl, pr);
    SCOPED_TRACE("rig " + std::to_string(i));
    expect_recovers(rig, t);
    // save_ros_stereo (both alphas) and back.
    for (double alpha : {0.0, -1.0}) {
      save_ros_stereo(rig, pl, pr, alpha);
      expect_recovers(load_ros_stereo(pl, pr), t);
      // A ROS file: plain YAML that load_camera also reads.
      EXPECT_EQ(load_camera(pr).distortion(), t.D2);
    }
    // The rig's world placement is not stored: only the relative pose.
    save_ros_stereo(rig.with_pose(vtest::rodrigues(0.3, -0.2, 0.1), Eigen::Vector3d(1, 2, 3)), pl, pr);
    expect_recovers(load_ros_stereo(pl, pr), t);
  }
}

std::string read_text(const std::string& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
void write_text(const std::string& p, const std::string& s) { std::ofstream(p) << s; }
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  if (i != std::string::npos) s.replace(i, from.size(), to);
  return s;
}

void expect_error(const std::string& l, const std::string& r, const std::vector<std::string>& words) {
  try {
    (void)load_ros_stereo(l, r);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    for (const auto& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}

TEST(VisionIO, RosStereoBadInput) {
  const std::string pl = tmp("bad_left.yaml"), pr = tmp("bad_right.yaml"), pb = tmp("bad_edit.yaml");
  save_ros_stereo(vtest::sample_like_rig(true), pl, pr);
  const std::string left = read_text(pl), right = read_text(pr);
  // Each key, removed, is named.
  for (const char* key : {"image_width", "image_height", "camera_matrix", "distortion_model",
                          "distortion_coefficients", "rectification_matrix", "projection_matrix"}) {
    write_text(pb, replaced(right, std::string(key) + ":", "other_" + std::string(key) + ":"));
    expect_error(pl, pb, {"missing key '" + std::string(key) + "'", pb});
  }
  // Inconsistent image sizes.
  write_text(pb, replaced(right, "image_width: 640", "image_width: 1280"));
  expect_error(pl, pb, {"image sizes differ", "640x480", "1280x480"});
  // The left file as the right one: Tx = 0, no baseline.
  expect_error(pl, pl, {"Tx", "no baseline"});
  // Non-finite values.
  const std::size_t at = right.find("projection_matrix:");
  const std::size_t data = right.find("data: [", at) + 7;
  write_text(pb, right.substr(0, data) + ".nan" + right.substr(right.find(',', data)));
  expect_error(pl, pb, {"'projection_matrix'", "non-finite"});
  {
    std::string s = left;
    const std::size_t k = s.find("data: [") + 7;
    s = s.substr(0, k) + "1e400" + s.substr(s.find(',', k));
    write_text(pb, s);
    expect_error(pb, pr, {"'camera_matrix'", "non-finite"});
  }
  // A distortion model that is not plumb_bob / rational_polynomial.
  write_text(pb, replaced(right, "plumb_bob", "equidistant"));
  expect_error(pl, pb, {"equidistant"});
  // A missing file.
  expect_error(pl, tmp("no_such_right.yaml"), {"no_such_right.yaml"});
  // save: a rig without a baseline.
  const Camera c = vtest::sample_like_rig(false).left();
  EXPECT_THROW(save_ros_stereo(StereoRig(c, c), pl, pr), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
