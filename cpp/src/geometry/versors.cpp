// Versors of section 4; see versors.hpp.
#include "cgakin/geometry/versors.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/geometry/decompose.hpp"
#include "cgakin/geometry/entities.hpp"

namespace cgakin {
namespace {

Decomposition expect_line(const Multivector& L, const char* fn) {
  const Decomposition d = decompose(L, Form::ipns);
  if (d.kind != Kind::line) throw std::invalid_argument(std::string(fn) + ": expected a line, got a " + kind_name(d.kind));
  return d;
}

void check_finite(double v, const char* fn, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(fn) + ": " + what + " is not finite");
}

}  // namespace

Multivector reflection(const Multivector& pi) {
  const Decomposition d = decompose(pi, Form::ipns);
  if (d.kind != Kind::plane) throw std::invalid_argument(std::string("reflection: expected a plane, got a ") + kind_name(d.kind));
  return euclidean_vector(d.normal) + d.distance * basis::einf;
}

Motor translator(const Eigen::Vector3d& t) {
  if (!t.allFinite()) throw std::invalid_argument("translator: t is not finite");
  Motor T;
  T.c = {1, 0, 0, 0, -0.5 * t[0], -0.5 * t[1], -0.5 * t[2], 0};
  return T;
}

Motor rotor(const Eigen::Vector3d& axis, double angle) {
  check_finite(angle, "rotor", "angle");
  if (!axis.allFinite() || !(axis.norm() > 0)) throw std::invalid_argument("rotor: axis must be finite and non-zero");
  return motor_exp(line_bivector(Eigen::Vector3d::Zero(), axis.normalized()), angle);
}

Motor motor(const Multivector& L, double angle) {
  check_finite(angle, "motor", "angle");
  const Decomposition d = expect_line(L, "motor");
  return motor_exp(line_bivector(d.location, d.direction), angle);
}

Motor motor(const Eigen::Vector3d& p, const Eigen::Vector3d& direction, double angle) {
  check_finite(angle, "motor", "angle");
  if (!p.allFinite() || !direction.allFinite() || !(direction.norm() > 0))
    throw std::invalid_argument("motor: p and direction must be finite, direction non-zero");
  return motor_exp(line_bivector(p, direction.normalized()), angle);
}

Motor screw(const Multivector& L, double angle, double translation) {
  check_finite(angle, "screw", "angle");
  check_finite(translation, "screw", "translation");
  const Decomposition d = expect_line(L, "screw");
  LineBivector B = line_bivector(d.location, d.direction);
  for (auto& v : B.c) v *= -0.5 * angle;
  for (int i = 0; i < 3; ++i) B.c[3 + i] += -0.5 * translation * d.direction[i];
  return exp(B);
}

Multivector dilator(double factor) {
  check_finite(factor, "dilator", "factor");
  if (!(factor > 0)) throw std::invalid_argument("dilator: factor must be > 0, got " + std::to_string(factor));
  return exp(-0.5 * std::log(factor) * basis::E);
}

Multivector dilator(const Eigen::Vector3d& center, double factor) {
  const Multivector T = translator(center).to_multivector();
  return T * dilator(factor) * T.reverse();
}

Motor motor_product(const std::vector<Motor>& motors) noexcept {
  Motor M;
  for (const Motor& m : motors) M = M * m;
  return M;
}

void motor_to_rt(const Motor& M, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  const Multivector X = M.to_multivector();
  const Multivector n = X * X.reverse();
  if (std::abs(n[0] - 1.0) > 1e-9 || (n - Multivector(n[0])).max_abs() > 1e-9)
    throw std::domain_error("motor_to_matrix: not a unit rigid motor (M ~M = " + n.str() + ")");
  // rotor part as the unit quaternion (w, -b23, b13, -b12) (motor.hpp apply_point)
  const Eigen::Quaterniond q(M.c[0], -M.c[3], M.c[2], -M.c[1]);
  R = q.toRotationMatrix();
  t = motor_translation(M);
}

Eigen::Matrix4d motor_to_matrix(const Motor& M) {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  motor_to_rt(M, R, t);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

Motor rt_to_motor(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  if (!R.allFinite() || !t.allFinite()) throw std::invalid_argument("matrix_to_motor: the matrix is not finite");
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-6 || R.determinant() < 0)
    throw std::invalid_argument("matrix_to_motor: R is not a rotation (|R^T R - 1| = " + std::to_string(orth) +
                                ", det R = " + std::to_string(R.determinant()) + ")");
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  Motor Rm;
  Rm.c = {q.w(), -q.z(), q.y(), -q.x(), 0, 0, 0, 0};
  return translator(t) * Rm;
}

Motor matrix_to_motor(const Eigen::Matrix4d& T) {
  if (!T.allFinite()) throw std::invalid_argument("matrix_to_motor: the matrix is not finite");
  const Eigen::RowVector4d last = T.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    throw std::invalid_argument("matrix_to_motor: the last row must be (0, 0, 0, 1)");
  return rt_to_motor(T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>());
}

Screw motor_screw(const Motor& M) {
  const LineBivector B = log(M);  // exp(B) = M
  // B = -angle/2 (u I_E + (p x u) einf-part) - translation/2 u einf-part
  const Eigen::Vector3d beta(B.c[2], -B.c[1], B.c[0]);  // = -angle/2 u
  const Eigen::Vector3d b(B.c[3], B.c[4], B.c[5]);      // = -angle/2 (p x u) - translation/2 u
  Screw s;
  const double half = beta.norm();
  if (half > 1e-12) {
    double angle = 2.0 * half;  // in [0, 4pi]: the motor double-covers the motions
    Eigen::Vector3d u = -beta / half;
    const double d = -2.0 * b.dot(u);
    const Eigen::Vector3d m = (-2.0 / angle) * (b + 0.5 * d * u);  // p x u
    s.point = u.cross(m);
    const Eigen::Vector3d t_axis = d * u;  // the translation along the axis, independent of u's sign
    // the same motion with the least rotation: angle in [0, pi]
    angle = std::remainder(angle, 2.0 * pi);
    if (angle < 0) angle = -angle, u = -u;
    s.angle = angle;
    s.direction = u;
    s.translation = t_axis.dot(u);
    s.pitch = s.angle > 0 ? s.translation / s.angle : (s.translation != 0 ? std::numeric_limits<double>::infinity() : 0.0);
  } else if (b.norm() > 0) {
    // a pure translation by t = -2 b: angle 0, infinite pitch
    s.direction = -b / b.norm();
    s.translation = 2.0 * b.norm();
    s.pitch = std::numeric_limits<double>::infinity();
  }
  s.axis = line(s.point, s.direction);
  return s;
}

}  // namespace cgakin
