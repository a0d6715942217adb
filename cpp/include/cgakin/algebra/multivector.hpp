// The conformal geometric algebra G(4,1): the Multivector type and its products.
//
// Paper: section 2, eqs (1)-(10).  Conventions (docs/design.md section 2):
//   * the metric: orthonormal e1, e2, e3, e+, e- with e_i^2 = e+^2 = 1, e-^2 = -1
//     (2)-(4); e0 = (e- - e+)/2 and einf = e- + e+ (5)-(6), so e0^2 = einf^2 = 0 and
//     einf . e0 = -1 (7); E = einf ^ e0 = e+ e- (8); I = e1 e2 e3 e+ e-, I^2 = -1;
//   * storage: 32 coefficients over the NULL basis, coefficient k belongs to the
//     blade whose bitmask is k (bit 0 = e1, bit 1 = e2, bit 2 = e3, bit 3 = e0,
//     bit 4 = einf), the outer product of its factors in ascending order: index 3
//     is e12, index 17 is e1 ^ einf, index 24 is e0 ^ einf = -E, index 31 is
//     e1 ^ e2 ^ e3 ^ e0 ^ einf = -I.  Why not e+, e-: a round of size l has an e0
//     part ~1 and an einf part ~l^2; stored in e+ and e- they share the same two
//     coefficients and the e0 part keeps only ~eps l^2 (1e-3 at l ~ 3e6).  In the
//     null basis every coefficient is homogeneous in length (eo: l^0, e_i: l^1,
//     einf: l^2 per Euclidean factor), so rounding is relative at any scale;
//   * blade names: factors 1, 2, 3, o (e0), i (einf): 'e12', 'e1o', 'e3i', 'eoi';
//     to_orthonormal / from_orthonormal convert to and from e+, e- coordinates
//     (for oracles such as kingdon's G(4,1));
//   * the paper's inner product "." of a vector with a blade is the LEFT
//     contraction, operator|.
//
// Storage is a fixed std::array: no heap, trivially copyable.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "cgakin/algebra/generated/dense_products.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(1, algebra);

namespace cgakin {

/// Bitmasks of the basis vectors.
namespace blade {
/// Blade k has bit i set for each basis vector i it contains: scalar 0, e1 1, e2 2, e3 4,
/// e0 8, einf 16 (the null basis, header comment).
inline constexpr int scalar = 0;
inline constexpr int e1 = 1;
inline constexpr int e2 = 2;
inline constexpr int e3 = 4;
inline constexpr int e0 = 8;     ///< e0, the origin
inline constexpr int einf = 16;  ///< einf, the point at infinity
inline constexpr int e0inf = 24;  ///< e0 ^ einf = -E
inline constexpr int pseudo = 31;  ///< e1 ^ e2 ^ e3 ^ e0 ^ einf = -I
}  // namespace blade

/// Grade (number of vector factors) of the blade with bitmask k.
[[nodiscard]] constexpr int blade_grade(int k) noexcept {
  int g = 0;
  for (; k; k &= k - 1) ++g;
  return g;
}

/// A multivector of G(4,1): 32 real coefficients in bitmask order.
class Multivector {
 public:
  static constexpr int size = 32;
  using Coeffs = std::array<double, size>;

  /// Zero.
  constexpr Multivector() noexcept : c_{} {}
  /// The scalar s.
  explicit constexpr Multivector(double s) noexcept : c_{} { c_[0] = s; }
  explicit constexpr Multivector(const Coeffs& c) noexcept : c_(c) {}

  /// From 32 coefficients in bitmask order (null basis).  Throws
  /// std::invalid_argument if any coefficient is NaN or infinite.
  static Multivector from_array(const double* coefficients);
  /// The unit blade with bitmask k (0 <= k < 32); throws std::invalid_argument otherwise.
  static Multivector basis_blade(int k);
  /// c1 * blade k1 + c2 * blade k2 (unchecked; for constants).
  static constexpr Multivector blades2(int k1, double c1, int k2 = 0, double c2 = 0.0) noexcept {
    Multivector r;
    r.c_[k1] += c1;
    r.c_[k2] += c2;
    return r;
  }

