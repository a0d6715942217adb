// The angle helpers of the numeric module against the C library (std::atan2) and
// the definition of wrapping.
#include <gtest/gtest.h>

#include <cmath>

#include "cgakin/numeric/angles.hpp"
#include "test_support.hpp"

namespace {

TEST(NumericAngles, FastAtan2MatchesLibm) {
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    double y = cgakin::test::uniform(-1, 1), x = cgakin::test::uniform(-1, 1);
    if (i % 7 == 0) x *= 1e-9;
    if (i % 11 == 0) y *= 1e9;
    worst = std::max(worst, std::abs(cgakin::numeric::fast_atan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 1e-15);
  const double edges[][2] = {{0, 1}, {0, -1}, {1, 0}, {-1, 0}, {1, 1}, {-1, -1}, {0.66, 1}, {1, 0.66}, {1e-300, 1}};
  for (auto& e : edges) EXPECT_NEAR(cgakin::numeric::fast_atan2(e[0], e[1]), std::atan2(e[0], e[1]), 1e-15);
  EXPECT_EQ(cgakin::numeric::fast_atan2(0.0, 0.0), 0.0);
  // the branch-free batch form agrees with libm too
  double y[16], x[16], a[16];
  for (int rep = 0; rep < 2000; ++rep) {
    for (int i = 0; i < 16; ++i) {
      y[i] = cgakin::test::uniform(-1, 1) * (i % 5 == 0 ? 1e-12 : 1.0);
      x[i] = (i == 3) ? 0.0 : cgakin::test::uniform(-1, 1);
    }
    if (rep == 0) y[7] = x[7] = 0.0;
    cgakin::numeric::atan2_batch(y, x, a, 16);
    for (int i = 0; i < 16; ++i) ASSERT_NEAR(a[i], (y[i] == 0 && x[i] == 0) ? 0.0 : std::atan2(y[i], x[i]), 1e-15);
  }
}
TEST(NumericAngles, WrapAngleLandsInTheHalfOpenInterval) {
  using cgakin::numeric::pi;
  using cgakin::numeric::wrap_angle;
  for (int i = 0; i < 100000; ++i) {
    const double a = cgakin::test::uniform(-50, 50), w = wrap_angle(a);
    ASSERT_GT(w, -pi);
    ASSERT_LE(w, pi);
    const double k = (a - w) / (2 * pi);  // a and w differ by a whole number of turns
    ASSERT_NEAR(k, std::round(k), 1e-12);
  }
  EXPECT_EQ(wrap_angle(-pi), pi);
  EXPECT_EQ(wrap_angle(pi), pi);
  EXPECT_EQ(wrap_angle(0.0), 0.0);
}

}  // namespace
