// Corners and markers of one stereo pair; see cgakin/control/grasp_measurement.hpp.
#include "cgakin/control/grasp_measurement.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/vision/triangulation.hpp"

namespace cgakin {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(nan);
const Eigen::Vector2d nan2 = Eigen::Vector2d::Constant(nan);

// A pixel coordinate truncated towards zero as Python's int() (the reference loop), kept
// inside +-1e9 so that the conversion is defined for any finite value.
long trunc_px(double x) noexcept { return static_cast<long>(std::clamp(x, -1e9, 1e9)); }

// The window of the prior corners' projections grown by roi_px (the tracker's search
// window), clipped to the image; empty if no projection is finite or it is under 8 px.
cv::Rect corner_window(const std::array<Eigen::Vector2d, 4>& pred, double roi_px, cv::Size size) noexcept {
  double u0 = 1e18, v0 = 1e18, u1 = -1e18, v1 = -1e18;
  bool any = false;
  for (const Eigen::Vector2d& p : pred) {
    if (!p.allFinite()) continue;
    any = true;
    u0 = std::min(u0, p[0]), u1 = std::max(u1, p[0]);
    v0 = std::min(v0, p[1]), v1 = std::max(v1, p[1]);
  }
  if (!any) return {};
  const long a0 = std::max(trunc_px(std::floor(u0 - roi_px)), 0L), b0 = std::max(trunc_px(std::floor(v0 - roi_px)), 0L);
  const long a1 = std::min(trunc_px(std::ceil(u1 + roi_px)) + 1, long(size.width));
  const long b1 = std::min(trunc_px(std::ceil(v1 + roi_px)) + 1, long(size.height));
  if (a1 - a0 < 8 || b1 - b0 < 8) return {};
  return {int(a0), int(b0), int(a1 - a0), int(b1 - b0)};
}

// Triangulate one group (the corners or the markers) if none of it is missing in an image;
// a pair of rays that does not meet in front of both cameras marks the feature and NaNs
// the whole group.  Writes arm-frame points.
template <int K>
void triangulate_group(const StereoRig& rig, const std::array<Eigen::Vector2d, K> (&uv)[2], const Eigen::Matrix4d& T,
                       int first, GraspMissing& missing, std::array<Eigen::Vector3d, K>& X, std::vector<double>& scratch) {
  X.fill(nan3);
  for (int i = 0; i < K; ++i)
    if (missing.has(GraspFeature(first + i))) return;
  double l[2 * K], r[2 * K], xyz[3 * K], gap[K];
  TriangulationStatus st[K];
  for (int i = 0; i < K; ++i) l[2 * i] = uv[0][i][0], l[2 * i + 1] = uv[0][i][1], r[2 * i] = uv[1][i][0], r[2 * i + 1] = uv[1][i][1];
  triangulate(rig, l, r, K, xyz, gap, st, &scratch);  // (153)-(154): the midpoint of the rays
  bool bad = false;
  for (int i = 0; i < K; ++i)
    if (st[i] != TriangulationStatus::ok) missing.set(GraspFeature(first + i), GraspView::triangulation), bad = true;
  if (bad) return;
  for (int i = 0; i < K; ++i)
    X[i] = T.topLeftCorner<3, 3>() * Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) + T.topRightCorner<3, 1>();
}

// Corners near the prior's projections and markers near their predictions in one image.
void measure_view(const Camera& cam, const cv::Mat& img, int side, const std::array<Eigen::Vector3d, 4>& corners_prior,
                  const std::array<Eigen::Vector3d, 3>& markers_predicted, const GraspImageOptions& o,
                  GraspScratch& scratch, GraspMeasurement& out) {
  const GraspView view = side == 0 ? GraspView::left : GraspView::right;
  std::array<Eigen::Vector2d, 4> pc;
  for (int i = 0; i < 4; ++i) cam.project(corners_prior[i].data(), 1, pc[i].data());
  const cv::Rect w = corner_window(pc, o.roi_px, img.size());
  scratch.detected.clear();
  if (!w.empty()) {
    // the detector sees the window alone (a crop), not the frame around it
    scratch.window.resize(std::max<std::size_t>(scratch.window.size(), std::size_t(img.cols) * img.rows));
    cv::Mat crop(w.height, w.width, CV_8UC1, scratch.window.data());
    img(w).copyTo(crop);
    detect_corners(crop, o.corners, scratch.detected);
  }
  const Eigen::Vector2d offset(w.x, w.y);
  for (int i = 0; i < 4; ++i) {
    out.uv_corners[side][i] = nan2;
    if (!nearest_within_gate(scratch.detected.data(), long(scratch.detected.size()), offset, pc[i], o.gate_px,
                             out.uv_corners[side][i]))
      out.missing.set(GraspFeature(i), view);
  }
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector2d pm;
    cam.project(markers_predicted[i].data(), 1, pm.data());
    out.uv_markers[side][i] = nan2;
    if (!marker_centroid(img, pm, o.window_px, o.marker_level, out.uv_markers[side][i]))
      out.missing.set(GraspFeature(4 + i), view);
  }
}

}  // namespace

const char* grasp_feature_name(GraspFeature f) noexcept {
  static const char* names[] = {"x1", "x2", "x3", "x4", "marker0", "marker1", "marker2"};
  const int i = static_cast<int>(f);
  return i >= 0 && i < grasp_feature_count ? names[i] : "unknown";
}