  [[nodiscard]] constexpr double operator[](int k) const noexcept { return c_[k]; }
  [[nodiscard]] constexpr double& operator[](int k) noexcept { return c_[k]; }
  /// The 32 coefficients in bitmask order (data(): the same as a raw pointer, for the kernels).
  [[nodiscard]] constexpr const Coeffs& coeffs() const noexcept { return c_; }
  [[nodiscard]] constexpr Coeffs& coeffs() noexcept { return c_; }
  [[nodiscard]] const double* data() const noexcept { return c_.data(); }
  [[nodiscard]] double* data() noexcept { return c_.data(); }

  /// <X>_0
  [[nodiscard]] constexpr double scalar() const noexcept { return c_[0]; }
  /// <X>_k, grade projection (an out-of-range k gives zero).
  [[nodiscard]] Multivector grade(int k) const noexcept;
  /// Bitmask of the grades present: bit g set if some coefficient of grade g
  /// exceeds tol in magnitude.
  [[nodiscard]] unsigned grades(double tol = 0.0) const noexcept;
  /// True if all coefficients are finite.
  [[nodiscard]] bool is_finite() const noexcept;
  /// Largest coefficient magnitude.
  [[nodiscard]] double max_abs() const noexcept;

  /// Reverse ~X: blade of grade g gets (-1)^(g(g-1)/2).
  [[nodiscard]] Multivector reverse() const noexcept;
  /// Grade involution: blade of grade g gets (-1)^g.
  [[nodiscard]] Multivector involute() const noexcept;
  /// Clifford conjugate: reverse of the grade involution.
  [[nodiscard]] Multivector conjugate() const noexcept;

  /// Dual X* = X I^-1 = -X I (the paper's s* = s I^-1, eq 18-19).
  [[nodiscard]] Multivector dual() const noexcept;
  /// Inverse of dual: undual(X) = X I, so undual(dual(X)) = X.
  [[nodiscard]] Multivector undual() const noexcept;

  /// Signed squared norm <X ~X>_0 (negative for e.g. a circle of imaginary radius).
  [[nodiscard]] double norm2() const noexcept;
  /// sqrt(|<X ~X>_0|).
  [[nodiscard]] double norm() const noexcept;

  /// Inverse.  Versors (X ~X a non-zero scalar) take the fast path ~X / (X ~X);
  /// any other invertible element is inverted through its 32x32 left
  /// multiplication matrix.  Throws std::domain_error if X is not invertible
  /// (for example a null vector such as a conformal point, or zero).
  [[nodiscard]] Multivector inverse() const;

  Multivector& operator+=(const Multivector& o) noexcept {
    for (int k = 0; k < size; ++k) c_[k] += o.c_[k];
    return *this;
  }
  Multivector& operator-=(const Multivector& o) noexcept {
    for (int k = 0; k < size; ++k) c_[k] -= o.c_[k];
    return *this;
  }
  Multivector& operator*=(double s) noexcept {
    for (auto& v : c_) v *= s;
    return *this;
  }

  /// Human-readable form, e.g. "1 + 3 e12 - 0.5 e1i"; factors 1, 2, 3, o (e0), i (einf).
  [[nodiscard]] std::string str(int precision = 6) const;

  friend bool operator==(const Multivector& a, const Multivector& b) noexcept { return a.c_ == b.c_; }
  friend bool operator!=(const Multivector& a, const Multivector& b) noexcept { return !(a == b); }

