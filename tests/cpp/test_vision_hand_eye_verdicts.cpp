// Hand-eye calibration: the verdicts on degenerate motion sets (never a wrong X), bad input,
// and the refinement by the reprojection error of board corners (truth: the synthetic X).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>

#include "test_vision_hand_eye_support.hpp"

namespace cgakin {
namespace {

using hetest::Data;
using hetest::Mat4;
using hetest::pose;
using hetest::rotation_error;
using hetest::translation_error;

// Views whose robot poses are P_i = (rotation_i, t_i), the camera poses from the chain of a
// known X, Y (eye in hand: C = X^-1 P^-1 Y).
Data chain_views(const std::vector<Eigen::Matrix3d>& R, std::mt19937_64& g, double noise = 0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Data d;
  d.X = pose(hetest::random_rotation(g), Eigen::Vector3d(0.02, -0.03, 0.1));
  d.Y = pose(hetest::random_rotation(g), Eigen::Vector3d(0.7, 0.1, 0.2));
  for (const auto& Ri : R) {
    const Mat4 P = pose(Ri, Eigen::Vector3d(0.4 + 0.1 * u(g), 0.1 * u(g), 0.4 + 0.1 * u(g)));
    d.robot.push_back(noise > 0 ? hetest::perturbed(P, g, noise, noise) : P);
    d.camera.push_back(hetest::inv(d.X) * hetest::inv(P) * d.Y);
  }
  return d;
}

void expect_verdict(const Data& d, HandEyeStatus status, const char* words) {
  const HandEyeResult r = hand_eye(d.robot, d.camera);
  EXPECT_EQ(r.status, status) << r.message;
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find(hand_eye_status_name(status)), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(words), std::string::npos) << r.message;
  EXPECT_TRUE(r.X.isIdentity()) << "no X is given for a degenerate set";
}

TEST(HandEyeVerdict, TwoPosesAreTooFew) {
  std::mt19937_64 g(3);
  const Data d = chain_views({Eigen::Matrix3d::Identity(), hetest::rot(Eigen::Vector3d(0.3, 0.2, 0.1))}, g);
  expect_verdict(d, HandEyeStatus::too_few_poses, "at least 2 motions");
}

TEST(HandEyeVerdict, PureTranslationsHaveNoRotation) {
  std::mt19937_64 g(4);
  const Eigen::Matrix3d R = hetest::random_rotation(g);
  expect_verdict(chain_views({R, R, R, R, R}, g), HandEyeStatus::no_rotation, "rotate the tool");
}

TEST(HandEyeVerdict, TinyTurnsCountAsNoRotation) {
  std::mt19937_64 g(5);
  std::vector<Eigen::Matrix3d> R;
  for (int i = 0; i < 6; ++i) R.push_back(hetest::rot(0.01 * Eigen::Vector3d(i % 2, i % 3 == 0, 1).normalized()));
  expect_verdict(chain_views(R, g), HandEyeStatus::no_rotation, "less than min_angle");
}

TEST(HandEyeVerdict, RotationsAboutParallelAxesNameTheAxis) {
  // A SCARA-like robot: every pose turns about the base z axis (and translates).
  std::mt19937_64 g(6);
  std::vector<Eigen::Matrix3d> R;
  for (int i = 0; i < 6; ++i) R.push_back(hetest::rot(Eigen::Vector3d(0, 0, 0.3 * i - 0.7)));
  expect_verdict(chain_views(R, g), HandEyeStatus::parallel_axes, "(0.000, 0.000, 1.000)");
  expect_verdict(chain_views(R, g, 1e-4), HandEyeStatus::parallel_axes, "add a motion");
}

TEST(HandEyeVerdict, OneTiltedMotionIsEnough) {
  // The same turns about z and one pose tilted by 0.2 rad about x: X is solved exactly.
  std::mt19937_64 g(7);
  std::vector<Eigen::Matrix3d> R;
  for (int i = 0; i < 5; ++i) R.push_back(hetest::rot(Eigen::Vector3d(0, 0, 0.3 * i - 0.7)));
  R.push_back(hetest::rot(Eigen::Vector3d(0.2, 0, 0)));
  const Data d = chain_views(R, g);
  const HandEyeResult r = hand_eye(d.robot, d.camera);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(rotation_error(r.X, d.X), 1e-9);
  EXPECT_LT(translation_error(r.X, d.X), 1e-9);
  EXPECT_GT(r.axis_spread, 0.1);
}

TEST(HandEye, HalfTurnsKeepTheirSign) {
  // Motions of about half a turn, whose motors' scalar parts (cos(angle/2)) are near 0: the
  // sign of B against A comes from a first X.  Exact data: X exact; noisy: X within the noise.
  const double h = M_PI;
  const std::vector<Eigen::Matrix3d> R{Eigen::Matrix3d::Identity(),      hetest::rot(Eigen::Vector3d(h, 0, 0)),
                                       hetest::rot(Eigen::Vector3d(0, h - 0.01, 0)),
                                       hetest::rot(Eigen::Vector3d(0, 0, h + 0.02)),
                                       hetest::rot(Eigen::Vector3d(0.5, 0.2, 0.1)),
                                       hetest::rot(Eigen::Vector3d(h, 0, 0)) * hetest::rot(Eigen::Vector3d(0, 0.3, 0))};
  for (const double noise : {0.0, 1e-3}) {
    std::mt19937_64 g(13);
    double worst_rot = 0, worst_trans = 0;
    for (int t = 0; t < 10; ++t) {
      const Data d = chain_views(R, g, noise);
      const HandEyeResult r = hand_eye(d.robot, d.camera);
      ASSERT_TRUE(r.ok()) << r.message;
      worst_rot = std::max(worst_rot, rotation_error(r.X_linear, d.X));
      worst_trans = std::max(worst_trans, translation_error(r.X_linear, d.X));
    }
    EXPECT_LT(worst_rot, noise > 0 ? 20 * noise : 1e-10) << "noise " << noise;
    EXPECT_LT(worst_trans, noise > 0 ? 20 * noise : 1e-10) << "noise " << noise;
  }
}

TEST(HandEye, ExactlyRepresentablePosesStayFinite) {
  // Quarter turns and whole-number translations: every product is exact, the chain residuals
  // are exactly 0, and the reweighting must not divide by them.
  auto quarter = [](int axis) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    R(axis, axis) = 1, R(a, b) = -1, R(b, a) = 1;
    return R;
  };
  Data d;
  d.X = pose(quarter(2), Eigen::Vector3d(1, 0, 2));
  d.Y = pose(quarter(0), Eigen::Vector3d(4, 1, 0));
  const Eigen::Matrix3d R[] = {Eigen::Matrix3d::Identity(), quarter(0), quarter(1), quarter(2), quarter(0) * quarter(1)};
  for (int i = 0; i < 5; ++i) {
    const Mat4 P = pose(R[i], Eigen::Vector3d(i, 2 - i, 1));
    d.robot.push_back(P);
    d.camera.push_back(hetest::inv(d.X) * hetest::inv(P) * d.Y);
  }
  const HandEyeResult r = hand_eye(d.robot, d.camera);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.X.allFinite() && r.Y.allFinite());
  EXPECT_LT(rotation_error(r.X, d.X), 1e-12);
  EXPECT_LT(translation_error(r.X, d.X), 1e-12);
}

