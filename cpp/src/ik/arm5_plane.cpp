// The 5-DOF case (96-101): position p_t and gripper plane pi_t, the tool direction in
// pi_t free.  See Arm5::ik_position_plane in cgakin/ik/arm5.hpp; the departure from the
// printed pi_j construction (99-101) is in docs/paper-errata.md.  This file: the branch
// residuals, the dispatch, and the root path through the trigonometric polynomial F;
// the near-axis and sampled fallbacks are in arm5_plane_fallbacks.cpp.
#include "arm5_detail.hpp"
#include "cgakin/numeric/trig_roots.hpp"

namespace cgakin {

using namespace ik_detail;

unsigned Arm5::plane_residuals(const double p2[3], const double pt[3], const double normal[3], double g[4]) const noexcept {
  const double inv_d3 = 1.0 / d3_;
  const double t[3] = {(pt[0] - p2[0]) * inv_d3, (pt[1] - p2[1]) * inv_d3, (pt[2] - p2[2]) * inv_d3};
  const double rho = norm2d(p2[0], p2[2]);
  if (!(rho > ik_tol::on_axis_rel * size())) return 0u;
  const double ux = p2[0] / rho, uz = p2[2] / rho;
  unsigned valid = 0;
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double sigma = shoulder ? -1.0 : 1.0;
    const double s2 = sigma * rho, y2 = p2[1];
    const PlanarPointPair P = point_pair_of_spheres_in_plane(r0_, h_, d1_, s2, y2, d2_);  // (85)
    if (P.count == 0) continue;
    for (int side = 0; side < 2; ++side) {  // side 0: point a = m + h (-ey, ex) (continuous in p2)
      const double p1s = side ? P.bs() : P.as(), p1y = side ? P.by() : P.ay();
      const double fs = (s2 - p1s) / d2_, fy = (y2 - p1y) / d2_;
      const double f[3] = {fs * sigma * ux, fy, fs * sigma * uz};
      double nrm[3];
      cross3(f, t, nrm);
      const double s5 = std::sqrt(dot3(nrm, nrm));
      if (!(s5 > 0.0)) continue;
      g[2 * shoulder + side] = dot3(nrm, normal) / s5;
      valid |= 1u << (2 * shoulder + side);
    }
  }
  return valid;
}

void Arm5::ik_position_plane(const Eigen::Vector3d& ptv, const Eigen::Vector3d& normal, Arm5Result& out,
                             double plane_tol) const {
  require_finite(ptv.data(), 3, "target position");
  double n[3];
  require_unit(normal, "plane normal", n);
  const double* pt = ptv.data();
  if (theta1_free(ptv, Eigen::Vector3d(n[0], n[1], n[2]))) {
    // pi_t horizontal through p_t on l_y: the condition holds on all of z_t (F == 0), a family
    // in theta_1.  At theta_1 = 0 the wrist point lies on z_t and in pi_1 = xy-plane: p2 =
    // (+-d3, y, 0); l_2 and l_t lie in pi_1, so the wrist axis (normal of pi_1) is horizontal,
    // in pi_t.  p2 = (d3, y, 0) gives the front branches (theta_1 = 0) and the back ones at
    // theta_1 = pi, which rotated to theta_1 = 0 are the branches of p2 = (-d3, y, 0).
    const double ps[3] = {0.0, pt[1], 0.0}, p2[3] = {d3_, pt[1], 0.0}, nv[3] = {0.0, n[1] > 0.0 ? 1.0 : -1.0, 0.0};
    out.count = 0;
    int rejected = 0;
    bool singular = false;
    solve_from_wrist(p2, ps, 0u, nv, std::sin(plane_tol), out, singular, rejected);
    for (int i = 0; i < out.count; ++i) out.branch[i] |= 1u << 4;
    finish_theta1_family(ps, ReachReason::orientation_not_reachable, out);
    return;
  }
  if (norm2d(pt[0], pt[2]) <= near_axis_rel * size() && norm2d(n[0], n[2]) <= near_axis_tilt) {
    ik_position_plane_near_axis(pt, n, out, plane_tol);  // F ~ rho^4 is ill-conditioned there
    return;
  }
  ik_position_plane_roots(pt, n, out, plane_tol);
}

