// Denavit-Hartenberg import, both conventions.
//
//   standard (distal):  A_i = Rz(theta_i + q_i) Tz(d_i) Tx(a_i) Rx(alpha_i);
//                       joint i moves about / along z of frame i-1.
//   modified (Craig):   A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i + q_i) Tz(d_i);
//                       a row holds (a_{i-1}, alpha_{i-1}, d_i, theta_i), joint
//                       i moves about / along z of frame i.
// A prismatic joint adds q_i to d_i instead.  The tip is frame n.
#pragma once

#include <limits>
#include <vector>

#include "cgakin/kinematics/chain.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(3, kinematics);

namespace cgakin {

enum class DHConvention { standard, modified };

struct DHRow {
  double a = 0, alpha = 0, d = 0, theta = 0;
  JointType type = JointType::revolute;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

/// Throws std::invalid_argument on a non-finite entry.
[[nodiscard]] Chain chain_from_dh(const std::vector<DHRow>& rows, DHConvention convention = DHConvention::standard);

}  // namespace cgakin