TEST(HandEyeVerdict, ConditionGrowsAsTheAxesCloseIn) {
  // Turns about z plus one tilt about x by `tilt`: the smaller the tilt, the worse conditioned
  // the linear system, while X stays exact (the axes themselves stay far apart: the motion
  // from the tilted pose to its neighbour turns about x).
  std::mt19937_64 g(12);
  double last_condition = 0;
  for (const double tilt : {0.8, 0.3, 0.1}) {
    std::vector<Eigen::Matrix3d> R;
    for (int i = 0; i < 5; ++i) R.push_back(hetest::rot(Eigen::Vector3d(0, 0, 0.3 * i - 0.7)));
    R.push_back(hetest::rot(Eigen::Vector3d(0, 0, 0.5)) * hetest::rot(Eigen::Vector3d(tilt, 0, 0)));
    const Data d = chain_views(R, g);
    const HandEyeResult r = hand_eye(d.robot, d.camera);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LT(rotation_error(r.X, d.X), 1e-9);
    EXPECT_GT(r.condition, last_condition) << "tilt " << tilt;
    EXPECT_GT(r.axis_spread, 1.0);
    last_condition = r.condition;
  }
}

template <class F>
void expect_invalid(F f, const char* words) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << words;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(HandEyeBadInput, NamesThePoseAndTheDefect) {
  std::mt19937_64 g(8);
  const Data d = hetest::make_data(g, 5, HandEyeSetup::eye_in_hand, 1.0, 0, 0);
  auto with = [&](bool robot, int i, const Mat4& T) {
    Data e = d;
    (robot ? e.robot : e.camera)[static_cast<std::size_t>(i)] = T;
    return e;
  };
  const auto run = [](const Data& e) { return [e] { (void)hand_eye(e.robot, e.camera); }; };
  Mat4 nan = d.camera[1];
  nan(0, 3) = std::nan("");
  expect_invalid(run(with(false, 1, nan)), "camera[1]");
  expect_invalid(run(with(true, 2, 2.0 * d.robot[2])), "robot[2]");
  expect_invalid(run(with(true, 3, d.robot[3] * Eigen::Vector4d(1, 1, -1, 1).asDiagonal())), "det R");
  Mat4 row = d.robot[0];
  row(3, 0) = 0.1;
  expect_invalid(run(with(true, 0, row)), "last row");
  Data fewer = d;
  fewer.camera.pop_back();
  expect_invalid(run(fewer), "as many camera poses");
  HandEyeOptions o;
  o.min_angle = -1;
  expect_invalid([&] { (void)hand_eye(d.robot, d.camera, HandEyeSetup::eye_in_hand, o); }, "min_angle");
}

