// The error motor between the gripper circle and the grasping circle
// (paper section 10.3, eqs 162-169).
//
// Given the gripper circle z_h and the grasping circle z_t (plain IPNS forms):
//   (162)-(163) the spheres s_h, s_t of the circles: their centres c_h, c_t;
//   (164)       l_T* = s_h ^ s_t ^ einf, the translation axis, and d = |l_T*| = |c_t - c_h|;
//   (165)-(166) the axes l_h* = z_h ^ einf, l_t* = z_t ^ einf (OPNS lines through the
//               centres along the circles' normals n_h, n_t);
//   (167)       pi_th* = l_t* ^ (l_h* E), the plane through l_t parallel to n_h;
//   (168)       l_r* = s_h ^ pi_th ^ einf, the rotation axis through c_h along the
//               normal of pi_th, i.e. along +-(n_h x n_t);
//   (169)       cos(theta) = l_t* . l_h* / (|l_t*| |l_h*|) = n_h . n_t.
// The motor M = T R with R = exp(-theta/2 l_r) about l_r and T the translator by
// c_t - c_h takes z_h onto z_t (centre and axis; the radii are not changed).
//
// Departures (docs/paper-errata.md):
//   (165)-(166) need the plain (IPNS) circle: z* ^ einf is the carrier plane, not the axis.
//   (167) is zero when n_h and n_t are parallel or antiparallel: then there is no plane
//         pi_th and no axis l_r.  Parallel: no rotation (AxisRelation::parallel).
//         Antiparallel (theta = pi): every axis through c_h normal to n_h turns n_h onto
//         n_t; the one normal to n_h and to the translation c_t - c_h is chosen (else the
//         one normal to n_h and to e1 or e2) (AxisRelation::antiparallel).
//   (169) gives an unsigned angle and (168) an unsigned axis: l_r is oriented along
//         n_h x n_t, so that +theta about it turns n_h onto n_t; theta is computed as
//         atan2(|n_h x n_t|, n_h . n_t), accurate at small angles (the arccos is not).
// error_motor() computes all of it in closed form from circle_frame (grasp.hpp);
// error_motor_construction() builds the paper's blades for plotting and checking.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <Eigen/Core>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/control/grasp.hpp"

namespace cgakin {

/// How the two circle axes lie (the cases of eq 167).
enum class AxisRelation : int {
  general = 0,     ///< theta in (tol, pi - tol): pi_th and l_r as printed
  parallel = 1,    ///< theta <= tol: pi_th = 0, no rotation
  antiparallel = 2 ///< theta >= pi - tol: pi_th = 0, an axis normal to n_h is chosen
};
[[nodiscard]] const char* axis_relation_name(AxisRelation r) noexcept;

/// The error between two circles as a translation and a rotation (eqs 162-169).
struct ErrorMotor {
  AxisRelation axes = AxisRelation::general;
  bool centers_coincide = false;  ///< d <= center_tol: l_T (164) is undefined, no translation
  Eigen::Vector3d center_h = Eigen::Vector3d::Zero();  ///< (162)
  Eigen::Vector3d center_t = Eigen::Vector3d::Zero();  ///< (163)
  Eigen::Vector3d translation_direction = Eigen::Vector3d::Zero();  ///< unit, c_h -> c_t (164); 0 if coincident
  double distance = 0.0;                               ///< d = |c_t - c_h| (164)
  Eigen::Vector3d axis_h = Eigen::Vector3d::UnitZ();   ///< n_h (165), unit
  Eigen::Vector3d axis_t = Eigen::Vector3d::UnitZ();   ///< n_t (166), unit
  Eigen::Vector3d rotation_direction = Eigen::Vector3d::UnitZ();  ///< l_r (168): unit, along n_h x n_t
  double angle = 0.0;                                  ///< theta in [0, pi] (169)
  Motor rotation;   ///< exp(-theta/2 l_r), l_r through c_h (170 with the full angle)
  Motor motor;      ///< translator(c_t - c_h) * rotation: takes z_h onto z_t
};

/// Tolerances of the degenerate cases.
struct ErrorMotorTolerance {
  double angle = 1e-12;   ///< rad: |theta| or |pi - theta| below it is (anti)parallel
  double center = 1e-12;  ///< relative to 1 + |c_h| + |c_t|: the centres coincide
};

/// The error motor from the gripper circle z_h to the grasping circle z_t (IPNS
/// circles; pass Form::opns for starred ones).  Closed form, no allocation.
/// Throws std::invalid_argument if an input is not a real circle (circle_frame).
[[nodiscard]] ErrorMotor error_motor(const Multivector& z_h, const Multivector& z_t, Form form = Form::ipns,
                                     ErrorMotorTolerance tol = {});
/// The same from the circles' centres and axes.
[[nodiscard]] ErrorMotor error_motor(const CircleFrame& h, const CircleFrame& t, ErrorMotorTolerance tol = {});

/// The paper's blades of eqs 162-169 (generic algebra; for plots and tests).
struct ErrorMotorConstruction {
  Multivector s_h, s_t;      ///< (162)-(163) z* / (z* ^ einf), IPNS spheres
  Multivector l_T_opns;      ///< (164) s_h ^ s_t ^ einf
  double d = 0.0;            ///< |l_T*| (164)
  Multivector l_h_opns;      ///< (165) z_h ^ einf
  Multivector l_t_opns;      ///< (166) z_t ^ einf
  Multivector pi_th_opns;    ///< (167) l_t* ^ (l_h* E): zero for (anti)parallel axes
  Multivector l_r_opns;      ///< (168) s_h ^ pi_th ^ einf (pi_th = to_ipns(pi_th*))
  double cos_theta = 1.0;    ///< (169)
};
/// Builds (162)-(169) as printed (with the IPNS circles of (165)-(166)).
[[nodiscard]] ErrorMotorConstruction error_motor_construction(const Multivector& z_h, const Multivector& z_t);

}  // namespace cgakin
