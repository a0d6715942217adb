// Corners and markers of one stereo pair; see cgakin/control/grasp_measurement.hpp.
#include "cgakin/control/grasp_measurement.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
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
// the whole group.  Writes arm-frame points, and the head-frame points and the gaps in
// pixels at their depths (gap fx / z, z in the left camera) to head and gap_px.
template <int K>
bool triangulate_group(const StereoRig& rig, const std::array<Eigen::Vector2d, K> (&uv)[2], const Eigen::Matrix4d& T,
                       int first, GraspMissing& missing, std::array<Eigen::Vector3d, K>& X,
                       std::array<Eigen::Vector3d, K>& head, std::array<double, K>& gap_px, std::vector<double>& scratch) {
  X.fill(nan3);
  for (int i = 0; i < K; ++i)
    if (missing.has(GraspFeature(first + i))) return false;
  double l[2 * K], r[2 * K], xyz[3 * K], gap[K];
  TriangulationStatus st[K];
  for (int i = 0; i < K; ++i) l[2 * i] = uv[0][i][0], l[2 * i + 1] = uv[0][i][1], r[2 * i] = uv[1][i][0], r[2 * i + 1] = uv[1][i][1];
  triangulate(rig, l, r, K, xyz, gap, st, &scratch);  // (153)-(154): the midpoint of the rays
  bool bad = false;
  for (int i = 0; i < K; ++i)
    if (st[i] != TriangulationStatus::ok) missing.set(GraspFeature(first + i), GraspView::triangulation), bad = true;
  if (bad) return false;
  const Camera& c = rig.left();
  for (int i = 0; i < K; ++i) {
    head[i] = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    const double z = c.R()(2, 0) * head[i][0] + c.R()(2, 1) * head[i][1] + c.R()(2, 2) * head[i][2] + c.t()[2];
    gap_px[i] = gap[i] * c.K()(0, 0) / z;  // z > 0: in front (status ok)
    X[i] = T.topLeftCorner<3, 3>() * head[i] + T.topRightCorner<3, 1>();
  }
  return true;
}

// The rays' and the box model's checks of the triangulated corners (the header comment):
// sets the verdict and its numbers, and on failure marks the corners and NaNs them.
void check_corners(const StereoRig& rig, const std::array<Eigen::Vector3d, 4>& model,
                   const std::array<Eigen::Vector3d, 4>& head, const std::array<double, 4>& gap_px,
                   const GraspImageOptions& o, GraspMeasurement& out) {
  out.max_ray_gap_px = o.max_ray_gap_px;
  out.ray_gap_px = *std::max_element(gap_px.begin(), gap_px.end());
  bool apart = false;
  for (int i = 0; i < 4; ++i)
    if (!(gap_px[i] <= o.max_ray_gap_px)) out.missing.set(GraspFeature(i), GraspView::triangulation), apart = true;
  if (apart) {
    out.corners = GraspCornerVerdict::rays_apart;
    out.x.fill(nan3);
    return;
  }
  const Camera& c = rig.left();
  double z = 0;  // the largest depth in the left camera
  for (const Eigen::Vector3d& p : head)
    z = std::max(z, c.R()(2, 0) * p[0] + c.R()(2, 1) * p[1] + c.R()(2, 2) * p[2] + c.t()[2]);
  out.model_tolerance = o.model_px * z * z / (c.K()(0, 0) * rig.baseline());  // depth of model_px of disparity
  const Eigen::Matrix4d F = fit_rigid(model.data(), head.data(), 4);  // the model onto the points
  out.model_residual = 0;
  for (int i = 0; i < 4; ++i)
    out.model_residual = std::max(
        out.model_residual, (F.topLeftCorner<3, 3>() * model[i] + F.topRightCorner<3, 1>() - head[i]).norm());
  if (!(out.model_residual <= out.model_tolerance)) {
    for (int i = 0; i < 4; ++i) out.missing.set(GraspFeature(i), GraspView::geometry);
    out.corners = GraspCornerVerdict::off_model;
    out.x.fill(nan3);
    return;
  }
  out.corners = GraspCornerVerdict::found;
}

