// Forward kinematics of a Chain (paper eq 58-59): the tip motor, the 4x4 pose,
// the placement of every joint and the image of any entity under the chain.
#pragma once

#include <cstddef>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/kinematics/chain.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(3, kinematics);

namespace cgakin {

template <class Visit>
/// The one pass over the moving joints at the axis values qa (n_axes() of
/// them; see walk_joints).
[[nodiscard]] Motor walk_axes(const Chain& chain, const double* qa, Visit&& visit) noexcept {
  const std::size_t n = chain.n_axes();
  const LineBivector* L = chain.axes();
  Motor A;
  constexpr std::size_t block = 16;
  double s[block], c[block];
  for (std::size_t j0 = 0; j0 < n; j0 += block) {
    const std::size_t m = n - j0 < block ? n - j0 : block;
    half_angle_sincos(qa + j0, m, s, c);
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t j = j0 + i;
      const Motor before = A;
      A = A * joint_motor_sc(L[j], chain.is_prismatic(j), qa[j], s[i], c[i]);
      visit(j, before, A);
    }
  }
  return A * chain.home_tip();
}

/// The one pass over the joints that forward kinematics and the Jacobians
/// share: A runs through M_1 ... M_j (eq 58), with the joint motors of
/// joint_motor_sc from blocked half-angle sines and cosines.
/// visit(j, A_{j-1}, A_j) sees the product before and after moving joint j
/// (j < n_axes(): with mimic joints, j indexes the axes, not q); the
/// return value is the tip motor A_n M_home.  q (dof() variables) must be
/// checked by the caller.
template <class Visit>
/// (walk_joints: the pass described above, on the dof() variables q.)
[[nodiscard]] Motor walk_joints(const Chain& chain, const double* q, Visit&& visit) noexcept {
  if (chain.has_mimic()) {
    double qa[Chain::max_mimic_axes];
    chain.expand_q(q, qa);
    return walk_axes(chain, qa, visit);
  }
  return walk_axes(chain, q, visit);
}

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

/// World placement oMj of each moving joint frame (n_axes() of them, mimic
/// joints included) at the q of the last forward() call:
/// out[j] = (M_1 ... M_{j+1}) H_j with H_j the joint's home frame.
void joint_placements(const Chain& chain, const ChainData& data, Motor* out) noexcept;

/// Image M X ~M of any entity (point, line, plane, sphere, circle, ...) under
/// the tip motor of the last forward() call (eq 58).
[[nodiscard]] Multivector transform_entity(const ChainData& data, const Multivector& X);

}  // namespace cgakin
