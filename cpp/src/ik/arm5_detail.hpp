// Private helpers shared by the arm5_*.cpp files (not installed, not API).
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/geometry/typed_meets.hpp"
#include "cgakin/ik/arm5.hpp"
#include "cgakin/ik/tolerances.hpp"
#include "cgakin/numeric/angles.hpp"

namespace cgakin::ik_detail {

using numeric::pi;
using numeric::two_pi;
using numeric::wrap_angle;

/// sqrt(a^2 + b^2) without std::hypot's overflow guard (lengths here are O(1); hypot costs ~20 ns).
inline double norm2d(double a, double b) noexcept { return std::sqrt(a * a + b * b); }
inline double dot3(const double a[3], const double b[3]) noexcept { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross3(const double a[3], const double b[3], double c[3]) noexcept {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/// Throws std::invalid_argument naming `what` unless every entry is finite.
inline void require_finite(const double* v, int n, const char* what) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string(what) + " contains NaN or infinity (entry " + std::to_string(i) + ")");
}

/// Unit vector of a direction; throws std::invalid_argument for a non-finite or zero one.
inline void require_unit(const Eigen::Vector3d& v, const char* what, double out[3]) {
  require_finite(v.data(), 3, what);
  const double n = v.norm();
  if (!(n > ik_tol::min_direction_norm))
    throw std::invalid_argument(std::string(what) + " must be a non-zero vector, got norm " + std::to_string(n));
  for (int i = 0; i < 3; ++i) out[i] = v[i] / n;
}

/// The private steps of Arm5 that the arm5_*.cpp helpers call.
struct Arm5Access {
  static void solve_from_wrist(const Arm5& arm, const double p2[3], const double pt[3], unsigned far_bit,
                               const double* plane_normal, double plane_sin_tol, Arm5Result& out, bool& singular,
                               int& rejected) noexcept {
    arm.solve_from_wrist(p2, pt, far_bit, plane_normal, plane_sin_tol, out, singular, rejected);
  }
  static unsigned plane_residuals(const Arm5& arm, const double p2[3], const double pt[3], const double normal[3],
                                  double g[4]) noexcept {
    return arm.plane_residuals(p2, pt, normal, g);
  }
  static void finish_limits(const Arm5& arm, Arm5Result& out) noexcept { arm.finish_limits(out); }
};

/// The section 8.1 verdict of a position (joint limits ignored), and whether p_t is on l_y.
struct PositionVerdict {
  Reach reach;
  ReachReason reason;
  bool on_axis;
};
[[nodiscard]] PositionVerdict position_verdict(const Arm5& arm, const double pt[3]) noexcept;

/// True if q equals one of out.q[from .. to) in every wrapped angle within tol.
[[nodiscard]] inline bool is_duplicate(const Arm5Result& out, int from, int to, const std::array<double, 5>& q,
                                       double tol) noexcept {
  for (int j = from; j < to; ++j) {
    double d = 0.0;
    for (int c = 0; c < 5; ++c) d = std::max(d, std::abs(wrap_angle(out.q[j][c] - q[c])));
    if (d < tol) return true;
  }
  return false;
}

/// Appends (q, bits) to out unless out holds that branch already (is_duplicate over all
/// of out) or out is full.  Returns whether it was appended.
inline bool append_unique(Arm5Result& out, const std::array<double, 5>& q, unsigned bits,
                          double tol = ik_tol::duplicate_rad) noexcept {
  if (out.count >= Arm5Result::max_solutions || is_duplicate(out, 0, out.count, q, tol)) return false;
  out.q[out.count] = q;
  out.branch[out.count++] = bits;
  return true;
}

/// Removes, in place, the entries of out.q[from ..) that repeat an earlier one of that range.
inline void remove_duplicates(Arm5Result& out, int from, double tol = ik_tol::duplicate_rad) noexcept {
  int k = from;
  for (int i = from; i < out.count; ++i) {
    if (is_duplicate(out, from, k, out.q[i], tol)) continue;
    out.q[k] = out.q[i];
    out.branch[k++] = out.branch[i];
  }
  out.count = k;
}

/// The verdict of an answer without solutions: the position's own reason if the position
/// is unreachable (or `override_reason`), else `none_reason`.
inline void set_none_verdict(const PositionVerdict& v, ReachReason none_reason, bool override_reason,
                             Arm5Result& out) noexcept {
  out.reach = Reach::unreachable;
  out.reason = (v.reach == Reach::unreachable && !override_reason) ? v.reason : none_reason;
}

/// Finishes an answer of a direction / pose / plane target: limits, then the verdict:
/// none -> set_none_verdict; p2 on l_y -> singular_base_axis / wrist_on_base_axis;
/// else the position's verdict (an unreachable one at the tolerance edge -> tangent).
inline void finish_verdict(const Arm5& arm, const double pt[3], ReachReason none_reason, bool singular,
                           Arm5Result& out, bool override_reason = false) noexcept {
  Arm5Access::finish_limits(arm, out);
  const PositionVerdict v = position_verdict(arm, pt);
  if (out.count == 0) {
    set_none_verdict(v, none_reason, override_reason, out);
  } else if (singular) {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::wrist_on_base_axis;
  } else {
    out.reach = v.reach == Reach::unreachable ? Reach::tangent : v.reach;  // tolerance edge
    out.reason = v.reach == Reach::unreachable ? ReachReason::touches_outer_sphere : v.reason;
  }
}

/// An orthonormal basis e_a, e_b of the plane with unit normal n (e_b = n x e_a).
inline void plane_basis(const double n[3], double ea[3], double eb[3]) noexcept {
  const double helper[3] = {std::abs(n[0]) < 0.9 ? 1.0 : 0.0, std::abs(n[0]) < 0.9 ? 0.0 : 1.0, 0.0};
  cross3(n, helper, ea);
  const double na = 1.0 / std::sqrt(dot3(ea, ea));
  for (int i = 0; i < 3; ++i) ea[i] *= na;
  cross3(n, ea, eb);
}

/// The circle z_t = S_t ^ pi_t (97) of wrist points of a position + gripper-plane target:
/// centre p_t, radius d3, in the plane through p_t with unit normal n, parametrized as
/// p2(phi) = p_t + d3 (cos phi e_a + sin phi e_b) (then the tool direction is
/// t = -(cos phi e_a + sin phi e_b)).
struct WristCircle {
  CircleParams z;
  double ea[3], eb[3];
  double radius;
  WristCircle(const double pt[3], const double n[3], double d3) noexcept {
    const Eigen::Vector3d P(pt[0], pt[1], pt[2]), N(n[0], n[1], n[2]);
    z = circle_of_sphere_and_plane(P, d3, N, N.dot(P));  // centre p_t, r^2 = d3^2 exactly
    radius = std::sqrt(z.radius2);
    plane_basis(n, ea, eb);
  }
  void point(double phi, double p2[3]) const noexcept {
    const double c = std::cos(phi), s = std::sin(phi);
    for (int i = 0; i < 3; ++i) p2[i] = z.centre[i] + radius * (c * ea[i] + s * eb[i]);
  }
};

/// Appends the branches of `one`, found at the root numbered ++roots, to out with the
/// root number in bits 4.. and without duplicates; `keep(i)` may veto branch i.
template <class Keep>
void append_root_branches(const Arm5Result& one, int& roots, Arm5Result& out, Keep keep) noexcept {
  ++roots;
  for (int i = 0; i < one.count && out.count < Arm5Result::max_solutions; ++i)
    if (keep(i)) append_unique(out, one.q[i], one.branch[i] | (static_cast<unsigned>(roots) << 4));
}

}  // namespace cgakin::ik_detail
