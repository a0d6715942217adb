// Exact linearization of the stereo head (sections 9.2-9.4, eqs 130-148);
// see cgakin/control/pan_tilt_controller.hpp.
#include "cgakin/control/pan_tilt_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/control/wedge.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/numeric/angles.hpp"

namespace cgakin {

const char* to_string(ControlStatus s) noexcept {
  switch (s) {
    case ControlStatus::tracking: return "tracking";
    case ControlStatus::saturated: return "saturated";
    case ControlStatus::singular: return "singular";
    case ControlStatus::no_target: return "no_target";
    case ControlStatus::turning: return "turning";
    case ControlStatus::no_direction: return "no_direction";
    case ControlStatus::searching: return "searching";
  }
  return "unknown";
}

namespace {

void check_step_input(const double* q, int n, const Eigen::Vector3d* target, double dt, const char* who,
                      const Eigen::Vector3d* target_velocity) {
  // messages are built only on failure: the check is on the hot path
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(q[i]))
      throw std::invalid_argument(std::string(who) + ": q contains NaN or infinity (entry " + std::to_string(i) + ")");
  if (target && !target->allFinite())
    throw std::invalid_argument(std::string(who) + ": the target contains NaN or infinity");
  if (target_velocity && !target_velocity->allFinite())
    throw std::invalid_argument(std::string(who) + ": the target velocity contains NaN or infinity");
  if (!std::isfinite(dt) || !(dt > 0))
    throw std::invalid_argument(std::string(who) + ": dt must be a finite time > 0, got " + std::to_string(dt));
}

}  // namespace

Eigen::Vector3d damped_solve3(const Eigen::Vector3d& j1, const Eigen::Vector3d& j2, const Eigen::Vector3d& j3,
                              const Eigen::Vector3d& V, double lambda_max, double h0, double& h,
                              double& lambda) noexcept {
  const double det = wedge(j1, j2, j3);  // j1 ^ j2 ^ j3 = det(J) I_e (137)
  const double a23 = std::sqrt(wedge(j2, j3).norm2());
  h = a23 > 0 ? std::abs(det) / a23 : 0.0;  // height of j1 over span(j2, j3)
  lambda = damping_of(h, lambda_max, h0);
  if (lambda == 0.0 && det != 0.0) return cramer_solve(j1, j2, j3, V, det);  // (137)
  // Damped least squares: (J^T J + lambda^2 I) U = J^T V, by Cramer's rule on its columns.
  const double l2 = lambda * lambda;
  const double g11 = j1.dot(j1) + l2, g22 = j2.dot(j2) + l2, g33 = j3.dot(j3) + l2;
  const double g12 = j1.dot(j2), g13 = j1.dot(j3), g23 = j2.dot(j3);
  const Eigen::Vector3d a1(g11, g12, g13), a2(g12, g22, g23), a3(g13, g23, g33);
  const Eigen::Vector3d b(j1.dot(V), j2.dot(V), j3.dot(V));
  const double detA = wedge(a1, a2, a3);
  if (!(detA > 0)) return Eigen::Vector3d::Zero();  // exactly singular and undamped: hold
  return cramer_solve(a1, a2, a3, b, detA);
}

Eigen::Vector2d damped_solve2(const Eigen::Vector3d& j1, const Eigen::Vector3d& j2, const Eigen::Vector3d& V,
                              double lambda_max, double h0, double& h, double& lambda) noexcept {
  const Bivector3 B = wedge(j1, j2);
  const double area2 = B.norm2(), n2 = j2.norm();
  h = n2 > 0 ? std::sqrt(area2) / n2 : 0.0;  // height of j1 over j2
  lambda = damping_of(h, lambda_max, h0);
  if (lambda == 0.0 && area2 > 0.0) return pinv2_apply(j1, j2, V);  // (148)
  // (J^T J + lambda^2 I)^-1 J^T V: the determinant |j1 ^ j2|^2 + lambda^2 (|j1|^2 + |j2|^2) + lambda^4 (141-144 damped).
  const double l2 = lambda * lambda;
  const double g11 = j1.dot(j1) + l2, g22 = j2.dot(j2) + l2, g12 = j1.dot(j2);
  const double detG = area2 + l2 * (j1.dot(j1) + j2.dot(j2)) + l2 * l2;
  if (!(detG > 0)) return Eigen::Vector2d::Zero();
  const double b1 = j1.dot(V), b2 = j2.dot(V);
  return {(g22 * b1 - g12 * b2) / detG, (g11 * b2 - g12 * b1) / detG};
}

