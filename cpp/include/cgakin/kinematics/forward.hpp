// Forward kinematics of a Chain (paper eq 58-59): the tip motor, the 4x4 pose,
// the placement of every joint and the image of any entity under the chain.
#pragma once

#include <cstddef>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/kinematics/chain.hpp"

namespace cgakin {

/// Tip motor M(q) = M_1(q_1) ... M_n(q_n) M_home (eq 58), needing no workspace.
/// \param[in] q  nq joint values (must equal chain.dof(), all finite; else
///               std::invalid_argument).
[[nodiscard]] Motor tip_motor(const Chain& chain, const double* q, std::size_t nq);

/// Same without the checks of q (the caller has checked it): the hot path of
/// the batch calls.
[[nodiscard]] Motor tip_motor_unchecked(const Chain& chain, const double* q) noexcept;

/// Full forward pass: data.joint_motors, data.lines (eq 71) and data.tip.
/// data must have been made for (or resized to) this chain.
void forward(const Chain& chain, ChainData& data, const double* q, std::size_t nq);
void forward_unchecked(const Chain& chain, ChainData& data, const double* q) noexcept;

/// Homogeneous pose (row-major 4x4) of the tip at q.
void tip_pose(const Chain& chain, const double* q, std::size_t nq, double T[16]);

/// World placement oMj of each joint frame at the q of the last forward()
/// call: out[j] = (M_1 ... M_{j+1}) H_j with H_j the joint's home frame.
void joint_placements(const Chain& chain, const ChainData& data, Motor* out) noexcept;

/// Image M X ~M of any entity (point, line, plane, sphere, circle, ...) under
/// the tip motor of the last forward() call (eq 58).
[[nodiscard]] Multivector transform_entity(const ChainData& data, const Multivector& X);

}  // namespace cgakin
