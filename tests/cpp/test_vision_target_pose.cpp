// target_pose (one camera, PnP) and target_pose_stereo (triangulation by lines + rigid fit)
// against the known pose of synthetic projections: exact pixels, noise, metres and
// millimetres, distortion, and the degenerate inputs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "cgakin/geometry/versors.hpp"
#include "cgakin/vision/target_pose.hpp"

namespace {

using namespace cgakin;

// A random rotation (a uniform quaternion) and a translation that keeps the target at
// depth ~ `depth` in front of the camera.
struct Pose {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};
Pose random_pose(std::mt19937_64& g, double depth, double tilt) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(-1, 1);
  // A tilt-limited rotation so that the target faces the camera (a PnP target does).
  const Eigen::Vector3d axis = Eigen::Vector3d(n(g), n(g), n(g)).normalized();
  Pose p;
  p.R = Eigen::AngleAxisd(tilt * u(g), axis).toRotationMatrix();
  p.t = Eigen::Vector3d(0.1 * depth * u(g), 0.1 * depth * u(g), depth * (1 + 0.2 * u(g)));
  return p;
}

// Pixels of the pinhole (no distortion) written out: u = fx x / z + cx, independent of OpenCV.
std::vector<double> pinhole(const cv::Matx33d& K, const Pose& p, const std::vector<double>& obj) {
  std::vector<double> uv;
  for (std::size_t i = 0; i < obj.size() / 3; ++i) {
    const Eigen::Vector3d x = p.R * Eigen::Vector3d(obj[3 * i], obj[3 * i + 1], obj[3 * i + 2]) + p.t;
    uv.push_back(K(0, 0) * x[0] / x[2] + K(0, 2));
    uv.push_back(K(1, 1) * x[1] / x[2] + K(1, 2));
  }
  return uv;
}

double rotation_error(const Motor& M, const Eigen::Matrix3d& R) {
  Eigen::Matrix3d Rm;
  Eigen::Vector3d tm;
  motor_to_rt(M, Rm, tm);
  return Eigen::AngleAxisd(Rm.transpose() * R).angle();
}
Eigen::Vector3d translation(const Motor& M) { return motor_translation(M); }

const cv::Matx33d K(800, 0, 319.5, 0, 790, 239.5, 0, 0, 1);

// Four dots of a square (planar, the servo's target) and six points off a plane, scaled.
std::vector<double> square(double s) { return {-s, -s, 0, s, -s, 0, s, s, 0, -s, s, 0}; }
std::vector<double> cloud(double s) {
  return {-s, -s, 0, s, -s, 0.3 * s, s, s, 0, -s, s, -0.4 * s, 0, 0, 0.5 * s, 0.5 * s, -0.2 * s, -0.3 * s};
}

TEST(VisionTargetPose, ExactPixelsGiveThePoseInMetresAndMillimetres) {
  for (const double scale : {1.0, 1000.0}) {
    std::mt19937_64 g(11);
    const Camera cam(K, {}, cv::Matx33d::eye(), Eigen::Vector3d::Zero());
    for (int k = 0; k < 20; ++k) {
      const Pose p = random_pose(g, 0.8 * scale, 0.8);
      for (const auto& obj : {square(0.1 * scale), cloud(0.1 * scale)}) {
        const auto uv = pinhole(K, p, obj);
        const TargetPose r = target_pose(cam, obj.data(), uv.data(), long(obj.size() / 3));
        ASSERT_TRUE(r.ok()) << to_string(r.status);
        EXPECT_LT(rotation_error(r.pose, p.R), 1e-9) << "scale " << scale << " case " << k;
        EXPECT_LT((translation(r.pose) - p.t).norm(), 1e-9 * scale) << "scale " << scale << " case " << k;
        EXPECT_LT(r.rms_px, 1e-7);
        EXPECT_LE(r.rms_px, r.max_px + 1e-15);
        EXPECT_TRUE(std::isnan(r.max_gap));
      }
    }
  }
}

TEST(VisionTargetPose, DistortedPixelsThroughTheCameraModel) {
  // Pixels distorted by Camera::project (OpenCV's model): the pose comes back through it.
  const std::vector<double> dist{-0.2, 0.08, 0.001, -0.0005, -0.01};
  Camera cam0(K, dist, cv::Matx33d::eye(), Eigen::Vector3d::Zero());
  std::mt19937_64 g(12);
  for (int k = 0; k < 10; ++k) {
    const Pose p = random_pose(g, 0.6, 0.6);
    const auto obj = square(0.12);
    std::vector<double> xc;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d x = p.R * Eigen::Vector3d(obj[3 * i], obj[3 * i + 1], obj[3 * i + 2]) + p.t;
      xc.insert(xc.end(), {x[0], x[1], x[2]});
    }
    std::vector<double> uv(8);
    cam0.project(xc.data(), 4, uv.data());
    const TargetPose r = target_pose(cam0, obj.data(), uv.data(), 4);
    ASSERT_TRUE(r.ok());
    EXPECT_LT(rotation_error(r.pose, p.R), 1e-8);
    EXPECT_LT((translation(r.pose) - p.t).norm(), 1e-8);
  }
}