// ---------------------------------------------------------------- the condition F
namespace {

// The condition without square roots.  In the arm plane of shoulder sigma (meridian
// coordinates, u_b = sigma u): D = p2 - p0 = (sigma rho - r0, y2 - h), |D|^2 (p2 - p1)
// = P D - eps sqrt(Q) D_perp with P = (|D|^2 - d1^2 + d2^2)/2, Q = d2^2 |D|^2 - P^2 (85).
// The wrist axis l_2 x l_t lies in pi_t iff l_2 . k = 0, k = s e_a - c e_b = n x t;
// times rho: l_2 . g = 0 with g = (sigma A, k_y rho), A = p2_x k_x + p2_z k_z.
// Squaring away eps: e_sigma = P^2 (D.g)^2 - Q (D_perp.g)^2 = 0.  e_{-sigma}(rho) =
// e_sigma(-rho), so F = e_+ e_- is even in rho, a polynomial in (c, s) = (cos phi, sin phi)
// and rho^2 = p2_x^2 + p2_z^2 (degree 2).
// Its degree (docs/paper-errata.md; tested in tests/python/test_certify_plane.py).  Count rho
// as degree 1 (F has only even powers of it).  With t = c e_a + s e_b (unit, in pi_t) and
// k = s e_a - c e_b (unit, normal to t and n), p2 = p_t + d3 t gives
//   |p2|^2 = |p_t|^2 + d3^2 + 2 d3 p_t.t     (degree 1, not 2),
//   p2.k  = p_t.k                            (degree 1: k . t = 0),
// so A = p2.k - y2 k_y is of degree 2 and
//   |D|^2 = |p2|^2 - 2 h y2 + h^2 + r0^2 - 2 sigma r0 rho             degree 1,
//   P     = (|D|^2 - d1^2 + d2^2) / 2, P^2                           degree 1, 2,
//   Q     = d2^2 |D|^2 - P^2                                          degree 2,
//   D.g   = rho (p_t.k - h k_y) - sigma r0 A                          degree 2,
//   D_perp.g = sigma (k_y |p2|^2 - y2 p_t.k + h p_t.k - h y2 k_y) - r0 k_y rho   degree 2,
// (using A + (y2 - h) k_y = p_t.k - h k_y and rho^2 k_y - (y2 - h) A = the bracket).  So
// e_sigma = P^2 (D.g)^2 - Q (D_perp.g)^2 has degree <= 6 and F = e_+ e_- degree <= 12.
// That bound is what the scan rests on: 32 samples > 2 * 12, so the DFT gives F's
// coefficients exactly up to rounding.  (The coefficients of degree 11 and 12 vanish as
// well, F has degree 10 in fact; the test samples F at 256 points over random poses.)
// Lengths are scaled by 1/L (dimensionless F).
struct PlaneCondition {
  static constexpr int degree = 12;   // the proven bound on F's degree in phi (see above)
  static constexpr int samples = 32;  // > 2 degree: the DFT of the samples is exact
  double r0, h, d1, d2, d3, P0[3];
  const WristCircle& zt;

  PlaneCondition(const Arm5& arm, const double pt[3], const WristCircle& circle) noexcept : zt(circle) {
    const double L = arm.size() + std::sqrt(dot3(pt, pt)), iL = 1.0 / L;
    r0 = arm.r0() * iL, h = arm.h() * iL, d1 = arm.d1() * iL, d2 = arm.d2() * iL, d3 = arm.d3() * iL;
    for (int i = 0; i < 3; ++i) P0[i] = pt[i] * iL;
  }
  // p2 (scaled) and k = n x t at the angle with cosine c, sine s.
  void wrist(double c, double s, double p2[3], double k[3]) const noexcept {
    for (int i = 0; i < 3; ++i) {
      p2[i] = P0[i] + d3 * (c * zt.ea[i] + s * zt.eb[i]);
      k[i] = s * zt.ea[i] - c * zt.eb[i];
    }
  }
  // e_sigma's two terms P^2 (D.g)^2 and Q (D_perp.g)^2 for g = (g0, g1).
  void terms(double rho, double y2, int sh, double g0, double g1, double& t1, double& t2) const noexcept {
    const double sg = sh ? -1.0 : 1.0;
    const double ds = sg * rho - r0, dy = y2 - h, D2 = ds * ds + dy * dy;
    const double P = 0.5 * (D2 - d1 * d1 + d2 * d2), Q = d2 * d2 * D2 - P * P;
    const double Dg = ds * sg * g0 + dy * g1, Dpg = -dy * sg * g0 + ds * g1;
    t1 = P * P * Dg * Dg;
    t2 = Q * Dpg * Dpg;
  }
  // F = e_+ e_- and the size of its terms (for the rounding floor).
  double F(double c, double s, double& mag) const noexcept {
    double p2[3], k[3];
    wrist(c, s, p2, k);
    const double rho = norm2d(p2[0], p2[2]);
    const double A = p2[0] * k[0] + p2[2] * k[2], Bg = k[1] * rho;
    double f = 1.0;
    mag = 1.0;
    for (int sh = 0; sh < 2; ++sh) {
      double t1, t2;
      terms(rho, p2[1], sh, A, Bg, t1, t2);
      f *= t1 - t2;
      mag *= t1 + std::abs(t2) + 1e-300;  // (1e-300: never a zero scale)
    }
    return f;
  }
  // G_sigma = e_sigma / rho^2: one shoulder's factor, well scaled near l_y (F / rho^4 = G_+ G_-).
  double G(double phi, int sh) const noexcept {
    double p2[3], k[3];
    wrist(std::cos(phi), std::sin(phi), p2, k);
    const double rho = norm2d(p2[0], p2[2]);
    const double al = rho > 0.0 ? (p2[0] * k[0] + p2[2] * k[2]) / rho : 0.0;
    double t1, t2;
    terms(rho, p2[1], sh, al, k[1], t1, t2);
    return t1 - t2;
  }
};

}  // namespace

