// Certified root isolation of trigonometric polynomials (see cgakin/numeric/trig_roots.hpp).
#include "cgakin/numeric/trig_roots.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/numeric/angles.hpp"

namespace cgakin::numeric {

namespace {
inline double norm2d(double a, double b) noexcept { return std::sqrt(a * a + b * b); }
/// rad: a refined root's bracket stops at a few ulp of 2 pi ...
constexpr double bracket_ulps = 4e-16 * two_pi;
/// ... or when a Newton step moves it by less than this (rad).
constexpr double newton_converged = 1e-15;
}  // namespace

const TrigTable& trig_table() noexcept {
  static const TrigTable t = [] {
    TrigTable x;
    for (int j = 0; j < trig_grid; ++j) {
      x.c[j] = std::cos(2.0 * pi * j / trig_grid);
      x.s[j] = std::sin(2.0 * pi * j / trig_grid);
    }
    return x;
  }();
  return t;
}

TrigPoly TrigPoly::from_samples(const double* samples, int n_samples, int degree) {
  if (degree < 0 || degree > max_degree)
    throw std::invalid_argument("TrigPoly::from_samples: degree must be in [0, " + std::to_string(max_degree) + "], got " +
                                std::to_string(degree));
  if (n_samples <= 2 * degree || n_samples <= 0 || trig_grid % n_samples != 0)
    throw std::invalid_argument("TrigPoly::from_samples: n_samples must divide " + std::to_string(trig_grid) +
                                " and exceed 2 degree, got " + std::to_string(n_samples));
  const TrigTable& T = trig_table();
  const int stride = trig_grid / n_samples;
  TrigPoly f;
  f.degree = degree;
  for (int k = 0; k <= degree; ++k) {
    double sa = 0.0, sb = 0.0;
    for (int j = 0; j < n_samples; ++j) {
      const int idx = (k * stride * j) & (trig_grid - 1);
      sa += samples[j] * T.c[idx];
      sb += samples[j] * T.s[idx];
    }
    const double w = (k ? 2.0 : 1.0) / n_samples;
    f.a[k] = sa * w;
    f.b[k] = k ? sb * w : 0.0;
  }
  return f;
}

double TrigPoly::coefficient_sum() const noexcept {
  double S = 0.0;
  for (int k = 0; k <= degree; ++k) S += norm2d(a[k], b[k]);
  return S;
}

double TrigPoly::operator()(double phi) const noexcept {
  double f, df;
  eval(phi, f, df);
  return f;
}

void TrigPoly::eval(double phi, double& f, double& df) const noexcept {
  const double c1 = std::cos(phi), s1 = std::sin(phi);
  double ck = 1.0, sk = 0.0;
  f = a[0];
  df = 0.0;
  for (int k = 1; k <= degree; ++k) {  // cos/sin of k phi by the angle-addition recurrence
    const double c2 = ck * c1 - sk * s1;
    sk = sk * c1 + ck * s1;
    ck = c2;
    f += a[k] * ck + b[k] * sk;
    df += k * (b[k] * ck - a[k] * sk);
  }
}

void TrigPoly::eval3(double phi, double& f, double& d1, double& d2, double& d3) const noexcept {
  const double c1 = std::cos(phi), s1 = std::sin(phi);
  double ck = 1.0, sk = 0.0;
  f = a[0];
  d1 = d2 = d3 = 0.0;
  for (int k = 1; k <= degree; ++k) {
    const double c2 = ck * c1 - sk * s1;
    sk = sk * c1 + ck * s1;
    ck = c2;
    const double v = a[k] * ck + b[k] * sk, w = b[k] * ck - a[k] * sk;
    f += v;
    d1 += k * w;
    d2 -= k * k * v;
    d3 -= k * k * k * w;
  }
}

void TrigRoots::add(double phi, bool leaf, double half_window, double r, double same) noexcept {
  if (leaf)  // a leaf already inside the window of an earlier leaf adds nothing
    for (int i = 0; i < count; ++i)
      if (items[i].leaf && std::abs(wrap_angle(items[i].phi - phi)) + r <= 0.9 * items[i].half_window) return;
  for (int i = 0; i < count; ++i)
    if (items[i].leaf == leaf && std::abs(wrap_angle(items[i].phi - phi)) < same) return;
  if (count < capacity)
    items[count++] = {phi, leaf, half_window};
  else
    overflow = true;
}

namespace {

// One simple root in [a, b] where f is monotone: safeguarded Newton.
void refine_root(const TrigPoly& f, const TrigRootOptions& opt, double a, double fa, double b, double fb,
                 TrigRoots& out) noexcept {
  double x = (std::abs(fa) < std::abs(fb)) ? a : b;
  for (int it = 0; it < 60 && b - a > bracket_ulps; ++it) {
    double fx, dx;
    f.eval(x, fx, dx);
    if (fx == 0.0) break;
    if ((fx < 0.0) == (fa < 0.0)) { a = x; fa = fx; } else { b = x; fb = fx; }
    double xn = x - fx / dx;
    if (!(xn > a && xn < b)) xn = 0.5 * (a + b);
    if (std::abs(xn - x) < newton_converged) { x = xn; break; }
    x = xn;
  }
  double fx, dx;
  f.eval(x, fx, dx);
  // f changing by less than ~its rounding over flat_span: other roots may hide next to
  // this one below the rounding floor; the caller examines a window around it.
  out.add(x, std::abs(dx) * opt.flat_span < 16.0 * opt.eps, opt.leaf_window, 0.0);
}

struct Interval {
  double a, fa, b, fb;
};

// What the Taylor bounds say about one interval (see the header comment).
enum class Step { no_root, leaf, monotone, tiny, split };

Step classify_interval(const TrigPoly& f, const TrigRootOptions& opt, double M4, const Interval& I, double& fm) noexcept {
  const double eps = opt.eps;
  const double w = I.b - I.a, r = 0.5 * w, m = I.a + r;
  double f1, f2, f3;
  f.eval3(m, fm, f1, f2, f3);
  // The rounding of f and its derivatives evaluated from the coefficients is ~eps, k eps,
  // k^2 eps, k^3 eps (k <= 10): hence the factors 10, 50 (~10^2 / 2), 170 (~10^3 / 6) of eps
  // in the Taylor bound of f, and 10, 100, 1000 in that of f'.
  const double spread = std::abs(f1) * r + (std::abs(f2) * 0.5 + (std::abs(f3) / 6.0 + M4 * r / 24.0) * r) * r * r +
                        eps * (10.0 * r + 50.0 * r * r + 170.0 * r * r * r);
  if (std::abs(fm) - eps > spread) return Step::no_root;
  if (std::abs(fm) + spread <= 2.0 * eps) return Step::leaf;  // f at its rounding floor on all of [a, b]
  if (std::abs(f1) - 10.0 * eps > (std::abs(f2) + 100.0 * eps + (0.5 * (std::abs(f3) + 1000.0 * eps) + M4 * r / 6.0) * r) * r)
    return Step::monotone;
  if (w < opt.w_min) return Step::tiny;
  return Step::split;
}

}  // namespace

void isolate_trig_roots(const TrigPoly& f, const TrigRootOptions& opt, TrigRoots& out) noexcept {
  const TrigTable& T = trig_table();
  const double h = two_pi / trig_grid, eps = opt.eps;
  double M4 = 0.0;
  for (int k = 1; k <= f.degree; ++k) M4 += k * k * k * k * norm2d(f.a[k], f.b[k]);
  // f on the start grid, from the table (every other grid angle)
  double gf[trig_grid + 1];
  for (int j = 0; j < trig_grid; j += 2) {
    double v = f.a[0];
    for (int k = 1; k <= f.degree; ++k) {
      const int idx = (k * j) & (trig_grid - 1);
      v += f.a[k] * T.c[idx] + f.b[k] * T.s[idx];
    }
    gf[j] = v;
  }
  gf[trig_grid] = gf[0];
  constexpr int max_stack = 256;
  Interval stack[max_stack];
  int nodes = 0;
  for (int j = 0; j < trig_grid && !out.overflow; j += 2) {
    if (gf[j] == 0.0) out.add(h * j);
    int top = 0;
    stack[top++] = {h * j, gf[j], h * (j + 2), gf[j + 2]};
    while (top > 0) {
      const Interval I = stack[--top];
      const double r = 0.5 * (I.b - I.a), m = I.a + r;
      double fm;
      ++nodes;
      switch (classify_interval(f, opt, M4, I, fm)) {
        case Step::no_root: break;
        case Step::leaf: out.add(m, true, std::max(opt.leaf_window, r), r); break;
        case Step::monotone:
          if (std::abs(I.fa) <= eps || std::abs(I.fb) <= eps)
            out.add(m, true, std::max(opt.leaf_window, r), r);  // the end signs are rounding: a leaf
          else if ((I.fa < 0.0) != (I.fb < 0.0))
            refine_root(f, opt, I.a, I.fa, I.b, I.fb, out);
          break;
        case Step::tiny: {  // a double root of f, or two roots closer than w_min
          const double fmin = std::min({std::abs(I.fa), std::abs(I.fb), std::abs(fm)});
          out.add(fmin == std::abs(fm) ? m : (fmin == std::abs(I.fa) ? I.a : I.b));
          break;
        }
        case Step::split:
          if (top + 2 > max_stack || nodes > opt.max_nodes) {  // budget spent: a leaf
            out.add(m, true, std::max(opt.leaf_window, r), r);
            break;
          }
          stack[top++] = {m, fm, I.b, I.fb};
          stack[top++] = {I.a, I.fa, m, fm};
          break;
      }
    }
  }
}

}  // namespace cgakin::numeric