TEST(VisionTargetPose, NoiseGivesAnErrorOfTheNoisesOrder) {
  // 0.5 px noise on 4 dots of a 0.2 m square at 0.8 m: the RMS residual is below the noise
  // (4 of 8 degrees of freedom are fitted away... 8 - 6 = 2 remain), the pose within a few
  // mm and a degree (a first-order bound: 0.5 px / 800 px * 0.8 m = 0.5 mm lateral, depth
  // error ~ Z / (s f) * 0.5 px * Z ~ 4 mm).
  std::mt19937_64 g(13);
  std::normal_distribution<double> noise(0, 0.5);
  const Camera cam(K, {}, cv::Matx33d::eye(), Eigen::Vector3d::Zero());
  double worst_t = 0, worst_r = 0, mean_rms = 0;
  const int N = 50;
  for (int k = 0; k < N; ++k) {
    const Pose p = random_pose(g, 0.8, 0.5);
    const auto obj = square(0.1);
    auto uv = pinhole(K, p, obj);
    for (double& v : uv) v += noise(g);
    const TargetPose r = target_pose(cam, obj.data(), uv.data(), 4);
    ASSERT_TRUE(r.ok());
    worst_t = std::max(worst_t, (translation(r.pose) - p.t).norm());
    worst_r = std::max(worst_r, rotation_error(r.pose, p.R));
    mean_rms += r.rms_px / N;
  }
  EXPECT_LT(worst_t, 0.02);
  EXPECT_LT(worst_r, 0.1);
  EXPECT_GT(mean_rms, 0.05);  // the noise is seen
  EXPECT_LT(mean_rms, 0.5);
}

TEST(VisionTargetPose, DegenerateInputIsRejectedByName) {
  const Camera cam(K, {}, cv::Matx33d::eye(), Eigen::Vector3d::Zero());
  const auto obj = square(0.1);
  Pose p{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1)};
  const auto uv = pinhole(K, p, obj);
  EXPECT_THROW(
      {
        try {
          (void)target_pose(cam, obj.data(), uv.data(), 3);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("at least 4 points, got 3"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  const std::vector<double> line{0, 0, 0, 0.1, 0, 0, 0.2, 0, 0, 0.3, 0, 0};
  try {
    (void)target_pose(cam, line.data(), uv.data(), 4);
    FAIL() << "collinear points accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  const std::vector<double> same(12, 0.5);
  EXPECT_THROW((void)target_pose(cam, same.data(), uv.data(), 4), std::invalid_argument);
  auto bad = uv;
  bad[5] = std::nan("");
  try {
    (void)target_pose(cam, obj.data(), bad.data(), 4);
    FAIL() << "NaN pixel accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pixels contain NaN or infinity (point 2)"), std::string::npos) << e.what();
  }
}

// A rig of two cameras 0.12 (x scale) apart, the right one toed in by 3 degrees.
StereoRig rig(double scale) {
  const cv::Matx33d R = cv::Matx33d(std::cos(0.05), 0, -std::sin(0.05), 0, 1, 0, std::sin(0.05), 0, std::cos(0.05));
  return StereoRig::from_opencv(K, {}, K, {}, R, Eigen::Vector3d(-0.12 * scale, 0.002 * scale, 0.003 * scale));
}
std::vector<double> right_pixels(const StereoRig& r, const Pose& p, const std::vector<double>& obj) {
  Eigen::Matrix3d Rr;
  const cv::Matx33d Rc = r.relative_rotation();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) Rr(a, b) = Rc(a, b);
  return pinhole(K, Pose{Rr * p.R, Rr * p.t + r.relative_translation()}, obj);
}

TEST(VisionTargetPose, StereoExactPixelsGiveThePoseInMetresAndMillimetres) {
  for (const double scale : {1.0, 1000.0}) {
    const StereoRig R = rig(scale);
    std::mt19937_64 g(21);
    for (int k = 0; k < 20; ++k) {
      const Pose p = random_pose(g, 0.9 * scale, 1.0);
      for (const auto& obj : {square(0.1 * scale), cloud(0.1 * scale)}) {
        const long n = long(obj.size() / 3);
        const auto uvl = pinhole(K, p, obj), uvr = right_pixels(R, p, obj);
        const TargetPose r = target_pose_stereo(R, obj.data(), uvl.data(), uvr.data(), n);
        ASSERT_TRUE(r.ok()) << to_string(r.status);
        EXPECT_LT(rotation_error(r.pose, p.R), 1e-9);
        EXPECT_LT((translation(r.pose) - p.t).norm(), 1e-9 * scale);
        EXPECT_LT(r.rms_px, 1e-6);
        EXPECT_LT(r.max_gap, 1e-9 * scale);
      }
      // three points suffice for the rig
      const auto obj = square(0.1 * scale);
      const auto uvl = pinhole(K, p, obj), uvr = right_pixels(R, p, obj);
      const TargetPose r3 = target_pose_stereo(R, obj.data(), uvl.data(), uvr.data(), 3);
      EXPECT_LT((translation(r3.pose) - p.t).norm(), 1e-9 * scale);
    }
  }
}

TEST(VisionTargetPose, StereoWithAWorldPlacedRigIsInTheLeftCamerasFrame) {
  // The same rig moved in the world: the pose is still object -> left camera.
  const StereoRig R0 = rig(1.0);
  const Eigen::Matrix3d Rw = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  cv::Matx33d Rwc;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) Rwc(a, b) = Rw(a, b);
  const StereoRig R = R0.with_pose(Rwc, Eigen::Vector3d(0.3, -0.2, 1.0));
  std::mt19937_64 g(22);
  const Pose p = random_pose(g, 0.9, 0.7);
  const auto obj = cloud(0.1);
  const auto uvl = pinhole(K, p, obj), uvr = right_pixels(R, p, obj);
  const TargetPose r = target_pose_stereo(R, obj.data(), uvl.data(), uvr.data(), 6);
  EXPECT_LT(rotation_error(r.pose, p.R), 1e-9);
  EXPECT_LT((translation(r.pose) - p.t).norm(), 1e-9);
}