// ---------------------------------------------------------------- leaves, brackets, candidates
namespace {

using numeric::TrigRoots;

// Multi-scale sampling of G_sigma on [lo, hi]: sign changes are bisected; a local minimum of
// |G| without a sign change (roots closer than the samples, or a double root) is sampled
// again 16 times finer, down to 4 levels, then its extremum is found by golden section.
void golden_minimum(const PlaneCondition& C, int sh, double lo, double hi, double sg, TrigRoots& roots);

void explore_leaf(const PlaneCondition& C, double lo0, double hi0, int depth, int sh, TrigRoots& roots) {
  constexpr int W0 = 480, W1 = 16;
  const int W = depth ? W1 : W0;
  double xs[W0 + 1], gs[W0 + 1];
  for (int j = 0; j <= W; ++j) {
    xs[j] = lo0 + (hi0 - lo0) * j / W;
    gs[j] = C.G(xs[j], sh);
  }
  for (int j = 0; j < W; ++j) {
    if (gs[j] == 0.0) roots.add(xs[j]);
    if ((gs[j] < 0.0) != (gs[j + 1] < 0.0) && gs[j] != 0.0 && gs[j + 1] != 0.0) {
      if (depth < 4) {  // an odd number of roots: look finer before bisecting
        explore_leaf(C, xs[j], xs[j + 1], depth + 1, sh, roots);
        continue;
      }
      double a = xs[j], b = xs[j + 1], ga = gs[j];
      for (int it = 0; it < 60 && b - a > ik_tol::bisect_rad; ++it) {
        const double mid = 0.5 * (a + b), gm = C.G(mid, sh);
        if ((gm < 0.0) == (ga < 0.0)) { a = mid; ga = gm; } else { b = mid; }
      }
      roots.add(0.5 * (a + b));
    } else if (j > 0 && std::abs(gs[j]) <= std::abs(gs[j - 1]) && std::abs(gs[j]) <= std::abs(gs[j + 1])) {
      if (depth < 4) {
        explore_leaf(C, xs[j - 1], xs[j + 1], depth + 1, sh, roots);
        continue;
      }
      if ((gs[j - 1] < 0.0) != (gs[j] < 0.0)) continue;
      golden_minimum(C, sh, xs[j - 1], xs[j + 1], gs[j] < 0.0 ? -1.0 : 1.0, roots);
    }
  }
}

// The extremum of |G| on [lo, hi] (sg G > 0 at the ends and the middle sample): if G
// changes sign there, both crossings are roots; else the extremum is a candidate.
void golden_minimum(const PlaneCondition& C, int sh, double lo0, double hi0, double sg, TrigRoots& roots) {
  auto G = [&](double x) { return sg * C.G(x, sh); };
  double lo = lo0, hi = hi0;
  constexpr double gr = 0.6180339887498949;
  double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), g1 = G(x1), g2 = G(x2);
  for (int it = 0; it < 60 && hi - lo > ik_tol::golden_rad; ++it) {
    if (g1 < g2) { hi = x2; x2 = x1; g2 = g1; x1 = hi - gr * (hi - lo); g1 = G(x1); }
    else { lo = x1; x1 = x2; g1 = g2; x2 = lo + gr * (hi - lo); g2 = G(x2); }
    if (g1 < 0.0 || g2 < 0.0) break;
  }
  const double xm = g1 < g2 ? x1 : x2, gm = std::min(g1, g2);
  if (!(gm < 0.0)) {
    roots.add(xm);
    return;
  }
  for (int side = 0; side < 2; ++side) {
    double a = side ? xm : lo0, b = side ? hi0 : xm;
    double ga = G(a);
    for (int it = 0; it < 60 && b - a > ik_tol::bisect_rad; ++it) {
      const double mid = 0.5 * (a + b), gmid = G(mid);
      if ((gmid < 0.0) == (ga < 0.0)) { a = mid; ga = gmid; } else { b = mid; }
    }
    roots.add(0.5 * (a + b));
  }
}

