// Manipulation by circles (section 10) and the tasks of section 8.
//   build/<dir>/bench_manipulation --benchmark_min_time=0.2
// Targets: the error motor from two circles <= 2 us; one grasp loop iteration
// on images without rendering (corners in two images, triangulate, motor, IK) >= 500 Hz.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "cgakin/control/error_motor.hpp"
#include "cgakin/control/grasp.hpp"
#include "cgakin/control/grasp_controller.hpp"
#include "cgakin/control/grasp_loop.hpp"
#include "cgakin/control/stereo_head.hpp"
#include "cgakin/control/tasks.hpp"
#include "cgakin/vision/renderer.hpp"

namespace {

using namespace cgakin;
using V = Eigen::Vector3d;

std::vector<Multivector> random_circles(int n) {
  std::mt19937_64 g(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Multivector> out;
  for (int i = 0; i < n; ++i)
    out.push_back(oriented_circle(V(u(g), u(g), u(g)) * 0.3, V(u(g), u(g), u(g)), 0.02 + 0.05 * std::abs(u(g))));
  return out;
}

// Eqs 162-169 in closed form from two IPNS circles (the issue's <= 2 us target).
void BM_ErrorMotor_TwoCircles(benchmark::State& st) {
  const auto z = random_circles(1024);
  size_t i = 0;
  for (auto _ : st) {
    const ErrorMotor e = error_motor(z[i & 1023], z[(i + 1) & 1023]);
    ++i;
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_ErrorMotor_TwoCircles);

// The paper's blades of 162-169 with the generic algebra (for plots; not the hot path).
void BM_ErrorMotor_Construction(benchmark::State& st) {
  const auto z = random_circles(1024);
  size_t i = 0;
  for (auto _ : st) {
    const ErrorMotorConstruction k = error_motor_construction(z[i & 1023], z[(i + 1) & 1023]);
    ++i;
    benchmark::DoNotOptimize(k);
  }
}
BENCHMARK(BM_ErrorMotor_Construction);

void BM_GraspingCircle(benchmark::State& st) {
  const V x1(0.27, -0.05, 0.05), x2(0.24, -0.05, 0.08), x3(0.21, -0.05, 0.05), x4(0.25, 0.01, 0.05);
  for (auto _ : st) {
    const GraspingCircle g = grasping_circle(x1, x2, x3, x4);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_GraspingCircle);

void BM_GripperCircle(benchmark::State& st) {
  const V p(0.25, 0.1, 0.02);
  for (auto _ : st) {
    const GripperCircle g = gripper_circle(p, p + V(0.03, 0, 0), p + V(0, 0, 0.03), 0.03);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_GripperCircle);

// One geometric loop iteration: fk -> gripper circle -> error motor -> step (170-172) -> Arm5 IK.
void BM_GraspLoopIteration(benchmark::State& st) {
  const Arm5 arm;
  const GraspController ctl(arm);
  const GraspingCircle g = grasping_circle(V(0.27, -0.05, 0.05), V(0.24, -0.05, 0.08), V(0.21, -0.05, 0.05),
                                           V(0.25, 0.01, 0.05));
  const std::array<double, 5> q{0.3, 0.2, 0.9, 0.1, 0.6};
  for (auto _ : st) {
    const GripperCircle zh = ctl.gripper_circle_at(q, 0.03);
    const GraspStep s = ctl.step(zh.z_h, g.z_t, q);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_GraspLoopIteration);

// The weld task of section 8.2 with 21 waypoints (planes, meet, guide lines, IK per waypoint).
void BM_WeldPath21(benchmark::State& st) {
  const Arm5 arm;
  const std::array<V, 3> table{V(0, 0, 0), V(1, 0, 0), V(0, 0, 1)};
  const std::array<V, 3> wall{V(0.25, 0, 0), V(0.25, 1, 0), V(0.25, 0, 1)};
  WeldOptions o;
  o.gamma = 0.03;
  o.from = V(0.25, 0, -0.12);
  o.to = V(0.25, 0, 0.12);
  o.steps = 20;
  for (auto _ : st) {
    const WeldTask w = weld_path(arm, table, wall, o, {0.0, 0.3, 1.0, 0.0, 0.8});
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_WeldPath21);

// ---- one grasp loop iteration on a rendered stereo pair (cgakin/control/grasp_loop.hpp) ----
// The scene of cgakin.sim.GraspSim: the head at (pan, tilt) = (-0.19, 0.37) watching a dark
// box (half size 25 mm, turned 0.6 rad) and the gripper's three marker balls, 640 x 480,
// rendered ONCE; each iteration is the library's GraspLoop step on that frame pair (what
// cgakin.sim.GraspLoop calls per period): Shi-Tomasi corners in both images (in the window
// 20 px about the prior corners' projections), the gated nearest corners, the markers'
// windowed centroids about their predicted pixels, triangulation of the 7 points, the
// gripper pose by Kabsch, the held object, the grasping and gripper circles, the error
// motor, the control step and Arm5's IK.  The per-iteration time is the benchmark's
// time column (and the Hz counter).
struct GraspImages {
  StereoRig rig;
  cv::Mat left, right;
  Eigen::Matrix4d head_from_arm = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d box = Eigen::Matrix4d::Identity();  // the box's pose, head frame
  double half = 0.025;
  std::array<V, 3> markers_tool{V(0.035, 0, -0.05), V(-0.035, 0, -0.05), V(0, 0.04, -0.05)};
  std::array<double, 5> q{0.3, 0.6, 1.2, 0.0, 0.8};
  Arm5 arm;
};

Eigen::Matrix4d arm_fk(const Arm5& arm, const std::array<double, 5>& q) {
  double p[16];
  arm.fk(q.data(), p);
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(p);
}

GraspImages make_grasp_images() {
  GraspImages g;
  const StereoHead head;
  const double qh[2] = {-0.19, 0.37};
  g.rig = head.rig(qh);
  g.head_from_arm.block<3, 1>(0, 3) = V(-0.40, 0.0, 0.90);
  const double yaw = 0.6;
  g.box.topLeftCorner<3, 3>() << std::cos(yaw), 0, std::sin(yaw), 0, 1, 0, -std::sin(yaw), 0, std::cos(yaw);
  g.box.topRightCorner<3, 1>() = V(-0.16, g.half, 0.82);
  Scene s;
  s.background.origin = V(-2.0, 0.0, 0.2);
  s.background.axis_u = V(4.0, 0.0, 0.0);
  s.background.axis_v = V(0.0, 0.0, 3.0);
  s.background.contrast = 12.0;
  s.background.base = 150.0;
  s.background.seed = 3;
  Box b;
  b.center = g.box.topRightCorner<3, 1>();
  b.half_size = V(g.half, g.half, g.half);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b.rotation(i, j) = g.box(i, j);
  b.color = cv::Scalar(30, 30, 30);
  s.boxes.push_back(b);
  const Eigen::Matrix4d G = g.head_from_arm * arm_fk(g.arm, g.q);
  for (const V& m : g.markers_tool) {
    Ball ball;
    ball.center = G.block<3, 3>(0, 0) * m + G.block<3, 1>(0, 3);
    ball.radius = 0.006;
    ball.color = cv::Scalar(250, 250, 250);
    s.balls.push_back(ball);
  }
  RenderOptions o;
  o.blur_sigma = 0.5;
  o.noise_sigma = 1.0;
  const StereoFrame f = StereoRenderer(g.rig).render(s, o);
  g.left = f.left;
  g.right = f.right;
  return g;
}

void BM_GraspLoopIteration_Images640(benchmark::State& st) {
  const GraspImages g = make_grasp_images();
  GraspGains gains;  // cgakin.sim.GraspLoop.DEFAULT_GAINS
  gains.tol_distance_rel = 0.0015 / 0.43, gains.tol_angle = 0.02, gains.max_translation_step_rel = 0.04 / 0.43;
  const GraspLoopModel model(GraspController(g.arm, gains), g.head_from_arm, g.half, g.box, g.markers_tool);
  GraspLoopData data;
  GraspLoopStep s;
  double not_moving = 0;
  for (auto _ : st) {
    grasp_loop_step(model, data, g.rig, g.left, g.right, g.q, s);
    not_moving += s.status == GraspLoopStatus::moving ? 0.0 : 1.0;
    benchmark::DoNotOptimize(s);
  }
  st.counters["not_moving"] = not_moving;  // 0: every iteration saw everything and stepped
  st.counters["Hz"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GraspLoopIteration_Images640)->Unit(benchmark::kMicrosecond);

}  // namespace
