// Triangulation by lines: the point where two back-projected rays meet or, when
// they miss (always, with noise), the midpoint of their common perpendicular
// (paper section 8.1 and eqs 153-154).
//
// The rays are the OPNS lines L* = up(c) ^ up(c + d) ^ einf (eq 27, 153) of
// the two optical centres c1, c2 and directions d1, d2 (Camera::ray_line
// builds them with the algebra; line_plucker reads back d and m = c x d).
// Their closest points c1 + s d1 and c2 + t d2 are the geometry layer's
// closest points of two lines (closest_point_parameters in incidence.hpp:
// the 2x2 normal equations of |c1 + s d1 - c2 - t d2|^2 -> min, determinant
// |d1 x d2|^2, zero exactly when the lines are parallel).
// The result is the midpoint of the two closest points and the gap is their
// distance (zero when the lines meet).  The hot path evaluates this closed
// form on (c, d), which is the same line as L*; triangulate_lines() does it
// from the multivectors and is tested equal.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "cgakin/geometry/incidence.hpp"
#include "cgakin/vision/stereo_rig.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

/// Outcome per point.
enum class TriangulationStatus : std::uint8_t {
  ok = 0,        ///< the point is in front of both cameras
  parallel = 1,  ///< the rays are parallel (sin of their angle < 1e-7): no point, xyz = NaN, gap = their distance
  behind = 2,    ///< the closest points are not in front of both cameras (a bad match): xyz is still the midpoint
};

/// sin^2 of the angle between rays below which they count as parallel.
inline constexpr double parallel_sin2 = 1e-14;

/// Closest approach of the rays c1 + s d1 and c2 + t d2 through the geometry
/// layer's closest points of two lines (closest_point_parameters,
/// incidence.hpp): writes the midpoint of the two closest points to xyz and
/// their distance to gap, and returns the status.  Allocation-free.
inline TriangulationStatus midpoint_of_rays(const Eigen::Vector3d& c1, const Eigen::Vector3d& d1,
                                            const Eigen::Vector3d& c2, const Eigen::Vector3d& d2, double* xyz,
                                            double* gap) noexcept {
  const LineParameters k = closest_point_parameters(c1, d1, c2, d2, parallel_sin2);
  const Eigen::Vector3d p = c1 + k.s * d1, q = c2 + k.t * d2;
  *gap = (p - q).norm();
  if (k.parallel) {
    // Parallel: no point; the gap is the distance of c2 from line 1.
    xyz[0] = xyz[1] = xyz[2] = std::numeric_limits<double>::quiet_NaN();
    return TriangulationStatus::parallel;
  }
  const Eigen::Vector3d m = 0.5 * (p + q);
  xyz[0] = m[0], xyz[1] = m[1], xyz[2] = m[2];
  // Directions have z_cam = 1, so s and t are the depths in each camera.
  return (k.s > 0 && k.t > 0) ? TriangulationStatus::ok : TriangulationStatus::behind;
}

/// Triangulate n correspondences given in normalized image coordinates
/// (distortion already removed): xy_left, xy_right are n x 2; writes xyz (n x 3),
/// gap (n) and status (n, may be null).  Allocation-free.
void triangulate_normalized(const StereoRig& rig, const double* xy_left, const double* xy_right, long n, double* xyz,
                            double* gap, TriangulationStatus* status) noexcept;

/// Triangulate n pixel correspondences (uv_left, uv_right: n x 2): undistort
/// (cv::undistortPoints with a TermCriteria, into `scratch` which grows as needed), back-project
/// both rays and meet them.  Without distortion no scratch is used and the call
/// is allocation-free.  Throws std::invalid_argument for non-finite pixels.
void triangulate(const StereoRig& rig, const double* uv_left, const double* uv_right, long n, double* xyz, double* gap,
                 TriangulationStatus* status, std::vector<double>* scratch = nullptr);

/// Reference form on two CGA lines (grade-3 OPNS multivectors, e.g. from
/// Camera::ray_line): the meeting point or the midpoint of the common
/// perpendicular, read through line_plucker.  No behind-camera test (a line has
/// no front): returns ok or parallel.
TriangulationStatus triangulate_lines(const Multivector& L1, const Multivector& L2, Eigen::Vector3d& xyz, double& gap);

}  // namespace cgakin
