// The tolerances of the closed-form IK, in one place.
//
// Units: "rel" constants multiply the arm's size L = d0 + d1 + d2 + d3 (or the
// length named), so that the IK behaves the same in metres and millimetres;
// "rad" constants are angles; "unit" constants apply to unit vectors or to
// dimensionless residuals (sines of angles, normalized conditions).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(4, ik);

namespace cgakin::ik_tol {

// ---------------------------------------------------------------- inputs
/// Least norm of a given direction (tool direction, plane normal) before it is
/// normalized; below it the input is rejected (std::invalid_argument).  Absolute.
inline constexpr double min_direction_norm = 1e-12;
/// Least norm of the gripper-plane normal (the x column made orthogonal to the tool
/// direction) of a pose target, relative to the tool direction's unit length.
inline constexpr double min_plane_normal = 1e-9;

/// unit: a pose target must be rigid: its rotation block R has |R^T R - 1| (largest entry)
/// at most rigid_pose and det R > 0, and its last row is (0, 0, 0, 1) within rigid_pose;
/// otherwise it is rejected (std::invalid_argument).  Dimensionless, so any length unit.
/// With match_plane = false only the last row and |z|^2 - 1 (the tool direction) are checked.
inline constexpr double rigid_pose = 1e-6;

// ---------------------------------------------------------------- the base axis
/// rel: a point (p2 in steps 2-5, p_t in the verdict) within on_axis_rel L of l_y
/// spans no arm plane pi_1 = l_y ^ p (81): theta_1 is then chosen, not computed.
inline constexpr double on_axis_rel = 1e-12;
/// unit: a unit vector (tool direction, plane normal, wrist axis) whose horizontal
/// part is below this is vertical (parallel to l_y).
inline constexpr double vertical_unit = 1e-12;

// ---------------------------------------------------------------- meets and verdicts
/// rel (of the squared radius d1^2): a squared half chord of P_n1 = S_1 ^ S_2 ^ pi_1
/// (85) within tangent_rel d1^2 of 0 is a tangent (the rounding of r1^2 - a^2 is
/// ~1e-16 d1^2).
inline constexpr double tangent_rel = 1e-13;
/// rel: the section 8.1 verdict's bounds d3 vs [m, M] are equal within verdict_rel L
/// (tangent verdicts), and a wrist point lies in the workspace within it.
inline constexpr double verdict_rel = 1e-13;
/// unit: |forearm . w| / d2 below this: l_2 has no horizontal part, the on-axis plane
/// condition does not involve theta_1.
inline constexpr double straight_forearm = 1e-12;
/// unit: sin(theta_5) below this: the tool lies along the forearm, theta_4 is free.
inline constexpr double straight_wrist = 1e-12;
/// unit: |c0| may exceed 1 by this (rounding) in the on-axis arm-plane condition.
inline constexpr double cosine_slack = 1e-12;

// ---------------------------------------------------------------- branches
/// rad: two joint vectors closer than this in every wrapped angle are one branch.
inline constexpr double duplicate_rad = 1e-9;
/// rad: the same for branches polished by Gauss-Newton near l_y (their accuracy).
inline constexpr double polished_duplicate_rad = 1e-7;

// ---------------------------------------------------------------- near-axis pose polishing
/// unit: plane filter (sine) of the on-axis seed construction near l_y.
inline constexpr double near_axis_seed_sin = 1e-6;
/// unit: plane filter (sine) of the normal-path seeds near l_y (loose: they are polished).
inline constexpr double near_axis_loose_sin = 1e-2;
/// Gauss-Newton on the exact pose residual: at most this many steps ...
inline constexpr int polish_steps = 4;
/// ... central-difference step of the FK Jacobian (rad; truncation ~1e-14) ...
inline constexpr double polish_fd_step = 1e-7;
/// ... stop once max |residual| (unit: the position part divided by L) is below this ...
inline constexpr double polish_converged = 1e-14;
/// ... and keep a polished branch only if max |residual| is below this.
inline constexpr double polish_accept = 1e-10;

// ---------------------------------------------------------------- position + gripper plane (96-101)
/// Relative rounding of the condition F (times the size of its terms and coefficients).
inline constexpr double condition_rounding = 4e-15;
/// F vanishes identically (whole arcs of solutions) if its coefficient sum is below
/// this times the size of its terms.
inline constexpr double condition_vanishes = 1e-11;
/// rad: two root candidates closer than this are one.
inline constexpr double same_root_rad = 1e-13;
/// unit: a branch residual below this at a candidate is polished by Newton steps.
inline constexpr double root_polish_window = 1e-4;
/// rad: central-difference step of those Newton steps.
inline constexpr double root_fd_step = 1e-7;
/// unit: a branch residual below this needs no polishing.
inline constexpr double root_converged = 1e-15;
/// rad: the bracket grown around a candidate on G_sigma starts at this half width ...
inline constexpr double bracket_start = 1e-11;
/// ... and gives up beyond this one.
inline constexpr double bracket_max = 2e-2;
/// rad: G_sigma is compared at phi and phi + this to pick the shoulder that vanishes.
inline constexpr double shoulder_probe = 1e-3;
/// rad: bisection / golden-section stop width on the circle.
inline constexpr double bisect_rad = 1e-15;
/// rad: golden-section stop width of a minimum of |G_sigma|.
inline constexpr double golden_rad = 1e-14;
/// rad: the narrower stop width of the bisections of the sampled fallbacks.
inline constexpr double bisect_fine_rad = 1e-16;
/// unit: near l_y every branch residual is small; a residual minimum counts as a root
/// only at the rounding level of the residual, and the plane filter there is this tight.
inline constexpr double near_axis_residual = 1e-13;
/// unit: the sampled fallback scan looks closer where |residual| < this without a sign change.
inline constexpr double scan_close_look = 0.3;

// ---------------------------------------------------------------- entities (generic algebra)
/// rel: pi_1* = l_y* ^ p2 (81) counts as zero below this times d0 + d1 + d2.
inline constexpr double entity_flat_rel = 1e-12;
/// unit (decompose's relative radius tolerance): P_n1 (85) of a near-straight elbow is a
/// tangent below this, as the hot path's tangent_rel decides it.
inline constexpr double entity_elbow_radius = 1e-8;
/// The same for the pan-tilt's P_p2 (116).
inline constexpr double entity_camera_radius = 1e-10;

}  // namespace cgakin::ik_tol
