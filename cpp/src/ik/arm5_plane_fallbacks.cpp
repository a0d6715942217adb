// Two sampled searches of the 5-DOF position + gripper-plane case (96-101), used where
// the trigonometric polynomial of arm5_plane.cpp is of no help:
//   * ik_position_plane_scan: F vanishes identically (whole arcs of solutions);
//   * ik_position_plane_near_axis: p_t near l_y with a near-vertical normal (F ~ rho^4).
#include "arm5_detail.hpp"

namespace cgakin {

using namespace ik_detail;

// ---------------------------------------------------------------- the sampled scan
namespace {

struct ScanSearch {
  const Arm5& arm;
  const double* pt;
  const double* n;
  WristCircle zt;
  double sin_tol;
  Arm5Result& out;
  int roots = 0, rejected = 0;
  bool singular = false;

  unsigned residuals(double phi, double g[4]) const {
    double p2[3];
    zt.point(phi, p2);
    return Arm5Access::plane_residuals(arm, p2, pt, n, g);
  }
  // Bisection for a sign change of combination c on [lo, hi] (g(lo) = glo), then steps 2-5.
  void refine_and_solve(int c, double lo, double glo, double hi) {
    for (int it = 0; it < 60 && std::abs(hi - lo) > ik_tol::bisect_fine_rad; ++it) {
      const double mid = 0.5 * (lo + hi);
      double gm[4];
      if (!((residuals(mid, gm) >> c) & 1u)) {
        hi = mid;  // left the branch: the root is nearer lo
        continue;
      }
      if ((gm[c] < 0.0) == (glo < 0.0)) {
        lo = mid;
        glo = gm[c];
      } else {
        hi = mid;
      }
    }
    double p2[3];
    zt.point(0.5 * (lo + hi), p2);
    Arm5Result one;
    one.count = 0;
    Arm5Access::solve_from_wrist(arm, p2, pt, 0u, n, sin_tol, one, singular, rejected);
    append_root_branches(one, roots, out, [](int) { return true; });  // (numbers every root, even empty)
  }
  // No sign change but |g| small on [phi0, phi1]: two close roots may hide here; look closer.
  void look_closer(int c, double phi0, double g0, double phi1) {
    constexpr int S = 24;
    double gprev = g0;
    for (int j = 1; j <= S; ++j) {
      const double pj = phi0 + (phi1 - phi0) * j / S;
      double gj[4];
      if (!((residuals(pj, gj) >> c) & 1u)) break;
      if (gj[c] * gprev < 0.0) refine_and_solve(c, phi0 + (phi1 - phi0) * (j - 1) / S, gprev, pj);
      gprev = gj[c];
    }
  }
  // The elbow pair ends inside [phi0, phi1] (h -> 0), where sides a and b meet with a
  // common residual: a root next to the end is a sign change up to that end.
  void pair_end(int c, double phi0, double phi1, bool v0, double g_in) {
    double in = v0 ? phi0 : phi1, outside = v0 ? phi1 : phi0;
    for (int it = 0; it < 60 && std::abs(outside - in) > ik_tol::bisect_fine_rad; ++it) {
      const double mid = 0.5 * (in + outside);
      double gm[4];
      if ((residuals(mid, gm) >> c) & 1u) in = mid; else outside = mid;
    }
    double ge[4];
    if (!((residuals(in, ge) >> c) & 1u)) return;
    if (ge[c] == 0.0 || (ge[c] < 0.0) != (g_in < 0.0)) refine_and_solve(c, v0 ? phi0 : phi1, g_in, in);
  }
};

}  // namespace

void Arm5::ik_position_plane_scan(const double pt[3], const double n[3], Arm5Result& out, double plane_tol) const {
  ScanSearch S{*this, pt, n, WristCircle(pt, n, d3_), std::sin(plane_tol), out};
  constexpr int K = 96;
  double g[K + 1][4];
  unsigned valid[K + 1];
  for (int k = 0; k <= K; ++k) valid[k] = S.residuals(two_pi * k / K, g[k]);
  out.count = 0;
  for (int k = 0; k < K; ++k)
    for (int c = 0; c < 4; ++c) {
      const bool v0 = (valid[k] >> c) & 1u, v1 = (valid[k + 1] >> c) & 1u;
      const double phi0 = two_pi * k / K, phi1 = two_pi * (k + 1) / K;
      if (v0 && v1) {
        if (g[k][c] == 0.0 || g[k][c] * g[k + 1][c] < 0.0)
          S.refine_and_solve(c, phi0, g[k][c], phi1);
        else if (std::min(std::abs(g[k][c]), std::abs(g[k + 1][c])) < ik_tol::scan_close_look)
          S.look_closer(c, phi0, g[k][c], phi1);
      } else if (v0 != v1) {
        S.pair_end(c, phi0, phi1, v0, v0 ? g[k][c] : g[k + 1][c]);
      }
    }
  finish_verdict(*this, pt, ReachReason::orientation_not_reachable, false, out);
}

// ---------------------------------------------------------------- near the base axis
// Near l_y with a near-vertical pi_t normal (see ik_position_plane): parametrize by theta_1.
// Every solution has p2 in its arm plane pi_1 = l_y ^ p2 (81) and on z_t = S_t ^ pi_t (97),
// so p2 is a point of the point pair z_t ^ pi_1(theta) (82's meet, geometry's
// point_pair_of_circle_and_plane with v the horizontal normal of pi_1); its other point
// is p2(theta + pi), so theta in [0, 2 pi) covers both.  p_t is reached exactly by
// construction; what is left is the wrist-axis condition (l_2 meets j_z, 98) for each
// shoulder / elbow combination, the unsquared residual n_hat(l_2 x l_t) . n of
// plane_residuals, a smooth function of theta whose size is set by the offset and tilt
// themselves (no rho^4 factor: rho(p2) ~ d3 here).  Its roots are bracketed on a 128-point
// grid (local minima of |residual| are resampled 64 times finer for close pairs), bisected
// to rounding, and passed through steps 2-5 with the plane filter (minima of |residual|
// above ik_tol::near_axis_residual are not solutions: the residual of a near-axis target is
// itself small, so plane_tol alone would accept whole arcs there).
namespace {

struct NearAxisSearch {
  const Arm5& arm;
  const double* pt;
  const double* n;
  CircleParams zt;
  double plane_tol, sin_tol;
  Arm5Result& out;
  int roots = 0, rejected = 0;
  bool singular = false;