 private:
  Coeffs c_;
};

/// Name of blade k ("1", "e1", "e12", "e1o", "e1i", "eoi", "e123oi", ...).
[[nodiscard]] std::string blade_name(int k);
/// Inverse of blade_name (also "e0" for "eo" and "einf" for "ei"); throws
/// std::invalid_argument for an unknown name, saying that e+ / e- blades are not
/// stored ones.
[[nodiscard]] int blade_index(const std::string& name);

/// The 32 coefficients of X over the orthonormal blades (bitmask over e1, e2, e3,
/// e+, e-, ascending), e.g. for an oracle written in that basis.  Exact but for the
/// rounding of the halves: e0 = (e- - e+)/2 mixes an entity's e0 and einf parts.
void to_orthonormal(const Multivector& X, double out[32]) noexcept;
/// Inverse of to_orthonormal; throws std::invalid_argument for a non-finite coefficient.
[[nodiscard]] Multivector from_orthonormal(const double* coefficients);

// ---------------------------------------------------------------- products
/// Geometric product (eq 1).
[[nodiscard]] inline Multivector operator*(const Multivector& a, const Multivector& b) noexcept {
  Multivector r;
  generated::gp_dense(a.data(), b.data(), r.data());
  return r;
}
/// Outer (wedge) product.
[[nodiscard]] inline Multivector operator^(const Multivector& a, const Multivector& b) noexcept {
  Multivector r;
  generated::op_dense(a.data(), b.data(), r.data());
  return r;
}
/// Left contraction a | b: the paper's inner product "." (x . s, x . L, eq 14, 72).
[[nodiscard]] inline Multivector operator|(const Multivector& a, const Multivector& b) noexcept {
  Multivector r;
  generated::lc_dense(a.data(), b.data(), r.data());
  return r;
}
/// Left contraction a | b by name (the paper's inner product).
[[nodiscard]] inline Multivector left_contraction(const Multivector& a, const Multivector& b) noexcept { return a | b; }
/// Right contraction a |_r b.
[[nodiscard]] inline Multivector right_contraction(const Multivector& a, const Multivector& b) noexcept {
  Multivector r;
  generated::rc_dense(a.data(), b.data(), r.data());
  return r;
}
/// Scalar product <a b>_0.
[[nodiscard]] inline double scalar_product(const Multivector& a, const Multivector& b) noexcept {
  return generated::sp_dense(a.data(), b.data());
}
/// Regressive product a v b = J^-1(J(a) ^ J(b)) with the metric-free right
/// complement J (a ^ J(a) = I): the meet of OPNS (outer-product form) blades
/// whose join is the whole space (eq 25).  It agrees with undual(dual(a) ^
/// dual(b)) up to a sign that depends on the grades only.
[[nodiscard]] inline Multivector regressive(const Multivector& a, const Multivector& b) noexcept {
  Multivector r;
  generated::rp_dense(a.data(), b.data(), r.data());
  return r;
}

[[nodiscard]] inline Multivector operator+(Multivector a, const Multivector& b) noexcept { return a += b; }
[[nodiscard]] inline Multivector operator-(Multivector a, const Multivector& b) noexcept { return a -= b; }
[[nodiscard]] inline Multivector operator-(Multivector a) noexcept { return a *= -1.0; }
[[nodiscard]] inline Multivector operator*(Multivector a, double s) noexcept { return a *= s; }
[[nodiscard]] inline Multivector operator*(double s, Multivector a) noexcept { return a *= s; }
[[nodiscard]] inline Multivector operator+(Multivector a, double s) noexcept {
  a[0] += s;
  return a;
}
[[nodiscard]] inline Multivector operator+(double s, Multivector a) noexcept { return a + s; }
[[nodiscard]] inline Multivector operator-(Multivector a, double s) noexcept { return a + (-s); }
[[nodiscard]] inline Multivector operator-(double s, const Multivector& a) noexcept { return (-a) + s; }
/// Division by a scalar; throws std::domain_error for s == 0.
[[nodiscard]] Multivector operator/(const Multivector& a, double s);
/// a b^-1; throws std::domain_error if b is not invertible.
[[nodiscard]] inline Multivector operator/(const Multivector& a, const Multivector& b) { return a * b.inverse(); }

/// Versor action of V on X: V X V^-1 for an even versor, V X^ V^-1 (grade
/// involution of X) for an odd one, so that a plane reflects a point into a
/// point with the same sign: x' = -pi x pi^-1 (eq 50).  For rotors, motors,
/// translators and dilators this is the paper's sandwich (52)-(58).  Throws
/// std::domain_error if V is not invertible or mixes even and odd grades.
[[nodiscard]] Multivector apply(const Multivector& V, const Multivector& X);

/// True if |a_k - b_k| <= atol + rtol * max(|a|_max, |b|_max) for every k.
[[nodiscard]] bool isclose(const Multivector& a, const Multivector& b, double rtol = 1e-9, double atol = 1e-12) noexcept;

// ---------------------------------------------------------------- constants
namespace basis {
/// The scalar 1.
inline constexpr Multivector one{1.0};
/// The Euclidean basis vectors e1, e2, e3.
inline constexpr Multivector e1 = Multivector::blades2(blade::e1, 1.0);
inline constexpr Multivector e2 = Multivector::blades2(blade::e2, 1.0);
inline constexpr Multivector e3 = Multivector::blades2(blade::e3, 1.0);
/// e0, the origin (eq 5): a stored basis vector.
inline constexpr Multivector e0 = Multivector::blades2(blade::e0, 1.0);
/// einf, the point at infinity (eq 6): a stored basis vector.
inline constexpr Multivector einf = Multivector::blades2(blade::einf, 1.0);
/// e+ = einf/2 - e0 (e+^2 = 1), from (5)-(6).
inline constexpr Multivector ep = Multivector::blades2(blade::einf, 0.5, blade::e0, -1.0);
/// e- = einf/2 + e0 (e-^2 = -1), from (5)-(6).
inline constexpr Multivector em = Multivector::blades2(blade::einf, 0.5, blade::e0, 1.0);
/// E = einf ^ e0 = e+ e- (eq 8) = -(e0 ^ einf).
inline constexpr Multivector E = Multivector::blades2(blade::e0inf, -1.0);
/// I = e1 e2 e3 e+ e- = -(e1 ^ e2 ^ e3 ^ e0 ^ einf).
inline constexpr Multivector I = Multivector::blades2(blade::pseudo, -1.0);
}  // namespace basis

// ---------------------------------------------------------------- exp / log
/// exp(B) of a bivector B (any grade-2 element: rotations, translations,
/// dilations, boosts and their mixes), in closed form.  Rigid-motion
/// bivectors (span of e12, e13, e23, e_i ^ einf) use the screw closed form of
/// motor.hpp; the others use the invariant decomposition B = B1 + B2 into
/// commuting 2-blades, exp(B) = exp(B1) exp(B2) with exp(Bi) = cos / cosh /
/// 1 + Bi sinc.  Where the two squares of B1, B2 nearly coincide the split is
/// ill-conditioned and a scaling-and-squaring Taylor series is used instead.
/// Throws std::domain_error if B is not a bivector (other grades above 1e-12 of its size).
[[nodiscard]] Multivector exp(const Multivector& B);
/// log of a rigid motor M (M ~M = 1, in the even Euclidean subalgebra): the
/// bivector B with exp(B) = M, rotation angle of B in [0, 2pi].  Throws
/// std::domain_error if M is not a unit rigid motor (to 1e-9).
[[nodiscard]] Multivector log_motor(const Multivector& M);

// ---------------------------------------------------------------- points
/// Conformal point X = x + 1/2 x^2 einf + e0 (eq 9).  Throws
/// std::invalid_argument for a non-finite x.
[[nodiscard]] Multivector up(double x, double y, double z);
/// The same for an Eigen vector: up(x) (eq 9).
[[nodiscard]] Multivector up(const Eigen::Vector3d& x);
/// Euclidean point of a conformal point: x = X_E / (-X . einf), the weight-
/// normalized Euclidean part.  For a dual sphere (a non-null vector) this is
/// its centre.  Throws std::domain_error if X is not a vector or its weight
/// -X . einf (the e0 coefficient) is zero (a plane, einf itself) or so small
/// that the point overflows.
[[nodiscard]] Eigen::Vector3d down(const Multivector& X);
/// Raw-array form of down (3 doubles), for array-based callers; Eigen::Vector3d
/// is the API type (docs/design.md section 2).
void down(const Multivector& X, double out[3]);

}  // namespace cgakin
