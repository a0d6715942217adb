// StereoRenderer: projected geometry drawn with OpenCV in painter's order.
#include "cgakin/vision/renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace cgakin {
namespace {

constexpr double near_z = 1e-3;  // metres in front of the camera
constexpr int shift = 4;         // sub-pixel bits of cv::fillConvexPoly / cv::circle
constexpr double one = 1 << shift;

// Ideal (distortion-free) pixel of a world point; returns the camera depth z.
double ideal_pixel(const Camera& cam, const Eigen::Vector3d& X, cv::Point2d& uv) {
  const Eigen::Vector3d x = matx_mul(cam.R(), X) + cam.t();
  if (x[2] > 0) {
    const cv::Matx33d& K = cam.K();
    const double xn = x[0] / x[2], yn = x[1] / x[2];
    uv = {K(0, 0) * xn + K(0, 1) * yn + K(0, 2), K(1, 1) * yn + K(1, 2)};
  }
  return x[2];
}

struct Polygon {
  double depth;                      // distance from the optical centre, painter's key
  std::vector<Eigen::Vector3d> vertices;   // world
  cv::Scalar color;
};

Eigen::Vector3d unit(const Eigen::Vector3d& v) {
  const double n = v.norm();
  if (!(n > 0)) throw std::invalid_argument("StereoRenderer: zero-length direction in the scene");
  return v / n;
}

// Two unit vectors orthogonal to n (and to each other).
void basis_of(const Eigen::Vector3d& n, Eigen::Vector3d& a, Eigen::Vector3d& b) {
  const Eigen::Vector3d helper = std::abs(n[0]) < 0.9 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 1, 0);
  a = unit(n.cross(helper));
  b = n.cross(a);
}

std::vector<Eigen::Vector3d> circle_points(const Eigen::Vector3d& c, const Eigen::Vector3d& n, double r, int k = 72) {
  Eigen::Vector3d a, b;
  basis_of(unit(n), a, b);
  std::vector<Eigen::Vector3d> p;
  p.reserve(k);
  for (int i = 0; i < k; ++i) {
    const double t = 2 * CV_PI * i / k;
    p.push_back(c + r * (std::cos(t) * a + std::sin(t) * b));
  }
  return p;
}

std::array<Eigen::Vector3d, 8> box_corners(const Box& b) {
  std::array<Eigen::Vector3d, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local((i & 1 ? 1 : -1) * b.half_size[0], (i & 2 ? 1 : -1) * b.half_size[1],
                          (i & 4 ? 1 : -1) * b.half_size[2]);
    c[i] = b.center + matx_mul(b.rotation, local);
  }
  return c;
}

cv::Mat distortion_map(const Camera& cam) {
  if (!cam.has_distortion()) return {};
  const cv::Size s = cam.image_size();
  std::vector<double> grid(2 * static_cast<std::size_t>(s.area())), ideal(grid.size());
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      grid[2 * (static_cast<std::size_t>(v) * s.width + u)] = u;
      grid[2 * (static_cast<std::size_t>(v) * s.width + u) + 1] = v;
    }
  cam.undistort(grid.data(), s.area(), ideal.data());
  cv::Mat map(s, CV_32FC2);
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      const std::size_t k = 2 * (static_cast<std::size_t>(v) * s.width + u);
      map.at<cv::Vec2f>(v, u) = cv::Vec2f(static_cast<float>(ideal[k]), static_cast<float>(ideal[k + 1]));
    }
  return map;
}

}  // namespace

cv::Mat plane_texture(const TexturedPlane& p) {
  if (p.texture_size < 8) throw std::invalid_argument("plane_texture: texture_size must be >= 8");
  cv::RNG rng(p.seed);
  const cv::Size size(p.texture_size, p.texture_size);
  cv::Mat coarse(12, 12, CV_32F), fine(48, 48, CV_32F), a, b;
  rng.fill(coarse, cv::RNG::UNIFORM, -1.0, 1.0);
  rng.fill(fine, cv::RNG::UNIFORM, -1.0, 1.0);
  cv::resize(coarse, a, size, 0, 0, cv::INTER_CUBIC);
  cv::resize(fine, b, size, 0, 0, cv::INTER_CUBIC);
  cv::Mat t = p.base + p.contrast * (0.7 * a + 0.3 * b);
  cv::Mat out;
  t.convertTo(out, CV_8U);
  return out;
}

