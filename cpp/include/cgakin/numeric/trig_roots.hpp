// Real roots of a trigonometric polynomial on the circle, by a certified
// interval scan (used by the 5-DOF "position + gripper plane" IK, eqs 96-101,
// whose condition is such a polynomial of degree <= 12 (10 in fact) in the angle of the wrist
// point on z_t).  The numeric module sits below the ik layer and uses only the
// standard library (docs/design.md section 1).
//
//   f(phi) = a_0 + sum_{k=1}^{n} (a_k cos k phi + b_k sin k phi),  n <= max_degree.
//
// The coefficients come from N equally spaced samples by the discrete Fourier
// transform, exact (up to rounding) when N > 2n.  Why not companion-matrix
// eigenvalues of the degree-2n polynomial in tan(phi/2): a 20x20 eigensolve per
// call costs more than the whole scan, and it certifies nothing.
//
// The scan (isolate_trig_roots).  On [m - r, m + r] Taylor's theorem with the
// remainder bound |f^(4)| <= M4 = sum k^4 |c_k| gives
//   |f - f(m)| <= |f'(m)| r + |f''(m)| r^2/2 + |f'''(m)| r^3/6 + M4 r^4/24,
// and the like for f'.  An interval where that bound is below |f(m)| - eps has no
// root; where the bound for f' is below |f'(m)|, f is monotone and has a root iff
// its end values differ in sign (then refined by safeguarded Newton).  Other
// intervals are halved.  Below `w_min` the point of least |f| is a candidate (a
// double root, or two roots closer than w_min).  Where f is at its rounding floor
// `eps` (including the rounding of the derivatives), or the budget is spent, the
// interval becomes a "leaf": a window the caller must decide on better-scaled
// information.  So every real root of f is a refined candidate, a w_min
// candidate, or inside a leaf window.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(0, numeric);

#include <array>

namespace cgakin::numeric {

/// Size of the sample / evaluation grid on the circle (angles 2 pi j / trig_grid).
inline constexpr int trig_grid = 128;

/// cos and sin of 2 pi j / trig_grid, j < trig_grid (computed once).
struct TrigTable {
  double c[trig_grid], s[trig_grid];
};
[[nodiscard]] const TrigTable& trig_table() noexcept;

/// A real trigonometric polynomial of degree <= max_degree (see the header comment).
struct TrigPoly {
  static constexpr int max_degree = 16;
  int degree = 0;
  std::array<double, max_degree + 1> a{}, b{};  ///< b[0] is unused (0)

  /// From the samples f(2 pi j / n_samples), j < n_samples; n_samples must divide
  /// trig_grid and exceed 2 degree (then the transform is exact up to rounding).
  /// Throws std::invalid_argument otherwise.
  [[nodiscard]] static TrigPoly from_samples(const double* samples, int n_samples, int degree);
  /// sum_k |c_k|, |c_k| = sqrt(a_k^2 + b_k^2): a bound of |f| on the circle.
  [[nodiscard]] double coefficient_sum() const noexcept;
  [[nodiscard]] double operator()(double phi) const noexcept;
  /// f and f'.
  void eval(double phi, double& f, double& df) const noexcept;
  /// f, f', f'', f'''.
  void eval3(double phi, double& f, double& d1, double& d2, double& d3) const noexcept;
};

/// One place where f may vanish.  leaf = false: a root (refined, or the point of least
/// |f| of an interval below w_min).  leaf = true: f is at its rounding floor on
/// [phi - half_window, phi + half_window] (or the scan's budget ran out there).
struct TrigRootCandidate {
  double phi = 0.0;
  bool leaf = false;
  double half_window = 0.0;
};

/// The candidates of one scan, fixed capacity (no allocation).
struct TrigRoots {
  static constexpr int capacity = 256;
  std::array<TrigRootCandidate, capacity> items{};
  int count = 0;
  bool overflow = false;  ///< more than `capacity` candidates: the set is incomplete
  /// Adds a candidate unless it repeats one: a non-leaf within `same` rad of one of its
  /// kind, a leaf whose window [phi - r, phi + r] lies inside 0.9 of an earlier leaf's.
  void add(double phi, bool leaf = false, double half_window = 0.03, double r = 0.0, double same = 1e-8) noexcept;
};

/// Parameters of the scan.
struct TrigRootOptions {
  double eps = 0.0;         ///< absolute rounding floor of f (and its coefficients)
  double w_min = 1e-9;      ///< below this interval width: a double-root candidate (rad)
  int max_nodes = 4000;     ///< interval budget; then a leaf
  double leaf_window = 0.03;  ///< least half width of a leaf window (rad)
  /// A refined root where |f'| * flat_span < 16 eps (f changes by less than its rounding
  /// over flat_span rad) is a leaf: other roots may hide next to it.
  double flat_span = 1e-3;
};

/// The certified scan of the header comment, started on trig_grid / 2 intervals.
void isolate_trig_roots(const TrigPoly& f, const TrigRootOptions& opt, TrigRoots& out) noexcept;

}  // namespace cgakin::numeric
