// The control layer: controller step (with and without the feed-forward), the Kalman
// filter's step, visual Jacobian 2x3, one closed-loop iteration.
//   build/<dir>/bench_control --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "cgakin/control/fixation_loop.hpp"
#include "cgakin/control/ibvs.hpp"
#include "cgakin/control/kalman.hpp"
#include "cgakin/control/pan_tilt_controller.hpp"
#include "cgakin/control/visual_jacobian.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/vision/renderer.hpp"

namespace {

using namespace cgakin;

struct Case {
  double q[3];
  Eigen::Vector3d target;
};

std::vector<Case> cases(const StereoHead& head, int n) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Case> out(n);
  for (auto& c : out) {
    c.q[0] = u(g), c.q[1] = 0.6 * u(g), c.q[2] = 1.2 + 0.5 * u(g);
    c.target = head.fixation_point(c.q, c.q[2]) + 0.2 * Eigen::Vector3d(u(g), u(g), u(g));
  }
  return out;
}

// One controller law (PanTiltController::step or ::step2) of the default head over the
// 1024 cases, one case per iteration.
// With feed_forward, a target velocity is fed forward (V = xdot_t - k e).
using Law = ControlResult (PanTiltController::*)(const double*, const Eigen::Vector3d*, double,
                                                 const Eigen::Vector3d*) const;
void run_law(benchmark::State& st, Law law, bool feed_forward = false) {
  const StereoHead head;
  const PanTiltController ctl(head);
  const auto c = cases(head, 1024);
  const Eigen::Vector3d v(0.2, -0.1, 0.05);
  std::size_t i = 0;
  for (auto _ : st) {
    const Case& k = c[i++ & 1023];
    ControlResult r = (ctl.*law)(k.q, &k.target, 0.01, feed_forward ? &v : nullptr);
    benchmark::DoNotOptimize(r);
  }
}

// PanTiltController::step: FK of the 3-DOF head, the columns j_i, Cramer's rule in wedges, limits.
void BM_Control_Step(benchmark::State& st) { run_law(st, &PanTiltController::step); }
BENCHMARK(BM_Control_Step);

// The 2-DOF law (pseudo-inverse in wedges, eq 148).
void BM_Control_Step2(benchmark::State& st) { run_law(st, &PanTiltController::step2); }
BENCHMARK(BM_Control_Step2);

// The 3-DOF law with the target velocity fed forward.
void BM_Control_StepFeedForward(benchmark::State& st) { run_law(st, &PanTiltController::step, true); }
BENCHMARK(BM_Control_StepFeedForward);

// One step of the constant-velocity Kalman filter (predict and update) of a 3-D target.
void BM_Kalman_Step3(benchmark::State& st) {
  ConstantVelocityKalman kf(3, 1.0, 0.002);
  Eigen::VectorXd z = Eigen::Vector3d(0.0, 0.35, 1.2);
  kf.update(z);
  double t = 0.0;
  for (auto _ : st) {
    t += 0.04;
    z[0] = 0.2 * t;  // a target at constant velocity
    kf.step(0.04, &z);
    benchmark::DoNotOptimize(kf.velocity().data());
  }
}
BENCHMARK(BM_Kalman_Step3);

Chain chain3() {
  std::vector<Joint> j(3);
  j[0].axis = kin::line_bivector(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0));
  j[1].axis = kin::line_bivector(Eigen::Vector3d(0, 0.3, 0), Eigen::Vector3d(1, 0, 0));
  j[2].axis = kin::line_bivector(Eigen::Vector3d(0.2, 0.3, 0.1), Eigen::Vector3d(0, 0, 1));
  return Chain(j, translator(Eigen::Vector3d(0.3, 0.35, 0.1)));
}

// The fixed camera of the eye-to-hand benchmarks, as the kernel's projection rows P = K [R | t].
void camera_rows(double P[12]) {
  const Camera cam(cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1), {}, cv::Matx33d::eye(), Eigen::Vector3d(-0.3, -0.3, 1.5));
  projection_rows(cam, P);
}

