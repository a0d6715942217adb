// What one stereo pair tells the grasp loop (section 10 on images, Figs. 29-32):
// the object's key corners x1..x4 (155) and the gripper's three markers (159), found
// in each image near where the loop predicts them, triangulated by lines (eqs
// 153-154, section 8.1) and mapped into the arm's frame; the gripper pose fitted to
// the markers.  The circles and the control step are in grasp_loop.hpp.
//
// The search is gated (a tracker's window, not a whole-image search):
//   * corners: Shi-Tomasi corners (vision/features.hpp) in the bounding box of the
//     prior corners' projections grown by roi_px, copied out of the frame first (so
//     the detector sees only the window, as a tracker's crop); for each prior corner
//     the detected corner nearest its projection, if within gate_px;
//   * markers: the intensity-weighted centroid of the pixels brighter than
//     marker_level in the square of half size window_px about each marker's predicted
//     projection (the encoders' forward kinematics carries the markers).
// A feature not found in an image, or whose rays do not meet in front of both
// cameras, is reported in GraspMissing (feature, view); its group (the corners or the
// markers) is then NaN: a measurement is never a guess.
//
// The corner detector's quality threshold is relative to the window's strongest corner,
// so a window without the box (absent, hidden) still yields corners: floor texture,
// image noise, a distractor's corner.  Three checks, none relative, keep them out:
//   * strength: a detected corner counts only if the smaller eigenvalue of its mean
//     structure tensor (central differences over the block_size^2 pixels about it) is
//     at least min_corner_strength, in (grey level / px)^2: an absolute contrast, the
//     same in any length unit;
//   * the rays: the gap of a corner's two rays, in pixels at the point's depth
//     (gap fx / z, z in the left camera), at most max_ray_gap_px; else the corner is
//     missed in the triangulation (two image corners that are not one 3D point);
//   * the box model: the rigid fit (Kabsch) of the model's x1..x4 (the prior's, any
//     rigid pose of the model: the residual does not depend on it) to the triangulated
//     corners leaves every corner within model_tolerance = model_px * z^2 / (fx b) of
//     its fitted place -- model_px pixels of disparity at the corners' largest depth z
//     (b the baseline), the depth a disparity error of model_px moves a point by; else
//     all four corners are missed in the geometry.
// The verdict and its numbers are in GraspMeasurement (corners, ray_gap_px,
// model_residual, model_tolerance); grasp_corner_reason() says it in words.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cgakin/vision/features.hpp"
#include "cgakin/vision/stereo_rig.hpp"
#include "cgakin/vision/target_pose.hpp"