  void wrist_point(double th, double p2[3]) const noexcept {
    const Eigen::Vector3d v(std::sin(th), 0.0, std::cos(th));  // normal of pi_1, whose u = (cos, 0, -sin)
    const PointPairPoints P = point_pair_of_circle_and_plane(zt, v, 0.0);  // (imaginary: its centre)
    for (int i = 0; i < 3; ++i) p2[i] = P.a[i];
  }
  bool res(double th, int c, double& gc) const noexcept {
    double p2[3], gg[4];
    wrist_point(th, p2);
    const bool ok = (Arm5Access::plane_residuals(arm, p2, pt, n, gg) >> c) & 1u;
    gc = gg[c];
    return ok;
  }
  // Solutions at a root of combination c only: all four combinations share their roots to
  // leading order when the normal is vertical (the condition is then p_t in pi_1), so the
  // others' residuals at this p2 are at rounding level too, their own roots differing by
  // rounding (~1e-16 / offset in theta_1); each is taken at its own root.  Combination
  // c = 2 shoulder + side; side a of plane_residuals is theta_3 >= 0 in steps 2-5.
  void solve_at(double th, int c, double tol_at = 0.0) {
    double p2[3];
    wrist_point(th, p2);
    Arm5Result one;
    one.count = 0;
    Arm5Access::solve_from_wrist(arm, p2, pt, 0u, n, std::min(std::sin(plane_tol), std::max(sin_tol, tol_at)), one, singular,
                         rejected);
    if (one.count == 0) return;
    append_root_branches(one, roots, out, [&](int i) {
      if (((one.branch[i] & arm5_branch::back) != 0u) != ((c >> 1) != 0)) return false;
      return !((c & 1) ? one.q[i][2] > 0.0 : one.q[i][2] < 0.0);
    });
  }
  void bisect(int c, double a, double ga, double b) {
    double gb = 0.0;
    res(b, c, gb);
    for (int it = 0; it < 64 && b - a > ik_tol::bisect_fine_rad; ++it) {
      const double mid = 0.5 * (a + b);
      double gm;
      if (!res(mid, c, gm)) { b = mid; continue; }
      if (gm == 0.0) { a = b = mid; ga = gb = 0.0; break; }
      if ((gm < 0.0) == (ga < 0.0)) { a = mid; ga = gm; } else { b = mid; gb = gm; }
    }
    // the residual's rounding grows like 1 / sin(theta_5) (tool nearly along the forearm):
    // accept what the bracket ends, a rounding step apart, attain
    solve_at(0.5 * (a + b), c, 2.0 * std::max(std::abs(ga), std::abs(gb)));
  }
  // The elbow pair ends in [in, outside]: a root at that end (sides a, b meet there)?
  void pair_end(int c, double in, double outside) {
    double gi;
    for (int it = 0; it < 64 && std::abs(outside - in) > ik_tol::bisect_fine_rad; ++it) {
      const double mid = 0.5 * (in + outside);
      if (res(mid, c, gi)) in = mid; else outside = mid;
    }
    if (res(in, c, gi) && std::abs(gi) <= ik_tol::near_axis_residual) solve_at(in, c);
  }
  // A local minimum of |g| on [lo, hi] without a sign change: two close roots (or a double one)?
  void close_pair(int c, double lo, double hi) {
    constexpr int S = 64;
    double gp, xp = lo;
    if (!res(lo, c, gp)) return;
    double best = std::abs(gp), xbest = lo;
    for (int k = 1; k <= S; ++k) {
      const double x = lo + (hi - lo) * k / S;
      double gx;
      if (!res(x, c, gx)) break;
      if ((gx < 0.0) != (gp < 0.0)) bisect(c, xp, gp, x);
      if (std::abs(gx) < best) { best = std::abs(gx); xbest = x; }
      gp = gx;
      xp = x;
    }
    // a tangency (double root) only if the minimum is at the rounding level of the residual;
    // otherwise the plane filter's tolerance would accept whole arcs when the residual is small
    if (best <= ik_tol::near_axis_residual) solve_at(xbest, c);
  }
};

}  // namespace

void Arm5::ik_position_plane_near_axis(const double pt[3], const double n[3], Arm5Result& out, double plane_tol) const {
  // Every combination's residual is small here (of the order of the offset and tilt), so the
  // plane filter of steps 2-5 gets a tolerance at the rounding level of a bisected root:
  // plane_tol alone would also pass the other, non-vanishing combinations at that p2.
  const double sin_tol = std::min(std::sin(plane_tol), ik_tol::near_axis_residual);  // raised to a bracket's |residual|
  NearAxisSearch S{*this, pt, n, WristCircle(pt, n, d3_).z, plane_tol, sin_tol, out};
  constexpr int N = 128;
  double g[N + 1][4];
  unsigned valid[N + 1];
  for (int j = 0; j <= N; ++j) {
    double p2[3];
    S.wrist_point(two_pi * j / N, p2);
    valid[j] = plane_residuals(p2, pt, n, g[j]);
  }
  out.count = 0;
  for (int c = 0; c < 4; ++c)
    for (int j = 0; j < N; ++j) {
      const bool v0 = (valid[j] >> c) & 1u, v1 = (valid[j + 1] >> c) & 1u;
      if (!v0 || !v1) {
        if (v0 != v1) S.pair_end(c, two_pi * (v0 ? j : j + 1) / N, two_pi * (v0 ? j + 1 : j) / N);
        continue;
      }
      const double a = two_pi * j / N, b = two_pi * (j + 1) / N;
      if (g[j][c] == 0.0) { S.solve_at(a, c); continue; }
      if ((g[j][c] < 0.0) != (g[j + 1][c] < 0.0)) { S.bisect(c, a, g[j][c], b); continue; }
      const int jm = j == 0 ? N - 1 : j - 1;
      if (!((valid[jm] >> c) & 1u) || std::abs(g[j][c]) > std::abs(g[jm][c]) || std::abs(g[j][c]) > std::abs(g[j + 1][c]))
        continue;
      S.close_pair(c, a - two_pi / N, b);
    }
  finish_verdict(*this, pt, ReachReason::orientation_not_reachable, false, out);
}

}  // namespace cgakin
