// The conformal geometric control step of section 10.3 (eqs 170-172) on the
// paper's 5-DOF arm: move the gripper circle z_h towards the grasping circle z_t
// by an incremental motor, then take the arm there by Arm5 inverse kinematics.
//
// Step (given z_h, z_t, the current joints q):
//   1. the error motor (162-169, error_motor.hpp): d, the unit direction u of l_T,
//      theta and the oriented rotation axis l_r through c_h;
//   2. increments Delta theta = min(rotation_gain theta, max_rotation_step),
//      Delta d = min(translation_gain d, max_translation_step);
//   3. (170) R = exp(-1/2 Delta theta l_r); (171) T = translator(Delta d u);
//      (172) z_h' = T R z_h ~R ~T;
//   4. the gripper pose of z_h': tool point c_h' and tool direction n_h' (the axis of
//      the circle; the roll about it is free, the circle does not see it), solved by
//      Arm5::ik_direction; the branch within the limits nearest to q is taken.
//      If no branch within the limits reaches z_h', the increments are halved (up to
//      max_halvings times) before the step reports `unreachable`.  They are halved too
//      while the nearest branch moves a joint by more than max_joint_step (near the wrist
//      singularity theta_5 = 0 the roll theta_4 swings fast; a branch that leaves the
//      limits forces another branch); a jump that persists at the shortest step is taken
//      and flagged as a `reconfiguration`.
// Printed (171) T = 1 + 1/2 Delta d l_t einf multiplies by the line l_t (a bivector)
// and has the sign that moves by -Delta d: the translator by the direction u of l_T
// is used (docs/paper-errata.md).
//
// Gains (the paper gives none).  rotation_gain = translation_gain = 0.5: with exact
// kinematics the error halves each step, monotonically (no overshoot for a gain <= 1),
// and a single noisy circle estimate moves the arm by only half its error.  The caps
// 0.25 rad and 0.1 (d1 + d2 + d3) per step keep the motion between two images small
// (the gripper stays in view, and the nearest IK branch stays on the same branch).
// Convergence: |c_t - c_h| <= tol_distance_rel (d1 + d2 + d3) and theta <= tol_angle
// (defaults 1e-6 of the arm's length and 1e-6 rad).  Without shortened steps, from a
// distance D and an angle Theta the step count is at most max(ceil(D / cap_d),
// ceil(Theta / cap_theta)) + log2(max(cap_d / tol_d, cap_theta / tol_theta)) + 1 (linear
// while capped, then halving): D <= 2 (d1 + d2 + d3) and Theta <= pi give 20 + 18 + 1 = 39.
// Steps shortened for reach or for max_joint_step add to it; the tests bound the whole
// loop by 60 steps (grasp targets in front of the arm, random starts).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <Eigen/Core>
#include <array>
#include <vector>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/control/error_motor.hpp"
#include "cgakin/control/grasp.hpp"
#include "cgakin/ik/arm5.hpp"

namespace cgakin {

/// Gains, caps and tolerances of the grasp controller (see the header comment).
struct GraspGains {
  double rotation_gain = 0.5;             ///< Delta theta = rotation_gain theta (170)
  double translation_gain = 0.5;          ///< Delta d = translation_gain d (171)
  double max_rotation_step = 0.25;        ///< rad per step
  double max_translation_step_rel = 0.1;  ///< per step, times d1 + d2 + d3
  double tol_distance_rel = 1e-6;         ///< converged: |c_t - c_h| <= this (d1 + d2 + d3)
  double tol_angle = 1e-6;                ///< converged: theta <= this (rad)
  int max_halvings = 6;                   ///< step shortening when z_h' is out of reach
  double max_joint_step = 0.5;            ///< rad: a larger joint jump shortens the step too
};

/// What a step did.
enum class GraspStatus : int {
  moving = 0,     ///< a step towards z_t was taken
  converged = 1,  ///< the circles coincide within the tolerances: no motion
  unreachable = 2 ///< no branch within the limits reaches even the shortest step: no motion
};
[[nodiscard]] const char* grasp_status_name(GraspStatus s) noexcept;

/// The result of one control step.
struct GraspStep {
  GraspStatus status = GraspStatus::moving;
  ErrorMotor error;                ///< (162-169) between the given z_h and z_t
  double delta_theta = 0.0;        ///< the rotation increment used (170)
  double delta_d = 0.0;            ///< the translation increment used (171)
  int halvings = 0;                ///< how often the increments were halved
  Multivector z_h_next;            ///< (172) the new gripper circle (= z_h if not moving)
  CircleFrame next;                ///< its centre and axis: the commanded tool point and direction
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  ///< fk(q): the gripper pose reached
  std::array<double, 5> q{};       ///< the joint angles (the nearest branch; = q_current if not moving)
  unsigned branch = 0;             ///< its Arm5 branch bits
  double joint_step = 0.0;         ///< max_i |q_i - q_current_i|
  bool reconfiguration = false;    ///< joint_step > max_joint_step even for the shortest step
  double distance_after = 0.0;     ///< |c_t - c_h'|
  double angle_after = 0.0;        ///< angle between n_h' and n_t
};

/// A closed loop run in pure geometry (FK -> gripper circle -> step -> IK).
struct GraspRun {
  GraspStatus status = GraspStatus::moving;  ///< converged, unreachable, or moving (step bound hit)
  std::vector<GraspStep> steps;              ///< every step taken (the last one converged or failed)
  std::array<double, 5> q{};                 ///< final joints
};

/// Grasp control on an Arm5 (holds a copy of the arm).
class GraspController {
 public:
  /// Throws std::invalid_argument for gains outside (0, 1], non-positive caps or tolerances.
  explicit GraspController(const Arm5& arm, GraspGains gains = {});

  /// The controller's copy of the arm.
  const Arm5& arm() const noexcept { return arm_; }
  /// The gains, caps and tolerances.
  const GraspGains& gains() const noexcept { return gains_; }
  /// The absolute distance tolerance and translation cap (gains times d1 + d2 + d3).
  double tol_distance() const noexcept { return tol_distance_; }
  double max_translation_step() const noexcept { return max_translation_; }

  /// One step of eqs 170-172 and the IK (see the header comment).  z_h, z_t IPNS circles.
  [[nodiscard]] GraspStep step(const Multivector& z_h, const Multivector& z_t, const std::array<double, 5>& q_current) const;
  /// True if the error is within the tolerances.
  [[nodiscard]] bool converged(const ErrorMotor& e) const noexcept {
    return e.distance <= tol_distance_ && e.angle <= gains_.tol_angle;
  }
  /// The gripper circle at q: centre the tool point p_t, radius rho, built by
  /// gripper_circle from the markers p_h = p_t, a = p_t + rho x, b = p_t + rho y of the
  /// gripper frame of fk (so its axis is the tool direction z).
  [[nodiscard]] GripperCircle gripper_circle_at(const std::array<double, 5>& q, double rho) const;
  /// Run the loop from q0 until converged, unreachable, or max_steps steps.
  [[nodiscard]] GraspRun run(const Multivector& z_t, const std::array<double, 5>& q0, double rho, int max_steps = 60) const;

 private:
  Arm5 arm_;
  GraspGains gains_;
  double tol_distance_, max_translation_;
};

}  // namespace cgakin
