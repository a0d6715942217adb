// Private helpers of the fitted models (cgakin/ik/fitted_arm.hpp; not installed, not API).
#pragma once

#include "cgakin/ik/arm5.hpp"

namespace cgakin::ik_detail {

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
