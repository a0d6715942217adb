// Reachability verdicts of the closed-form IK (paper section 8.1, Figs. 14-15).
//
// A target is classified, instead of raising, as one of
//   unreachable         no joint vector reaches it (the reason says why);
//   tangent             S_t touches the workspace of p2: a single solution (Fig. 14b);
//   circle              S_t cuts the workspace of p2: a circle of solutions (Fig. 14a);
//                       for the pan-tilt: the circle S_1 ^ S_2 of camera centres, cut by pi_1;
//   sphere              S_t lies inside the shell of S_e: every tool direction works (Fig. 15a);
//   singular_base_axis  the point that spans pi_1 = l_y ^ p (81) lies on the base axis, so
//                       pi_1 and theta_1 are undefined; a documented default theta_1 is used.
//                       With the reason theta1_free (arm: p_t on l_y and the request invariant
//                       under rotations about l_y) theta_1 is free: every rotation of a solution
//                       about l_y is a solution, and the answer holds every branch of the one
//                       representative theta_1 = 0 (never a sample of the family).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(4, ik);

namespace cgakin {

/// The reachability verdict of section 8.1 (plus the base-axis singularity).
enum class Reach : int {
  unreachable = 0,
  tangent = 1,
  circle = 2,
  sphere = 3,
  singular_base_axis = 4,
  finite = 5,    ///< a 6-DOF pose: finitely many branches (cgakin/ik/ur_arm.hpp)
  singular = 6,  ///< a 6-DOF pose at a singularity: a free joint (the reason names it); a representative returned
};

/// "unreachable", "tangent", "circle", "sphere", "singular_base_axis", "finite", "singular".
[[nodiscard]] const char* reach_name(Reach r) noexcept;

/// Why a verdict was given (a code, so that the hot path does not allocate).
enum class ReachReason : int {
  none = 0,
  beyond_outer_sphere,      ///< S_t does not meet the outer sphere S_e = p0 - 1/2 (d1+d2)^2 einf
  inside_inner_hole,        ///< S_t lies inside the inner sphere of radius |d1-d2| around p0
  encloses_workspace,       ///< S_t encloses the whole workspace of p2 (d3 too long)
  direction_not_reachable,  ///< the position is reachable but not with this tool direction
  orientation_not_reachable,///< no branch reaching p_t along l_t has the requested gripper plane
  touches_outer_sphere,     ///< S_t is tangent to S_e (Fig. 14b)
  touches_inner_sphere,     ///< S_t is tangent to the inner sphere
  meets_outer_sphere,       ///< S_t cuts a sphere bounding the workspace: a circle z_s of p2 (Fig. 14a)
  inside_shell,             ///< S_t inside S_e and outside the inner sphere (Fig. 15a)
  target_on_base_axis,      ///< p_t on the y-axis: pi_1 of p_t undefined, theta_1 = default
  wrist_on_base_axis,       ///< p2 on the y-axis: pi_1 = l_y ^ p2 undefined, theta_1 = default
  behind_or_inside_sphere,  ///< pan-tilt: target within d2 of the tilt centre (no tangent line)
  fixates_target,           ///< pan-tilt: S_1 ^ S_2 is the circle of camera centres; pi_1 cuts it in P_p2 (116)
  theta1_free,              ///< arm: p_t on l_y and the request symmetric about l_y: a 1-parameter family in
                            ///< theta_1; all branches of the representative theta_1 = 0 are returned
  wrist_inside_shoulder_cylinder,  ///< 6R arm: the wrist point is closer to the base axis than the shoulder offset
  touches_shoulder_cylinder,  ///< 6R arm: the wrist point on the shoulder offset's cylinder: the two shoulders coincide
  elbow_beyond_reach,         ///< UR arm: the elbow spheres (radii |a2|, |a3|) do not meet in the arm plane
  arm_stretched,              ///< UR arm: the elbow spheres touch: the arm stretched or folded, one elbow
  wrist_free_theta6,          ///< UR arm: sin theta_5 = 0, axis 6 parallel to axes 2-4: theta_6 is free (0 returned)
  wrist_axes_coincide,        ///< spherical wrist: sin theta_5 = 0, axes 4 and 6 coincide: theta_4 free (0 returned)
  wrist_centre_on_base_axis,  ///< spherical wrist: the wrist centre on axis 1: theta_1 free (0 returned)
  elbow_spheres_apart,        ///< SRS arm: the shoulder and wrist spheres (radii d_se, d_ew) do not meet
  shoulder_axes_coincide,     ///< SRS arm: sin q2 = 0, axes 1 and 3 coincide: q1 free (0 returned)
  elbow_straight,             ///< SRS arm: sin q4 = 0, the elbow circle a point, axes 3 and 5 coincide: q3 free
  wrist_axes_coincide_7,      ///< SRS arm: sin q6 = 0, axes 5 and 7 coincide: q5 free (0 returned)
  arm_angle_reference_from_x, ///< SRS arm: the wrist centre on axis 1: psi measured from e1 (not a singularity)
  sw_position_unreachable,    ///< spherical-wrist 6R: joints 1-3 cannot place the wrist centre
  sw_orientation_unreachable, ///< spherical-wrist 6R: the wrist centre is placed, but no wrist gives the rotation
  sw_roots_coincide,          ///< spherical-wrist 6R: two roots of a step coincide (a fold of the arm or the wrist)
};

/// A one-line English explanation of the reason.
[[nodiscard]] const char* reach_reason_text(ReachReason r) noexcept;

}  // namespace cgakin