TEST(VisionTargetPose, StereoNoiseAndDegenerateInput) {
  const StereoRig R = rig(1.0);
  std::mt19937_64 g(23);
  std::normal_distribution<double> noise(0, 0.5);
  double worst_t = 0;
  for (int k = 0; k < 30; ++k) {
    const Pose p = random_pose(g, 0.8, 0.5);
    const auto obj = square(0.1);
    auto uvl = pinhole(K, p, obj), uvr = right_pixels(R, p, obj);
    for (double& v : uvl) v += noise(g);
    for (double& v : uvr) v += noise(g);
    const TargetPose r = target_pose_stereo(R, obj.data(), uvl.data(), uvr.data(), 4);
    ASSERT_TRUE(r.ok());
    worst_t = std::max(worst_t, (translation(r.pose) - p.t).norm());
    EXPECT_GT(r.rms_px, 0.01);
    EXPECT_GT(r.max_gap, 0.0);
  }
  // depth error of a 0.12 m baseline at 0.8 m: Z^2 / (b f) * 0.5 px ~ 3.4 mm per point
  EXPECT_LT(worst_t, 0.02);
  const auto obj = square(0.1);
  const Pose p{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1)};
  const auto uvl = pinhole(K, p, obj), uvr = right_pixels(R, p, obj);
  EXPECT_THROW((void)target_pose_stereo(R, obj.data(), uvl.data(), uvr.data(), 2), std::invalid_argument);
  const std::vector<double> line{0, 0, 0, 0.1, 0.1, 0.1, 0.2, 0.2, 0.2, 0.3, 0.3, 0.3};
  EXPECT_THROW((void)target_pose_stereo(R, line.data(), uvl.data(), uvr.data(), 4), std::invalid_argument);
  // the same pixel in both images of a rig whose cameras look the same way: parallel rays
  const StereoRig parallel = StereoRig::from_opencv(K, {}, K, {}, cv::Matx33d::eye(), Eigen::Vector3d(-0.1, 0, 0));
  try {
    (void)target_pose_stereo(parallel, obj.data(), uvl.data(), uvl.data(), 4);
    FAIL() << "parallel rays accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parallel"), std::string::npos) << e.what();
  }
}

TEST(VisionTargetPose, BehindTheCameraIsReported) {
  // Pixels of a square behind the camera (z < 0) projected through the pinhole: the
  // triangulated points lie behind both cameras.
  const StereoRig R = rig(1.0);
  const auto obj = square(0.1);
  const Pose p{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -1)};
  const auto uvl = pinhole(K, p, obj), uvr = right_pixels(R, p, obj);
  const TargetPose r = target_pose_stereo(R, obj.data(), uvl.data(), uvr.data(), 4);
  EXPECT_EQ(r.status, TargetPoseStatus::behind);
  EXPECT_FALSE(r.ok());
  EXPECT_STREQ(to_string(r.status), "behind");
}

}  // namespace
