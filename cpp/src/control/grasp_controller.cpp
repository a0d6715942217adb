// The grasp control step (eqs 170-172); see grasp_controller.hpp.
#include "cgakin/control/grasp_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "arm5_calls.hpp"

namespace cgakin {

const char* grasp_status_name(GraspStatus s) noexcept {
  switch (s) {
    case GraspStatus::moving: return "moving";
    case GraspStatus::converged: return "converged";
    case GraspStatus::unreachable: return "unreachable";
  }
  return "unknown";
}

namespace {

// (170) R = exp(-1/2 dtheta l_r), l_r through c_h along n_h x n_t; (171) T = translator(dd u),
// u the direction of l_T (printed: 1 + 1/2 dd l_t einf); (172) z_h' = T R z_h ~R ~T.
Multivector incremental_circle(const ErrorMotor& e, const Bivector& z_h, double dtheta, double dd) {
  Motor R = Motor::identity();
  if (dtheta > 0) {
    const Eigen::Vector3d m = e.center_h.cross(e.rotation_direction);
    LineBivector L;
    L.c = {e.rotation_direction[2], -e.rotation_direction[1], e.rotation_direction[0], m[0], m[1], m[2]};
    R = motor_exp(L, dtheta);
  }
  const Eigen::Vector3d t = dd * e.translation_direction;
  Motor T;
  T.c = {1, 0, 0, 0, -0.5 * t[0], -0.5 * t[1], -0.5 * t[2], 0};
  return apply(T * R, z_h).to_multivector();
}

void require_positive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("GraspController: ") + what + " must be finite and > 0, got " +
                                std::to_string(v));
}

}  // namespace

GraspController::GraspController(const Arm5& arm, GraspGains gains) : arm_(arm), gains_(gains) {
  for (double g : {gains.rotation_gain, gains.translation_gain})
    if (!(g > 0 && g <= 1))
      throw std::invalid_argument("GraspController: gains must lie in (0, 1], got " + std::to_string(g));
  require_positive(gains.max_rotation_step, "max_rotation_step");
  require_positive(gains.max_translation_step_rel, "max_translation_step_rel");
  require_positive(gains.tol_distance_rel, "tol_distance_rel");
  require_positive(gains.tol_angle, "tol_angle");
  require_positive(gains.max_joint_step, "max_joint_step");
  if (gains.max_halvings < 0) throw std::invalid_argument("GraspController: max_halvings must be >= 0");
  const double length = arm.d1() + arm.d2() + arm.d3();
  tol_distance_ = gains.tol_distance_rel * length;
  max_translation_ = gains.max_translation_step_rel * length;
}

GraspStep GraspController::step(const Multivector& z_h, const Multivector& z_t, const std::array<double, 5>& q_current) const {
  for (double v : q_current)
    if (!std::isfinite(v)) throw std::invalid_argument("GraspController::step: q_current contains NaN or infinity");
  GraspStep s;
  const CircleFrame fh = circle_frame(z_h), ft = circle_frame(z_t);
  s.error = error_motor(fh, ft);
  s.q = q_current;
  s.z_h_next = z_h;
  s.next = fh;
  s.distance_after = s.error.distance;
  s.angle_after = s.error.angle;
  s.pose = detail::arm5_fk(arm_, q_current);
  if (converged(s.error)) {
    s.status = GraspStatus::converged;
    return s;
  }
  const ErrorMotor& e = s.error;
  double dtheta = std::min(gains_.rotation_gain * e.angle, gains_.max_rotation_step);
  double dd = std::min(gains_.translation_gain * e.distance, max_translation_);
  if (e.axes == AxisRelation::parallel) dtheta = 0.0;
  if (e.centers_coincide) dd = 0.0;
  const Bivector zb = Bivector::from_multivector(z_h);
  Arm5Result r;
  bool found = false;
  for (int h = 0; h <= gains_.max_halvings; ++h, dtheta *= 0.5, dd *= 0.5) {
    const Multivector z_next = incremental_circle(e, zb, dtheta, dd);  // (170)-(172)
    const CircleFrame fn = circle_frame(z_next);
    detail::arm5_ik_tool_line(arm_, fn.center, fn.normal, r);
    const int k = detail::nearest_branch(r, q_current);
    if (k < 0) continue;
    found = true;
    s.status = GraspStatus::moving;
    s.delta_theta = dtheta;
    s.delta_d = dd;
    s.halvings = h;
    s.z_h_next = z_next;
    s.next = fn;
    for (int i = 0; i < 5; ++i) s.q[i] = r.q[k][i];
    s.branch = r.branch[k];
    s.joint_step = 0.0;
    for (int i = 0; i < 5; ++i) s.joint_step = std::max(s.joint_step, std::abs(s.q[i] - q_current[i]));
    // A joint jump larger than max_joint_step (near the wrist singularity theta_5 = 0, or a
    // branch leaving the limits) shortens the step; if it persists it is a reconfiguration.
    if (s.joint_step <= gains_.max_joint_step) break;
  }
  if (!found) {
    s.status = GraspStatus::unreachable;
    s.halvings = gains_.max_halvings;
    return s;
  }
  s.reconfiguration = s.joint_step > gains_.max_joint_step;
  s.pose = detail::arm5_fk(arm_, s.q);
  s.distance_after = (ft.center - s.next.center).norm();
  s.angle_after = std::atan2(s.next.normal.cross(ft.normal).norm(), s.next.normal.dot(ft.normal));
  return s;
}

GripperCircle GraspController::gripper_circle_at(const std::array<double, 5>& q, double rho) const {
  const Eigen::Matrix4d T = detail::arm5_fk(arm_, q);
  const Eigen::Vector3d p = T.block<3, 1>(0, 3), x = T.block<3, 1>(0, 0), y = T.block<3, 1>(0, 1);
  return gripper_circle(p, p + rho * x, p + rho * y, rho);  // axis x x y = z, the tool direction
}

GraspRun GraspController::run(const Multivector& z_t, const std::array<double, 5>& q0, double rho, int max_steps) const {
  GraspRun out;
  out.q = q0;
  for (int k = 0; k < max_steps; ++k) {
    const GripperCircle g = gripper_circle_at(out.q, rho);
    out.steps.push_back(step(g.z_h, z_t, out.q));
    const GraspStep& s = out.steps.back();
    out.q = s.q;
    if (s.status != GraspStatus::moving) {
      out.status = s.status;
      return out;
    }
  }
  out.status = GraspStatus::moving;
  return out;
}

}  // namespace cgakin
