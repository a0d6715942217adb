// The two points of an IPNS point pair through the geometry layer's decompose (private
// to the ik layer's generic-algebra entity builders).
#pragma once

#include <Eigen/Core>

#include "cgakin/geometry/decompose.hpp"

namespace cgakin::ik_detail {

/// Points of the IPNS point pair P: a real pair gives its two points, a tangent (radius^2
/// within tol.radius of 0) its touching point twice; false for anything else (an
/// imaginary pair, or no pair).
inline bool pair_points(const Multivector& P, Eigen::Vector3d& a, Eigen::Vector3d& b, ClassifyTolerance tol = {}) {
  const Decomposition d = decompose(P, Form::ipns, tol);
  if (d.kind == Kind::point_pair) {
    a = d.points[0];
    b = d.points[1];
    return true;
  }
  if (d.kind == Kind::tangent) {
    a = b = d.location;
    return true;
  }
  return false;
}

}  // namespace cgakin::ik_detail
