// Private helpers of the fitted models (cgakin/ik/fitted_arm.hpp; not installed, not API).
#pragma once

#include <Eigen/Core>
#include <array>

#include "cgakin/ik/arm5.hpp"
#include "cgakin/ik/fitted_arm.hpp"

namespace cgakin::ik_detail {

/// The target of an Arm5 polish: p_T, the unit tool axis z_T with a, b orthogonal to it
/// (for a pose: x_T, y_T; for position + plane: a = the plane's unit normal).
struct ArmTarget {
  Eigen::Vector3d p, z, a, b;
};

/// The target kinds of FittedArm5 (see fitted_arm.hpp): tool line, pose, position + gripper
/// plane, position only.
enum class ArmKind : unsigned char { line, pose, plane, position };

/// Polishes the extra seeds `extra` (fitted_polish.cpp): each with 3 x the iterations, kept
/// only if it converges onto a new solution (the next root number, ++roots); with `mirror`
/// also the reflection of each converged seed through it.  No allocation.
void polish_extra(const Chain& chain, const ArmTarget& T, ArmKind kind, double L, const Arm5Result& extra, bool mirror,
                  int& roots, FittedArm5Result& out, const PolishOptions& o) noexcept;

/// The fold partner of a solution q1 (kind plane: the 5 rows of position + plane; line or
/// pose: the 5 rows of the tool line): where the Jacobian is nearly singular, the second root
/// of the pair predicted from the quadratic model (fitted_polish.cpp).  False where none is.
/// `sigma_min` (if given): the Jacobian's smallest singular value at q1 (NaN if not found).
bool fold_partner(const Chain& chain, const ArmTarget& T, ArmKind kind, double L, const std::array<double, 5>& q1,
                  std::array<double, 5>& seed, double* sigma_min = nullptr) noexcept;

/// The rigid correction C = N(q) R(q)^-1 from the chain's tip pose R(q) to the nominal arm's
/// N(q), applied to the target T: the point p = C(T.p), and the rotated directions a = C(T.a)
/// (the plane normal of a position + plane target) and z = C(T.z) (the tool axis of a tool
/// line): the target the nominal arm must reach for the chain to reach T near q
/// (fitted_line_seeds.cpp).
void corrected_target(const Chain& chain, const Arm5& nominal, const double* q, const ArmTarget& T, Eigen::Vector3d& p,
                      Eigen::Vector3d& a, Eigen::Vector3d& z) noexcept;

/// The extra seeds of a tool-line (kind line) or pose (kind pose) target after its nominal
/// branches (see fitted_arm.hpp, fitted_line_seeds.cpp); `depth`: how far (sine, and relative
/// to L) the chain's deviation reaches, as plane_fold_seeds'; `roots`: the largest root number
/// so far.  No allocation.
void polish_line_extras(const Chain& chain, const Arm5& nominal, const Arm5& extended, const ArmTarget& T,
                        ArmKind kind, double L, double depth, int roots, FittedArm5Result& out,
                        const PolishOptions& o) noexcept;

/// The fold seeds of a position + gripper-plane target (eqs 96-101) for a chain within
/// `depth` of the nominal `arm` (depth: the sine of the wrist axis's tilt out of pi_t that the
/// chain's deviation can make up).  On the wrist circle z_t (97), p2(phi), each shoulder /
/// elbow combination c has the residual g_c(phi) = (wrist axis) . n (98); its sign changes
/// are the nominal roots.  A local minimum of |g_c| that does not cross zero but lies within
/// `depth` of it (a fold: a root pair of the nominal arm that is complex at this target, and
/// may be real on the chain), and an end of c's interval of existence with |g_c| <= depth (a
/// straight elbow, where a root pair may lie just beyond the nominal reach), give a wrist
/// point; steps 2-5 there give the branches with |g_c| <= depth (both wrist twins).  Appends
/// them to `seeds` (unique, capacity permitting) with root numbers after `first_root`; at most
/// `max_points` fold points, the shallowest first.  `n` unit.  No allocation.
void plane_fold_seeds(const Arm5& arm, const double pt[3], const double n[3], double depth, int first_root,
                      Arm5Result& seeds, int max_points = 8) noexcept;

}  // namespace cgakin::ik_detail
