// Exact linearization of the stereo head by state feedback (paper sections
// 9.2-9.4, eqs 130-148).
//
// State: q = (pan, tilt, depth), depth the virtual prismatic joint of section
// 9.1 (cgakin/control/stereo_head.hpp); output the fixation point x'_p (128).
// With J = (j1 j2 j3), j_i = x'_p . L'_i (134-136), the feedback U = J^-1 V
// (130, 133) turns xdot'_p = J U (129) into xdot'_p = V (131), and
//   V = -k e,  e = x'_p - x_t                                         (132)
// makes the error decay as e(t) = e(0) exp(-k t) for a constant target.
// Eq (132) prints e = (x'_p ^ x_t) . e_inf, which is x_t - x'_p (for
// normalized points (X ^ Y) . e_inf = X (Y . e_inf) - Y (X . e_inf) = Y - X):
// with V = -k e that drives the head away from the target.  The error used is
// e = e_inf . (x'_p ^ x_t) = x'_p - x_t (its Euclidean part), see
// docs/paper-errata.md, (132).
//
// Feed-forward (beyond the paper).  For a moving target V = -k e lags: with
// xdot'_p = V, edot = V - xdot_t, so a target at constant velocity leaves the
// steady error e = -xdot_t / k.  Given an estimate of the target's velocity
// (cgakin/control/kalman.hpp), V = xdot_t - k e makes edot = -k e + (xdot_t - its
// estimate): with the exact velocity the error decays as for a still target on any
// path; a constant-velocity filter's estimate is exact at constant velocity (on a
// turning path it lags, and that lag over k is the error left).  The 2-DOF
// law uses the same V in its pseudo-inverse (the part of xdot_t along the optical
// axis, which pan and tilt cannot follow, is dropped by the least squares).
//
// U = J^-1 V by Cramer's rule in wedges (137): u_i = (j1 ^ .. V .. ^ j3) / (j1 ^ j2 ^ j3).
// The 2-DOF head (no depth joint: q = (pan, tilt)) uses the pseudo-inverse
// of J = (j1 j2) in wedges (139-148, with the sign of (147) corrected), at the
// fixation point at the target's depth along the optical axis.
//
// Singularities.  The pan column j1 vanishes when x'_p lies on the pan axis
// (the target straight above or below the head); the measure is
//   h = |j1 ^ j2 ^ j3| / |j2 ^ j3|   (3-DOF)   or   h = |j1 ^ j2| / |j2|   (2-DOF),
// the height of j1 over the span of the other columns: for this head exactly
// the distance of x'_p from the pan axis.  Below the threshold h0 the solve is
// damped least squares U = (J^T J + lambda^2 I)^-1 J^T V (Cramer's rule on the
// normal equations, again in wedges) with
//   lambda^2 = lambda_max^2 (1 - (h / h0)^2)       (h < h0; 0 above),
// which bounds |U| <= |V| / (2 lambda) (each singular direction gains
// sigma / (sigma^2 + lambda^2) <= 1 / (2 lambda)) and at h = 0 leaves the pan
// rate at zero instead of a blow-up.  Status `singular` says the damping acted.
// In the 3-DOF law the (unitless) depth column is scaled by the head's size
// l = |h| + d2 before the solve (U = diag(1, 1, l) U_s, J_s = J diag(1, 1, l)),
// so that every column is a length and the damping is the same in metres and
// millimetres; the bound then reads |(u1, u2, u3 / l)| <= |V| / (2 lambda).
//
// Rates and limits.  The rates are then scaled down together (direction kept)
// so that |u_i| <= max_rate_i (status `saturated`), and each is clipped so that
// the Euler step q_i + u_i dt stays within [lower_i, upper_i] (a joint already
// beyond a limit may only move back); the depth limits are [min_depth,
// max_depth].  A lost target (no measurement) holds: zero rates, status
// `no_target`.  step() is a pure function of (state, measurement, dt): const,
// allocation-free, thread-safe.
//
// Targets far off the optical axis.  The law above acts on the Euclidean error
// e = x'_p - x_t.  For a target behind the head (at the angle alpha from the
// optical axis, alpha near pi) e lies along the optical axis, which only the
// depth joint can follow: pan and tilt get rates of order sin(alpha), zero for a
// target straight behind, and the depth is driven to its minimum -- the head
// never turns.  So beyond `turn_angle` (default 2 pi / 3) the controller turns
// instead: it takes the front or back branch of the closed-form pan-tilt IK
// (section 7.1, eqs 114-118) nearest to q and drives the joints towards it,
// u = k (q* - q) (pan wrapped to the shorter way), the depth towards the
// tangent length d3 = sqrt(|x_t - p1|^2 - d2^2) of (115), within the same
// rate bounds and limits (status `turning`).  This law is valid over the whole
// sphere of directions; once the target is within turn_angle of the axis the
// linearized law takes over.  A target at the cameras' centre (within 1e-9 of
// the head's size), or one that no optical axis can pass through (within d2 of
// the tilt centre: the IK's `behind_or_inside_sphere`), has no direction to
// turn to: zero rates, status `no_direction`.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "cgakin/control/stereo_head.hpp"

