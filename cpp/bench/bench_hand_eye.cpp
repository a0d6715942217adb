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
