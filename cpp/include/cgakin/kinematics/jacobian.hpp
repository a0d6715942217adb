// The geometric Jacobian from the transformed axis lines L'_j (paper eq 71-73).
//
// For a point x' carried by the tip, dx'/dq_j = x' . L'_j (eq 72): with
// L'_j = n I_E + m^einf (see kinematics/frames.hpp) the Euclidean part of the
// left contraction up(x') . L'_j is n x x' + m, which is what is computed
// here (tested against the 32-blade left contraction).  A prismatic joint has
// n = 0, so the same formula gives its column d (eq 127).
//
// The frame Jacobian has rows [linear; angular] in world axes at the tip
// (Pinocchio's LOCAL_WORLD_ALIGNED): column j is (n'_j x p + m'_j ; n'_j)
// with p the tip position.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "cgakin/kinematics/chain.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(3, kinematics);

namespace cgakin {

/// Velocity of the world point x under a unit rate of the joint with world
/// axis line L (the Euclidean part of up(x) . L, eq 72).
[[nodiscard]] inline Eigen::Vector3d point_velocity(const LineBivector& L, const Eigen::Vector3d& x) noexcept {
  const double n0 = L.c[2], n1 = -L.c[1], n2 = L.c[0];
  return {n1 * x[2] - n2 * x[1] + L.c[3], n2 * x[0] - n0 * x[2] + L.c[4], n0 * x[1] - n1 * x[0] + L.c[5]};
}

/// 6 x dof frame Jacobian (row-major, J[r * dof + j]) from a finished forward().
void frame_jacobian(const Chain& chain, const ChainData& data, double* J) noexcept;

/// forward() then frame_jacobian(); q is checked (std::invalid_argument).
void frame_jacobian(const Chain& chain, ChainData& data, const double* q, std::size_t nq, double* J);

/// 3 x dof point Jacobian (row-major) of the point x_tip given in tip-frame
/// coordinates, from a finished forward(): column j = x' . L'_j (eq 72-73).
void point_jacobian(const Chain& chain, const ChainData& data, const Eigen::Vector3d& x_tip, double* J) noexcept;

/// forward() then point_jacobian(); q and x_tip are checked.
void point_jacobian(const Chain& chain, ChainData& data, const double* q, std::size_t nq,
                    const Eigen::Vector3d& x_tip, double* J);

}  // namespace cgakin