// Leaf candidates lie where |F| is at its rounding floor.  F carries a factor ~rho^4
// (g = rho (sigma u.k, k_y)), so near the base axis that floor hides roots, and so do
// clusters of near-coincident roots (theta_4 ~ 0 / pi).  There each shoulder's factor
// G_sigma, well scaled and with half the roots of the product, is explored on a window
// around the candidate; its sign changes and local minima join the candidates.
void explore_leaves(const PlaneCondition& C, TrigRoots& roots) {
  const int n0 = roots.count;
  double done_c[16], done_h[16];
  int ndone = 0;
  for (int i = 0; i < n0 && !roots.overflow; ++i) {
    const numeric::TrigRootCandidate cand = roots.items[i];
    if (!cand.leaf) continue;
    bool covered = false;  // leaves come in runs: one window serves a whole run
    for (int d = 0; d < ndone && !covered; ++d) covered = std::abs(wrap_angle(cand.phi - done_c[d])) < 0.5 * done_h[d];
    if (covered) continue;
    if (ndone < 16) {
      done_c[ndone] = cand.phi;
      done_h[ndone++] = cand.half_window;
    }
    for (int sh = 0; sh < 2; ++sh) explore_leaf(C, cand.phi - cand.half_window, cand.phi + cand.half_window, 0, sh, roots);
  }
}