const char* grasp_view_name(GraspView v) noexcept {
  static const char* names[] = {"left", "right", "triangulation", "geometry"};
  const int i = static_cast<int>(v);
  return i >= 0 && i < grasp_view_count ? names[i] : "unknown";
}

bool GraspMissing::has(GraspFeature f) const noexcept {
  for (int v = 0; v < grasp_view_count; ++v)
    if (has(f, GraspView(v))) return true;
  return false;
}

bool GraspMeasurement::corners_found() const noexcept {
  for (const Eigen::Vector3d& p : x)
    if (!p.allFinite()) return false;
  return true;
}

bool GraspMeasurement::markers_found() const noexcept {
  for (const Eigen::Vector3d& p : markers)
    if (!p.allFinite()) return false;
  return true;
}

std::array<Eigen::Vector3d, 8> box_corners(const Eigen::Matrix4d& T, double half) noexcept {
  std::array<Eigen::Vector3d, 8> C;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 4) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 1) ? 1.0 : -1.0);
    C[i] = T.topLeftCorner<3, 3>() * (half * s) + T.topRightCorner<3, 1>();
  }
  return C;
}

std::array<int, 4> grasp_corner_indices(const std::array<Eigen::Vector3d, 8>& C, const Eigen::Vector3d& eye) noexcept {
  int i1 = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int i : {0, 1, 4, 5}) {  // the base: sy = -1
    const double d = (C[i] - eye).norm();
    if (d < best) best = d, i1 = i;
  }
  const int i2 = i1 ^ 4, i3 = i1 ^ 1;  // flip x, flip z
  return {i1, i2, i3, i2 | 2};
}

bool marker_centroid(const cv::Mat& grey, const Eigen::Vector2d& p, double window_px, double level,
                     Eigen::Vector2d& uv) noexcept {
  if (!p.allFinite()) return false;
  const long u0 = std::max(trunc_px(p[0] - window_px), 0L), u1 = std::min(trunc_px(p[0] + window_px) + 1, long(grey.cols));
  const long v0 = std::max(trunc_px(p[1] - window_px), 0L), v1 = std::min(trunc_px(p[1] + window_px) + 1, long(grey.rows));
  double su = 0, sv = 0, sw = 0;
  for (long y = v0; y < v1; ++y) {
    const unsigned char* row = grey.ptr<unsigned char>(int(y));
    for (long x = u0; x < u1; ++x) {
      const double w = row[x] - level;
      if (w > 0) su += w * double(x), sv += w * double(y), sw += w;
    }
  }
  if (!(sw > 0)) return false;
  uv = {su / sw, sv / sw};
  return true;
}

bool nearest_within_gate(const cv::Point2f* det, long n, const Eigen::Vector2d& offset, const Eigen::Vector2d& p,
                         double gate_px, Eigen::Vector2d& uv) noexcept {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d q;
  for (long j = 0; j < n; ++j) {
    const Eigen::Vector2d c(double(det[j].x) + offset[0], double(det[j].y) + offset[1]);
    const double d = (c - p).norm();
    if (d < best) best = d, q = c;
  }
  if (!(best <= gate_px)) return false;  // also false for a NaN prediction
  uv = q;
  return true;
}

Eigen::Matrix4d fit_rigid(const Eigen::Vector3d* a, const Eigen::Vector3d* b, int n) noexcept {
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) ca += a[i], cb += b[i];
  ca /= n, cb /= n;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) H += (a[i] - ca) * (b[i] - cb).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1.0;  // a rotation, not a reflection
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = svd.matrixV() * D * svd.matrixU().transpose();
  T.topRightCorner<3, 1>() = cb - T.topLeftCorner<3, 3>() * ca;
  return T;
}

void check_grey_frame(const cv::Mat& image, cv::Size size, const char* what) {
  if (image.empty()) throw std::invalid_argument(std::string(what) + ": empty image");
  if (image.type() != CV_8UC1)
    throw std::invalid_argument(std::string(what) + ": expected a grey 8-bit image (CV_8UC1), got OpenCV type " +
                                cv::typeToString(image.type()));
  if (image.size() != size)
    throw std::invalid_argument(std::string(what) + ": expected the camera's image size " + std::to_string(size.width) +
                                " x " + std::to_string(size.height) + ", got " + std::to_string(image.cols) + " x " +
                                std::to_string(image.rows));
}

void grasp_measure(const StereoRig& rig, const cv::Mat& left, const cv::Mat& right, const Eigen::Matrix4d& arm_from_head,
                   const std::array<Eigen::Vector3d, 4>& corners_prior,
                   const std::array<Eigen::Vector3d, 3>& markers_predicted,
                   const std::array<Eigen::Vector3d, 3>& markers_in_tool, const GraspImageOptions& o,
                   GraspScratch& scratch, GraspMeasurement& out) {
  check_grey_frame(left, rig.left().image_size(), "left");
  check_grey_frame(right, rig.right().image_size(), "right");
  out.missing = {};
  measure_view(rig.left(), left, 0, corners_prior, markers_predicted, o, scratch, out);
  measure_view(rig.right(), right, 1, corners_prior, markers_predicted, o, scratch, out);
  triangulate_group<4>(rig, out.uv_corners, arm_from_head, 0, out.missing, out.x, scratch.triangulation);
  triangulate_group<3>(rig, out.uv_markers, arm_from_head, 4, out.missing, out.markers, scratch.triangulation);
  out.gripper = out.markers_found() ? fit_rigid(markers_in_tool.data(), out.markers.data(), 3)
                                    : Eigen::Matrix4d::Constant(nan);
}

}  // namespace cgakin