// The kernel of (113): 2 x 3 from the moved lines and the camera rows (eye-to-hand).
void BM_VisualJacobian_2x3(benchmark::State& st) {
  const Chain chain = chain3();
  ChainData data(chain);
  const double q[3] = {0.2, -0.3, 0.4};
  forward(chain, data, q, 3);
  double P[12];
  camera_rows(P);
  double x[3];
  apply_point(data.tip, Eigen::Vector3d::Zero().eval().data(), x);
  double J[6];
  for (auto _ : st) {
    benchmark::DoNotOptimize(visual_jacobian(P, data.lines.data(), 3, x, VisualCase::eye_to_hand, J));
    benchmark::DoNotOptimize(J);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_VisualJacobian_2x3);

// The same with forward kinematics of the chain at a new q each time.
void BM_VisualJacobian_2x3_WithForward(benchmark::State& st) {
  const Chain chain = chain3();
  ChainData data(chain);
  double P[12];
  camera_rows(P);
  std::mt19937_64 g(3);
  std::vector<double> qs(3 * 1024);
  for (auto& v : qs) v = std::uniform_real_distribution<double>(-1, 1)(g);
  double J[6];
  std::size_t i = 0;
  for (auto _ : st) {
    const double* q = &qs[3 * (i++ & 1023)];
    forward_unchecked(chain, data, q);
    double x[3];
    motor_translation(data.tip, x);
    benchmark::DoNotOptimize(visual_jacobian(P, data.lines.data(), 3, x, VisualCase::eye_to_hand, J));
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_VisualJacobian_2x3_WithForward);

// StereoHead::visual_jacobian (4 x 2): builds the rig at q, both cameras.
void BM_Head_VisualJacobian_4x2(benchmark::State& st) {
  const StereoHead head;
  const auto c = cases(head, 1024);
  std::size_t i = 0;
  for (auto _ : st) {
    const Case& k = c[i++ & 1023];
    auto J = head.visual_jacobian(k.q, k.target);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_Head_VisualJacobian_4x2);

void BM_Ibvs_Step(benchmark::State& st) {
  const StereoHead head;
  const IbvsController ctl(head);
  const double q[2] = {0.1, 0.2}, uvl[2] = {340, 250}, uvr[2] = {300, 252}, dl[2] = {355.5, 239.5},
               dr[2] = {283.5, 239.5}, depth[2] = {1.0, 1.0};
  for (auto _ : st) {
    IbvsResult r = ctl.step(q, uvl, uvr, dl, dr, depth, 0.01);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Ibvs_Step);

// One closed-loop iteration without rendering: two 640x480 grey frames through the
// centroid trackers, triangulation from the rig at q, one controller step.  The frames
// alternate between the background and the background with a ball, so the target is found.
void BM_FixationLoop_Iterate(benchmark::State& st) {
  const StereoHead head;
  const double q[3] = {0.1, 0.05, 1.0};
  const StereoRenderer renderer(head.rig(q));
  Scene scene;
  const StereoFrame empty = renderer.render(scene);
  Ball b;
  const Eigen::Vector3d x = head.fixation_point(q, 1.2) + Eigen::Vector3d(0.05, -0.03, 0);
  b.center = {x[0], x[1], x[2]};
  b.color = {255, 255, 255};
  scene.balls.push_back(b);
  const StereoFrame with = renderer.render(scene);
  FixationLoop loop(PanTiltController(head), FixationLoopOptions{4, 20.0, 200.0, false});
  std::size_t i = 0, found = 0;
  for (auto _ : st) {
    const StereoFrame& f = (i++ & 1) ? with : empty;
    FixationStep s = loop.iterate(f.left, f.right, q, 0.01);
    found += s.found;
    benchmark::DoNotOptimize(s);
  }
  st.counters["found"] = benchmark::Counter(static_cast<double>(found) / static_cast<double>(i));
  st.counters["Hz"] = benchmark::Counter(static_cast<double>(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FixationLoop_Iterate)->Unit(benchmark::kMicrosecond);

}  // namespace
