// Closed-form IK by spheres: one 5-DOF solve (all branches), one UR5 and one OPW
// arm solve (all branches) and one pan-tilt solve.
//   build/<dir>/bench_ik --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "cgakin/ik/arm5.hpp"
#include "cgakin/ik/fitted_arm.hpp"
#include "cgakin/ik/pan_tilt.hpp"
#include "cgakin/ik/opw_arm.hpp"
#include "cgakin/ik/spherical_wrist.hpp"
#include "cgakin/ik/srs_arm.hpp"
#include "cgakin/ik/ur_arm.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"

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

// The Arm5 with every axis line and the home tool frame moved by a random motor of about
// 1e-3 rad and 1e-3 m (a calibrated arm), as a FittedArm5.
Chain perturbed_arm_chain(std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-1e-3, 1e-3);
  auto motor = [&] {
    const LineBivector B{{U(g), U(g), U(g), U(g), U(g), U(g)}};
    return motor_exp(B, 1.0);
  };
  const Arm5 arm;
  const Chain& c = arm.chain();
  std::vector<LineBivector> lines;
  for (std::size_t j = 0; j < 5; ++j) lines.push_back(kin::transform_line(motor(), c.axes()[j]));
  return chain_from_lines(lines, motor() * c.home_tip());
}

// Tip poses (row-major 4x4) of n random configurations within the nominal limits, from the
// exact chain's FK: reachable targets of the polished IK.
std::vector<std::array<double, 16>> chain_targets(const FittedArm5& fit, std::size_t n) {
  std::mt19937_64 g(42);
  std::vector<std::array<double, 16>> T(n);
  for (auto& P : T) {
    double q[5];
    for (int j = 0; j < 5; ++j)
      q[j] = std::uniform_real_distribution<double>(fit.nominal().lower()[j], fit.nominal().upper()[j])(g);
    fit.fk(q, P.data());
  }
  return T;
}

// Polished IK on a calibrated arm over n (a power of 2) chain targets: solve(fit, pose, r, o),
// with (arg 1) or without (arg 0) the extra seeds.
template <class Solve>
void run_polished(benchmark::State& st, std::size_t n, Solve&& solve) {
  const FittedArm5 fit(perturbed_arm_chain(7));
  const auto T = chain_targets(fit, n);
  PolishOptions o;
  o.extra_seeds = st.range(0) != 0;
  FittedArm5Result r;
  std::size_t i = 0;
  for (auto _ : st) {
    solve(fit, T[i++ & (n - 1)], r, o);
    benchmark::DoNotOptimize(r);
  }
}

// A pose: the nominal tool-line branches, each polished by Gauss-Newton on the exact chain
// (then the gripper plane); the extra seeds are those of the tool line.
void BM_FittedArm5_IkPose_Polished(benchmark::State& st) {
  run_polished(st, 1024, [](const FittedArm5& fit, const std::array<double, 16>& P, FittedArm5Result& r,
                            const PolishOptions& o) { fit.ik_pose(P.data(), r, o); });
}
BENCHMARK(BM_FittedArm5_IkPose_Polished)->ArgName("extra_seeds")->Arg(1)->Arg(0);

// An oriented tool line (position + tool axis): up to 8 polished branches; extra seeds:
// corrected-target, reach-extended, partner, ring and twin seeds.
void BM_FittedArm5_IkDirection_Polished(benchmark::State& st) {
  run_polished(st, 1024, [](const FittedArm5& fit, const std::array<double, 16>& P, FittedArm5Result& r,
                            const PolishOptions& o) {
    fit.ik_direction(Eigen::Vector3d(P[3], P[7], P[11]), Eigen::Vector3d(P[2], P[6], P[10]), r, o);
  });
}
BENCHMARK(BM_FittedArm5_IkDirection_Polished)->ArgName("extra_seeds")->Arg(1)->Arg(0);

