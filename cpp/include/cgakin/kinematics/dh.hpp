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

/// Which Denavit-Hartenberg convention a table uses (see the header comment).
enum class DHConvention { standard, modified };

/// One row of a DH table: the link parameters (lengths in the chain's unit, angles in
/// rad; in the modified convention a and alpha are a_{i-1}, alpha_{i-1}), the joint
/// type and its limits (rad or length; unbounded by default).
struct DHRow {
  double a = 0, alpha = 0, d = 0, theta = 0;  ///< offsets at q = 0: q adds to theta (revolute) or d (prismatic)
  JointType type = JointType::revolute;
  double lower = -std::numeric_limits<double>::infinity();  ///< lower limit of q_i
  double upper = std::numeric_limits<double>::infinity();   ///< upper limit of q_i
};

/// Throws std::invalid_argument on a non-finite entry.
[[nodiscard]] Chain chain_from_dh(const std::vector<DHRow>& rows, DHConvention convention = DHConvention::standard);

}  // namespace cgakin
