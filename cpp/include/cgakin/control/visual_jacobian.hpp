// The visual Jacobian (paper section 7, eqs 102-113): image velocities of a
// point from joint velocities, for a camera given as three conformal planes.
//
// A camera is the three IPNS planes pi_i of the rows of P = K [R | t] (102,
// cgakin/vision/camera.hpp), so m_i = pi_i . X (103) and s = (m1/m3, m2/m3)
// (104).  Its lines are L_x = pi1 ^ pi3 and L_y = pi2 ^ pi3 (109-110).
//
// Image velocity of a point X moving with Xdot past a fixed camera, (106)-(107)
// and (108)/(111) with the sign corrected (docs/paper-errata.md, (108)):
//   sdot_x = kappa (m3 mdot1 - m1 mdot3) = -kappa (X . L_x) . Xdot
//          =  kappa (X . (pi3 ^ pi1)) . Xdot,       kappa = 1 / m3^2,
// because X . (pi1 ^ pi3) = (X . pi1) pi3 - (X . pi3) pi1 = m1 pi3 - m3 pi1.
//
// Joint velocities (112): a point carried by a chain moves with
// Xdot = sum_j (X . L'_j) qdot_j (eq 72, the moved lines L'_j of eq 71).
// The visual Jacobian (113), column j, in the two cases:
//   eye-to-hand (fixed camera, the point carried by the chain):
//       J_xj = -kappa (X' . L_x) . (X' . L'_j)
//   eye-in-hand (the camera carried by the chain, a fixed point X):
//       J_xj = +kappa (X . L'_x) . (X . L'_j)
// with L'_x the camera's line at the current configuration.  The printed (113)
// is the eye-in-hand form: the camera moving with qdot sees the fixed point as a
// point moving with -qdot past a fixed camera, which cancels the sign of (108).
// Same for the y row with L_y.  (docs/paper-errata.md, (113).)
//
// The fast kernels evaluate these contractions in Euclidean coordinates: with
// pi_i = n_i - w_i einf (no e0 part), X . L_x = m1 pi3 - m3 pi1 has no e0 part,
// so its inner product with a conformal velocity xdot + (x . xdot) einf is
// (m1 n3 - m3 n1) . xdot.  tests/cpp/test_control_visual_jacobian.cpp checks
// the kernels against the multivector forms, finite differences of projection
// after forward kinematics, and the classical interaction matrix.
//
// The camera is the paper's linear camera: distortion is ignored (use
// undistorted pixels with a distorting lens).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/kinematics/chain.hpp"
#include "cgakin/vision/camera.hpp"
#include "cgakin/vision/stereo_rig.hpp"

namespace cgakin {

/// Which of camera and point the chain carries.
enum class VisualCase { eye_in_hand, eye_to_hand };

/// "eye_in_hand" or "eye_to_hand".
[[nodiscard]] const char* to_string(VisualCase c) noexcept;
/// "eye_in_hand" / "eye_to_hand"; std::invalid_argument otherwise.
[[nodiscard]] VisualCase visual_case_from_string(const std::string& s);

/// The lines L_x = pi1 ^ pi3 and L_y = pi2 ^ pi3 of the camera's planes (109-110).
[[nodiscard]] std::array<Multivector, 2> camera_lines(const Camera& camera);

/// Image velocity (pixels per unit time) of the conformal point X moving with
/// the conformal velocity Xdot past the fixed, distortion-free camera:
/// sdot = -kappa ((X . L_x) . Xdot, (X . L_y) . Xdot), kappa = 1/(pi3 . X)^2
/// ((108)/(111) with the sign of (107)).  Computed with the Multivector
/// products.  Throws std::domain_error in the focal plane (pi3 . X = 0).
[[nodiscard]] Eigen::Vector2d image_velocity(const Camera& camera, const Multivector& X, const Multivector& Xdot);

/// P = K [R | t] row-major (12 doubles) of a camera: the kernels' form of its planes.
void projection_rows(const Camera& camera, double P[12]) noexcept;

/// The kernel of (113): the 2 x n visual Jacobian (row-major, J[r * n + j]) of
/// the world point x for the moved joint lines lines[0..n) (eq 71), with the
/// camera P at its current pose.  eye_to_hand: x is the current position of the
/// point the chain carries; eye_in_hand: x is a fixed point and P the camera
/// the chain carries.  Returns false (J untouched) if x has no image: in the
/// focal plane (|pi3 . X| <= 1e-12 of its terms) or behind the camera
/// (pi3 . X < 0, as Camera::project).  Allocation-free.
bool visual_jacobian(const double P[12], const LineBivector* lines, std::size_t n, const double x[3], VisualCase c,
                     double* J) noexcept;

/// Why visual_jacobian(P, ...) returned false for x: in the focal plane, or behind the camera.
[[nodiscard]] std::string no_image_reason(const double P[12], const double x[3]);

/// Same for a Camera; throws std::domain_error in the focal plane or behind the camera.
void visual_jacobian(const Camera& camera, const LineBivector* lines, std::size_t n, const Eigen::Vector3d& x,
                     VisualCase c, double* J);

/// The reference form of (113) with the Multivector products, term by term:
/// J_rj = -+kappa (X . L_r) . (X . L'_j) for lines L'_j given as IPNS line
/// bivectors (Multivector) and X = up(x).  Used by the tests; allocates.
void visual_jacobian_reference(const Camera& camera, const std::vector<Multivector>& lines, const Eigen::Vector3d& x,
                               VisualCase c, double* J);

/// The visual Jacobian of a chain at q (2 x dof, row-major):
///   eye_in_hand: `camera` is mounted on the chain's tip, its pose (R, t)
///     relative to the tip frame (x_cam = R x_tip + t); `x` is a fixed world point;
///   eye_to_hand: `camera` is fixed in the world; `x` is a point of the tip,
///     in tip-frame coordinates (as point_jacobian).
/// data is the chain's workspace (forward() is run).  Throws
/// std::invalid_argument for a bad q or non-finite x, std::domain_error in the
/// focal plane or behind the camera.
void visual_jacobian(const Camera& camera, const Chain& chain, ChainData& data, const double* q, std::size_t nq,
                     const Eigen::Vector3d& x, VisualCase c, double* J);

/// The camera carried by a tip motor: the world pose of a camera whose pose
/// relative to the tip frame is camera's (x_cam = R x_tip + t).
[[nodiscard]] Camera camera_on_tip(const Camera& camera, const Motor& tip);

}  // namespace cgakin
