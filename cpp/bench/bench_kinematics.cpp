// Google Benchmark: forward kinematics, FK + frame Jacobian, and numerical IK
// of 6- and 7-DOF chains (UR5- and Panda-like URDFs under tests/data and the
// example-robot-data originals if found).  Compare with Pinocchio's C++
// figures in docs/design.md section 6 (FK 0.21 us, frame Jacobian 0.33 us).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "cgakin/kinematics/batch.hpp"
#include "cgakin/kinematics/chain.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"
#include "cgakin/kinematics/numerical_ik.hpp"
#include "cgakin/kinematics/urdf.hpp"

using namespace cgakin;

namespace {

#ifndef CGAKIN_BENCH_DATA
#define CGAKIN_BENCH_DATA CGAKIN_BENCH_SOURCE "/tests/data/"
#endif

std::string source_dir() {
  // The benchmark target has no source-dir macro: find tests/data from the
  // CGAKIN_SOURCE_DIR environment variable or the working directory.
  if (const char* s = std::getenv("CGAKIN_SOURCE_DIR")) return s;
  for (std::string p : {".", "..", "../.."})
    if (std::ifstream(p + "/tests/data/six_r.urdf")) return p;
  return ".";
}

const Chain& robot(int which) {
  // 0: six_r (6R, tests/data), 1: Panda (7R, tests/data/panda_arm.urdf-like DH)
  static const Chain six = chain_from_urdf_file(source_dir() + "/tests/data/six_r.urdf");
  static const Chain panda = chain_from_urdf_string(R"(<robot name="panda_arm">
    <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
    <link name="l5"/><link name="l6"/><link name="l7"/><link name="tcp"/>
    <joint name="j1" type="revolute"><origin xyz="0 0 0.333"/><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-2.8973" upper="2.8973"/></joint>
    <joint name="j2" type="revolute"><origin rpy="-1.5707963267948966 0 0"/><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/><limit lower="-1.7628" upper="1.7628"/></joint>
    <joint name="j3" type="revolute"><origin rpy="1.5707963267948966 0 0" xyz="0 -0.316 0"/><parent link="l2"/><child link="l3"/><axis xyz="0 0 1"/><limit lower="-2.8973" upper="2.8973"/></joint>
    <joint name="j4" type="revolute"><origin rpy="1.5707963267948966 0 0" xyz="0.0825 0 0"/><parent link="l3"/><child link="l4"/><axis xyz="0 0 1"/><limit lower="-3.0718" upper="-0.0698"/></joint>
    <joint name="j5" type="revolute"><origin rpy="-1.5707963267948966 0 0" xyz="-0.0825 0.384 0"/><parent link="l4"/><child link="l5"/><axis xyz="0 0 1"/><limit lower="-2.8973" upper="2.8973"/></joint>
    <joint name="j6" type="revolute"><origin rpy="1.5707963267948966 0 0"/><parent link="l5"/><child link="l6"/><axis xyz="0 0 1"/><limit lower="-0.0175" upper="3.7525"/></joint>
    <joint name="j7" type="revolute"><origin rpy="1.5707963267948966 0 0" xyz="0.088 0 0"/><parent link="l6"/><child link="l7"/><axis xyz="0 0 1"/><limit lower="-2.8973" upper="2.8973"/></joint>
    <joint name="flange" type="fixed"><origin xyz="0 0 0.2104" rpy="0 0 -0.7853981633974483"/><parent link="l7"/><child link="tcp"/></joint>
  </robot>)");
  return which == 0 ? six : panda;
}

std::vector<double> random_q(const Chain& c, std::mt19937_64& g) {
  std::vector<double> q(c.dof());
  for (std::size_t j = 0; j < c.dof(); ++j) q[j] = std::uniform_real_distribution<double>(c.joint(j).lower, c.joint(j).upper)(g);
  return q;
}

}  // namespace

