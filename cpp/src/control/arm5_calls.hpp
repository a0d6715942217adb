// The control layer's only calls into Arm5 (ik layer), in one place: the ik layer's
// API is being moved from double[3] to Eigen::Vector3d, and only these lines follow it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

#include "cgakin/ik/arm5.hpp"

namespace cgakin::detail {

using Q5 = std::array<double, 5>;

inline void arm5_ik_tool_line(const Arm5& arm, const Eigen::Vector3d& p_t, const Eigen::Vector3d& l_t,
                              Arm5Result& out) {
  arm.ik_direction(p_t, l_t, out, /*both_points=*/false);  // l_t oriented from p2 to p_t
}

inline void arm5_ik_position(const Arm5& arm, const Eigen::Vector3d& p_t, Arm5Result& out) {
  arm.ik_position(p_t, out);
}

inline Reach arm5_reachability(const Arm5& arm, const Eigen::Vector3d& p_t, ReachReason* reason) {
  return arm.reachability(p_t, reason);
}

/// The joint points p0, p1, p2, p_t at q.
inline std::array<Eigen::Vector3d, 4> arm5_joint_points(const Arm5& arm, const Q5& q) {
  const Arm5Points p = arm.joint_points(q.data());
  return {p.p0, p.p1, p.p2, p.pt};
}

inline Eigen::Matrix4d arm5_fk(const Arm5& arm, const Q5& q) {
  double T[16];
  arm.fk(q.data(), T);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = T[4 * r + c];  // fk is row-major
  return M;
}

/// Squared joint-space distance (no wrapping: the limits lie in [-pi, pi], so a
/// straight joint path between two configurations within them stays within them).
inline double joint_distance2(const Q5& a, const Q5& b) noexcept {
  double s = 0;
  for (int i = 0; i < 5; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

/// Index of the branch within the limits nearest to q_ref, or -1.
inline int nearest_branch(const Arm5Result& r, const Q5& q_ref) noexcept {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (int k = 0; k < r.count; ++k) {
    if (!r.within_limits[k]) continue;
    Q5 q;
    for (int i = 0; i < 5; ++i) q[i] = r.q[k][i];
    const double d = joint_distance2(q, q_ref);
    if (d < bd) bd = d, best = k;
  }
  return best;
}

inline Q5 nan_q() noexcept {
  Q5 q;
  q.fill(std::numeric_limits<double>::quiet_NaN());
  return q;
}

}  // namespace cgakin::detail
