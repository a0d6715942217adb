// General numerical inverse kinematics on the line Jacobian (eq 72-73):
// Levenberg-Marquardt damped least squares with joint limits (projection onto
// the box after each step) and random restarts.
//
// Error of a pose M against the target T (world frame, matching the frame
// Jacobian's LOCAL_WORLD_ALIGNED rows): e = [p_T - p ; log(R_T R^T)] where log
// is the rotation vector; position-only uses the first three rows.  A step
// solves (J J^T + lambda 1) y = e, dq = J^T y; it is accepted if |e| drops
// (lambda shrinks) and rejected otherwise (lambda grows).  An attempt stops on
// convergence, on max_iterations, or when lambda exceeds 1e8 (stuck); then a
// restart draws q uniformly within the limits (unbounded joints: [-pi, pi]).
// Units: the position rows of e and J are divided by the chain's length scale L (its
// axes' and home tip's distances from the origin, finite prismatic limits) and prismatic
// variables are measured in units of L, so the damping, the stuck test and the iterates
// are the same in any length unit; tol_position is in the chain's unit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cgakin/kinematics/chain.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(3, kinematics);

namespace cgakin {

/// Settings of solve_ik (damped least squares with random restarts); position_only
/// matches the tip position alone.
struct IkOptions {
  bool position_only = false;
  int max_iterations = 50;   ///< per attempt
  int max_attempts = 30;     ///< the first from q0, then random restarts
  double tol_position = 1e-6;     ///< in the chain's length unit (metres: 1 um; pass 1e-3 for 1 um in mm)
  double tol_orientation = 1e-6;  ///< radians
  double damping = 1e-3;     ///< initial lambda
  std::uint64_t seed = 0;    ///< for the restarts (deterministic)
};

/// The answer of solve_ik: q the best joint vector found (dof), its errors, converged
/// when both are within the tolerances, and the work done.
struct IkResult {
  std::vector<double> q;
  double position_error = 0;     ///< |p_T - p| at q
  double orientation_error = 0;  ///< rotation angle between R_T and R at q (0 if position_only)
  bool converged = false;
  int iterations = 0;  ///< total over all attempts
  int attempts = 0;
};

/// Solve M(q) = target.  q0 may be nullptr (start from the middle of the
/// limits, or 0 for unbounded joints); otherwise nq must equal dof and q0 is
/// clamped into the limits.  Throws std::invalid_argument on a bad q0, a
/// non-unit or non-finite target, or bad options.
[[nodiscard]] IkResult solve_ik(const Chain& chain, const Motor& target, const double* q0, std::size_t nq,
                                const IkOptions& options = {});

}  // namespace cgakin
