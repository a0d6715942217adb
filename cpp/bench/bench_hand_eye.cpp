// Hand-eye calibration: cgakin's linear motor solution and its refinement against
// cv::calibrateHandEye's five methods and cv::calibrateRobotWorldHandEye's two, on the same
// synthetic eye-in-hand poses (12 and 24 views, 1e-3 rad / 1e-4 m noise per axis).
// The data are the tests' (tests/cpp/test_vision_hand_eye_support.hpp).
#include <benchmark/benchmark.h>

#include <map>

#include "../../tests/cpp/test_vision_hand_eye_support.hpp"

namespace {

using namespace cgakin;

const hetest::Data& data(long views) {
  static std::map<long, hetest::Data> cache;
  auto it = cache.find(views);
  if (it != cache.end()) return it->second;
  std::mt19937_64 g(1);
  return cache[views] = hetest::make_data(g, static_cast<int>(views), HandEyeSetup::eye_in_hand, 1.0, 1e-3, 1e-4);
}

void BM_HandEyeLinear(benchmark::State& st) {
  const auto& d = data(st.range(0));
  HandEyeOptions o;
  o.refine = false;
  for (auto _ : st) benchmark::DoNotOptimize(hand_eye(d.robot, d.camera, HandEyeSetup::eye_in_hand, o));
}
BENCHMARK(BM_HandEyeLinear)->Arg(12)->Arg(24)->Unit(benchmark::kMicrosecond);

void BM_HandEyeRefined(benchmark::State& st) {
  const auto& d = data(st.range(0));
  for (auto _ : st) benchmark::DoNotOptimize(hand_eye(d.robot, d.camera));
}
BENCHMARK(BM_HandEyeRefined)->Arg(12)->Arg(24)->Unit(benchmark::kMicrosecond);

// The refinement by the reprojection of a 7 x 5 board's corners (0.3 px noise), after the
// pose solution from the solvePnP poses of the same corners.
void BM_HandEyeReprojection(benchmark::State& st) {
  std::mt19937_64 g(2);
  const auto d = hetest::make_data(g, static_cast<int>(st.range(0)), HandEyeSetup::eye_in_hand, 1.0, 0, 0, 0.5, true);
  std::vector<cv::Point3d> board;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 7; ++c) board.emplace_back(0.03 * (c - 3), 0.03 * (r - 2), 0.0);
  const cv::Matx33d K(800, 0, 320, 0, 800, 240, 0, 0, 1);
  std::normal_distribution<double> n(0.0, 0.3);
  std::vector<std::vector<cv::Point2d>> uv;
  for (const auto& C : d.camera) {
    std::vector<cv::Point3d> p;
    for (const auto& b : board) {
      const Eigen::Vector3d x = C.topLeftCorner<3, 3>() * Eigen::Vector3d(b.x, b.y, b.z) + C.topRightCorner<3, 1>();
      p.emplace_back(x[0], x[1], x[2]);
    }
    std::vector<cv::Point2d> u;
    cv::projectPoints(p, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, std::vector<double>{}, u);
    for (auto& q : u) q += cv::Point2d(n(g), n(g));
    uv.push_back(u);
  }
  const HandEyeResult r0 = hand_eye(d.robot, board_poses(uv, board, K, {}));
  for (auto _ : st) benchmark::DoNotOptimize(refine_hand_eye_reprojection(r0, d.robot, uv, board, K, {}));
}
BENCHMARK(BM_HandEyeReprojection)->Arg(12)->Unit(benchmark::kMillisecond);

void BM_OpenCvHandEye(benchmark::State& st) {
  const auto& d = data(st.range(0));
  const auto method = static_cast<cv::HandEyeCalibrationMethod>(st.range(1));
  std::vector<cv::Mat> Rg, tg, Rc, tc;
  hetest::split(d.robot, Rg, tg);
  hetest::split(d.camera, Rc, tc);
  for (auto _ : st) {
    cv::Mat R, t;
    cv::calibrateHandEye(Rg, tg, Rc, tc, R, t, method);
    benchmark::DoNotOptimize(R.data);
  }
}
// method: 0 TSAI, 1 PARK, 2 HORAUD, 3 ANDREFF, 4 DANIILIDIS
BENCHMARK(BM_OpenCvHandEye)->ArgsProduct({{12, 24}, {0, 1, 2, 3, 4}})->Unit(benchmark::kMicrosecond);

void BM_OpenCvRobotWorld(benchmark::State& st) {
  const auto& d = data(st.range(0));
  const auto method = static_cast<cv::RobotWorldHandEyeCalibrationMethod>(st.range(1));
  for (auto _ : st) {
    hetest::Mat4 X, Y;
    hetest::opencv_robot_world(d, method, X, Y);
    benchmark::DoNotOptimize(X.data());
  }
}
// method: 0 SHAH, 1 LI
BENCHMARK(BM_OpenCvRobotWorld)->ArgsProduct({{12, 24}, {0, 1}})->Unit(benchmark::kMicrosecond);

}  // namespace
