// The fold seeds of FittedArm5::ik_position_plane (see fitted_detail.hpp): the nominal
// condition (96-101) sampled on the wrist circle z_t (97), its near-roots (local minima of
// |g_c| that do not cross zero, and ends of a combination's existence) turned into nominal
// configurations by steps 2-5.  Fixed size, no allocation.
#include <algorithm>

#include "arm5_detail.hpp"
#include "fitted_detail.hpp"

namespace cgakin::ik_detail {

namespace {

/// A near-root of one combination's residual: its angle on z_t, |g_c| there, and |g_c| over
/// the depth allowed there (the order of the seeds).
struct FoldPoint {
  double phi, depth, rank = 0;
};

/// Residual g_c at angle phi, or NaN where combination c does not exist.
double residual(const Arm5& arm, const WristCircle& zt, const double pt[3], const double n[3], int c, double phi) {
  double p2[3], g[4];
  zt.point(phi, p2);
  const unsigned valid = Arm5Access::plane_residuals(arm, p2, pt, n, g);
  return ((valid >> c) & 1u) ? g[c] : NAN;
}

/// The minimum of sg g_c on [lo, hi] by golden section (a missing combination counts as +inf).
FoldPoint golden(const Arm5& arm, const WristCircle& zt, const double pt[3], const double n[3], int c, double sg,
                 double lo, double hi) {
  auto f = [&](double x) {
    const double v = sg * residual(arm, zt, pt, n, c, x);
    return std::isnan(v) ? HUGE_VAL : v;
  };
  constexpr double gr = 0.6180339887498949;
  double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 50 && hi - lo > 1e-10; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - gr * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + gr * (hi - lo), f2 = f(x2);
    }
  }
  return f1 < f2 ? FoldPoint{x1, std::abs(f1)} : FoldPoint{x2, std::abs(f2)};
}

/// The last angle of [a, b] (a valid, b not) where combination c exists, by bisection.
FoldPoint edge(const Arm5& arm, const WristCircle& zt, const double pt[3], const double n[3], int c, double a, double b) {
  for (int it = 0; it < 40; ++it) {
    const double m = 0.5 * (a + b);
    (std::isnan(residual(arm, zt, pt, n, c, m)) ? b : a) = m;
  }
  return FoldPoint{a, std::abs(residual(arm, zt, pt, n, c, a))};
}

}  // namespace

void plane_fold_seeds(const Arm5& arm, const double pt[3], const double n[3], double depth, int first_root,
                      Arm5Result& seeds, int max_points) noexcept {
  if (!(depth > 0.0) || max_points <= 0) return;
  const WristCircle zt(pt, n, arm.d3());
  // The allowed depth grows near l_y: an offset of the chain's axes turns the arm plane pi_1
  // by ~ offset / rho (rho = the distance of p2 from l_y), and the residual with it.
  const double dmin = std::min({arm.d1(), arm.d2(), arm.d3()});
  auto allowed = [&](double phi) {
    double p2[3];
    zt.point(phi, p2);
    return depth * std::max(1.0, dmin / std::max(norm2d(p2[0], p2[2]), 1e-3 * dmin));
  };
  constexpr int N = 360;  // samples of z_t: the extrema of g_c are a few degrees apart at least
  double g[N][4], thr[N];
  unsigned valid[N];
  for (int j = 0; j < N; ++j) {
    double p2[3];
    zt.point(two_pi * j / N, p2);
    valid[j] = Arm5Access::plane_residuals(arm, p2, pt, n, g[j]);
    thr[j] = allowed(two_pi * j / N);
  }
  constexpr int cap = 32;
  FoldPoint folds[cap];
  int count = 0;
  const double step = two_pi / N;
  for (int c = 0; c < 4; ++c) {
    for (int j = 0; j < N && count < cap; ++j) {
      const int a = (j + N - 1) % N, b = (j + 1) % N;
      const bool vj = (valid[j] >> c) & 1u, va = (valid[a] >> c) & 1u, vb = (valid[b] >> c) & 1u;
      const double phi = step * j;
      if (vj && !vb && std::abs(g[j][c]) <= thr[j]) folds[count++] = edge(arm, zt, pt, n, c, phi, phi + step);
      if (vj && !va && std::abs(g[j][c]) <= thr[j] && count < cap) folds[count++] = edge(arm, zt, pt, n, c, phi, phi - step);
      if (!(vj && va && vb) || std::abs(g[j][c]) > thr[j]) continue;
      const double ga = g[a][c], gj = g[j][c], gb = g[b][c];
      if ((ga < 0) != (gj < 0) || (gb < 0) != (gj < 0)) continue;  // a sign change: a nominal root
      if (!(std::abs(gj) <= std::abs(ga) && std::abs(gj) < std::abs(gb))) continue;
      const FoldPoint f = golden(arm, zt, pt, n, c, gj < 0 ? -1.0 : 1.0, phi - step, phi + step);
      folds[count++] = f;
    }
  }
  for (int i = 0; i < count; ++i) folds[i].rank = folds[i].depth / allowed(folds[i].phi);
  count = static_cast<int>(std::remove_if(folds, folds + count, [](const FoldPoint& f) { return !(f.rank <= 1.0); }) - folds);
  std::sort(folds, folds + count, [](const FoldPoint& x, const FoldPoint& y) { return x.rank < y.rank; });
  int roots = first_root;
  for (int i = 0; i < std::min(count, max_points); ++i) {
    double p2[3];
    zt.point(folds[i].phi, p2);
    Arm5Result one;
    one.count = 0;
    bool singular = false;
    int rejected = 0;
    Arm5Access::solve_from_wrist(arm, p2, pt, 0u, n, folds[i].depth * (1 + 1e-6) + 1e-12, one, singular, rejected);
    append_root_branches(one, roots, seeds, [](int) { return true; });
  }
}

}  // namespace cgakin::ik_detail
