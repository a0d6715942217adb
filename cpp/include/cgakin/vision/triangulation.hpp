// Triangulation by lines: the point where two back-projected rays meet or, when
// they miss (always, with noise), the midpoint of their common perpendicular
// (paper section 8.1 and eqs 153-154).
//
// The rays are the OPNS lines L* = up(c) ^ up(c + d) ^ einf (eq 27, 153) of
// the two optical centres c1, c2 and directions d1, d2 (Camera::ray_line
// builds them with the algebra; line_plucker reads back d and m = c x d).
// Their closest points c1 + s d1 and c2 + t d2 solve the 2x2 normal equations
// of |c1 + s d1 - c2 - t d2|^2 ->  min:
//   [d1.d1  -d1.d2] [s]   [-d1.w]
//   [d1.d2  -d2.d2] [t] = [-d2.w],   w = c1 - c2,
// with determinant |d1 x d2|^2 (zero exactly when the lines are parallel).
// The result is the midpoint of the two closest points and the gap is their
// distance (zero when the lines meet).  The hot path evaluates this closed
// form on (c, d), which is the same line as L*; triangulate_lines() does it
// from the multivectors and is tested equal.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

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

/// Closest approach of the lines c1 + s d1 and c2 + t d2: writes the midpoint
/// and returns the status; gap = distance of the closest points.  Allocation-free.
inline TriangulationStatus midpoint_of_rays(const double c1[3], const double d1[3], const double c2[3],
                                            const double d2[3], double xyz[3], double* gap) noexcept {
  const double w0 = c1[0] - c2[0], w1 = c1[1] - c2[1], w2 = c1[2] - c2[2];
  const double a = d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2];
  const double b = d1[0] * d2[0] + d1[1] * d2[1] + d1[2] * d2[2];
  const double c = d2[0] * d2[0] + d2[1] * d2[1] + d2[2] * d2[2];
  const double d = d1[0] * w0 + d1[1] * w1 + d1[2] * w2;
  const double e = d2[0] * w0 + d2[1] * w1 + d2[2] * w2;
  const double den = a * c - b * b;  // |d1 x d2|^2
  if (!(den > parallel_sin2 * a * c)) {
    // Parallel: the distance of c2 from line 1.
    const double s0 = -d / a;
    const double g0 = w0 + s0 * d1[0], g1 = w1 + s0 * d1[1], g2 = w2 + s0 * d1[2];
    *gap = std::sqrt(g0 * g0 + g1 * g1 + g2 * g2);
    xyz[0] = xyz[1] = xyz[2] = std::numeric_limits<double>::quiet_NaN();
    return TriangulationStatus::parallel;
  }
  const double inv = 1.0 / den;
  const double s = (b * e - c * d) * inv, t = (a * e - b * d) * inv;
  const double p0 = c1[0] + s * d1[0], p1 = c1[1] + s * d1[1], p2 = c1[2] + s * d1[2];
  const double q0 = c2[0] + t * d2[0], q1 = c2[1] + t * d2[1], q2 = c2[2] + t * d2[2];
  xyz[0] = 0.5 * (p0 + q0);
  xyz[1] = 0.5 * (p1 + q1);
  xyz[2] = 0.5 * (p2 + q2);
  *gap = std::sqrt((p0 - q0) * (p0 - q0) + (p1 - q1) * (p1 - q1) + (p2 - q2) * (p2 - q2));
  // Directions have z_cam = 1, so s and t are the depths in each camera.
  return (s > 0 && t > 0) ? TriangulationStatus::ok : TriangulationStatus::behind;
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
TriangulationStatus triangulate_lines(const Multivector& L1, const Multivector& L2, double xyz[3], double* gap);

}  // namespace cgakin
