// Rotations about the coordinate axes from their cosine and sine, shared by the arms whose
// models turn about z and y (private to the ik layer: opw_arm.cpp, srs_arm.cpp).
#pragma once

#include <Eigen/Core>

namespace cgakin::ik_detail {

/// R_z of the angle with cosine c and sine s.
inline Eigen::Matrix3d rot_z(double c, double s) {
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

/// R_y of the angle with cosine c and sine s.
inline Eigen::Matrix3d rot_y(double c, double s) {
  Eigen::Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

}  // namespace cgakin::ik_detail
