// Batch forward kinematics and frame Jacobians, SIMD across configurations.
//
// The kernels evaluate batch_lanes() configurations at once in
// structure-of-arrays form (lane w of every vector belongs to row begin + k W
// + w): the joint half-angle sin/cos (a lane-parallel copy of
// half_angle_sincos: same reduction and polynomial), the joint motor products
// of eq (57-58), the transformed axis lines of eq (71) and the Jacobian
// columns of eq (72-73).  GCC/Clang vector extensions: 8 lanes with AVX-512,
// 4 otherwise (split into narrower instructions where the target has none).
// Rows that do not fill a whole vector use the scalar path (tip_motor,
// forward + frame_jacobian).  Results equal the single-configuration
// functions up to rounding (a few ulp; tested to 1e-13).
//
// Layouts are those of the Python batch calls: Q is row-major (rows, dof),
// T row-major (rows, 4, 4), J row-major (rows, 6, dof); row i reads
// Q + i dof and writes T + 16 i, J + 6 dof i.  Q is not checked (the caller
// has checked every entry finite).  No allocation.
#pragma once

#include <cstddef>

#include "cgakin/kinematics/chain.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(3, kinematics);

namespace cgakin {

/// Configurations per SIMD vector of the batch kernels (8 or 4).
[[nodiscard]] std::size_t batch_lanes() noexcept;

/// Homogeneous tip poses of rows [begin, end): kin::motor_to_matrix(tip_motor(chain, Q + i dof)).
void tip_poses_rows(const Chain& chain, const double* Q, std::size_t begin, std::size_t end, double* T) noexcept;

/// 6 x dof frame Jacobians (see jacobian.hpp) of rows [begin, end).
void frame_jacobians_rows(const Chain& chain, const double* Q, std::size_t begin, std::size_t end,
                          double* J) noexcept;

}  // namespace cgakin
