// Google Benchmark: generic geometric product, motor x motor, motor on point.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"

using namespace cgakin;

namespace {
Multivector random_mv(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-1, 1);
  Multivector X;
  for (int k = 0; k < 32; ++k) X[k] = u(g);
  return X;
}
Motor random_motor(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-1, 1);
  LineBivector B;
  for (auto& v : B.c) v = u(g);
  return exp(B);
}
}  // namespace

static void BM_GeometricProduct32(benchmark::State& st) {
  std::mt19937_64 g(1);
  Multivector a = random_mv(g), b = random_mv(g);
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    Multivector r = a * b;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_GeometricProduct32);

static void BM_MotorTimesMotor(benchmark::State& st) {
  std::mt19937_64 g(2);
  Motor a = random_motor(g), b = random_motor(g);
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    Motor r = a * b;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MotorTimesMotor);

static void BM_MotorOnPoint(benchmark::State& st) {
  std::mt19937_64 g(3);
  Motor m = random_motor(g);
  Eigen::Vector3d x(0.1, 0.2, 0.3), y;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(x);
    y = apply_point(m, x);
    benchmark::DoNotOptimize(y);
  }
}
BENCHMARK(BM_MotorOnPoint);

// Throughput form: one motor on a block of 1024 points, time per point.
static void BM_MotorOnPointBatch(benchmark::State& st) {
  std::mt19937_64 g(3);
  Motor m = random_motor(g);
  std::vector<double> x(3 * 1024, 0.25), y(3 * 1024);
  for (auto _ : st) {
    benchmark::DoNotOptimize(m);
    apply_points(m, x.data(), y.data(), 1024);
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations() * 1024);
  st.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(st.iterations()) * 1024,
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MotorOnPointBatch);

static void BM_MotorOnConformalVector(benchmark::State& st) {
  std::mt19937_64 g(4);
  Motor m = random_motor(g);
  Vector v;
  v.c = {0.1, 0.2, 0.3, 0.4, 0.5};
  for (auto _ : st) {
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(v);
    Vector r = apply(m, v);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MotorOnConformalVector);

static void BM_MotorOnLine(benchmark::State& st) {
  std::mt19937_64 g(5);
  Motor m = random_motor(g);
  Bivector b;
  for (int i = 0; i < 10; ++i) b.c[i] = 0.1 * i;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(b);
    Bivector r = apply(m, b);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MotorOnLine);

static void BM_MotorExp(benchmark::State& st) {
  LineBivector B;
  B.c = {0.3, -0.2, 0.5, 0.1, 0.7, -0.4};
  for (auto _ : st) {
    benchmark::DoNotOptimize(B);
    Motor r = exp(B);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MotorExp);
