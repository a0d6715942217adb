// Acquiring the target: the phase of a closed loop from what the two cameras
// saw, and the rates of the phases that section 9.5 does not cover.
//
// The paper's loop triangulates the target from both images (eqs 153-154) and
// steers the head by the laws of sections 9.2-9.4.  A real head starts, and
// after every fast motion of the target finds itself, with the target in one
// image or in none.  The phases:
//   tracking   both centroids found and triangulated: the chosen law;
//   acquiring  one camera sees the target: the same law on the point of that
//              camera's back-projected ray (eq 153) at a prior distance (the
//              last triangulated distance, or prior_distance before the
//              first); or the IBVS law on that camera's rows alone.  The head
//              turns towards the ray, and the other camera finds the target;
//   searching  neither camera sees it: the spiral of cgakin/control/search.hpp
//              from where the search starts, until a camera finds it;
//   coasting   the last command, for up to `coast` frames after the target
//              was lost (a constant-velocity guess over a short loss);
//   holding    zero rates: a dropped frame (no measurement by design), or the
//              phase's law is disabled.
// A dropped frame during a search keeps searching.
//
// The hand-over.  At a change between tracking, acquiring and searching the
// rates jump: the laws differ, and
// the prior distance is not the triangulated one.  command() fades the
// difference out: with delta = (last command) - (new rates) at the change and
// N = ceil(handover_time / dt), frame j = 0..N-1 after it commands
//   u_j = rates_j + delta (N - j) / (N + 1),
// so that the step from the last command to the first is |delta| / (N + 1),
// and each later step is |delta| / (N + 1) plus the law's own change.  The
// faded rates are a convex combination of two commands, so within their rate
// bounds; the joint limits are enforced again over dt.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "cgakin/control/search.hpp"
#include "cgakin/control/stereo_head.hpp"
#include "cgakin/vision/stereo_rig.hpp"

namespace cgakin {

/// The phase of a closed loop (see the header comment).
enum class AcquisitionPhase : std::uint8_t { tracking = 0, acquiring = 1, searching = 2, coasting = 3, holding = 4 };

/// "tracking", "acquiring", "searching", "coasting" or "holding".
[[nodiscard]] const char* to_string(AcquisitionPhase p) noexcept;

/// What the phases may do, and their settings.
struct AcquisitionOptions {
  bool acquire = true;  ///< turn towards a target that one camera sees (else: holding or coasting)
  bool search = true;   ///< search for a target that neither camera sees (else: holding)
  int coast = 0;        ///< frames of the last command after a loss (>= 0)
  double handover_time = 0.2;  ///< s over which a change of phase fades in (>= 0; 0: none)
  /// Distance (length) along a ray before the first triangulation; NaN: 8 head sizes.
  double prior_distance = std::numeric_limits<double>::quiet_NaN();
  SearchOptions search_options;  ///< the spiral
};

/// What the trackers made of one stereo pair.
struct Sighting {
  bool left = false, right = false;  ///< a centroid was found in that image
  bool triangulated = false;         ///< both, and the rays meet in front of both cameras
  bool dropped = false;              ///< no measurement this frame (by design, or no background yet)
};

/// The phase machine and the rates of acquisition and search (header comment).
/// Per frame: phase = update(sighting, q); the rates of that phase (the law,
/// the law on ray_target(), or search_rates()); then command(rates).
class Acquisition {
 public:
  /// Throws std::invalid_argument for coast < 0, handover_time < 0,
  /// prior_distance <= 0 or bad search options (as SpiralSearch).
  explicit Acquisition(const StereoHead& head, AcquisitionOptions options = {});
  /// The options with the defaults resolved.
  [[nodiscard]] const AcquisitionOptions& options() const noexcept { return opt_; }
  /// The search pattern.
  [[nodiscard]] const SpiralSearch& search() const noexcept { return search_; }

  /// The phase of this frame at q = (pan, tilt).  Throws std::invalid_argument for a non-finite q.
  AcquisitionPhase update(const Sighting& sighting, const double q[2]);
  /// The current phase (holding before the first update).
  [[nodiscard]] AcquisitionPhase phase() const noexcept { return phase_; }
  /// In the searching phase: the spiral's rates at q, and the search clock advances by dt.
  [[nodiscard]] Eigen::Vector2d search_rates(const double q[2], double dt);
  /// The point of camera `camera`'s (0 left, 1 right) back-projected ray through
  /// the pixel uv at the prior distance from its centre.  Throws for a non-finite uv.
  [[nodiscard]] Eigen::Vector3d ray_target(const StereoRig& rig, int camera, const double uv[2]) const;
  /// The prior distance (length): the last set_distance(), or the option.
  [[nodiscard]] double prior_distance() const noexcept { return distance_; }
  /// Record the distance of a triangulated target from the cameras' centre
  /// (ignored unless finite and > 0).
  void set_distance(double distance) noexcept;
  /// The rates to command, in place (n = 2 or 3 entries; the first two pan and
  /// tilt, within the joint limits over dt from q): the last command while
  /// coasting, zero while holding, faded after a change of phase.  Throws
  /// std::invalid_argument for n other than 2 or 3, non-finite input or dt <= 0.
  void command(double* rates, int n, const double q[2], double dt);
  /// Seconds since the search started (0 outside a search).
  [[nodiscard]] double search_time() const noexcept { return search_t_; }
  /// Where the current search started.
  [[nodiscard]] const Eigen::Vector2d& search_centre() const noexcept { return centre_; }
  /// Back to the state before the first frame (the prior distance to the option).
  void reset() noexcept;

 private:
  [[nodiscard]] bool law_phase(AcquisitionPhase p) const noexcept;
  SpiralSearch search_;
  AcquisitionOptions opt_;
  std::array<double, 2> lower_{}, upper_{};
  AcquisitionPhase phase_ = AcquisitionPhase::holding;
  double distance_ = 0;
  int lost_ = 0;  // coasting frames so far
  double search_t_ = 0;
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero(), delta_ = Eigen::Vector3d::Zero();
  bool fade_start_ = false;
  int fade_j_ = 0, fade_n_ = 0;
};

}  // namespace cgakin
