// Closed-form IK by spheres: one 5-DOF solve (all branches) and one pan-tilt solve.
//   build/<dir>/bench_ik --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "cgakin/ik/arm5.hpp"
#include "cgakin/ik/pan_tilt.hpp"

namespace {

using namespace cgakin;

std::vector<std::array<double, 16>> arm_targets(const Arm5& arm, int n) {
  std::mt19937_64 g(42);
  std::vector<std::array<double, 16>> out(n);
  for (auto& T : out) {
    double q[5];
    for (int j = 0; j < 5; ++j) q[j] = std::uniform_real_distribution<double>(arm.lower()[j], arm.upper()[j])(g);
    arm.fk(q, T.data());
  }
  return out;
}

// All 8 branches reaching p_t along l_t (shoulder x elbow x wrist sign), no plane filter.
void BM_Arm5_IkPose_AllBranches(benchmark::State& st) {
  const Arm5 arm;
  const auto T = arm_targets(arm, 1024);
  Arm5Result r;
  size_t i = 0;
  for (auto _ : st) {
    arm.ik_pose(T[i++ & 1023].data(), r, false);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Arm5_IkPose_AllBranches);

// The pose with its gripper plane (the branches that reproduce the whole pose).
void BM_Arm5_IkPose_MatchPlane(benchmark::State& st) {
  const Arm5 arm;
  const auto T = arm_targets(arm, 1024);
  Arm5Result r;
  size_t i = 0;
  for (auto _ : st) {
    arm.ik_pose(T[i++ & 1023].data(), r, true);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Arm5_IkPose_MatchPlane);

// An unoriented tool line: both points of P_n2, up to 16 branches.
void BM_Arm5_IkDirection_16Branches(benchmark::State& st) {
  const Arm5 arm;
  const auto T = arm_targets(arm, 1024);
  Arm5Result r;
  size_t i = 0;
  for (auto _ : st) {
    const auto& P = T[i++ & 1023];
    const Eigen::Vector3d pt(P[3], P[7], P[11]), lt(P[2], P[6], P[10]);
    arm.ik_direction(pt, lt, r, true);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Arm5_IkDirection_16Branches);

// The 5-DOF case (96-101): position and gripper plane, the tool direction free.
void BM_Arm5_IkPositionPlane(benchmark::State& st) {
  const Arm5 arm;
  const auto T = arm_targets(arm, 1024);
  Arm5Result r;
  size_t i = 0;
  for (auto _ : st) {
    const auto& P = T[i++ & 1023];
    const Eigen::Vector3d pt(P[3], P[7], P[11]), n(P[0], P[4], P[8]);
    arm.ik_position_plane(pt, n, r);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Arm5_IkPositionPlane);

void BM_Arm5_Fk(benchmark::State& st) {
  const Arm5 arm;
  double q[5] = {0.1, 0.2, 0.3, 0.4, 0.5}, T[16];
  for (auto _ : st) {
    arm.fk(q, T);
    benchmark::DoNotOptimize(T);
    q[0] += 1e-9;
  }
}
BENCHMARK(BM_Arm5_Fk);

void BM_PanTilt_Ik(benchmark::State& st) {
  const PanTilt head;
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> U(-3, 3);
  std::vector<Eigen::Vector3d> X(1024);
  for (auto& x : X) x = {U(g), U(g), U(g)};
  PanTiltResult r;
  size_t i = 0;
  for (auto _ : st) {
    head.ik(X[i++ & 1023], r);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_PanTilt_Ik);

}  // namespace