// Every candidate is re-located on the factor G_sigma that vanishes there, whose rounding
// is not scaled by rho^4: a sign-change bracket is grown around it and refined by the
// Illinois method.  A candidate without a bracket (a double root of G) stays as it is.
double rebracket(const PlaneCondition& C, double x0) {
  const double p = ik_tol::shoulder_probe;
  const int sh = std::abs(C.G(x0, 0)) * std::abs(C.G(x0 + p, 1)) < std::abs(C.G(x0, 1)) * std::abs(C.G(x0 + p, 0)) ? 0 : 1;
  auto G = [&](double phi) { return C.G(phi, sh); };
  double a = x0, b = x0, ga = G(x0), gb = ga;
  if (ga == 0.0) return x0;
  bool bracket = false;
  for (double dl = ik_tol::bracket_start; dl < ik_tol::bracket_max && !bracket; dl *= 4.0) {
    a = x0 - dl;
    b = x0 + dl;
    ga = G(a);
    gb = G(b);
    const double g0 = G(x0);
    if ((ga < 0.0) != (g0 < 0.0)) { b = x0; gb = g0; bracket = true; }
    else if ((gb < 0.0) != (g0 < 0.0)) { a = x0; ga = g0; bracket = true; }
  }
  if (!bracket) return x0;
  int side = 0;
  for (int it = 0; it < 80 && b - a > ik_tol::bisect_rad; ++it) {
    double x = (a * gb - b * ga) / (gb - ga);
    if (!(x > a && x < b)) x = 0.5 * (a + b);
    const double gx = G(x);
    if (gx == 0.0) { a = b = x; break; }
    if ((gx < 0.0) == (ga < 0.0)) {
      a = x; ga = gx;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      b = x; gb = gx;
      if (side == 1) ga *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

// ---------------------------------------------------------------- the root path
namespace {

// Steps 2-5 at the wrist point of angle phi, the branches with the gripper plane kept.
struct RootSolver {
  const Arm5& arm;
  const double* pt;
  const double* n;
  const WristCircle& zt;
  double sin_tol;
  Arm5Result& out;
  int roots = 0, rejected = 0;
  bool singular = false;

  void solve_at(double phi) {
    double p2[3];
    zt.point(phi, p2);
    Arm5Result one;
    one.count = 0;
    Arm5Access::solve_from_wrist(arm, p2, pt, 0u, n, sin_tol, one, singular, rejected);
    if (one.count == 0) return;
    append_root_branches(one, roots, out, [](int) { return true; });
  }
  // Newton steps on the unsquared residual of combination c from phi0 (central differences);
  // returns the polished angle (phi0 if no step helped).
  double polish(double phi0, int c, double gc) const {
    double phi = phi0;
    for (int it = 0; it < 3 && std::abs(gc) > ik_tol::root_converged; ++it) {
      constexpr double dl = ik_tol::root_fd_step;
      double q2[3], gp[4], gm[4];
      zt.point(phi + dl, q2);
      if (!((Arm5Access::plane_residuals(arm, q2, pt, n, gp) >> c) & 1u)) break;
      zt.point(phi - dl, q2);
      if (!((Arm5Access::plane_residuals(arm, q2, pt, n, gm) >> c) & 1u)) break;
      const double d = (gp[c] - gm[c]) / (2.0 * dl);
      if (!(std::abs(d) > 0.0)) break;
      const double pn = phi - gc / d;
      double gn[4];
      zt.point(pn, q2);
      if (!((Arm5Access::plane_residuals(arm, q2, pt, n, gn) >> c) & 1u) || !(std::abs(gn[c]) < std::abs(gc))) break;
      phi = pn;
      gc = gn[c];
    }
    return phi;
  }
  // Each candidate: polish the branch residuals that vanish there, then steps 2-5 keep the
  // branches whose gripper plane is pi_t within plane_tol.
  void solve_candidate(double phi0) {
    double p2[3], g[4];
    zt.point(phi0, p2);
    const unsigned valid = Arm5Access::plane_residuals(arm, p2, pt, n, g);
    bool solved_plain = false;
    for (int c = 0; c < 4; ++c) {
      if (!((valid >> c) & 1u) || !(std::abs(g[c]) < ik_tol::root_polish_window)) continue;
      const double phi = polish(phi0, c, g[c]);
      if (phi == phi0) {
        if (!solved_plain) solve_at(phi0);
        solved_plain = true;
      } else {
        solve_at(phi);
      }
    }
    if (!solved_plain && valid != 0u) solve_at(phi0);  // tangent elbows: let steps 2-5 decide
  }
};

}  // namespace

void Arm5::ik_position_plane_roots(const double pt[3], const double n[3], Arm5Result& out, double plane_tol) const {
  // z_t = S_t ^ pi_t (97): p2(phi) = p_t + d3 (cos phi e_a + sin phi e_b).
  const WristCircle zt(pt, n, d3_);
  const PlaneCondition C(*this, pt, zt);
  // Fourier coefficients of F from 32 samples (exact for degree <= 12 up to rounding).
  const numeric::TrigTable& T = numeric::trig_table();
  constexpr int stride = numeric::trig_grid / PlaneCondition::samples;
  double Fs[PlaneCondition::samples], mag_max = 0.0;
  for (int j = 0; j < PlaneCondition::samples; ++j) {
    double mag;
    Fs[j] = C.F(T.c[stride * j], T.s[stride * j], mag);
    mag_max = std::max(mag_max, mag);
  }
  const numeric::TrigPoly F = numeric::TrigPoly::from_samples(Fs, PlaneCondition::samples, PlaneCondition::degree);
  const double S = F.coefficient_sum();
  if (!(S > ik_tol::condition_vanishes * mag_max)) {
    // F vanishes identically (to rounding): the condition holds on whole arcs of z_t
    // (e.g. p_t on l_y with a symmetric plane).  No finite root set exists; fall back to
    // the sampled search of the individual branch residuals.
    ik_position_plane_scan(pt, n, out, plane_tol);
    return;
  }
  numeric::TrigRootOptions opt;
  opt.eps = ik_tol::condition_rounding * (mag_max + S);  // rounding of F and of its coefficients
  numeric::TrigRoots roots;
  numeric::isolate_trig_roots(F, opt, roots);
  if (!roots.overflow) explore_leaves(C, roots);
  if (roots.overflow) {  // not expected (more than 256 candidates); stay complete by sampling
    ik_position_plane_scan(pt, n, out, plane_tol);
    return;
  }
  double cand[numeric::TrigRoots::capacity];
  int ncand = roots.count;
  for (int i = 0; i < ncand; ++i) cand[i] = rebracket(C, roots.items[i].phi);
  std::sort(cand, cand + ncand);
  ncand = static_cast<int>(
      std::unique(cand, cand + ncand, [](double x, double y) { return std::abs(x - y) < ik_tol::same_root_rad; }) - cand);
  out.count = 0;
  RootSolver solver{*this, pt, n, zt, std::sin(plane_tol), out};
  for (int i = 0; i < ncand; ++i) solver.solve_candidate(cand[i]);
  finish_verdict(*this, pt, ReachReason::orientation_not_reachable, false, out);
}

}  // namespace cgakin