StereoRenderer::StereoRenderer(StereoRig rig) : rig_(std::move(rig)) {
  map_left_ = distortion_map(rig_.left());
  map_right_ = distortion_map(rig_.right());
}

namespace {

// 1. The background plane: a homography of its texture, H = P [u/n v/n o].
void draw_background(const Camera& cam, const TexturedPlane& bg, cv::Mat& img) {
  if (!bg.enabled) return;
  const double n = bg.texture_size;
  bool in_front = true;
  const std::array<Eigen::Vector3d, 4> corners = {bg.origin, bg.origin + bg.axis_u, bg.origin + bg.axis_v,
                                                  bg.origin + bg.axis_u + bg.axis_v};
  for (const Eigen::Vector3d& c : corners) {
    cv::Point2d uv;
    in_front = in_front && ideal_pixel(cam, c, uv) > near_z;
  }
  if (!in_front) return;
  const cv::Matx34d P = cam.projection_matrix();
  cv::Matx43d A(bg.axis_u[0] / n, bg.axis_v[0] / n, bg.origin[0], bg.axis_u[1] / n, bg.axis_v[1] / n,
                bg.origin[1], bg.axis_u[2] / n, bg.axis_v[2] / n, bg.origin[2], 0, 0, 1);
  const cv::Matx33d H = P * A;
  cv::Mat tex, tex3;
  tex = plane_texture(bg);
  cv::cvtColor(tex, tex3, cv::COLOR_GRAY2BGR);
  cv::warpPerspective(tex3, img, cv::Mat(H), cv::Size(img.cols, img.rows), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
}

// 2a. The front faces of the boxes, the silhouettes of the balls and the discs, far to near.
std::vector<Polygon> scene_polygons(const Camera& cam, const Scene& scene) {
  const Eigen::Vector3d C = cam.center();
  const Eigen::Vector3d light = unit(Eigen::Vector3d(0.3, -0.6, -0.75));
  std::vector<Polygon> polys;
  for (const Box& b : scene.boxes) {
    const auto c = box_corners(b);
    // Faces as corner indices, counter-clockwise seen from outside.
    static const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
      const Eigen::Vector3d centre = 0.25 * (c[f[0]] + c[f[1]] + c[f[2]] + c[f[3]]);
      const Eigen::Vector3d normal = unit((c[f[1]] - c[f[0]]).cross(c[f[3]] - c[f[0]]));
      if (normal.dot(C - centre) <= 0) continue;  // back face
      const double shade = 0.55 + 0.45 * std::abs(normal.dot(light));
      polys.push_back({(centre - C).norm(), {c[f[0]], c[f[1]], c[f[2]], c[f[3]]}, b.color * shade});
    }
  }
  for (const Ball& s : scene.balls) {
    const Eigen::Vector3d to = s.center - C;
    const double D = to.norm();
    if (!(D > s.radius)) continue;
    const Eigen::Vector3d nrm = to / D;
    // The silhouette is the circle of tangency seen from C.
    const double r = s.radius * std::sqrt(1 - s.radius * s.radius / (D * D));
    polys.push_back({D - s.radius, circle_points(s.center - (s.radius * s.radius / D) * nrm, nrm, r), s.color});
  }
  for (const Disc& d : scene.discs) polys.push_back({(d.center - C).norm(), circle_points(d.center, d.normal, d.radius), d.color});
  std::stable_sort(polys.begin(), polys.end(), [](const Polygon& a, const Polygon& b) { return a.depth > b.depth; });
  return polys;
}

// 2b, 3. The polygons in painter's order, then the markers on top.
void paint(const Camera& cam, const std::vector<Polygon>& polys, const std::vector<Marker>& markers, cv::Mat& img) {
  std::vector<cv::Point> pts;
  for (const Polygon& p : polys) {
    pts.clear();
    bool ok = true;
    for (const Eigen::Vector3d& X : p.vertices) {
      cv::Point2d uv;
      if (ideal_pixel(cam, X, uv) <= near_z || std::abs(uv.x) > 1e5 || std::abs(uv.y) > 1e5) {
        ok = false;
        break;
      }
      pts.emplace_back(cvRound(uv.x * one), cvRound(uv.y * one));
    }
    if (ok) cv::fillConvexPoly(img, pts, p.color, cv::LINE_AA, shift);
  }
  for (const Marker& m : markers) {
    cv::Point2d uv;
    if (ideal_pixel(cam, m.position, uv) <= near_z || std::abs(uv.x) > 1e5 || std::abs(uv.y) > 1e5) continue;
    cv::circle(img, cv::Point(cvRound(uv.x * one), cvRound(uv.y * one)), cvRound(m.radius_px * one), m.color,
               cv::FILLED, cv::LINE_AA, shift);
  }
}

// 4. Lens distortion, grey conversion, blur, noise.
void finish_image(const cv::Mat& dmap, double background, const RenderOptions& o, std::uint64_t seed, cv::Mat& img) {
  if (!dmap.empty()) {
    cv::Mat d;
    cv::remap(img, d, dmap, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(background));
    img = d;
  }
  if (!o.color) {
    cv::Mat g;
    cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
    img = g;
  }
  if (o.blur_sigma > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), o.blur_sigma);
  if (o.noise_sigma > 0) {
    cv::RNG rng(seed);
    cv::Mat noise(img.size(), CV_MAKETYPE(CV_32F, img.channels()));
    rng.fill(noise, cv::RNG::NORMAL, 0.0, o.noise_sigma);
    cv::Mat f;
    img.convertTo(f, CV_32F);
    f += noise;
    f.convertTo(img, CV_8U);  // rounds and saturates
  }
}

}  // namespace

