// Hand-eye calibration by motors against a known X (synthetic truth) and against OpenCV's
// cv::calibrateHandEye (TSAI, PARK, HORAUD, ANDREFF, DANIILIDIS) and
// cv::calibrateRobotWorldHandEye (SHAH, LI) on the same data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "cgakin/geometry/versors.hpp"
#include "test_vision_hand_eye_support.hpp"

namespace cgakin {
namespace {

using hetest::Data;
using hetest::make_data;
using hetest::rotation_error;
using hetest::translation_error;

constexpr cv::HandEyeCalibrationMethod kHandEye[] = {cv::CALIB_HAND_EYE_TSAI, cv::CALIB_HAND_EYE_PARK,
                                                     cv::CALIB_HAND_EYE_HORAUD, cv::CALIB_HAND_EYE_ANDREFF,
                                                     cv::CALIB_HAND_EYE_DANIILIDIS};
constexpr const char* kHandEyeNames[] = {"TSAI", "PARK", "HORAUD", "ANDREFF", "DANIILIDIS"};

TEST(HandEye, NoiseFreeXToTenDigitsBothSetupsAndScales) {
  std::mt19937_64 g(1);
  for (const auto setup : {HandEyeSetup::eye_in_hand, HandEyeSetup::eye_to_hand})
    for (const double scale : {1e-3, 1.0, 1e3}) {
      for (int trial = 0; trial < 5; ++trial) {
        const Data d = make_data(g, 8, setup, scale, 0, 0);
        const HandEyeResult r = hand_eye(d.robot, d.camera, setup);
        ASSERT_TRUE(r.ok()) << r.message;
        EXPECT_LT(rotation_error(r.X, d.X), 1e-10);
        EXPECT_LT(translation_error(r.X, d.X), 1e-10 * scale);
        EXPECT_LT(rotation_error(r.X_linear, d.X), 1e-10);
        EXPECT_LT(translation_error(r.X_linear, d.X), 1e-10 * scale);
        EXPECT_LT(rotation_error(r.Y, d.Y), 1e-10);
        EXPECT_LT(translation_error(r.Y, d.Y), 1e-10 * scale);
        EXPECT_LT(r.rotation_rms, 1e-10);
        EXPECT_LT(r.translation_rms, 1e-10 * scale);
        EXPECT_GT(r.condition, 1.0);
        EXPECT_EQ(r.motions, 8 * 7 / 2);
      }
    }
}

TEST(HandEye, LinearSolutionFromMotorsAlone) {
  // A_k = X B_k ~X for random screws B_k: hand_eye_motors gives X back (up to its sign).
  std::mt19937_64 g(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Motor X = normalized(rt_to_motor(hetest::random_rotation(g), Eigen::Vector3d(0.3, -0.2, 0.5)));
  std::vector<Motor> A, B;
  for (int k = 0; k < 4; ++k) {
    const Motor b = rt_to_motor(hetest::random_rotation(g), Eigen::Vector3d(u(g), u(g), u(g)));
    B.push_back(b);
    A.push_back(normalized(X * b * X.reverse()));
  }
  HandEyeResult r;
  ASSERT_EQ(hand_eye_motors(A, B, r), HandEyeStatus::ok) << r.message;
  EXPECT_LT((r.X - motor_to_matrix(X)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(HandEye, NoisyDataInMillimetresGiveTheSameX) {
  // The same noisy poses in m and in mm: the same rotation, the translation times 1000, for
  // the linear solution and the refinement alike (no length in the method has a unit).
  std::mt19937_64 g(14);
  for (const auto setup : {HandEyeSetup::eye_in_hand, HandEyeSetup::eye_to_hand}) {
    const Data m = make_data(g, 10, setup, 1.0, 2e-3, 2e-4);
    Data mm = m;
    for (auto* v : {&mm.robot, &mm.camera})
      for (auto& T : *v) T.topRightCorner<3, 1>() *= 1000.0;
    const HandEyeResult a = hand_eye(m.robot, m.camera, setup), b = hand_eye(mm.robot, mm.camera, setup);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_LT(rotation_error(a.X, b.X), 1e-9);
    EXPECT_LT(rotation_error(a.X_linear, b.X_linear), 1e-9);
    EXPECT_LT((1000.0 * a.X.topRightCorner<3, 1>() - b.X.topRightCorner<3, 1>()).norm(), 1e-6);
    EXPECT_NEAR(b.translation_rms, 1000.0 * a.translation_rms, 1e-9 * b.translation_rms);
    EXPECT_NEAR(b.rotation_rms, a.rotation_rms, 1e-9);
  }
}

struct Errors {
  double rot = 0, trans = 0;
};

// Mean errors of X over `trials` data sets of one noise level: cgakin (refined, linear)
// and each OpenCV method, eye in hand, 12 views.
void run_level(double sigma_r, double sigma_t, int trials, HandEyeSetup setup, Errors& ours, Errors& linear,
               Errors (&cv)[5]) {
  std::mt19937_64 g(1000 + static_cast<unsigned>(sigma_r * 1e6));
  for (int t = 0; t < trials; ++t) {
    const Data d = make_data(g, 12, setup, 1.0, sigma_r, sigma_t);
    const HandEyeResult r = hand_eye(d.robot, d.camera, setup);
    ASSERT_TRUE(r.ok()) << r.message;
    ours.rot += rotation_error(r.X, d.X) / trials, ours.trans += translation_error(r.X, d.X) / trials;
    linear.rot += rotation_error(r.X_linear, d.X) / trials;
    linear.trans += translation_error(r.X_linear, d.X) / trials;
    for (int m = 0; m < 5; ++m) {
      const auto X = hetest::opencv_hand_eye(d, setup, kHandEye[m]);
      cv[m].rot += rotation_error(X, d.X) / trials, cv[m].trans += translation_error(X, d.X) / trials;
    }
  }
}

// The five noise levels: sigma_r rad and sigma_t m per axis on every robot and camera pose.
constexpr double kLevels[] = {1e-4, 3e-4, 1e-3, 3e-3, 1e-2};

void check_against_opencv(HandEyeSetup setup) {
  for (const double level : kLevels) {
    Errors ours, linear, cv[5];
    run_level(level, level * 0.1, 20, setup, ours, linear, cv);
    double best_rot = 1e300, best_trans = 1e300;
    std::printf("sigma %.0e: cgakin %.3e rad %.3e m (linear %.3e %.3e)", level, ours.rot, ours.trans, linear.rot,
                linear.trans);
    for (int m = 0; m < 5; ++m) {
      best_rot = std::min(best_rot, cv[m].rot), best_trans = std::min(best_trans, cv[m].trans);
      std::printf(" | %s %.3e %.3e", kHandEyeNames[m], cv[m].rot, cv[m].trans);
    }
    std::printf("\n");
    EXPECT_LE(ours.rot, best_rot) << "sigma " << level;
    EXPECT_LE(ours.trans, best_trans) << "sigma " << level;
  }
}

TEST(HandEye, EyeInHandAtLeastAsGoodAsEveryOpenCvMethodAtEveryNoiseLevel) {
  check_against_opencv(HandEyeSetup::eye_in_hand);
}

TEST(HandEye, EyeToHandAtLeastAsGoodAsEveryOpenCvMethodAtEveryNoiseLevel) {
  check_against_opencv(HandEyeSetup::eye_to_hand);
}

TEST(HandEye, RobotWorldAtLeastAsGoodAsShahAndLi) {
  for (const double level : kLevels) {
    std::mt19937_64 g(2000 + static_cast<unsigned>(level * 1e6));
    Errors ours, shah, li;
    const int trials = 20;
    for (int t = 0; t < trials; ++t) {
      const Data d = make_data(g, 12, HandEyeSetup::eye_in_hand, 1.0, level, 0.1 * level);
      const HandEyeResult r = robot_world_hand_eye(d.robot, d.camera);
      ASSERT_TRUE(r.ok()) << r.message;
      ours.rot += (rotation_error(r.X, d.X) + rotation_error(r.Y, d.Y)) / trials;
      ours.trans += (translation_error(r.X, d.X) + translation_error(r.Y, d.Y)) / trials;
      for (auto [method, e] : {std::pair{cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH, &shah},
                               std::pair{cv::CALIB_ROBOT_WORLD_HAND_EYE_LI, &li}}) {
        hetest::Mat4 X, Y;
        hetest::opencv_robot_world(d, method, X, Y);
        e->rot += (rotation_error(X, d.X) + rotation_error(Y, d.Y)) / trials;
        e->trans += (translation_error(X, d.X) + translation_error(Y, d.Y)) / trials;
      }
    }
    std::printf("sigma %.0e: X+Y cgakin %.3e rad %.3e m | SHAH %.3e %.3e | LI %.3e %.3e\n", level, ours.rot,
                ours.trans, shah.rot, shah.trans, li.rot, li.trans);
    EXPECT_LE(ours.rot, std::min(shah.rot, li.rot)) << "sigma " << level;
    EXPECT_LE(ours.trans, std::min(shah.trans, li.trans)) << "sigma " << level;
  }
}

}  // namespace
}  // namespace cgakin
