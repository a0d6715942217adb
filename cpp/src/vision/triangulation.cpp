// Triangulation by the midpoint of the common perpendicular of two rays (section 8.1).
#include "cgakin/vision/triangulation.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cgakin {
namespace {

void check_pixels(const double* uv, long n, const char* which) {
  for (long i = 0; i < 2 * n; ++i)
    if (!std::isfinite(uv[i]))
      throw std::invalid_argument(std::string("triangulate: ") + which + " pixels contain NaN or infinity (point " +
                                  std::to_string(i / 2) + ")");
}

}  // namespace

void triangulate_normalized(const StereoRig& rig, const double* xy_left, const double* xy_right, long n, double* xyz,
                            double* gap, TriangulationStatus* status) noexcept {
  const Camera& L = rig.left();
  const Camera& R = rig.right();
  const Eigen::Vector3d c1 = L.center(), c2 = R.center();
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector3d d1 = L.ray_direction_normalized(xy_left[2 * i], xy_left[2 * i + 1]);
    const Eigen::Vector3d d2 = R.ray_direction_normalized(xy_right[2 * i], xy_right[2 * i + 1]);
    const TriangulationStatus s = midpoint_of_rays(c1, d1, c2, d2, xyz + 3 * i, gap + i);
    if (status) status[i] = s;
  }
}

void triangulate(const StereoRig& rig, const double* uv_left, const double* uv_right, long n, double* xyz, double* gap,
                 TriangulationStatus* status, std::vector<double>* scratch) {
  if (n < 0) throw std::invalid_argument("triangulate: negative point count");
  check_pixels(uv_left, n, "left");
  check_pixels(uv_right, n, "right");
  const Camera& L = rig.left();
  const Camera& R = rig.right();
  if (!L.has_distortion() && !R.has_distortion()) {
    // Fused: K^-1 inline, no buffer.
    const cv::Matx33d Ki = L.K().inv(), Kj = R.K().inv();
    const Eigen::Vector3d c1 = L.center(), c2 = R.center();
    for (long i = 0; i < n; ++i) {
      const double ul = uv_left[2 * i], vl = uv_left[2 * i + 1], ur = uv_right[2 * i], vr = uv_right[2 * i + 1];
      const Eigen::Vector3d d1 =
          L.ray_direction_normalized(Ki(0, 0) * ul + Ki(0, 1) * vl + Ki(0, 2), Ki(1, 1) * vl + Ki(1, 2));
      const Eigen::Vector3d d2 =
          R.ray_direction_normalized(Kj(0, 0) * ur + Kj(0, 1) * vr + Kj(0, 2), Kj(1, 1) * vr + Kj(1, 2));
      const TriangulationStatus s = midpoint_of_rays(c1, d1, c2, d2, xyz + 3 * i, gap + i);
      if (status) status[i] = s;
    }
    return;
  }
  std::vector<double> local;
  std::vector<double>& buf = scratch ? *scratch : local;
  if (buf.size() < static_cast<std::size_t>(4 * n)) buf.resize(4 * n);
  L.normalize(uv_left, n, buf.data());
  R.normalize(uv_right, n, buf.data() + 2 * n);
  triangulate_normalized(rig, buf.data(), buf.data() + 2 * n, n, xyz, gap, status);
}

TriangulationStatus triangulate_lines(const Multivector& L1, const Multivector& L2, Eigen::Vector3d& xyz, double& gap) {
  Eigen::Vector3d d1, m1, d2, m2;
  line_plucker(L1, d1, m1);
  line_plucker(L2, d2, m2);
  // The point of each line nearest the origin: p = d x m / |d|^2 (m = c x d).
  auto foot = [](const Eigen::Vector3d& d, const Eigen::Vector3d& m) -> Eigen::Vector3d {
    const double dd = d.squaredNorm();
    if (!(dd > 0)) throw std::invalid_argument("triangulate_lines: a line has zero direction");
    return d.cross(m) / dd;
  };
  const TriangulationStatus s = midpoint_of_rays(foot(d1, m1), d1, foot(d2, m2), d2, xyz.data(), &gap);
  return s == TriangulationStatus::behind ? TriangulationStatus::ok : s;
}

}  // namespace cgakin
