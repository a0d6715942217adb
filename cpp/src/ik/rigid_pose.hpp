// The check that a 6R arm's pose target is a rigid transform (private to the ik layer).
#pragma once

#include <algorithm>
#include <cmath>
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

}  // namespace cgakin::ik_detail
