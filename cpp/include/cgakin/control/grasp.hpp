// Grasping by circles: the grasping circle of an object and the gripper circle
// (paper section 10.1-10.2, eqs 155-161).
//
// Both circles are returned in their plain (IPNS) form z = s ^ pi (eqs 24-25,
// 161), unit weight, oriented: the circle's axis n (the normal that
// circle_frame reads) is part of the result.  The error motor between them
// (error_motor.hpp) turns one axis onto the other, so orientation matters:
//   * the gripper circle's axis is (a - p_h) x (b - p_h) (right-handed in the
//     tracked points a, b);
//   * the grasping circle's axis points from the top point x4 towards the base
//     plane, the direction in which a gripper coming from above points its tool.
//
// Departures from the printed equations (docs/paper-errata.md):
//   (157) T = 1 + 1/4 (pi_b . x4) pi_b einf moves the circle by -h/2 n (h = the
//         signed height of x4 over pi_b): away from x4.  Used:
//         T = 1 - 1/4 (pi_b . x4) pi_b einf = translator(+h/2 n), pi_b of unit normal.
//   (160) pi_h = p_h ^ a ^ b ^ einf is the starred (OPNS) plane pi_h*; S_h ^ pi_h*
//         is zero (S_h lies in the span of p_h and einf).  Used: z_h = S_h ^ to_ipns(pi_h*).
//   (159) the text's "centre p_t" is p_h.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <Eigen/Core>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/geometry/decompose.hpp"

namespace cgakin {

/// Centre, unit axis (normal of the carrier plane) and radius of a real circle.
struct CircleFrame {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double radius = 0.0;
};

/// Closed-form reading of a real circle (no inverse, no allocation; the hot path
/// of error_motor).  For z = w (s ^ pi) with s = C - 1/2 rho^2 einf and pi = n + (n.c) einf
/// the e0-part of z is -w n, its e0^einf part w (n.c), its Euclidean part w c^n
/// and its einf-part w (n.c c - 1/2 (c^2 - rho^2) n): centre, axis (sign of w
/// included, so -z has the opposite axis) and radius follow.  An OPNS circle is
/// read through to_ipns first.  Throws std::invalid_argument naming the problem
/// if z is not finite, not a bivector, a flat (line), imaginary, or not of the
/// form s ^ pi (relative residual above 1e-8).
[[nodiscard]] CircleFrame circle_frame(const Multivector& z, Form form = Form::ipns);

/// The IPNS circle of centre c, unit axis n (normalized here) and radius r, unit weight:
/// circle_frame of it gives back (c, n, r).  Throws std::invalid_argument for r <= 0,
/// a zero or non-finite normal.
[[nodiscard]] Multivector oriented_circle(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double radius);

/// The grasping circle of section 10.1 and its construction.
struct GraspingCircle {
  Multivector z_b_opns;    ///< (155) z_b* = x1 ^ x2 ^ x3
  Multivector pi_b;        ///< (156) base plane (z_b* ^ einf) I, IPNS, unit normal
  Motor translator;        ///< (157) corrected: translator(+h/2 n)
  Multivector z_b;         ///< base circle, IPNS, unit weight, axis from x4 towards the base
  Multivector z_t;         ///< (158) T z_b ~T: the grasping circle (the target), IPNS
  CircleFrame base;        ///< centre / axis / radius of z_b
  CircleFrame target;      ///< centre / axis / radius of z_t
  double height = 0.0;     ///< distance of x4 from the base plane (> 0)
};

/// Grasping circle from the three base corners x1, x2, x3 and the top corner x4
/// (eqs 155-158, (157) corrected).  Throws std::invalid_argument for non-finite
/// input, collinear base points, or x4 in the base plane (no height; relative 1e-9).
[[nodiscard]] GraspingCircle grasping_circle(const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                                             const Eigen::Vector3d& x3, const Eigen::Vector3d& x4);

/// The gripper circle of section 10.2 and its construction.
struct GripperCircle {
  Multivector S_h;         ///< (159) p_h - 1/2 rho^2 einf
  Multivector pi_h_opns;   ///< (160) p_h ^ a ^ b ^ einf (the starred plane)
  Multivector pi_h;        ///< to_ipns of (160), unit normal along (a - p_h) x (b - p_h)
  Multivector z_h;         ///< (161) corrected: S_h ^ pi_h, IPNS, unit weight
  CircleFrame frame;       ///< centre p_h, axis, radius rho
};

/// Gripper circle of centre p_h and radius rho (half the aperture) in the plane of
/// p_h, a, b (eqs 159-161, (160) read as OPNS).  Throws std::invalid_argument for
/// non-finite input, rho <= 0, or collinear p_h, a, b.
[[nodiscard]] GripperCircle gripper_circle(const Eigen::Vector3d& p_h, const Eigen::Vector3d& a,
                                           const Eigen::Vector3d& b, double rho);

}  // namespace cgakin