// A position with a gripper plane (eqs 96-101): the nominal roots, each polished on the tool
// point and the tool and wrist axes in the plane; extra seeds: fold, corrected-target,
// reach-extended, partner and twin seeds.
void BM_FittedArm5_IkPositionPlane_Polished(benchmark::State& st) {
  run_polished(st, 256, [](const FittedArm5& fit, const std::array<double, 16>& P, FittedArm5Result& r,
                           const PolishOptions& o) {
    fit.ik_position_plane(Eigen::Vector3d(P[3], P[7], P[11]), Eigen::Vector3d(P[0], P[4], P[8]), r, o);
  });
}
BENCHMARK(BM_FittedArm5_IkPositionPlane_Polished)->ArgName("extra_seeds")->Arg(1)->Arg(0);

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

// Flange poses of 1024 random joint vectors of a 6R arm.
template <class Arm>
std::vector<std::array<double, 16>> six_r_targets(const Arm& arm, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-3.14159, 3.14159);
  std::vector<std::array<double, 16>> T(1024);
  for (auto& t : T) {
    double q[6];
    for (double& x : q) x = U(g);
    arm.fk(q, t.data());
  }
  return T;
}

// Every branch (up to 8) of one pose of a 6R arm: the UR5 (UrArm) and the KUKA KR 6 R700 (OpwArm).
template <class Arm, class Result>
void BM_Arm6_Ik_AllBranches(benchmark::State& st, const Arm& arm) {
  const auto T = six_r_targets(arm, 8);
  Result r;
  size_t i = 0;
  for (auto _ : st) {
    arm.ik(T[i++ & 1023].data(), r);
    benchmark::DoNotOptimize(r);
  }
}
void BM_UrArm_Ik_AllBranches(benchmark::State& st) { BM_Arm6_Ik_AllBranches<UrArm, UrResult>(st, UrArm(UrArm::ur5())); }
BENCHMARK(BM_UrArm_Ik_AllBranches);
void BM_OpwArm_Ik_AllBranches(benchmark::State& st) { BM_Arm6_Ik_AllBranches<OpwArm, OpwResult>(st, OpwArm()); }
BENCHMARK(BM_OpwArm_Ik_AllBranches);

// Every branch (up to 8) of one pose of the KUKA iiwa 14 (SrsArm) at a given arm angle.
void BM_SrsArm_Ik_AtArmAngle(benchmark::State& st) {
  const SrsArm arm;
  std::mt19937_64 g(8);
  std::uniform_real_distribution<double> U(-3.14159, 3.14159);
  std::vector<std::array<double, 16>> T(1024);
  std::vector<double> psi(1024);
  for (int k = 0; k < 1024; ++k) {
    double q[7];
    for (double& x : q) x = U(g);
    arm.fk(q, T[k].data());
    psi[k] = U(g);
  }
  SrsResult r;
  size_t i = 0;
  for (auto _ : st) {
    const size_t k = i++ & 1023;
    arm.ik(T[k].data(), psi[k], r);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SrsArm_Ik_AtArmAngle);

// Every branch of one pose of the KUKA KR 6 R700 by the general spherical-wrist solver (built on
// its chain: the planar-elbow construction), beside OpwArm's closed form of the same arm.
void BM_SphericalWrist_Ik_KR6(benchmark::State& st) {
  const OpwArm kr6;
  const SphericalWristArm arm(kr6.chain());
  const auto T = six_r_targets(kr6, 8);
  SwResult r;
  size_t i = 0;
  for (auto _ : st) {
    arm.ik(T[i++ & 1023].data(), r);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SphericalWrist_Ik_KR6);

// The arm-angle intervals of one pose (all 8 branches) under the iiwa's limits.
void BM_SrsArm_ArmAngleIntervals(benchmark::State& st) {
  const SrsArm arm;
  const double q[7] = {0.4, 0.7, -0.3, 1.1, 0.5, -0.6, 0.2};
  double T[16];
  arm.fk(q, T);
  for (auto _ : st) benchmark::DoNotOptimize(arm.arm_angle_intervals(T));
}
BENCHMARK(BM_SrsArm_ArmAngleIntervals);

void BM_UrArm_Fk(benchmark::State& st) {
  const UrArm arm(UrArm::ur5());
  double q[6] = {0.1, -1.2, 1.3, 0.4, -0.5, 0.6}, T[16];
  for (auto _ : st) {
    arm.fk(q, T);
    benchmark::DoNotOptimize(T);
    q[0] += 1e-9;
  }
}
BENCHMARK(BM_UrArm_Fk);

}  // namespace
