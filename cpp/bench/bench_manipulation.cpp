// Manipulation by circles (section 10) and the tasks of section 8.
//   build/<dir>/bench_manipulation --benchmark_min_time=0.2
// Target (issue 11): the error motor from two circles <= 2 us.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "cgakin/control/error_motor.hpp"
#include "cgakin/control/grasp.hpp"
#include "cgakin/control/grasp_controller.hpp"
#include "cgakin/control/tasks.hpp"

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

}  // namespace
