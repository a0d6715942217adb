// Typed wedges of Euclidean 3-vectors for the controller's inverses
// (paper section 9.3-9.4, eqs 137-148).
//
// The columns j_i of the pan-tilt Jacobian are Euclidean vectors (the
// Euclidean part of x'_p . L'_i, eq 134-136).  Their wedges live in the
// Euclidean subalgebra G(3) of G(4,1): a bivector has the three coefficients
// of e12, e13, e23 (the Multivector storage order), a trivector the one of
// e123 = I_e.  These kernels are those products written out, allocation-free;
// tests/cpp/test_control_wedge.cpp checks each against the Multivector
// products ^ and | (left contraction) and against Eigen's matrix algebra.
//
// Identities used (left contraction, a, b vectors, A, B bivectors, T, S trivectors):
//   a ^ b ^ c = det[a b c] I_e                                     (137)
//   <T^-1 S> = S / T for trivectors (T^-1 = -T/|T|^2, I_e^2 = -1)   (137)
//   <A^-1 B> = (A . B)_coef / |A|^2 (A^-1 = -A/|A|^2, <e12 e12> = -1) (148)
//   a | (a ^ b) = (a . a) b - (a . b) a                              (145-146)
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <Eigen/Core>

namespace cgakin {

/// A bivector of G(3): coefficients of e12, e13, e23.
struct Bivector3 {
  double e12 = 0, e13 = 0, e23 = 0;
  /// |B|^2 = -<B B> (sum of squared coefficients).
  [[nodiscard]] double norm2() const noexcept { return e12 * e12 + e13 * e13 + e23 * e23; }
};

/// a ^ b.
[[nodiscard]] inline Bivector3 wedge(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept {
  return {a[0] * b[1] - a[1] * b[0], a[0] * b[2] - a[2] * b[0], a[1] * b[2] - a[2] * b[1]};
}

/// The e123 coefficient of B ^ c.
[[nodiscard]] inline double wedge(const Bivector3& B, const Eigen::Vector3d& c) noexcept {
  return B.e12 * c[2] - B.e13 * c[1] + B.e23 * c[0];
}

/// The e123 coefficient of a ^ b ^ c (= det[a b c], eq 137).
[[nodiscard]] inline double wedge(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) noexcept {
  return wedge(wedge(a, b), c);
}

/// a | B (left contraction of a vector onto a bivector, a vector).
[[nodiscard]] inline Eigen::Vector3d contract(const Eigen::Vector3d& a, const Bivector3& B) noexcept {
  return {-a[1] * B.e12 - a[2] * B.e13, a[0] * B.e12 - a[2] * B.e23, a[0] * B.e13 + a[1] * B.e23};
}

/// The coefficient dot product A . B = <A ~B> = -<A B>.
[[nodiscard]] inline double dot(const Bivector3& A, const Bivector3& B) noexcept {
  return A.e12 * B.e12 + A.e13 * B.e13 + A.e23 * B.e23;
}

/// Cramer's rule in wedges (eq 137): U with [j1 j2 j3] U = V,
///   u1 = (V ^ j2 ^ j3) / (j1 ^ j2 ^ j3), u2 = (j1 ^ V ^ j3) / (...), u3 = (j1 ^ j2 ^ V) / (...).
/// det = j1 ^ j2 ^ j3 must be non-zero (the caller checks it).
[[nodiscard]] inline Eigen::Vector3d cramer_solve(const Eigen::Vector3d& j1, const Eigen::Vector3d& j2,
                                                  const Eigen::Vector3d& j3, const Eigen::Vector3d& V,
                                                  double det) noexcept {
  const double inv = 1.0 / det;
  const Bivector3 j23 = wedge(j2, j3), j12 = wedge(j1, j2), j13 = wedge(j1, j3);
  // V ^ j2 ^ j3 = j2 ^ j3 ^ V;  j1 ^ V ^ j3 = -(j1 ^ j3 ^ V).
  return {wedge(j23, V) * inv, -wedge(j13, V) * inv, wedge(j12, V) * inv};
}

/// The Moore-Penrose pseudo-inverse of J = [j1 j2] applied to V in wedges
/// (eq 148, with (147) corrected, docs/paper-errata.md):
///   U = (j1 ^ j2)^-1 . (V ^ j2, j1 ^ V)   i.e.
///   u1 = ((j1 ^ j2) . (V ^ j2)) / |j1 ^ j2|^2,  u2 = ((j1 ^ j2) . (j1 ^ V)) / |j1 ^ j2|^2.
/// |j1 ^ j2| must be non-zero (the caller checks it).
[[nodiscard]] inline Eigen::Vector2d pinv2_apply(const Eigen::Vector3d& j1, const Eigen::Vector3d& j2,
                                                 const Eigen::Vector3d& V) noexcept {
  const Bivector3 B = wedge(j1, j2);
  const double inv = 1.0 / B.norm2();
  return {dot(B, wedge(V, j2)) * inv, dot(B, wedge(j1, V)) * inv};
}

/// Row i of J^+ for J = [j1 j2] by (147) corrected: J^+ = (j2 | (j1 ^ j2)^-1 ; j1 | (j2 ^ j1)^-1)
/// = (j2 | (j2 ^ j1) ; j1 | (j1 ^ j2)) / |j1 ^ j2|^2  (the first form of (147), 145-146).
inline void pinv2_rows(const Eigen::Vector3d& j1, const Eigen::Vector3d& j2, Eigen::Vector3d& row1,
                       Eigen::Vector3d& row2) noexcept {
  const Bivector3 B = wedge(j1, j2);
  const double inv = 1.0 / B.norm2();
  const Bivector3 Bm{-B.e12, -B.e13, -B.e23};  // j2 ^ j1
  row1 = contract(j2, Bm) * inv;
  row2 = contract(j1, B) * inv;
}

}  // namespace cgakin
