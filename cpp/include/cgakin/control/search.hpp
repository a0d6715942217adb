// The search for a target that neither camera sees: an Archimedean spiral in
// (pan, tilt), from where the search starts, within the joint limits.
//
// The paper's section 9.5 assumes the target in both images.  When neither
// camera sees it the head scans.  The reference path is the spiral
//   q_s(theta) = c + a theta (cos theta, sin theta),   a = pitch / (2 pi),
// clamped to the limits [lower, upper], run at a constant speed v along the
// unclamped curve: its arc length s(theta) = (a/2) (theta sqrt(1 + theta^2) +
// asinh theta) equals v t (inverted by Newton's method).  It starts at c (no
// jump at the start) and reaches every point of the limits' rectangle.
//
// Why it covers the range.  Consecutive turns are `pitch` apart, so every
// point of the plane lies within pitch/2 of the spiral; the clamp is the
// nearest-point projection onto the rectangle, which is non-expansive, so
// every (pan, tilt) within the limits lies within pitch/2 of the clamped path
// once the spiral's radius a theta has passed the farthest corner of the
// rectangle from c (coverage_time).  The optical axis (cos t sin p, -sin t,
// cos t cos p) turns by at most the joint-space distance (its metric is
// dt^2 + cos^2 t dp^2), so every direction in the range comes within
// pitch/2 + v dt/2 of the optical axis at some frame.  The default pitch is the
// half-angle beta of the cone inscribed in the image, atan(min(cx, w-cx)/fx,
// min(cy, h-cy)/fy); the other beta/2 is the margin for the offset of each
// camera from the cameras' centre, the target's size and the tracking error.
//
// The rates follow the reference by feedback and feed-forward,
//   u = qdot_s(t) + k (q_s(t) - q),
// within the rate bounds and the joint limits (limit_rates).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <array>
#include <limits>

#include <Eigen/Core>

#include "cgakin/control/stereo_head.hpp"

namespace cgakin {

/// The search pattern's settings (NaN: the default from the head's camera).
struct SearchOptions {
  double speed = 1.5;  ///< v, rad/s along the spiral (> 0)
  /// Distance between turns (rad, > 0); NaN: the inscribed half-angle of the image.
  double pitch = std::numeric_limits<double>::quiet_NaN();
  double gain = 5.0;  ///< k of the feedback on the reference (1/s, > 0)
  std::array<double, 2> max_rate{3.0, 3.0};  ///< |pan rate|, |tilt rate| bounds (rad/s, > 0)
};

/// The reference of the search at one time: joints and their rates.
struct SearchReference {
  Eigen::Vector2d q = Eigen::Vector2d::Zero();     ///< q_s(t), within the limits
  Eigen::Vector2d qdot = Eigen::Vector2d::Zero();  ///< dq_s/dt (zero in a clamped component)
  double radius = 0;                               ///< a theta of the unclamped spiral (rad)
};

/// The spiral search of the header comment, within the head's joint limits.
class SpiralSearch {
 public:
  /// Throws std::invalid_argument for speed, pitch, gain or max_rate <= 0 or non-finite.
  explicit SpiralSearch(const StereoHead& head, SearchOptions options = {});
  /// The options with the defaults resolved.
  [[nodiscard]] const SearchOptions& options() const noexcept { return opt_; }
  /// The joint limits the search stays within.
  [[nodiscard]] const std::array<double, 2>& lower() const noexcept { return lower_; }
  [[nodiscard]] const std::array<double, 2>& upper() const noexcept { return upper_; }
  /// The half-angle (rad) of the cone inscribed in the image (the default pitch).
  [[nodiscard]] static double inscribed_half_angle(const Camera& camera) noexcept;

  /// The reference at time t >= 0 after a start at `centre` (clamped to the limits).
  /// Throws std::invalid_argument for a non-finite centre or t, or t < 0.
  [[nodiscard]] SearchReference reference(const double centre[2], double t) const;
  /// The time (s) after which every (pan, tilt) within the limits has come
  /// within pitch/2 of the reference path started at `centre` (header comment).
  [[nodiscard]] double coverage_time(const double centre[2]) const;
  /// The rates at q for the reference at t (feedback and feed-forward, rate
  /// bounds, joint limits over dt).  saturated / limited as limit_rates.
  /// Throws std::invalid_argument for non-finite input or dt <= 0.
  [[nodiscard]] Eigen::Vector2d rates(const double centre[2], double t, const double q[2], double dt,
                                      bool* saturated = nullptr, bool* limited = nullptr) const;

 private:
  [[nodiscard]] double theta_at(double s) const noexcept;
  SearchOptions opt_;
  std::array<double, 2> lower_{}, upper_{};
  double a_ = 0;  // pitch / (2 pi)
};

}  // namespace cgakin
