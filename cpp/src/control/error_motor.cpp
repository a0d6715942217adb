// The error motor of section 10.3; see error_motor.hpp.
#include "cgakin/control/error_motor.hpp"

#include <cmath>

#include "cgakin/geometry/entities.hpp"
#include "cgakin/geometry/incidence.hpp"
#include "cgakin/geometry/versors.hpp"

namespace cgakin {

const char* axis_relation_name(AxisRelation r) noexcept {
  switch (r) {
    case AxisRelation::general: return "general";
    case AxisRelation::parallel: return "parallel";
    case AxisRelation::antiparallel: return "antiparallel";
  }
  return "unknown";
}

namespace {

// exp(-theta/2 L) for the unit line through p along unit u (motor.hpp, entities.hpp line()).
Motor motor_about(const Eigen::Vector3d& p, const Eigen::Vector3d& u, double theta) noexcept {
  const Eigen::Vector3d m = p.cross(u);
  LineBivector L;
  L.c = {u[2], -u[1], u[0], m[0], m[1], m[2]};
  return motor_exp(L, theta);
}

Motor translator_by(const Eigen::Vector3d& t) noexcept {
  Motor T;
  T.c = {1, 0, 0, 0, -0.5 * t[0], -0.5 * t[1], -0.5 * t[2], 0};  // 1 - 1/2 t einf (eq 53 as intended)
  return T;
}

}  // namespace

ErrorMotor error_motor(const CircleFrame& h, const CircleFrame& t, ErrorMotorTolerance tol) {
  ErrorMotor e;
  e.center_h = h.center;
  e.center_t = t.center;
  const Eigen::Vector3d dc = t.center - h.center;
  e.distance = dc.norm();  // (164): d = |l_T*|
  e.centers_coincide = e.distance <= tol.center * (1.0 + h.center.norm() + t.center.norm());
  if (!e.centers_coincide) e.translation_direction = dc / e.distance;
  e.axis_h = h.normal;
  e.axis_t = t.normal;
  const Eigen::Vector3d cr = h.normal.cross(t.normal);
  const double s = cr.norm(), c = h.normal.dot(t.normal);
  e.angle = std::atan2(s, c);  // (169), unsigned; accurate at small angles
  if (e.angle <= tol.angle) {
    e.axes = AxisRelation::parallel;  // (167) pi_th = 0: no rotation needed
    e.rotation_direction = h.normal;
  } else if (e.angle >= M_PI - tol.angle) {
    e.axes = AxisRelation::antiparallel;  // (167) pi_th = 0: pick an axis normal to n_h
    Eigen::Vector3d u = e.centers_coincide ? Eigen::Vector3d::Zero() : Eigen::Vector3d(h.normal.cross(dc));
    if (!(u.norm() > 1e-9 * e.distance) || e.centers_coincide) {
      u = h.normal.cross(Eigen::Vector3d::UnitX());
      if (u.norm() < 0.5) u = h.normal.cross(Eigen::Vector3d::UnitY());
    }
    e.rotation_direction = u.normalized();
  } else {
    e.rotation_direction = cr / s;  // (168) oriented along n_h x n_t
  }
  e.rotation = e.axes == AxisRelation::parallel ? Motor::identity()
                                                : motor_about(h.center, e.rotation_direction, e.angle);
  e.motor = translator_by(dc) * e.rotation;
  return e;
}

ErrorMotor error_motor(const Multivector& z_h, const Multivector& z_t, Form form, ErrorMotorTolerance tol) {
  return error_motor(circle_frame(z_h, form), circle_frame(z_t, form), tol);
}

ErrorMotorConstruction error_motor_construction(const Multivector& z_h, const Multivector& z_t) {
  using basis::einf;
  ErrorMotorConstruction k;
  k.s_h = sphere_of(to_opns(z_h), Form::opns);  // (162) z_h* / (z_h* ^ einf)
  k.s_t = sphere_of(to_opns(z_t), Form::opns);  // (163)
  k.l_T_opns = k.s_h ^ k.s_t ^ einf;            // (164)
  k.d = k.l_T_opns.norm();
  k.l_h_opns = z_h ^ einf;                      // (165), IPNS circle
  k.l_t_opns = z_t ^ einf;                      // (166)
  k.pi_th_opns = k.l_t_opns ^ (k.l_h_opns * basis::E);  // (167)
  k.l_r_opns = k.s_h ^ to_ipns(k.pi_th_opns) ^ einf;     // (168)
  k.cos_theta = (k.l_t_opns | k.l_h_opns).scalar() / (k.l_t_opns.norm() * k.l_h_opns.norm());  // (169)
  return k;
}

}  // namespace cgakin
