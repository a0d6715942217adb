// A small stereo renderer for closed-loop simulation and for tests with known
// ground truth.  It draws with OpenCV (cv::warpPerspective for the textured
// background plane, cv::fillConvexPoly for projected faces, silhouettes and
// discs, cv::circle for markers) in painter's order (far to near), then applies
// the lens distortion of each camera (cv::remap), optional Gaussian blur and
// Gaussian noise.  Everything is deterministic given the scene and the seeds.
//
// Limits (by design, it is small): no clipping (a face or a sphere with any
// point less than 1 mm in front of a camera is not drawn; the background
// plane is drawn only if its four corners are in front), flat shading of box
// faces by a fixed light, and ground-truth visibility means "in front and
// inside the image", not occlusion-tested.  It never detects anything: the
// vision code under test must find the targets in the pixels.
#pragma once

#include <cstdint>
#include <vector>

#include "cgakin/vision/stereo_rig.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

struct TexturedPlane {  ///< the background: a random-texture rectangle drawn by cv::warpPerspective
  bool enabled = true;
  Eigen::Vector3d origin{-1.5, -1.2, 3.0};  ///< world point of texture pixel (0, 0)
  Eigen::Vector3d axis_u{3.0, 0.0, 0.0};    ///< world span of the texture's width
  Eigen::Vector3d axis_v{0.0, 2.4, 0.0};    ///< world span of the texture's height
  int texture_size = 512;             ///< texture is texture_size x texture_size pixels
  double contrast = 50.0;             ///< grey-level amplitude of the texture
  double base = 110.0;                ///< mean grey level (also the empty background)
  std::uint64_t seed = 1;             ///< texture seed (keep it fixed over a sequence)
};

struct Box {  ///< a box of one colour (flat-shaded faces), any orientation
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size{0.05, 0.05, 0.05};
  cv::Matx33d rotation = cv::Matx33d::eye();  ///< box axes in world (columns)
  cv::Scalar color{40, 140, 220};             ///< BGR
};
struct Ball {  ///< a sphere of one colour
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.05;
  cv::Scalar color{60, 200, 60};
};
struct Disc {  ///< a flat disc of one colour with the given normal
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal{0, 0, -1};
  double radius = 0.05;
  cv::Scalar color{200, 80, 80};
};
struct Marker {  ///< a point target drawn as a filled image circle
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double radius_px = 4.0;  ///< drawn as a filled image circle of this radius
  cv::Scalar color{255, 255, 255};
};

struct Scene {  ///< what the renderer draws: planes, boxes, balls, discs and markers
  TexturedPlane background;
  std::vector<Box> boxes;
  std::vector<Ball> balls;
  std::vector<Disc> discs;
  std::vector<Marker> markers;
};

struct RenderOptions {  ///< colour, blur and noise of the rendered images
  bool color = false;        ///< CV_8UC3 BGR images, else CV_8UC1 grey
  double blur_sigma = 0.0;   ///< Gaussian blur (px), 0 = none
  double noise_sigma = 0.0;  ///< additive Gaussian noise (grey levels), 0 = none
  std::uint64_t seed = 0;    ///< noise seed (the right image uses seed + 1)
};

/// Ground-truth points and their pixels (with distortion, as Camera::project).
/// Order: markers, then the 8 corners of each box (local signs (-,-,-), (+,-,-),
/// (-,+,-), (+,+,-), (-,-,+), ...), then ball centres, then disc centres.
struct GroundTruth {
  enum Kind : std::uint8_t { marker = 0, box_corner = 1, ball_center = 2, disc_center = 3 };
  std::vector<Eigen::Vector3d> points;  ///< packed: points[0].data() is an (n, 3) buffer
  std::vector<std::uint8_t> kind;
  std::vector<cv::Vec2d> uv_left, uv_right;
  std::vector<std::uint8_t> visible_left, visible_right;  ///< in front and inside the image
};

struct StereoFrame {  ///< one rendered pair of images with its ground truth
  cv::Mat left, right;
  GroundTruth truth;
};

class StereoRenderer {  ///< renders a Scene into both cameras of a StereoRig
 public:
  /// Precomputes the distortion maps of both cameras (if any).
  explicit StereoRenderer(StereoRig rig);
  [[nodiscard]] StereoFrame render(const Scene& scene, const RenderOptions& options = {}) const;
  /// One camera's image (used by render for each eye); `seed` is the noise seed.
  [[nodiscard]] cv::Mat render_view(const Camera& camera, const cv::Mat& distortion_map, const Scene& scene,
                                    const RenderOptions& options, std::uint64_t seed) const;
  [[nodiscard]] const StereoRig& rig() const noexcept { return rig_; }

 private:
  StereoRig rig_;
  cv::Mat map_left_, map_right_;  // CV_32FC2: ideal pixel of each distorted pixel (empty: no distortion)
};

/// The background texture of a plane (CV_8UC1), deterministic in plane.seed.
[[nodiscard]] cv::Mat plane_texture(const TexturedPlane& plane);

}  // namespace cgakin