// Keep the detected corners (crop pixels) at least min_strength strong, in place.
void drop_weak(const cv::Mat& crop, int block, double min_strength, std::vector<cv::Point2f>& det) noexcept {
  std::size_t k = 0;
  for (const cv::Point2f& p : det)
    if (corner_strength(crop, p.x, p.y, block) >= min_strength) det[k++] = p;
  det.resize(k);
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
    drop_weak(crop, o.corners.block_size, o.min_corner_strength, scratch.detected);  // absolute, not relative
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

const char* grasp_corner_verdict_name(GraspCornerVerdict v) noexcept {
  static const char* names[] = {"found", "not_found", "not_in_front", "rays_apart", "off_model"};
  const int i = static_cast<int>(v);
  return i >= 0 && i < 5 ? names[i] : "unknown";
}

std::string grasp_corner_reason(const GraspMeasurement& m) {
  std::ostringstream s;
  switch (m.corners) {
    case GraspCornerVerdict::found: return "";
    case GraspCornerVerdict::not_found:
      s << "corners not found:";
      for (int v = 0; v < 2; ++v)
        for (int f = 0; f < 4; ++f)
          if (m.missing.has(GraspFeature(f), GraspView(v)))
            s << ' ' << grasp_feature_name(GraspFeature(f)) << " (" << grasp_view_name(GraspView(v)) << ")";
      s << " (no corner of the minimum strength within the gate)";
      break;
    case GraspCornerVerdict::not_in_front: s << "corners' rays do not meet in front of both cameras"; break;
    case GraspCornerVerdict::rays_apart:
      s << "corners' rays apart: gap " << m.ray_gap_px << " px > tolerance " << m.max_ray_gap_px << " px";
      break;
    case GraspCornerVerdict::off_model:
      s << "corners inconsistent with the box model: residual " << m.model_residual << " > tolerance "
        << m.model_tolerance << " (length units of the rig)";
      break;
  }
  return s.str();
}

double corner_strength(const cv::Mat& g, double u, double v, int block) noexcept {
  if (!(std::isfinite(u) && std::isfinite(v))) return 0.0;
  const long cu = std::lround(std::clamp(u, -1e9, 1e9)), cv_ = std::lround(std::clamp(v, -1e9, 1e9));
  const long r = block / 2;  // an odd block is centred; an even one reaches one pixel less to the left
  const long u0 = std::max(cu - r, 1L), u1 = std::min(cu - r + block, long(g.cols) - 1);
  const long v0 = std::max(cv_ - r, 1L), v1 = std::min(cv_ - r + block, long(g.rows) - 1);
  double a = 0, b = 0, c = 0;
  long n = 0;
  for (long y = v0; y < v1; ++y) {
    const unsigned char *up = g.ptr<unsigned char>(int(y - 1)), *row = g.ptr<unsigned char>(int(y)),
                        *dn = g.ptr<unsigned char>(int(y + 1));
    for (long x = u0; x < u1; ++x, ++n) {
      const double gx = 0.5 * (double(row[x + 1]) - double(row[x - 1])), gy = 0.5 * (double(dn[x]) - double(up[x]));
      a += gx * gx, b += gx * gy, c += gy * gy;
    }
  }
  if (n == 0) return 0.0;
  a /= n, b /= n, c /= n;
  return 0.5 * (a + c) - std::sqrt(0.25 * (a - c) * (a - c) + b * b);  // the smaller eigenvalue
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
  out.ray_gap_px = out.max_ray_gap_px = out.model_residual = out.model_tolerance = nan;
  std::array<Eigen::Vector3d, 4> head;
  std::array<double, 4> gap_px;
  bool seen = true;
  for (int i = 0; i < 4; ++i) seen = seen && !out.missing.has(GraspFeature(i));
  if (triangulate_group<4>(rig, out.uv_corners, arm_from_head, 0, out.missing, out.x, head, gap_px, scratch.triangulation))
    check_corners(rig, corners_prior, head, gap_px, o, out);  // the prior corners: a rigid image of the model
  else
    out.corners = seen ? GraspCornerVerdict::not_in_front : GraspCornerVerdict::not_found;
  std::array<Eigen::Vector3d, 3> head_m;
  std::array<double, 3> gap_m;
  triangulate_group<3>(rig, out.uv_markers, arm_from_head, 4, out.missing, out.markers, head_m, gap_m,
                       scratch.triangulation);
  out.gripper = out.markers_found() ? fit_rigid(markers_in_tool.data(), out.markers.data(), 3)
                                    : Eigen::Matrix4d::Constant(nan);
}

}  // namespace cgakin
