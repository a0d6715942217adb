// The checks shared by the 6R and 7R arms (private to the ik layer): a pose target is a rigid
// transform; an answer is within the joint limits up to whole turns.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "cgakin/ik/tolerances.hpp"

namespace cgakin::ik_detail {

/// Throws std::invalid_argument (naming `who`) unless T (row-major 4x4) is finite
/// and rigid: |R^T R - I| and the last row's departure from (0, 0, 0, 1) within
/// ik_tol::rigid_pose, det R > 0.  A scaled or sheared matrix is not a pose, and
/// answering it would hide the mistake.
inline void require_rigid_pose6(const double T[16], const char* who) {
  for (int i = 0; i < 16; ++i)
    if (!std::isfinite(T[i])) throw std::invalid_argument(std::string(who) + ": the pose contains NaN or infinity");
  double defect = std::max({std::abs(T[12]), std::abs(T[13]), std::abs(T[14]), std::abs(T[15] - 1.0)});
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      defect = std::max(defect, std::abs(T[a] * T[b] + T[4 + a] * T[4 + b] + T[8 + a] * T[8 + b] - (a == b)));
  const double det = T[0] * (T[5] * T[10] - T[6] * T[9]) - T[1] * (T[4] * T[10] - T[6] * T[8]) +
                     T[2] * (T[4] * T[9] - T[5] * T[8]);
  if (!(defect <= ik_tol::rigid_pose) || !(det > 0))
    throw std::invalid_argument(std::string(who) + ": not a pose (|R^T R - I| and the last row's departure from "
                                "(0,0,0,1): " + std::to_string(defect) + ", tolerance " +
                                std::to_string(ik_tol::rigid_pose) + "; det R " + std::to_string(det) + ")");
}

/// True if every q_i (in (-pi, pi]), or q_i +- 2 pi, lies in [lower_i, upper_i]: a
/// joint range wider than one turn admits the same branch one turn away.
template <std::size_t N>
inline bool within_limits_n(const double q[N], const std::array<double, N>& lower,
                            const std::array<double, N>& upper) noexcept {
  constexpr double turn = 6.283185307179586;
  bool ok = true;
  for (std::size_t i = 0; i < N; ++i) {
    const double v = q[i];
    ok = ok && ((v >= lower[i] && v <= upper[i]) || (v + turn >= lower[i] && v + turn <= upper[i]) ||
                (v - turn >= lower[i] && v - turn <= upper[i]));
  }
  return ok;
}

/// within_limits_n of a 6R arm.
inline bool within_limits6(const double q[6], const std::array<double, 6>& lower,
                           const std::array<double, 6>& upper) noexcept {
  return within_limits_n<6>(q, lower, upper);
}

}  // namespace cgakin::ik_detail