PanTiltController::PanTiltController(StereoHead head, PanTiltControllerOptions options)
    : head_(std::move(head)), opt_(options) {
  const double s = head_.size();
  if (std::isnan(opt_.damping)) opt_.damping = 0.15 * s;
  if (std::isnan(opt_.singular_threshold)) opt_.singular_threshold = opt_.damping;
  if (std::isnan(opt_.min_depth)) opt_.min_depth = 0.15 * s;
  if (!std::isfinite(opt_.gain) || !(opt_.gain > 0))
    throw std::invalid_argument("PanTiltController: gain must be finite and > 0, got " + std::to_string(opt_.gain));
  for (int i = 0; i < 3; ++i)
    if (std::isnan(opt_.max_rate[i]) || !(opt_.max_rate[i] > 0))
      throw std::invalid_argument("PanTiltController: max_rate[" + std::to_string(i) + "] must be > 0, got " +
                                  std::to_string(opt_.max_rate[i]));
  if (!std::isfinite(opt_.damping) || opt_.damping < 0)
    throw std::invalid_argument("PanTiltController: damping must be finite and >= 0, got " + std::to_string(opt_.damping));
  if (!std::isfinite(opt_.singular_threshold) || opt_.singular_threshold < 0)
    throw std::invalid_argument("PanTiltController: singular_threshold must be finite and >= 0, got " +
                                std::to_string(opt_.singular_threshold));
  if (std::isnan(opt_.min_depth) || std::isnan(opt_.max_depth) || !(opt_.min_depth <= opt_.max_depth))
    throw std::invalid_argument("PanTiltController: expected min_depth <= max_depth, got " +
                                std::to_string(opt_.min_depth) + ", " + std::to_string(opt_.max_depth));
  if (!(opt_.turn_angle > 0 && opt_.turn_angle <= pi))
    throw std::invalid_argument("PanTiltController: turn_angle must be an angle in (0, pi] rad, got " +
                                std::to_string(opt_.turn_angle));
}

void limit_rates(const double* q, int n, double dt, const double* max_rate, const double* lower, const double* upper,
                 double* rates, bool& saturated, bool& limited) noexcept {
  double scale = 1.0;
  for (int i = 0; i < n; ++i) {
    const double a = std::abs(rates[i]);
    if (a > max_rate[i]) scale = std::min(scale, max_rate[i] / a);
  }
  if (scale < 1.0) {
    for (int i = 0; i < n; ++i) rates[i] *= scale;  // keeps the direction of U
    saturated = true;
  }
  for (int i = 0; i < n; ++i) {
    // the Euler step q + u dt stays within [lower, upper]; beyond a limit, only back
    const double umax = std::max(0.0, (upper[i] - q[i]) / dt), umin = std::min(0.0, (lower[i] - q[i]) / dt);
    const double u = std::clamp(rates[i], umin, umax);
    if (u != rates[i]) {
      rates[i] = u;
      limited = true;
    }
  }
}

void PanTiltController::limit(const double* q, int n, double dt, ControlResult& r) const noexcept {
  const auto& lo = head_.pan_tilt().lower();
  const auto& hi = head_.pan_tilt().upper();
  const double lower[3] = {lo[0], lo[1], opt_.min_depth}, upper[3] = {hi[0], hi[1], opt_.max_depth};
  limit_rates(q, n, dt, opt_.max_rate.data(), lower, upper, r.rates.data(), r.saturated, r.limited);
}

bool PanTiltController::turn(const double* q, int n, const Eigen::Vector3d& target, const Eigen::Vector3d& o,
                             const Eigen::Vector3d& z, double dt, ControlResult& r) const {
  const Eigen::Vector3d d = target - o;
  const double dist = d.norm(), size = head_.size();
  const auto hold = [&r] {
    r.rates.setZero();
    r.status = ControlStatus::no_direction;
    return true;
  };
  if (!(dist > 1e-9 * size)) return hold();  // the target at the cameras' centre: no direction
  // Within d2 of the tilt centre p1 no optical axis passes through the target (the tangent
  // length d3 of (115) would be imaginary; on S_1 itself it is 0: the target would be the centre).
  const PanTilt& pt = head_.pan_tilt();
  const double D2 = (target - Eigen::Vector3d(0, pt.h(), 0)).squaredNorm();
  if (!(D2 > pt.d2() * pt.d2() * (1.0 + 1e-9))) return hold();
  r.off_axis = std::atan2(z.cross(d).norm(), z.dot(d));
  if (!(r.off_axis > opt_.turn_angle)) return false;  // the linearized law takes over
  // The fixating joints by spheres (114-118): the branch nearest to q, within the limits if one is.
  PanTiltResult ik;
  pt.ik(target, ik);
  if (ik.count == 0) return hold();  // a guard: the check above already excludes it
  // The pan goal: the equivalent p* + 2 pi j within the pan limits nearest to q (a straight
  // path between two points within the limits stays within them), else the shorter way round.
  const auto pan_goal = [&](double p) {
    double goal = q[0] + numeric::wrap_angle(p - q[0]);
    bool inside = false;
    for (int j = -2; j <= 2; ++j) {
      const double c = p + 2.0 * pi * j;
      if (c < pt.lower()[0] || c > pt.upper()[0]) continue;
      if (!inside || std::abs(c - q[0]) < std::abs(goal - q[0])) goal = c;
      inside = true;
    }
    return goal;
  };
  double goal[2] = {0, 0}, best_cost = std::numeric_limits<double>::infinity();
  for (int b = 0; b < ik.count; ++b) {
    const double pan = pan_goal(ik.q[b][0]);
    const double cost = std::abs(pan - q[0]) + std::abs(ik.q[b][1] - q[1]) +
                        (ik.within_limits[b] ? 0.0 : 4.0 * pi);  // prefer a branch within the limits
    if (cost < best_cost) best_cost = cost, goal[0] = pan, goal[1] = ik.q[b][1];
  }
  const double k = opt_.gain;
  r.rates[0] = k * (goal[0] - q[0]);
  r.rates[1] = k * (goal[1] - q[1]);
  if (n == 3) {
    // the tangent length d3 of (115): the target's depth on the fixating optical axis
    r.rates[2] = k * (std::sqrt(D2 - pt.d2() * pt.d2()) - q[2]);
  }
  limit(q, n, dt, r);
  r.status = ControlStatus::turning;
  return true;
}

