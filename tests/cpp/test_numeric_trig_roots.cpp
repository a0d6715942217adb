// The certified root isolation of trigonometric polynomials (numeric/trig_roots.hpp) on
// polynomials whose roots are known in closed form:
//   f(t) = A prod_{k=1}^{2m} sin((t - r_k)/2)
// is a trigonometric polynomial of degree m (each pair of factors is
// [cos((r_i - r_j)/2) - cos(t - (r_i + r_j)/2)] / 2) with exactly the real roots r_k.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "cgakin/numeric/angles.hpp"
#include "cgakin/numeric/trig_roots.hpp"
#include "test_support.hpp"

namespace {

using namespace cgakin::numeric;

double product(const std::vector<double>& r, double A, double t) {
  double f = A;
  for (double rk : r) f *= std::sin(0.5 * (t - rk));
  return f;
}

struct Scan {
  TrigPoly f;
  TrigRoots roots;
};

Scan scan_of(const std::vector<double>& r, double A) {
  constexpr int N = 32;
  double s[N], mag = 0.0;
  for (int j = 0; j < N; ++j) {
    s[j] = product(r, A, two_pi * j / N);
    mag = std::max(mag, std::abs(s[j]));
  }
  Scan S{TrigPoly::from_samples(s, N, static_cast<int>(r.size()) / 2), {}};
  TrigRootOptions opt;
  opt.eps = 4e-15 * (mag + S.f.coefficient_sum());
  isolate_trig_roots(S.f, opt, S.roots);
  return S;
}

double circle_distance(double a, double b) { return std::abs(wrap_angle(a - b)); }

// Every root is a non-leaf candidate within tol_root, or inside a leaf window; every
// non-leaf candidate lies within tol_cand of a true root (no spurious roots).
void expect_complete(const Scan& S, const std::vector<double>& r, double tol_root, double tol_cand) {
  ASSERT_FALSE(S.roots.overflow);
  for (double rk : r) {
    bool found = false;
    for (int i = 0; i < S.roots.count; ++i) {
      const TrigRootCandidate& c = S.roots.items[i];
      found = found || (c.leaf ? circle_distance(c.phi, rk) <= c.half_window : circle_distance(c.phi, rk) <= tol_root);
    }
    EXPECT_TRUE(found) << "root " << rk << " missed";
  }
  for (int i = 0; i < S.roots.count; ++i) {
    const TrigRootCandidate& c = S.roots.items[i];
    double best = 1e300;
    for (double rk : r) best = std::min(best, circle_distance(c.phi, rk));
    if (!c.leaf) EXPECT_LE(best, tol_cand) << "spurious candidate at " << c.phi;
  }
}

TEST(NumericTrigRoots, CoefficientsFromSamplesAreExact) {
  // from_samples against a closed form: f = 1 + 2 cos t - 3 sin 2t + 0.5 cos 10t + sin 10t
  constexpr int N = 32;
  auto g = [](double t) { return 1 + 2 * std::cos(t) - 3 * std::sin(2 * t) + 0.5 * std::cos(10 * t) + std::sin(10 * t); };
  double s[N];
  for (int j = 0; j < N; ++j) s[j] = g(two_pi * j / N);
  const TrigPoly f = TrigPoly::from_samples(s, N, 10);
  EXPECT_NEAR(f.a[0], 1, 1e-14);
  EXPECT_NEAR(f.a[1], 2, 1e-14);
  EXPECT_NEAR(f.b[2], -3, 1e-14);
  EXPECT_NEAR(f.a[10], 0.5, 1e-14);
  EXPECT_NEAR(f.b[10], 1, 1e-14);
  for (int i = 0; i < 200; ++i) {
    const double t = cgakin::test::uniform(-10, 10);
    double v, dv, d1, d2, d3, v3;
    f.eval(t, v, dv);
    f.eval3(t, v3, d1, d2, d3);
    EXPECT_NEAR(v, g(t), 1e-13);
    EXPECT_NEAR(v3, g(t), 1e-13);
    // derivatives against the closed form
    EXPECT_NEAR(dv, -2 * std::sin(t) - 6 * std::cos(2 * t) - 5 * std::sin(10 * t) + 10 * std::cos(10 * t), 1e-12);
    EXPECT_NEAR(d2, -2 * std::cos(t) + 12 * std::sin(2 * t) - 50 * std::cos(10 * t) - 100 * std::sin(10 * t), 1e-11);
    EXPECT_NEAR(d3, 2 * std::sin(t) + 24 * std::cos(2 * t) + 500 * std::sin(10 * t) - 1000 * std::cos(10 * t), 1e-10);
  }
  EXPECT_THROW((void)TrigPoly::from_samples(s, 20, 10), std::invalid_argument);  // 20 samples cannot carry degree 10
  EXPECT_THROW((void)TrigPoly::from_samples(s, 24, 5), std::invalid_argument);   // does not divide the grid
  EXPECT_THROW((void)TrigPoly::from_samples(s, 32, 17), std::invalid_argument);
}

TEST(NumericTrigRoots, SimpleRootsAreFoundToRoundingAndNothingElse) {
  for (int rep = 0; rep < 300; ++rep) {
    const int m = 1 + rep % 10;  // degrees 1 .. 10: 2 .. 20 roots
    std::vector<double> r;
    while (static_cast<int>(r.size()) < 2 * m) {  // separated by >= 0.05 rad
      const double x = cgakin::test::uniform(-pi, pi);
      bool ok = true;
      for (double y : r) ok = ok && circle_distance(x, y) > 0.05;
      if (ok) r.push_back(x);
    }
    const double A = std::pow(10.0, cgakin::test::uniform(-6, 6));  // any scale
    const Scan S = scan_of(r, A);
    expect_complete(S, r, 1e-9, 1e-9);
    int plain = 0;
    for (int i = 0; i < S.roots.count; ++i) plain += !S.roots.items[i].leaf;
    EXPECT_EQ(plain, 2 * m) << "rep " << rep;  // each root exactly once
    if (HasFailure()) break;
  }
}

TEST(NumericTrigRoots, DoubleAndClusteredRootsAreCandidatesOrInLeafWindows) {
  for (int rep = 0; rep < 200; ++rep) {
    std::vector<double> r;
    const double c = cgakin::test::uniform(-pi, pi);
    if (rep % 2 == 0) {
      r = {c, c};  // a double root (f touches 0)
    } else {
      const double gap = std::pow(10.0, cgakin::test::uniform(-7, -3));  // two roots 1e-7 .. 1e-3 apart
      r = {c, c + gap};
    }
    r.push_back(wrap_angle(c + 2.0));
    r.push_back(wrap_angle(c - 2.5));
    for (int k = 0; k < 2; ++k) r.push_back(wrap_angle(c + 1.0 + k * 2.2 + 0.3 * cgakin::test::uniform()));
    const Scan S = scan_of(r, 1.0);
    // a double root is only determined to ~sqrt(rounding); candidates within 1e-6 of one
    expect_complete(S, r, 1e-6, 1e-6);
    if (HasFailure()) break;
  }
}

TEST(NumericTrigRoots, TripleRootIsACandidateOrInALeafWindow) {
  for (int rep = 0; rep < 100; ++rep) {
    const double c = cgakin::test::uniform(-pi, pi);
    const std::vector<double> r = {c, c, c, wrap_angle(c + 1.0 + 2.0 * cgakin::test::uniform(0, 1)), wrap_angle(c - 2.0),
                                   wrap_angle(c + 3.0)};
    const Scan S = scan_of(r, 1.0);
    // a triple root is only determined to ~cbrt(rounding)
    expect_complete(S, r, 1e-4, 1e-4);
    if (HasFailure()) break;
  }
}

TEST(NumericTrigRoots, NoRealRootsGiveNoCandidates) {
  constexpr int N = 32;
  for (int rep = 0; rep < 100; ++rep) {
    const double c0 = 2.0 + cgakin::test::uniform(0, 1), ph = cgakin::test::uniform(-pi, pi);
    const int k = 1 + rep % 10;
    double s[N];
    for (int j = 0; j < N; ++j) s[j] = c0 + std::cos(k * two_pi * j / N + ph) + 0.5 * std::sin(3 * two_pi * j / N);
    const TrigPoly f = TrigPoly::from_samples(s, N, 10);
    TrigRootOptions opt;
    opt.eps = 4e-15 * (4.0 + f.coefficient_sum());
    TrigRoots roots;
    isolate_trig_roots(f, opt, roots);
    EXPECT_EQ(roots.count, 0);
  }
}

TEST(NumericTrigRoots, CandidateSetDropsRepeats) {
  TrigRoots R;
  R.add(1.0);
  R.add(1.0 + 1e-10);             // the same root
  R.add(1.0 + two_pi);            // the same angle, one turn on
  R.add(2.0, true, 0.1, 0.01);    // a leaf window
  R.add(2.02, true, 0.03, 0.01);  // inside it
  R.add(1.5);
  EXPECT_EQ(R.count, 3);
}

}  // namespace