namespace cgakin {

/// What a controller step did (the Python status strings).
enum class ControlStatus : std::uint8_t {
  tracking = 0,   ///< the exact (undamped, unsaturated) law
  saturated = 1,  ///< a rate bound or a joint limit cut the rates
  singular = 2,   ///< near a singularity: the damped solve was used
  no_target = 3,  ///< no measurement: zero rates (hold)
  turning = 4,    ///< the target is more than turn_angle off the optical axis: turning towards it
  no_direction = 5,  ///< the target is at the cameras' centre or within d2 of the tilt centre: hold
  searching = 6,  ///< no camera sees the target: the rates of the search (cgakin/control/search.hpp)
};

/// "tracking", "saturated", "singular", "no_target", "turning", "no_direction" or "searching".
[[nodiscard]] const char* to_string(ControlStatus s) noexcept;

/// Gains, rate bounds, damping and depth limits of PanTiltController (NaN: the head-scaled default).
struct PanTiltControllerOptions {
  double gain = 2.0;  ///< k of (132), 1/s (> 0)
  /// Bounds on |pan rate|, |tilt rate| (rad/s) and |depth rate| (length/s), > 0 (inf: none).
  std::array<double, 3> max_rate{3.0, 3.0, std::numeric_limits<double>::infinity()};
  /// lambda_max (length); NaN: 0.15 head.size().  0 disables the damping.
  double damping = std::numeric_limits<double>::quiet_NaN();
  /// h0 (length) below which the damping acts; NaN: equal to the damping.
  double singular_threshold = std::numeric_limits<double>::quiet_NaN();
  /// Limits of the virtual depth joint (length); NaN min_depth: 0.15 head.size().
  double min_depth = std::numeric_limits<double>::quiet_NaN();
  double max_depth = std::numeric_limits<double>::infinity();  ///< upper limit of the depth joint (length)
  /// Angle (rad, in (0, pi]) between the optical axis and the target direction
  /// beyond which the controller turns towards the target by the pan-tilt IK
  /// (see the header comment); pi: only a target straight behind.
  double turn_angle = 2.0943951023931957;  // 2 pi / 3
};

/// One controller step.
struct ControlResult {
  /// Joint rates: (pan, tilt, depth) for the 3-DOF law, (pan, tilt, 0) for the 2-DOF law.
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();
  /// e = x'_p - x_t (corrected 132); NaN without a target.
  Eigen::Vector3d error = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// The fixation point x'_p (128) at the state.
  Eigen::Vector3d fixation = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  ControlStatus status = ControlStatus::no_target;
  int dof = 3;             ///< 3: exact linearization (133, 137); 2: pseudo-inverse (148)
  double singularity = std::numeric_limits<double>::quiet_NaN();  ///< h (length)
  double damping = 0.0;    ///< lambda used (0: the exact inverse)
  double depth = std::numeric_limits<double>::quiet_NaN();  ///< the depth of x'_p used
  bool saturated = false;  ///< a max_rate bound scaled the rates
  bool limited = false;    ///< a joint limit clipped a rate
  /// Angle (rad) between the optical axis and the direction from the cameras'
  /// centre to the target; NaN without a target or at the centre.
  double off_axis = std::numeric_limits<double>::quiet_NaN();
};

/// Exact linearization of the stereo head by state feedback (sections 9.2-9.4, see the header comment).
class PanTiltController {
 public:
  /// Throws std::invalid_argument for gain <= 0, max_rate <= 0, damping or
  /// threshold < 0, min_depth > max_depth, turn_angle outside (0, pi], or NaN
  /// options (other than the NaN defaults).
  explicit PanTiltController(StereoHead head, PanTiltControllerOptions options = {});

