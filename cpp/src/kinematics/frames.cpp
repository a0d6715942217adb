// Motor <-> matrix conversions of kinematics/frames.hpp.
#include "cgakin/kinematics/frames.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cgakin::kin {

Motor motor_from_rotation_translation(const double R[9], const Eigen::Vector3d& t) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(R[i])) throw std::invalid_argument("rotation matrix contains NaN or infinity");
  if (!t.allFinite()) throw std::invalid_argument("translation contains NaN or infinity");
  // R R^T = 1 and det R = +1, within 1e-6.
  double err = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += R[3 * a + k] * R[3 * b + k];
      err = std::fmax(err, std::fabs(s - (a == b ? 1.0 : 0.0)));
    }
  const double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                     R[2] * (R[3] * R[7] - R[4] * R[6]);
  if (err > 1e-6 || det < 0)
    throw std::invalid_argument("expected a rotation matrix (orthonormal, det +1), got |R R^T - 1| = " +
                                std::to_string(err) + ", det = " + std::to_string(det));
  // Shepperd: pick the largest of w^2, x^2, y^2, z^2 for stability.
  const double tr = R[0] + R[4] + R[8];
  double w, x, y, z;
  if (tr >= R[0] && tr >= R[4] && tr >= R[8]) {
    const double s = 2.0 * std::sqrt(1.0 + tr);
    w = 0.25 * s, x = (R[7] - R[5]) / s, y = (R[2] - R[6]) / s, z = (R[3] - R[1]) / s;
  } else if (R[0] >= R[4] && R[0] >= R[8]) {
    const double s = 2.0 * std::sqrt(1.0 + R[0] - R[4] - R[8]);
    w = (R[7] - R[5]) / s, x = 0.25 * s, y = (R[1] + R[3]) / s, z = (R[2] + R[6]) / s;
  } else if (R[4] >= R[8]) {
    const double s = 2.0 * std::sqrt(1.0 + R[4] - R[0] - R[8]);
    w = (R[2] - R[6]) / s, x = (R[1] + R[3]) / s, y = 0.25 * s, z = (R[5] + R[7]) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + R[8] - R[0] - R[4]);
    w = (R[3] - R[1]) / s, x = (R[2] + R[6]) / s, y = (R[5] + R[7]) / s, z = 0.25 * s;
  }
  const double inv = 1.0 / std::sqrt(w * w + x * x + y * y + z * z);
  return translator(t) * rotor_from_quaternion(w * inv, x * inv, y * inv, z * inv);
}

Motor motor_from_matrix(const double T[16]) {
  for (int i = 0; i < 16; ++i)
    if (!std::isfinite(T[i])) throw std::invalid_argument("pose matrix contains NaN or infinity");
  if (std::fabs(T[12]) > 1e-9 || std::fabs(T[13]) > 1e-9 || std::fabs(T[14]) > 1e-9 || std::fabs(T[15] - 1.0) > 1e-9)
    throw std::invalid_argument("expected a homogeneous pose with last row (0, 0, 0, 1)");
  const double R[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
  return motor_from_rotation_translation(R, Eigen::Vector3d(T[3], T[7], T[11]));
}

Motor motor_from_rpy_xyz(const Eigen::Vector3d& rpy, const Eigen::Vector3d& xyz) {
  // Rz(yaw) Ry(pitch) Rx(roll): roll is applied first.
  return translator(xyz) * rotor_axis_angle(Eigen::Vector3d::UnitZ(), rpy[2]) *
         rotor_axis_angle(Eigen::Vector3d::UnitY(), rpy[1]) * rotor_axis_angle(Eigen::Vector3d::UnitX(), rpy[0]);
}

}  // namespace cgakin::kin
