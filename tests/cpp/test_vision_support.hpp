// Shared helpers of the vision tests: a seeded realistic rig and the sample data folder.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include <opencv2/calib3d.hpp>

#include "cgakin/vision/stereo_rig.hpp"
#include "test_support.hpp"

namespace cgakin::vtest {

/// The running test's own generator (seeded from its name, as in
/// test_support.hpp): a test draws the same numbers whatever runs before it.
inline std::mt19937_64& rng() { return cgakin::test::rng(); }
inline double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng()); }
inline double gauss(double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng()); }

inline cv::Matx33d rodrigues(double x, double y, double z) {
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(x, y, z), R);
  return cv::Matx33d(R);
}

/// A rig like OpenCV's sample head: 535 px focal length, 640x480, 8 cm baseline,
/// slight toe-in; with or without (the sample's) distortion.
inline StereoRig sample_like_rig(bool distortion) {
  const cv::Matx33d K1(535.9, 0, 342.3, 0, 535.9, 235.6, 0, 0, 1), K2(534.2, 0, 334.1, 0, 534.2, 241.0, 0, 0, 1);
  std::vector<double> D1, D2;
  if (distortion) {
    D1 = {-0.266, -0.0386, 0.00178, -0.00028, 0.238};
    D2 = {-0.275, 0.0127, -0.00047, 0.00018, 0.021};
  }
  return StereoRig::from_opencv(K1, D1, K2, D2, rodrigues(0.005, -0.012, 0.003), Eigen::Vector3d(-0.0836, 0.0004, 0.0012));
}

inline std::string samples_dir() { return std::string(test::source_dir()) + "/data/opencv-samples"; }

/// True if the real sample data is there.  If it is not: a test failure,
/// unless CGAKIN_ALLOW_MISSING_DATA=1, which turns it into a skip.
inline bool have_samples() {
  std::ifstream f(samples_dir() + "/left01.jpg");
  return static_cast<bool>(f);
}
#define CGAKIN_REQUIRE_SAMPLES()                                                                          \
  do {                                                                                                    \
    if (!::cgakin::vtest::have_samples()) {                                                               \
      const char* allow = std::getenv("CGAKIN_ALLOW_MISSING_DATA");                                       \
      if (allow && std::string(allow) == "1")                                                             \
        GTEST_SKIP() << "OpenCV sample data missing in " << ::cgakin::vtest::samples_dir()                \
                     << " (run data/fetch_opencv_samples.sh)";                                            \
      FAIL() << "OpenCV sample data missing in " << ::cgakin::vtest::samples_dir()                        \
             << ": run data/fetch_opencv_samples.sh (or set CGAKIN_ALLOW_MISSING_DATA=1 to skip)";        \
    }                                                                                                     \
  } while (0)

}  // namespace cgakin::vtest