static void BM_TipMotor(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  std::mt19937_64 g(1);
  auto q = random_q(c, g);
  for (auto _ : st) {
    benchmark::DoNotOptimize(q.data());
    Motor M = tip_motor(c, q.data(), q.size());
    benchmark::DoNotOptimize(M);
  }
}
BENCHMARK(BM_TipMotor)->Arg(0)->Arg(1)->ArgName("robot(0=6R,1=panda)");

static void BM_TipPose4x4(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  std::mt19937_64 g(2);
  auto q = random_q(c, g);
  double T[16];
  for (auto _ : st) {
    benchmark::DoNotOptimize(q.data());
    tip_pose(c, q.data(), q.size(), T);
    benchmark::DoNotOptimize(T);
  }
}
BENCHMARK(BM_TipPose4x4)->Arg(0)->Arg(1)->ArgName("robot");

static void BM_ForwardPlusFrameJacobian(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  ChainData data(c);
  std::mt19937_64 g(3);
  auto q = random_q(c, g);
  std::vector<double> J(6 * c.dof());
  for (auto _ : st) {
    benchmark::DoNotOptimize(q.data());
    frame_jacobian(c, data, q.data(), q.size(), J.data());
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_ForwardPlusFrameJacobian)->Arg(0)->Arg(1)->ArgName("robot");

// Batch kernels (SIMD across configurations, kinematics/batch.hpp), single
// thread: 4096 random rows per iteration; the "per_item" counter is the time
// per configuration, to compare with BM_TipPose4x4 / BM_ForwardPlusFrameJacobian.
static std::vector<double> random_rows(const Chain& c, std::size_t rows, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<double> Q;
  Q.reserve(rows * c.dof());
  for (std::size_t i = 0; i < rows; ++i)
    for (double v : random_q(c, g)) Q.push_back(v);
  return Q;
}

static void BM_TipPosesBatch(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  const std::size_t rows = 4096;
  const auto Q = random_rows(c, rows, 5);
  std::vector<double> T(16 * rows);
  for (auto _ : st) {
    tip_poses_rows(c, Q.data(), 0, rows, T.data());
    benchmark::DoNotOptimize(T.data());
    benchmark::ClobberMemory();
  }
  st.counters["per_item"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsIterationInvariantRate |
                                                                           benchmark::Counter::kInvert);
}
BENCHMARK(BM_TipPosesBatch)->Arg(0)->Arg(1)->ArgName("robot")->Unit(benchmark::kMicrosecond);

static void BM_FrameJacobiansBatch(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  const std::size_t rows = 4096;
  const auto Q = random_rows(c, rows, 6);
  std::vector<double> J(6 * c.dof() * rows);
  for (auto _ : st) {
    frame_jacobians_rows(c, Q.data(), 0, rows, J.data());
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  st.counters["per_item"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsIterationInvariantRate |
                                                                           benchmark::Counter::kInvert);
}
BENCHMARK(BM_FrameJacobiansBatch)->Arg(0)->Arg(1)->ArgName("robot")->Unit(benchmark::kMicrosecond);

static void BM_NumericalIk(benchmark::State& st) {
  const Chain& c = robot(static_cast<int>(st.range(0)));
  std::mt19937_64 g(4);
  std::vector<Motor> targets;
  for (int i = 0; i < 256; ++i) {
    auto q = random_q(c, g);
    targets.push_back(tip_motor(c, q.data(), q.size()));
  }
  std::size_t i = 0, ok = 0, n = 0;
  for (auto _ : st) {
    IkOptions opt;
    opt.seed = i;
    IkResult r = solve_ik(c, targets[i++ % targets.size()], nullptr, c.dof(), opt);
    ok += r.converged, ++n;
    benchmark::DoNotOptimize(r);
  }
  st.counters["success"] = static_cast<double>(ok) / static_cast<double>(n);
}
BENCHMARK(BM_NumericalIk)->Arg(0)->Arg(1)->ArgName("robot")->Unit(benchmark::kMicrosecond);