// A 7 x 5 chessboard of 30 mm squares about its centre, seen by a 640 x 480 camera.
std::vector<cv::Point3d> board() {
  std::vector<cv::Point3d> p;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 7; ++c) p.emplace_back(0.03 * (c - 3), 0.03 * (r - 2), 0.0);
  return p;
}
const cv::Matx33d kK(800, 0, 320, 0, 800, 240, 0, 0, 1);
const std::vector<double> kDist{-0.1, 0.02, 0.0, 0.0, 0.0};

std::vector<std::vector<cv::Point2d>> corners_of(const std::vector<Mat4>& C, std::mt19937_64& g, double px) {
  std::normal_distribution<double> n(0.0, px);
  std::vector<std::vector<cv::Point2d>> out;
  for (const auto& T : C) {
    cv::Matx33d R;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) R(a, b) = T(a, b);
    cv::Vec3d rvec, tvec(T(0, 3), T(1, 3), T(2, 3));
    cv::Rodrigues(R, rvec);
    std::vector<cv::Point2d> uv;
    cv::projectPoints(board(), rvec, tvec, kK, kDist, uv);
    for (auto& p : uv) p += cv::Point2d(n(g), n(g));
    out.push_back(uv);
  }
  return out;
}

TEST(HandEyeReprojection, ExactCornersGiveXToTenDigits) {
  std::mt19937_64 g(9);
  for (const auto setup : {HandEyeSetup::eye_in_hand, HandEyeSetup::eye_to_hand}) {
    const Data d = hetest::make_data(g, 10, setup, 1.0, 0, 0, 0.5, true);
    const auto uv = corners_of(d.camera, g, 0.0);
    const auto C = board_poses(uv, board(), kK, kDist);
    for (std::size_t i = 0; i < C.size(); ++i) EXPECT_LT(rotation_error(C[i], d.camera[i]), 1e-8);
    const HandEyeResult r0 = hand_eye(d.robot, C, setup);
    ASSERT_TRUE(r0.ok()) << r0.message;
    const HandEyeResult r = refine_hand_eye_reprojection(r0, d.robot, uv, board(), kK, kDist, setup);
    EXPECT_LT(r.reprojection_rms, 1e-6);
    EXPECT_LT(rotation_error(r.X, d.X), 1e-10);
    EXPECT_LT(translation_error(r.X, d.X), 1e-10);
    EXPECT_LT(rotation_error(r.Y, d.Y), 1e-10);
  }
}

TEST(HandEyeReprojection, NoisyCornersImproveOnThePoseSolution) {
  // 0.3 px corner noise, accurate robot: the reprojection refinement, which weights each
  // view by what its corners say, is on average at least as close to the true X.
  std::mt19937_64 g(10);
  double pose_rot = 0, pose_trans = 0, rep_rot = 0, rep_trans = 0, rms = 0;
  const int trials = 8;
  for (int t = 0; t < trials; ++t) {
    const Data d = hetest::make_data(g, 10, HandEyeSetup::eye_in_hand, 1.0, 0, 0, 0.5, true);
    const auto uv = corners_of(d.camera, g, 0.3);
    const HandEyeResult r0 = hand_eye(d.robot, board_poses(uv, board(), kK, kDist));
    ASSERT_TRUE(r0.ok()) << r0.message;
    const HandEyeResult r = refine_hand_eye_reprojection(r0, d.robot, uv, board(), kK, kDist);
    pose_rot += rotation_error(r0.X, d.X) / trials, pose_trans += translation_error(r0.X, d.X) / trials;
    rep_rot += rotation_error(r.X, d.X) / trials, rep_trans += translation_error(r.X, d.X) / trials;
    rms += r.reprojection_rms / trials;
  }
  std::printf("pose-only %.3e rad %.3e m, reprojection %.3e rad %.3e m, rms %.3f px\n", pose_rot, pose_trans, rep_rot,
              rep_trans, rms);
  EXPECT_LE(rep_rot, pose_rot);
  EXPECT_LE(rep_trans, pose_trans);
  // the RMS corner distance of 0.3 px noise per axis is 0.3 sqrt(2) = 0.42 px
  EXPECT_NEAR(rms, 0.3 * std::sqrt(2.0), 0.04);
}

TEST(HandEyeReprojection, RejectsMismatchedCornersAndABadInitial) {
  std::mt19937_64 g(11);
  const Data d = hetest::make_data(g, 5, HandEyeSetup::eye_in_hand, 1.0, 0, 0, 0.5, true);
  auto uv = corners_of(d.camera, g, 0.0);
  const HandEyeResult r0 = hand_eye(d.robot, d.camera);
  auto fewer = uv;
  fewer[2].pop_back();
  expect_invalid([&] { (void)refine_hand_eye_reprojection(r0, d.robot, fewer, board(), kK, kDist); }, "corners[2]");
  expect_invalid([&] { (void)board_poses(uv, board(), kK, {1.0, 2.0}); }, "distortion");
  HandEyeResult bad;
  EXPECT_THROW((void)refine_hand_eye_reprojection(bad, d.robot, uv, board(), kK, kDist), std::domain_error);
}

}  // namespace
}  // namespace cgakin