namespace {
ControlStatus status_of(const ControlResult& r) noexcept {
  if (r.damping > 0 || r.singularity == 0.0) return ControlStatus::singular;
  if (r.saturated || r.limited) return ControlStatus::saturated;
  return ControlStatus::tracking;
}
}  // namespace

ControlResult PanTiltController::step(const double q[3], const Eigen::Vector3d* target, double dt,
                                      const Eigen::Vector3d* target_velocity) const {
  check_step_input(q, 3, target, dt, "PanTiltController.step", target_velocity);
  ControlResult r;
  r.dof = 3;
  r.depth = q[2];
  Eigen::Matrix3d J;
  head_.fixation_jacobian(q, r.fixation, J);  // x'_p (128), j_i (134-136)
  if (!target) {
    r.status = ControlStatus::no_target;  // hold
    return r;
  }
  r.error = r.fixation - *target;  // e = e_inf . (x'_p ^ x_t) = x'_p - x_t (132, corrected)
  // The depth column j3 is the optical axis z (the unit velocity along the line at infinity
  // L'_3), so the cameras' centre is x'_p - depth z: no second forward kinematics.
  const Eigen::Vector3d z = J.col(2);
  if (turn(q, 3, *target, r.fixation - q[2] * z, z, dt, r)) return r;  // far off the optical axis
  Eigen::Vector3d V = -opt_.gain * r.error;  // (132)
  if (target_velocity) V += *target_velocity;  // feed-forward: edot = -k e for a target at constant velocity
  // U = J^-1 V (133, 137).  The depth column (unitless) is scaled by the head's size l so that
  // every column is a length and the damping does not depend on the unit: J_s = J diag(1, 1, l),
  // U = diag(1, 1, l) U_s.  Undamped, this is the same U.
  const double l = head_.size();
  r.rates = damped_solve3(J.col(0), J.col(1), l * J.col(2), V, opt_.damping, opt_.singular_threshold,
                          r.singularity, r.damping);
  r.rates[2] *= l;
  limit(q, 3, dt, r);
  r.status = status_of(r);
  return r;
}

ControlResult PanTiltController::step2(const double q[2], const Eigen::Vector3d* target, double dt,
                                       const Eigen::Vector3d* target_velocity) const {
  check_step_input(q, 2, target, dt, "PanTiltController.step", target_velocity);
  ControlResult r;
  r.dof = 2;
  if (!target) {
    r.status = ControlStatus::no_target;
    return r;
  }
  // The fixation point at the target's depth along the optical axis.
  const Motor M = tip_motor_unchecked(head_.chain(), q);
  double R[9], o[3];
  kin::motor_rotation(M, R);
  motor_translation(M, o);
  const Eigen::Vector3d z(R[2], R[5], R[8]);
  const double depth = std::clamp((*target - Eigen::Vector3d(o[0], o[1], o[2])).dot(z), opt_.min_depth, opt_.max_depth);
  r.depth = depth;
  const double q3[3] = {q[0], q[1], depth};
  Eigen::Matrix3d J;
  head_.fixation_jacobian(q3, r.fixation, J);
  r.error = r.fixation - *target;
  if (turn(q, 2, *target, Eigen::Vector3d(o[0], o[1], o[2]), z, dt, r)) return r;  // far off the optical axis
  Eigen::Vector3d V = -opt_.gain * r.error;
  if (target_velocity) V += *target_velocity;  // the same feed-forward, projected by the least squares
  const Eigen::Vector2d U = damped_solve2(J.col(0), J.col(1), V, opt_.damping, opt_.singular_threshold,
                                          r.singularity, r.damping);  // U = J^+ V (148)
  r.rates = Eigen::Vector3d(U[0], U[1], 0.0);
  limit(q, 2, dt, r);
  r.status = status_of(r);
  return r;
}

}  // namespace cgakin
