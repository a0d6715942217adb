// Rigid poses at the Python boundary of the control and vision bindings: a motor as a (4, 4)
// homogeneous matrix, and a checked (4, 4) rigid pose as a motor.
#pragma once

#include <pybind11/numpy.h>

#include <string>

#include <Eigen/Core>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "numpy_util.hpp"

namespace cgakin::py_util {

/// The motor's pose x' = R x + t as a (4, 4) array.
inline py::array_t<double> motor_pose_array(const Motor& M) {
  py::array_t<double> T({4, 4});
  kin::motor_to_matrix(M, T.mutable_data());
  return T;
}

/// A rigid pose (4, 4) as a motor; ValueError naming `what` for another shape, NaN, or a
/// non-rotation (|R^T R - I| > 1e-6, det R < 0, a last row other than (0, 0, 0, 1)).
inline Motor rigid_pose_motor(const py::handle& obj, const char* what) {
  darray T = to_darray(obj, what);
  if (T.ndim() != 2 || T.shape(0) != 4 || T.shape(1) != 4)
    throw std::invalid_argument(std::string(what) + ": expected a pose of shape (4, 4), got " + shape_str(T));
  check_finite(T, what);
  const double* p = T.data();
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = p[4 * r + c];
  const double dev = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(dev <= 1e-6) || R.determinant() < 0 || p[12] != 0 || p[13] != 0 || p[14] != 0 || p[15] != 1)
    throw std::invalid_argument(std::string(what) + ": expected a rigid pose [[R, t], [0, 0, 0, 1]] with R a rotation");
  return kin::motor_from_matrix(p);
}

}  // namespace cgakin::py_util
