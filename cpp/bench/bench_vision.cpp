// Vision benchmarks: triangulation against cv::triangulatePoints, the centroid
// tracker against cv::BackgroundSubtractorMOG2, on the same data in one run.
// Compare the items_per_second of each pair (bench/vision.py prints the ratios).
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video.hpp>

#include "cgakin/vision/centroid_tracker.hpp"
#include "cgakin/vision/triangulation.hpp"

namespace {

using namespace cgakin;

const StereoRig& rig() {
  static const StereoRig r = [] {
    const cv::Matx33d K(535.9, 0, 342.3, 0, 535.9, 235.6, 0, 0, 1);
    cv::Mat R;
    cv::Rodrigues(cv::Vec3d(0.005, -0.012, 0.003), R);
    return StereoRig::from_opencv(K, {}, K, {}, cv::Matx33d(R), Eigen::Vector3d(-0.0836, 0.0004, 0.0012));
  }();
  return r;
}

struct Pixels {
  std::vector<double> l, r;
  cv::Mat ml, mr;  // 2xN for OpenCV
};

const Pixels& pixels(long n) {
  static std::map<long, Pixels> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> N(0, 0.3);
  std::vector<double> X(3 * n);
  for (long i = 0; i < n; ++i) {
    const double z = 0.5 + 1.5 * (U(g) + 1);
    X[3 * i] = 0.4 * z * U(g), X[3 * i + 1] = 0.3 * z * U(g), X[3 * i + 2] = z;
  }
  Pixels p;
  p.l.resize(2 * n);
  p.r.resize(2 * n);
  rig().left().project(X.data(), n, p.l.data());
  rig().right().project(X.data(), n, p.r.data());
  for (auto& v : p.l) v += N(g);
  p.ml = cv::Mat(2, static_cast<int>(n), CV_64F);
  p.mr = cv::Mat(2, static_cast<int>(n), CV_64F);
  for (long i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k) p.ml.at<double>(k, i) = p.l[2 * i + k], p.mr.at<double>(k, i) = p.r[2 * i + k];
  return cache.emplace(n, std::move(p)).first->second;
}

void BM_Triangulate_cgakin(benchmark::State& s) {
  const long n = s.range(0);
  const Pixels& p = pixels(n);
  std::vector<double> xyz(3 * n), gap(n);
  std::vector<TriangulationStatus> st(n);
  for (auto _ : s) {
    triangulate(rig(), p.l.data(), p.r.data(), n, xyz.data(), gap.data(), st.data());
    benchmark::DoNotOptimize(xyz.data());
  }
  s.SetItemsProcessed(s.iterations() * n);
}
BENCHMARK(BM_Triangulate_cgakin)->Arg(100000);

void BM_Triangulate_cvTriangulatePoints(benchmark::State& s) {
  const long n = s.range(0);
  const Pixels& p = pixels(n);
  const cv::Mat P1(rig().left().projection_matrix()), P2(rig().right().projection_matrix());
  cv::Mat X4;
  for (auto _ : s) {
    cv::triangulatePoints(P1, P2, p.ml, p.mr, X4);
    benchmark::DoNotOptimize(X4.data);
  }
  s.SetItemsProcessed(s.iterations() * n);
}
BENCHMARK(BM_Triangulate_cvTriangulatePoints)->Arg(100000);

// 64 frames of 640x480: a textured background with a moving bright blob and noise.
const std::vector<cv::Mat>& frames(bool colour) {
  static std::vector<cv::Mat> grey, bgr;
  if (grey.empty()) {
    cv::RNG rng(3);
    cv::Mat bg(480, 640, CV_8UC1);
    rng.fill(bg, cv::RNG::UNIFORM, 60, 160);
    cv::GaussianBlur(bg, bg, cv::Size(0, 0), 3);
    for (int k = 0; k < 64; ++k) {
      cv::Mat f = bg.clone(), noise(480, 640, CV_8UC1);
      cv::circle(f, cv::Point(320 + static_cast<int>(200 * std::cos(0.2 * k)), 240 + static_cast<int>(150 * std::sin(0.2 * k))), 12,
                 cv::Scalar(250), cv::FILLED);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 4);
      f += noise;
      grey.push_back(f);
      cv::Mat c;
      cv::cvtColor(f, c, cv::COLOR_GRAY2BGR);
      bgr.push_back(c);
    }
  }
  return colour ? bgr : grey;
}

void BM_Tracker_cgakin(benchmark::State& s) {
  const auto& f = frames(s.range(0) != 0);
  CentroidTracker t(10, 20, 2000);
  std::size_t k = 0;
  for (auto _ : s) {
    const Centroid c = t.update(f[k++ % f.size()]);
    benchmark::DoNotOptimize(c);
  }
  s.SetItemsProcessed(s.iterations());
  s.SetLabel(s.range(0) ? "640x480 BGR" : "640x480 grey");
}
BENCHMARK(BM_Tracker_cgakin)->Arg(0)->Arg(1);

void BM_Tracker_MOG2(benchmark::State& s) {
  const auto& f = frames(s.range(0) != 0);
  cv::setNumThreads(1);  // one core, like the tracker
  auto mog = cv::createBackgroundSubtractorMOG2();
  cv::Mat mask;
  std::size_t k = 0;
  for (auto _ : s) {
    mog->apply(f[k++ % f.size()], mask);
    benchmark::DoNotOptimize(mask.data);
  }
  s.SetItemsProcessed(s.iterations());
  s.SetLabel(s.range(0) ? "640x480 BGR" : "640x480 grey");
}
BENCHMARK(BM_Tracker_MOG2)->Arg(0)->Arg(1);

}  // namespace
