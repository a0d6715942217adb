// FixationLoop closed on rendered images from starts where the target is in one
// image only and in none: the loop acquires (one camera), searches (neither),
// hands over to the 3-DOF law and fixates.  Truth: the renderer's projection of
// the ball's centre against the pixels of the fixation point at the ball's
// depth (the head's own fixation, eq 128), in metres and in millimetres.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "cgakin/control/fixation_loop.hpp"
#include "cgakin/vision/renderer.hpp"

namespace cgakin {
namespace {

constexpr double kDt = 0.04;

StereoHead small_head(double scale) {
  const Camera cam(cv::Matx33d(300, 0, 159.5, 0, 300, 119.5, 0, 0, 1), {}, cv::Matx33d::eye(),
                   Eigen::Vector3d::Zero(), cv::Size(320, 240));
  return StereoHead(PanTilt(0.30 * scale, 0.05 * scale), 0.12 * scale, cam);
}

/// How a camera sees the ball: 1 wholly inside the image (centre 3 px in), -1 wholly
/// outside (centre beyond the edge by its radius + 2 px, or behind), 0 in between.
int sighting(const Camera& c, const Eigen::Vector3d& x, double radius) {
  double uv[2];
  unsigned char front = 0;
  c.project(x.data(), 1, uv, &front);
  if (!front) return -1;
  const double r = c.K()(0, 0) * radius / (x - c.center()).norm() + 2.0;
  const double w = c.image_size().width, h = c.image_size().height;
  if (uv[0] >= r && uv[0] <= w - 1 - r && uv[1] >= r && uv[1] <= h - 1 - r) return 1;
  if (uv[0] < -r || uv[0] > w - 1 + r || uv[1] < -r || uv[1] > h - 1 + r) return -1;
  return 0;
}

struct LoopRun {
  int fixated_from = -1;  // first step from which the error stays below 1 px
  double final_px = NAN;
  int searching = 0, acquiring = 0;
  double handover_jump = 0;  // largest |rate change| (rad/s) at a change of phase
};

/// The loop from (pan, tilt) q0 with the depth state at 1 m, fixating `target`.
LoopRun run_loop(const StereoHead& head, const Eigen::Vector3d& target, const double q0[2], int steps) {
  const double scale = head.size() / 0.35;
  PanTiltControllerOptions co;
  co.gain = 4.0;
  const PanTiltController ctl(head, co);
  FixationLoopOptions o{1, 25.0, 300.0, false, CentroidBackground::level, 170.0};
  o.acquisition.search_options.speed = 2.5;
  FixationLoop loop(ctl, o);
  Scene scene;
  scene.background.enabled = false;
  Ball ball;
  ball.center = target;
  ball.radius = 0.03 * scale;
  ball.color = {235, 235, 235};
  scene.balls.push_back(ball);
  double q[3] = {q0[0], q0[1], 1.0 * scale};
  LoopRun out;
  AcquisitionPhase prev = AcquisitionPhase::holding;
  Eigen::Vector3d last_rates = Eigen::Vector3d::Zero();
  for (int k = 0; k < steps; ++k) {
    const StereoFrame f = StereoRenderer(head.rig(q)).render(scene);
    const FixationStep s = loop.iterate(f.left, f.right, q, kDt);
    out.searching += s.phase == AcquisitionPhase::searching;
    out.acquiring += s.phase == AcquisitionPhase::acquiring;
    if (k > 0 && s.phase != prev)
      out.handover_jump = std::max(out.handover_jump, (s.control.rates - last_rates).head<2>().cwiseAbs().maxCoeff());
    prev = s.phase;
    last_rates = s.control.rates;
    // The error: the ball's true pixels against those of the fixation point at its depth.
    Eigen::Matrix3d R;
    Eigen::Vector3d origin;
    head.head_frame(q, R, origin);
    const Eigen::Vector3d fix = head.fixation_point(q, (target - origin).dot(R.col(2)));
    const StereoRig rig = head.rig(q);
    double err = 0;
    for (const Camera* c : {&rig.left(), &rig.right()}) {
      double a[2], b[2];
      c->project(target.data(), 1, a);
      c->project(fix.data(), 1, b);
      err = std::max(err, std::hypot(a[0] - b[0], a[1] - b[1]));
    }
    if (!(err < 1.0)) out.fixated_from = -1;
    else if (out.fixated_from < 0) out.fixated_from = k;
    out.final_px = err;
    for (int i = 0; i < 3; ++i) q[i] += s.control.rates[i] * kDt;
    q[0] = std::clamp(q[0], -M_PI, M_PI);
    q[1] = std::clamp(q[1], -M_PI / 2, M_PI / 2);
  }
  return out;
}

/// Starts within `spread` rad of the head pose that looks at the target where the
/// left camera sees it as `left` and the right as `right` (see sighting()).
std::vector<std::array<double, 2>> starts(const StereoHead& head, const Eigen::Vector3d& target, int left, int right,
                                          double spread, int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-spread, spread);
  std::vector<std::array<double, 2>> out;
  const double radius = 0.03 * head.size() / 0.35;
  while (static_cast<int>(out.size()) < n) {
    const std::array<double, 2> q{d(gen), d(gen) * 0.6};
    const StereoRig rig = head.rig(q.data());
    const int l = sighting(rig.left(), target, radius), r = sighting(rig.right(), target, radius);
    if ((l == left && r == right) || (l == right && r == left)) out.push_back(q);
  }
  return out;
}

// From 10 starts with the ball wholly inside one image and wholly outside the
// other (and 3 in millimetres): acquired from that camera, then fixated within
// 1 px within 60 steps (2.4 s), staying so.
TEST(AcquisitionLoop, TargetInOneImageIsAcquiredAndFixated) {
  for (const double scale : {1.0, 1e3}) {
    const StereoHead head = small_head(scale);
    const Eigen::Vector3d target = Eigen::Vector3d(0.08, 0.40, 0.8) * scale;
    for (const auto& q0 : starts(head, target, 1, -1, 0.5, scale == 1.0 ? 10 : 3, 7)) {
      const LoopRun r = run_loop(head, target, q0.data(), 90);
      std::printf("one image, scale %g, q0 (%+.3f, %+.3f): acquiring %d steps, fixated from %d, final %.3f px, "
                  "largest rate change at a hand-over %.3f rad/s\n",
                  scale, q0[0], q0[1], r.acquiring, r.fixated_from, r.final_px, r.handover_jump);
      EXPECT_GE(r.acquiring, 1);
      EXPECT_EQ(r.searching, 0);
      EXPECT_GE(r.fixated_from, 0);
      EXPECT_LE(r.fixated_from, 60);
      EXPECT_LE(r.handover_jump, 0.5);
    }
  }
}

// From 10 starts with the ball outside both images, up to 1.1 rad away (and 3
// in millimetres): searched for, acquired, fixated within 1 px within 250 steps (10 s).
TEST(AcquisitionLoop, TargetInNeitherImageIsFoundBySearchAndFixated) {
  for (const double scale : {1.0, 1e3}) {
    const StereoHead head = small_head(scale);
    const Eigen::Vector3d target = Eigen::Vector3d(0.08, 0.40, 0.8) * scale;
    for (const auto& q0 : starts(head, target, -1, -1, 1.1, scale == 1.0 ? 10 : 3, 11)) {
      const LoopRun r = run_loop(head, target, q0.data(), 300);
      std::printf("neither image, scale %g, q0 (%+.3f, %+.3f): searching %d, acquiring %d steps, fixated from %d, "
                  "final %.3f px, largest rate change at a hand-over %.3f rad/s\n",
                  scale, q0[0], q0[1], r.searching, r.acquiring, r.fixated_from, r.final_px, r.handover_jump);
      EXPECT_GE(r.searching, 1);
      EXPECT_GE(r.fixated_from, 0);
      EXPECT_LE(r.fixated_from, 250);
      // The fade's bound: |delta| / (N + 1) with |delta| <= 2 max_rate = 6 rad/s and
      // N = ceil(0.2 s / dt) = 5 (without it a hand-over could jump by 6 rad/s).
      EXPECT_LE(r.handover_jump, 1.0);
    }
  }
}

}  // namespace
}  // namespace cgakin