cv::Mat StereoRenderer::render_view(const Camera& cam, const cv::Mat& dmap, const Scene& scene,
                                    const RenderOptions& o, std::uint64_t seed) const {
  const TexturedPlane& bg = scene.background;
  cv::Mat img(cam.image_size(), CV_8UC3, cv::Scalar::all(bg.base));
  draw_background(cam, bg, img);
  paint(cam, scene_polygons(cam, scene), scene.markers, img);
  finish_image(dmap, bg.base, o, seed, img);
  return img;
}

StereoFrame StereoRenderer::render(const Scene& scene, const RenderOptions& o) const {
  // Finite and bounded: sigma = inf or 1e9 px overflowed OpenCV's kernel size (an assertion, not a
  // ValueError), and noise_sigma = inf saturated every pixel silently.
  if (!(o.blur_sigma >= 0 && o.blur_sigma <= 1000.0) || !(o.noise_sigma >= 0 && o.noise_sigma <= 1000.0))
    throw std::invalid_argument("StereoRenderer: blur_sigma and noise_sigma must be finite, in [0, 1000] px, got " +
                                std::to_string(o.blur_sigma) + " and " + std::to_string(o.noise_sigma));
  StereoFrame f;
  f.left = render_view(rig_.left(), map_left_, scene, o, o.seed);
  f.right = render_view(rig_.right(), map_right_, scene, o, o.seed + 1);
  GroundTruth& g = f.truth;
  for (const Marker& m : scene.markers) {
    g.points.push_back(m.position);
    g.kind.push_back(GroundTruth::marker);
  }
  for (const Box& b : scene.boxes)
    for (const Eigen::Vector3d& c : box_corners(b)) {
      g.points.push_back(c);
      g.kind.push_back(GroundTruth::box_corner);
    }
  for (const Ball& s : scene.balls) {
    g.points.push_back(s.center);
    g.kind.push_back(GroundTruth::ball_center);
  }
  for (const Disc& d : scene.discs) {
    g.points.push_back(d.center);
    g.kind.push_back(GroundTruth::disc_center);
  }
  const std::size_t n = g.points.size();
  g.uv_left.resize(n);
  g.uv_right.resize(n);
  g.visible_left.resize(n);
  g.visible_right.resize(n);
  auto fill = [&](const Camera& cam, std::vector<cv::Vec2d>& uv, std::vector<std::uint8_t>& vis) {
    if (n == 0) return;
    cam.project(g.points[0].data(), static_cast<long>(n), uv[0].val, vis.data());
    const cv::Size s = cam.image_size();
    for (std::size_t i = 0; i < n; ++i)
      vis[i] = vis[i] && uv[i][0] >= -0.5 && uv[i][1] >= -0.5 && uv[i][0] < s.width - 0.5 && uv[i][1] < s.height - 0.5;
  };
  fill(rig_.left(), g.uv_left, g.visible_left);
  fill(rig_.right(), g.uv_right, g.visible_right);
  return f;
}

}  // namespace cgakin