  /// The head being steered.
  [[nodiscard]] const StereoHead& head() const noexcept { return head_; }
  /// The options with the defaults resolved.
  [[nodiscard]] const PanTiltControllerOptions& options() const noexcept { return opt_; }

  /// The 3-DOF law at q = (pan, tilt, depth) for the target x_t (nullptr: no
  /// target).  target_velocity: an estimate of xdot_t (length/s) fed forward,
  /// V = xdot_t - k e (header comment); nullptr: V = -k e (132).  Throws
  /// std::invalid_argument for non-finite q, target, target_velocity or dt, dt <= 0.
  [[nodiscard]] ControlResult step(const double q[3], const Eigen::Vector3d* target, double dt,
                                   const Eigen::Vector3d* target_velocity = nullptr) const;
  /// The 2-DOF law at q = (pan, tilt): the pseudo-inverse (148) at the
  /// fixation point at the target's depth along the optical axis (clamped to
  /// the depth limits), with the same optional feed-forward.  Same errors.
  [[nodiscard]] ControlResult step2(const double q[2], const Eigen::Vector3d* target, double dt,
                                    const Eigen::Vector3d* target_velocity = nullptr) const;

 private:
  void limit(const double* q, int n, double dt, ControlResult& r) const noexcept;
  /// The turning law (header comment) if the target needs it, with the cameras' centre o
  /// and the optical axis z at q; true if it set r.
  bool turn(const double* q, int n, const Eigen::Vector3d& target, const Eigen::Vector3d& o,
            const Eigen::Vector3d& z, double dt, ControlResult& r) const;
  StereoHead head_;
  PanTiltControllerOptions opt_;
};

/// U = J^-1 V, damped as above: the solve of step() on given columns (exposed
/// for tests).  Returns U; h and lambda out.
[[nodiscard]] Eigen::Vector3d damped_solve3(const Eigen::Vector3d& j1, const Eigen::Vector3d& j2,
                                            const Eigen::Vector3d& j3, const Eigen::Vector3d& V, double lambda_max,
                                            double h0, double& h, double& lambda) noexcept;
/// U = J^+ V for J = (j1 j2), damped as above (exposed for tests).
[[nodiscard]] Eigen::Vector2d damped_solve2(const Eigen::Vector3d& j1, const Eigen::Vector3d& j2,
                                            const Eigen::Vector3d& V, double lambda_max, double h0, double& h,
                                            double& lambda) noexcept;

/// The rate bounds and joint limits of step(): scale rates[0..n) together so
/// that |rates_i| <= max_rate_i (saturated = true if it acted), then clip each
/// so that q_i + rates_i dt stays in [lower_i, upper_i] (from beyond a limit only
/// back; limited = true if it acted).  dt > 0.
void limit_rates(const double* q, int n, double dt, const double* max_rate, const double* lower, const double* upper,
                 double* rates, bool& saturated, bool& limited) noexcept;

/// lambda(h) = lambda_max sqrt(1 - (h/h0)^2) for h < h0, else 0.
[[nodiscard]] inline double damping_of(double h, double lambda_max, double h0) noexcept {
  if (!(h < h0) || !(lambda_max > 0)) return 0.0;
  const double r = h / h0;
  return lambda_max * std::sqrt(1.0 - r * r);
}

}  // namespace cgakin
