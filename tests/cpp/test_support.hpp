// Shared helpers of the C++ tests: seeded random multivectors and entities.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"

namespace cgakin::test {

/// The source tree's path.  One generated translation unit carries it
/// (<build>/generated/test_source_dir.cpp), so that every other one compiles the same
/// in any clone and a compiler cache reuses it across clones.
[[nodiscard]] const char* source_dir() noexcept;

/// The random generator of the running test, seeded from the test's full name
/// (FNV-1a), so a test draws the same numbers whether ctest runs it alone or
/// the whole binary runs: failures reproduce.
inline std::mt19937_64& rng() {
  static std::mt19937_64 g;
  static std::string seeded_for;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("none");
  if (name != seeded_for) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char ch : name) h = (h ^ ch) * 1099511628211ull;
    g.seed(h);
    seeded_for = name;
  }
  return g;
}
/// The Eigen vector of 3 doubles (test data kept in arrays, so that the random
/// draws keep their left-to-right order).
inline Eigen::Vector3d v3(const double* a) { return {a[0], a[1], a[2]}; }

inline double uniform(double lo = -1.0, double hi = 1.0) {
  return std::uniform_real_distribution<double>(lo, hi)(rng());
}
inline Multivector random_mv(unsigned grade_mask = 0x3f) {
  Multivector X;
  for (int k = 0; k < 32; ++k)
    if (grade_mask >> blade_grade(k) & 1) X[k] = uniform();
  return X;
}
/// A rigid-motion bivector: rotation part up to |theta| <= max_angle, translation in [-2,2]^3.
inline LineBivector random_screw(double max_angle = 3.0) {
  LineBivector B;
  for (int i = 0; i < 3; ++i) B.c[i] = uniform(-max_angle / std::sqrt(3.0), max_angle / std::sqrt(3.0));
  for (int i = 3; i < 6; ++i) B.c[i] = uniform(-2, 2);
  return B;
}
inline Motor random_motor(double max_angle = 3.0) { return exp(random_screw(max_angle)); }

inline void expect_close(const Multivector& a, const Multivector& b, double tol) {
  for (int k = 0; k < 32; ++k) EXPECT_NEAR(a[k], b[k], tol) << "blade " << blade_name(k) << "\n a = " << a.str(17) << "\n b = " << b.str(17);
}

}  // namespace cgakin::test
