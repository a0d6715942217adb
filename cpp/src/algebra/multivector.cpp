#include "cgakin/algebra/multivector.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "cgakin/algebra/motor.hpp"

namespace cgakin {
namespace {

constexpr double sign_reverse(int g) { return ((g * (g - 1) / 2) & 1) ? -1.0 : 1.0; }
constexpr double sign_involute(int g) { return (g & 1) ? -1.0 : 1.0; }

std::string fmt_double(double v, int precision) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

}  // namespace

Multivector Multivector::from_array(const double* p) {
  Multivector r;
  for (int k = 0; k < size; ++k) {
    if (!std::isfinite(p[k]))
      throw std::invalid_argument("multivector coefficient " + std::to_string(k) + " (" + blade_name(k) +
                                  ") is not finite: " + fmt_double(p[k], 17));
    r.c_[k] = p[k];
  }
  return r;
}

Multivector Multivector::basis_blade(int k) {
  if (k < 0 || k >= size)
    throw std::invalid_argument("blade index must be in [0, 32), got " + std::to_string(k));
  Multivector r;
  r.c_[k] = 1.0;
  return r;
}

Multivector Multivector::grade(int g) const noexcept {
  Multivector r;
  for (int k = 0; k < size; ++k)
    if (blade_grade(k) == g) r.c_[k] = c_[k];
  return r;
}

unsigned Multivector::grades(double tol) const noexcept {
  unsigned m = 0;
  for (int k = 0; k < size; ++k)
    if (std::abs(c_[k]) > tol) m |= 1u << blade_grade(k);
  return m;
}

bool Multivector::is_finite() const noexcept {
  return std::all_of(c_.begin(), c_.end(), [](double v) { return std::isfinite(v); });
}

double Multivector::max_abs() const noexcept {
  double m = 0;
  for (double v : c_) m = std::max(m, std::abs(v));
  return m;
}

Multivector Multivector::reverse() const noexcept {
  Multivector r;
  for (int k = 0; k < size; ++k) r.c_[k] = sign_reverse(blade_grade(k)) * c_[k];
  return r;
}

Multivector Multivector::involute() const noexcept {
  Multivector r;
  for (int k = 0; k < size; ++k) r.c_[k] = sign_involute(blade_grade(k)) * c_[k];
  return r;
}

Multivector Multivector::conjugate() const noexcept {
  Multivector r;
  for (int k = 0; k < size; ++k) {
    const int g = blade_grade(k);
    r.c_[k] = sign_reverse(g) * sign_involute(g) * c_[k];
  }
  return r;
}

// I^2 = -1, so I^-1 = -I.
Multivector Multivector::dual() const noexcept { return -(*this * basis::I); }
Multivector Multivector::undual() const noexcept { return *this * basis::I; }

double Multivector::norm2() const noexcept { return scalar_product(*this, reverse()); }
double Multivector::norm() const noexcept { return std::sqrt(std::abs(norm2())); }

Multivector Multivector::inverse() const {
  const double scale = max_abs();
  if (!(scale > 0.0) || !is_finite())
    throw std::domain_error("cannot invert " + str() + ": zero or non-finite multivector");
  // Versor fast path: X ~X is a non-zero scalar.
  const Multivector rev = reverse();
  const Multivector n = *this * rev;
  const double tol = 1e-12 * scale * scale;
  bool scalar_only = std::abs(n[0]) > 1e3 * tol;
  for (int k = 1; k < size && scalar_only; ++k) scalar_only = std::abs(n[k]) <= tol;
  if (scalar_only) return rev * (1.0 / n[0]);
  // General element: solve L(X) y = 1 with L(X) the left-multiplication matrix.
  Eigen::Matrix<double, 32, 32> L;
  for (int j = 0; j < size; ++j) {
    const Multivector col = *this * basis_blade(j);
    for (int i = 0; i < size; ++i) L(i, j) = col[i] / scale;
  }
  Eigen::FullPivLU<Eigen::Matrix<double, 32, 32>> lu(L);
  lu.setThreshold(1e-12);
  if (!lu.isInvertible())
    throw std::domain_error("multivector is not invertible (its left-multiplication matrix is singular): " + str());
  Eigen::Matrix<double, 32, 1> rhs = Eigen::Matrix<double, 32, 1>::Zero();
  rhs(0) = 1.0;
  const Eigen::Matrix<double, 32, 1> y = lu.solve(rhs) / scale;
  Multivector r;
  for (int k = 0; k < size; ++k) r[k] = y(k);
  // Reject a numerically meaningless answer rather than return it.
  const Multivector check = *this * r - Multivector(1.0);
  if (check.max_abs() > 1e-8)
    throw std::domain_error("multivector is numerically not invertible (residual " + fmt_double(check.max_abs(), 3) +
                            "): " + str());
  return r;
}

std::string blade_name(int k) {
  if (k < 0 || k >= Multivector::size)
    throw std::invalid_argument("blade index must be in [0, 32), got " + std::to_string(k));
  if (k == 0) return "1";
  static const char* names[5] = {"1", "2", "3", "o", "i"};
  std::string s = "e";
  for (int i = 0; i < 5; ++i)
    if (k >> i & 1) s += names[i];
  return s;
}

int blade_index(const std::string& name) {
  if (name == "e0") return blade::e0;
  if (name == "einf") return blade::einf;
  for (int k = 0; k < Multivector::size; ++k)
    if (blade_name(k) == name) return k;
  const bool orthonormal = name.size() > 1 && name[0] == 'e' && name.find_first_of("pm") != std::string::npos;
  throw std::invalid_argument("unknown blade name '" + name +
                              "': expected '1' or 'e' followed by ascending factors from 1,2,3,o,i "
                              "(o = e0, i = einf; e.g. 'e12', 'e1i', 'eoi')" +
                              (orthonormal ? "; e+ / e- blades are not stored blades: use ep, em and the products, "
                                             "or from_orthonormal"
                                           : ""));
}

// Stored blade A ^ N (A Euclidean, N of e0 / einf) in orthonormal coordinates, from (5)-(6):
//   A ^ e0 = (A e- - A e+)/2,  A ^ einf = A e- + A e+,  A ^ e0 ^ einf = A ^ (e- ^ e+) = -A e+-.
// The orthonormal bitmask keeps bits 0-2 and uses bit 3 = e+, bit 4 = e-.
void to_orthonormal(const Multivector& X, double out[32]) noexcept {
  for (int k = 0; k < 32; ++k) out[k] = 0.0;
  for (int A = 0; A < 8; ++A) {
    const double x = X[A], o = X[A | blade::e0], i = X[A | blade::einf], oi = X[A | blade::e0inf];
    out[A] += x;
    out[A | 8] += i - 0.5 * o;
    out[A | 16] += i + 0.5 * o;
    out[A | 24] -= oi;
  }
}

// Inverse, from e+ = einf/2 - e0, e- = einf/2 + e0, e+ ^ e- = -(e0 ^ einf).
Multivector from_orthonormal(const double* p) {
  for (int k = 0; k < 32; ++k)
    if (!std::isfinite(p[k]))
      throw std::invalid_argument("orthonormal coefficient " + std::to_string(k) + " is not finite: " +
                                  fmt_double(p[k], 17));
  Multivector X;
  for (int A = 0; A < 8; ++A) {
    const double x = p[A], ep = p[A | 8], em = p[A | 16], pm = p[A | 24];
    X[A] = x;
    X[A | blade::e0] = em - ep;
    X[A | blade::einf] = 0.5 * (ep + em);
    X[A | blade::e0inf] = -pm;
  }
  return X;
}

std::string Multivector::str(int precision) const {
  std::string s;
  for (int k = 0; k < size; ++k) {
    const double v = c_[k];
    if (v == 0.0) continue;
    const double mag = std::abs(v);
    if (s.empty())
      s = (v < 0 ? "-" : "");
    else
      s += (v < 0 ? " - " : " + ");
    if (k == 0)
      s += fmt_double(mag, precision);
    else
      s += (mag == 1.0 ? "" : fmt_double(mag, precision) + " ") + blade_name(k);
  }
  return s.empty() ? "0" : s;
}

Multivector operator/(const Multivector& a, double s) {
  if (s == 0.0 || !std::isfinite(s))
    throw std::domain_error("division of a multivector by " + fmt_double(s, 17));
  return a * (1.0 / s);
}

Multivector apply(const Multivector& V, const Multivector& X) {
  const unsigned g = V.grades();
  constexpr unsigned even = 1u | 4u | 16u, odd = 2u | 8u | 32u;
  const bool is_even = (g & odd) == 0, is_odd = (g & even) == 0;
  if (!is_even && !is_odd)
    throw std::domain_error("apply: the versor mixes even and odd grades: " + V.str());
  if (is_even) {
    // Fast path: a unit rigid motor acting on a vector or a bivector uses the
    // typed kernels of motor.hpp (equal to the generic product, tested).
    Motor m;
    const unsigned gx = X.grades();
    if ((gx == 2u || gx == 4u) && exact_motor(V, m) && m.is_unit()) {
      if (gx == 2u) {
        Vector v;
        for (int i = 0; i < 5; ++i) v.c[i] = X[1 << i];
        return apply(m, v).to_multivector();
      }
      Bivector b;
      for (int i = 0; i < 10; ++i) b.c[i] = X[bivector_blades[i]];
      return apply(m, b).to_multivector();
    }
  }
  const Multivector Vinv = V.inverse();
  return is_even ? V * X * Vinv : V * X.involute() * Vinv;
}

bool isclose(const Multivector& a, const Multivector& b, double rtol, double atol) noexcept {
  const double scale = std::max(a.max_abs(), b.max_abs());
  for (int k = 0; k < Multivector::size; ++k)
    if (!(std::abs(a[k] - b[k]) <= atol + rtol * scale)) return false;
  return true;
}

Multivector up(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    throw std::invalid_argument("up: point coordinates must be finite, got (" + fmt_double(x, 17) + ", " +
                                fmt_double(y, 17) + ", " + fmt_double(z, 17) + ")");
  const double h = 0.5 * (x * x + y * y + z * z);
  // |x|^2 / 2 overflows beyond ~1.3e154: the einf coefficient would be inf (never silently)
  if (!std::isfinite(h))
    throw std::invalid_argument("up: |x|^2 / 2 overflows for the point (" + fmt_double(x, 17) + ", " +
                                fmt_double(y, 17) + ", " + fmt_double(z, 17) + ")");
  Multivector X;
  X[blade::e1] = x;
  X[blade::e2] = y;
  X[blade::e3] = z;
  // x + h einf + e0, stored as such (null basis)
  X[blade::e0] = 1.0;
  X[blade::einf] = h;
  return X;
}

Multivector up(const Eigen::Vector3d& x) { return up(x[0], x[1], x[2]); }

Eigen::Vector3d down(const Multivector& X) {
  Eigen::Vector3d x;
  down(X, x.data());
  return x;
}

void down(const Multivector& X, double out[3]) {
  const double scale = X.max_abs();
  if ((X.grades(1e-12 * scale) & ~2u) != 0)
    throw std::domain_error("down: expected a conformal point (a vector), got " + X.str());
  // weight -X . einf = the e0 coefficient.  It is stored on its own (null basis), so a
  // plane's is exactly zero after rigid motions and meets of flats; no tolerance relative
  // to the einf part (that would reject every point beyond ~1e6 of the origin).
  const double w = X[blade::e0];
  if (w == 0.0 || !std::isfinite(X[blade::e1] / w) || !std::isfinite(X[blade::e2] / w) ||
      !std::isfinite(X[blade::e3] / w))
    throw std::domain_error("down: the vector has zero weight (-X . einf = 0): it is a plane or a point at infinity: " +
                            X.str());
  out[0] = X[blade::e1] / w;
  out[1] = X[blade::e2] / w;
  out[2] = X[blade::e3] / w;
}

}  // namespace cgakin
