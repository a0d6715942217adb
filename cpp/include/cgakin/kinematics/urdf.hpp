// URDF import (tinyxml2): the serial chain from a base link to a tip link.
//
// Supported joint types: revolute, continuous, prismatic, fixed, with
// <origin rpy xyz> (x -> Rz(y) Ry(p) Rx(r) x + xyz), <axis xyz> (default
// 1 0 0, normalized), <limit lower upper> (continuous: unbounded) and
// <mimic joint multiplier offset> (defaults 1, 0: the joint follows
// multiplier * q_master + offset; Chain's dof counts only the independent
// variables, see Chain).  Joints off the base-to-tip path are ignored (an
// off-path master of a path joint becomes a variable of the chain); on the
// path, floating and planar joints are rejected.  Every error (missing file, malformed XML, a
// link with two parents or a loop, no path from base to tip, an unknown joint
// type, a bad number) is a std::invalid_argument that says what and where.
#pragma once

#include <string>

#include "cgakin/kinematics/chain.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(3, kinematics);

namespace cgakin {

/// \param[in] base  base link; "" = the root of the link tree.
/// \param[in] tip   tip link; "" = the last link of the longest chain from the
///                  root (most joints; ties go to the link declared first).
[[nodiscard]] Chain chain_from_urdf_file(const std::string& path, const std::string& tip = "",
                                         const std::string& base = "");
[[nodiscard]] Chain chain_from_urdf_string(const std::string& xml, const std::string& tip = "",
                                           const std::string& base = "");

}  // namespace cgakin