namespace cgakin {

/// The features the grasp loop looks for: the object's corners x1..x4 and the gripper's markers.
enum class GraspFeature : std::uint8_t { x1 = 0, x2, x3, x4, marker0, marker1, marker2 };
inline constexpr int grasp_feature_count = 7;  ///< x1..x4, marker0..marker2
/// "x1" .. "x4", "marker0" .. "marker2".
[[nodiscard]] const char* grasp_feature_name(GraspFeature f) noexcept;

/// Where a feature was missed: in an image, in the triangulation (rays that do not meet
/// in front of both cameras), or in the geometry (corners that give no circle).
enum class GraspView : std::uint8_t { left = 0, right, triangulation, geometry };
inline constexpr int grasp_view_count = 4;  ///< left, right, triangulation, geometry
/// "left", "right", "triangulation", "geometry".
[[nodiscard]] const char* grasp_view_name(GraspView v) noexcept;

/// The set of (feature, view) pairs that were missed (a bit mask; no allocation).
struct GraspMissing {
  std::uint32_t bits = 0;  ///< bit (view * grasp_feature_count + feature)
  /// Record that `f` was missed in `v`.
  void set(GraspFeature f, GraspView v) noexcept { bits |= 1u << bit(f, v); }
  /// True if `f` was missed in `v`.
  [[nodiscard]] bool has(GraspFeature f, GraspView v) const noexcept { return (bits >> bit(f, v)) & 1u; }
  /// True if `f` was missed anywhere.
  [[nodiscard]] bool has(GraspFeature f) const noexcept;
  /// True if anything was missed.
  [[nodiscard]] bool any() const noexcept { return bits != 0; }
  /// The bit of a pair.
  static int bit(GraspFeature f, GraspView v) noexcept {
    return static_cast<int>(v) * grasp_feature_count + static_cast<int>(f);
  }
};

/// The verdict on the corners x1..x4 of one stereo pair (the first check that failed).
enum class GraspCornerVerdict : std::uint8_t {
  found = 0,     ///< all four found, their rays meet, and they fit the box model
  not_found,     ///< a corner (at least min_corner_strength) not within gate_px in an image
  not_in_front,  ///< a corner's rays do not meet in front of both cameras
  rays_apart,    ///< a corner's rays miss each other by more than max_ray_gap_px
  off_model      ///< the four points do not fit the box model within model_tolerance
};
/// "found", "not_found", "not_in_front", "rays_apart", "off_model".
[[nodiscard]] const char* grasp_corner_verdict_name(GraspCornerVerdict v) noexcept;

/// Pixel tolerances and detector settings of the measurement (pixels and grey levels:
/// the same in any length unit).
struct GraspImageOptions {
  double gate_px = 6.0;        ///< a detected corner counts if within this of the prior's projection
  double roi_px = 20.0;        ///< the corner search window: the prior's projections grown by this
  double window_px = 5.0;      ///< half size of a marker's centroid window about its prediction
  double marker_level = 200.0; ///< grey level above which a pixel belongs to a marker
  CornerOptions corners{300, 0.01, 3.0, 3, 5};  ///< Shi-Tomasi settings in the window
  /// (grey level / px)^2: the smallest structure-tensor eigenvalue of a corner that counts.
  /// 20: an ideal 90-degree corner of contrast C (blur 0.5 px) has C^2 / 27 to C^2 / 19, so
  /// corners of edges of 20 to 25 grey levels and more count; sensor noise of sigma grey
  /// levels alone reaches about 1.5 sigma^2 (its gradients' variance is sigma^2 / 2), so
  /// noise up to sigma = 3 does not.
  double min_corner_strength = 20.0;
  /// Pixels: the largest gap of a corner's rays at its depth.  1: a true match misses by its
  /// corners' sub-pixel localisation error; two unrelated corners, each anywhere within
  /// gate_px of its prediction, by up to 2 gate_px.
  double max_ray_gap_px = 1.0;
  /// Pixels of disparity: the box-model tolerance (model_tolerance in the header comment).
  /// 0.5: corners found to 0.25 px in each image are off by at most 0.5 px of disparity.
  double model_px = 0.5;
};

/// What one stereo pair gave.  Points are in the ARM's frame; NaN where not found.
struct GraspMeasurement {
  GraspMissing missing;  ///< every (feature, view) missed; none: all found
  std::array<Eigen::Vector3d, 4> x;        ///< corners x1..x4 (all NaN if any is missing)
  std::array<Eigen::Vector3d, 3> markers;  ///< markers (all NaN if any is missing)
  Eigen::Matrix4d gripper;                 ///< the gripper pose fitted to the markers (NaN if missing)
  std::array<Eigen::Vector2d, 4> uv_corners[2];  ///< corner pixels found (left, right); NaN if not
  std::array<Eigen::Vector2d, 3> uv_markers[2];  ///< marker pixels found (left, right); NaN if not
  GraspCornerVerdict corners = GraspCornerVerdict::not_found;  ///< the corners' verdict
  double ray_gap_px = std::numeric_limits<double>::quiet_NaN();  ///< largest ray gap of the corners (px; NaN if untried)
  double max_ray_gap_px = std::numeric_limits<double>::quiet_NaN();  ///< the options' bound on it (px)
  double model_residual = std::numeric_limits<double>::quiet_NaN();  ///< largest box-model residual (length; NaN if untried)
  double model_tolerance = std::numeric_limits<double>::quiet_NaN(); ///< its bound at these depths (length)
  /// True if all four corners were found and triangulated.
  [[nodiscard]] bool corners_found() const noexcept;
  /// True if all three markers were found and triangulated.
  [[nodiscard]] bool markers_found() const noexcept;
};

/// The corners' verdict in words, with the numbers of the check that failed, e.g.
/// "corners inconsistent with the box model: residual 0.031 > tolerance 0.017 (length
/// units of the rig)"; "" when found.  (Allocates: for reports, not the hot path.)
[[nodiscard]] std::string grasp_corner_reason(const GraspMeasurement& m);

/// The strength of a corner at (u, v) of `grey` (CV_8UC1, not checked): the smaller
/// eigenvalue of the mean structure tensor [gx^2 gx gy; gx gy gy^2] of the central
/// differences gx = (I(x+1) - I(x-1)) / 2 over the block x block pixels about the pixel
/// nearest (u, v), clipped to the image, in (grey level / px)^2.  0 if no pixel is inside.
[[nodiscard]] double corner_strength(const cv::Mat& grey, double u, double v, int block) noexcept;

/// Working memory of grasp_measure, kept from frame to frame (no allocation once grown).
struct GraspScratch {
  std::vector<cv::Point2f> detected;    ///< corners found in the current window
  std::vector<unsigned char> window;    ///< the window copied out of the frame
  std::vector<double> triangulation;    ///< undistortion scratch of triangulate
};

/// The 8 corners of a cube of half size `half` at pose T (4x4), ordered by the signs
/// (x, y, z) over (-1, 1), z fastest: index 4 ix + 2 iy + iz (the renderer's and
/// MujocoSim.truth()'s order).
[[nodiscard]] std::array<Eigen::Vector3d, 8> box_corners(const Eigen::Matrix4d& T, double half) noexcept;

/// Indices into box_corners of x1, x2, x3 (the base y = -half) and x4 (the top corner
/// above x2): x1 the base corner nearest `eye` (the left camera's centre), x2 and x3 its
/// neighbours along x and z.  x4 is a silhouette corner, found whatever the shading.
[[nodiscard]] std::array<int, 4> grasp_corner_indices(const std::array<Eigen::Vector3d, 8>& corners,
                                                      const Eigen::Vector3d& eye) noexcept;

/// The intensity-weighted centroid of the pixels above `level` in the square of half size
/// window_px about `predicted` (truncated to whole pixels as the reference loop did,
/// clipped to the image).  Returns false (uv untouched) if `predicted` is not finite or the
/// window holds no such pixel.  `grey`: CV_8UC1 (not checked: the hot path).
bool marker_centroid(const cv::Mat& grey, const Eigen::Vector2d& predicted, double window_px, double level,
                     Eigen::Vector2d& uv) noexcept;

/// The detected point nearest `predicted` (the first of equals), if within gate_px.
bool nearest_within_gate(const cv::Point2f* detected, long n, const Eigen::Vector2d& offset,
                         const Eigen::Vector2d& predicted, double gate_px, Eigen::Vector2d& uv) noexcept;

// fit_rigid (the Kabsch fit of the markers and of the box model) is the vision layer's,
// cgakin/vision/target_pose.hpp.

/// Corners and markers of one stereo pair (see the header comment): `left`, `right` grey
/// CV_8UC1 frames of the rig's image sizes; the prior corners x1..x4 (a rigid image of the
/// box model: the model check fits them to what is seen) and the predicted
/// markers in the rig's (head) frame; `arm_from_head` maps the triangulated points into
/// the arm's frame; `markers_in_tool` is the marker layout (the gripper pose is fitted to
/// it).  Throws std::invalid_argument naming the image for a wrong type or size.
void grasp_measure(const StereoRig& rig, const cv::Mat& left, const cv::Mat& right,
                   const Eigen::Matrix4d& arm_from_head, const std::array<Eigen::Vector3d, 4>& corners_prior,
                   const std::array<Eigen::Vector3d, 3>& markers_predicted,
                   const std::array<Eigen::Vector3d, 3>& markers_in_tool, const GraspImageOptions& options,
                   GraspScratch& scratch, GraspMeasurement& out);

/// Throws std::invalid_argument unless `image` is CV_8UC1 of `size` (naming `what`).
void check_grey_frame(const cv::Mat& image, cv::Size size, const char* what);

}  // namespace cgakin
