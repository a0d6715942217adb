// Names and explanations of the reachability verdicts (cgakin/ik/reachability.hpp).
#include "cgakin/ik/reachability.hpp"

namespace cgakin {

const char* reach_name(Reach r) noexcept {
  switch (r) {
    case Reach::unreachable: return "unreachable";
    case Reach::tangent: return "tangent";
    case Reach::circle: return "circle";
    case Reach::sphere: return "sphere";
    case Reach::singular_base_axis: return "singular_base_axis";
    case Reach::finite: return "finite";
    case Reach::singular: return "singular";
  }
  return "?";
}

const char* reach_reason_text(ReachReason r) noexcept {
  switch (r) {
    case ReachReason::none: return "";
    case ReachReason::beyond_outer_sphere:
      return "S_t = p_t - 1/2 d3^2 einf does not meet the workspace of p2: p_t is beyond the outer sphere S_e = p0 - 1/2 (d1+d2)^2 einf";
    case ReachReason::inside_inner_hole:
      return "S_t lies inside the inner sphere of radius |d1-d2| around p0: p_t is in the workspace's inner hole";
    case ReachReason::encloses_workspace:
      return "S_t encloses the whole workspace of p2 (p_t is closer to every wrist point than d3)";
    case ReachReason::direction_not_reachable:
      return "the position is reachable, but not with this tool direction: |p2 - p0| is outside [|d1-d2|, d1+d2] for both shoulders";
    case ReachReason::orientation_not_reachable:
      return "p_t is reachable along l_t, but no branch has the requested gripper plane (a 5-DOF arm needs l_2 to meet the normal j_z of pi_t)";
    case ReachReason::touches_outer_sphere: return "S_t is tangent to the outer sphere S_e: a single wrist point (Fig. 14b)";
    case ReachReason::touches_inner_sphere: return "S_t is tangent to the inner sphere |x - p0| = |d1-d2|: a single wrist point";
    case ReachReason::meets_outer_sphere:
      return "S_t cuts the boundary of the workspace of p2: the wrist points form a circle-bounded cap z_s = S_e ^ S_t (Fig. 14a)";
    case ReachReason::inside_shell:
      return "S_t lies inside S_e and outside the inner sphere: every point of S_t is a wrist point (Fig. 15a)";
    case ReachReason::target_on_base_axis:
      return "p_t lies on the base axis l_y, so pi_1 = l_y ^ p_t is undefined; the default uses theta_1 = 0 (pi_1 = xy-plane)";
    case ReachReason::wrist_on_base_axis:
      return "p2 lies on the base axis l_y, so pi_1 = l_y ^ p2 (81) is undefined; theta_1 is taken so that pi_1 contains l_t (theta_1 = 0 if l_t is vertical); with a gripper plane, "
             "theta_1 is solved per elbow so that the wrist axis lies in that plane (a tilted tool), or pi_1 contains its normal (a vertical tool)";
    case ReachReason::behind_or_inside_sphere:
      return "the target lies within d2 of the tilt centre p1: no line through p_t is tangent to S_1, the cameras cannot fixate it";
    case ReachReason::fixates_target:
      return "S_1 ^ S_2 is the circle of camera centres that see p_t at right angles to l_2; pi_1 cuts it in the two points P_p2 (116)";
    case ReachReason::theta1_free:
      return "theta_1 is free: p_t lies on the base axis l_y and the request is symmetric about l_y (position only, or the tool "
             "direction / gripper-plane normal parallel to l_y), so every rotation of a solution about l_y is a solution; "
             "returned: every branch of the representative theta_1 = 0 (pi_1 = xy-plane)";
    case ReachReason::wrist_inside_shoulder_cylinder:
      return "the wrist point lies inside the cylinder of the shoulder offset around the base axis (radius |d4| of "
             "a UR arm, |b| of an OPW arm): no plane of the offset passes through it (the point pair of theta_1 is "
             "imaginary)";
    case ReachReason::touches_shoulder_cylinder:
      return "the wrist point lies on the cylinder of the shoulder offset around the base axis: the two shoulders coincide";
    case ReachReason::elbow_beyond_reach:
      return "the spheres of radii |a2| and |a3| around joints 2 and 4 do not meet in the arm plane: the elbow cannot "
             "reach (no shoulder and wrist gives a real point pair)";
    case ReachReason::arm_stretched:
      return "the spheres around joints 2 and 4 touch: the arm is stretched or folded, the two elbows coincide";
    case ReachReason::wrist_free_theta6:
      return "sin theta_5 = 0: axis 6 is parallel to axes 2-4, so theta_6 and theta_2 + theta_3 + theta_4 share one "
             "rotation; theta_6 is free, the representative theta_6 = 0 is returned";
    case ReachReason::wrist_axes_coincide:
      return "sin theta_5 = 0: axes 4 and 6 of the spherical wrist coincide, so theta_4 + theta_6 is fixed and "
             "theta_4 is free; the representative theta_4 = 0 is returned";
    case ReachReason::wrist_centre_on_base_axis:
      return "the wrist centre lies on axis 1 (no lateral offset b): theta_1 is free, every rotation of a solution "
             "about axis 1 is a solution; the representative theta_1 = 0 is returned";
    case ReachReason::elbow_spheres_apart:
      return "the shoulder sphere (radius d_se around S) and the wrist sphere (radius d_ew around the wrist centre) "
             "do not meet: the wrist centre is beyond the arm's reach or too close to the shoulder, no elbow circle";
    case ReachReason::shoulder_axes_coincide:
      return "sin q2 = 0: the elbow lies on axis 1, so axes 1 and 3 coincide and q1 + q3 is fixed; q1 is free, the "
             "representative q1 = 0 is returned";
    case ReachReason::elbow_straight:
      return "sin q4 = 0: the shoulder and wrist spheres touch, the elbow circle is a point (every arm angle is the "
             "same arm), axes 3 and 5 coincide and q3 is free; the representative q3 = 0 is returned";
    case ReachReason::wrist_axes_coincide_7:
      return "sin q6 = 0: axes 5 and 7 of the spherical wrist coincide, so q5 + q7 is fixed and q5 is free; the "
             "representative q5 = 0 is returned";
    case ReachReason::arm_angle_reference_from_x:
      return "the wrist centre lies on axis 1, so the vertical plane through the shoulder and the wrist centre is "
             "undefined; the arm angle is measured from the base x axis instead (the answers are regular)";
    case ReachReason::sw_position_unreachable:
      return "joints 1-3 cannot place the wrist centre: the circle it sweeps about axis 3 misses the sphere about "
             "the shoulder point (or the cylinder about axis 2) through the target's wrist centre";
    case ReachReason::sw_orientation_unreachable:
      return "the wrist centre is placed, but the cones of axes 4 and 5 cannot carry axis 6 onto the target's "
             "direction (a wrist whose axes are not at right angles)";
    case ReachReason::sw_roots_coincide:
      return "two roots of a step coincide: the arm or the wrist is at a fold, the two branches there are one";
  }
  return "?";
}

}  // namespace cgakin
