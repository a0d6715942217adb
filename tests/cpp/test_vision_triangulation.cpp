// Triangulation by lines (section 8.1, eqs 153-154) against ground truth and
// cv::triangulatePoints, on exact, noisy and rendered pixels.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "cgakin/vision/renderer.hpp"
#include "cgakin/vision/triangulation.hpp"
#include "test_vision_support.hpp"

namespace cgakin {
namespace {

using vtest::uniform;

std::vector<cv::Vec3d> points_in_view(int n) {
  std::vector<cv::Vec3d> p;
  for (int i = 0; i < n; ++i) {
    const double z = uniform(0.4, 3.0);
    p.emplace_back(uniform(-0.4, 0.4) * z, uniform(-0.3, 0.3) * z, z);
  }
  return p;
}

std::vector<double> project(const Camera& cam, const std::vector<cv::Vec3d>& p) {
  std::vector<double> uv(2 * p.size());
  cam.project(p[0].val, static_cast<long>(p.size()), uv.data());
  return uv;
}

// OpenCV's DLT on the same pixels: distortion removed with the same
// cv::undistortPoints criteria, then cv::triangulatePoints with P = [R | t].
std::vector<cv::Vec3d> cv_triangulate(const StereoRig& rig, const std::vector<double>& uvl, const std::vector<double>& uvr) {
  const long n = static_cast<long>(uvl.size() / 2);
  std::vector<double> xl(2 * n), xr(2 * n);
  rig.left().normalize(uvl.data(), n, xl.data());
  rig.right().normalize(uvr.data(), n, xr.data());
  cv::Mat a(2, static_cast<int>(n), CV_64F), b(2, static_cast<int>(n), CV_64F);
  for (long i = 0; i < n; ++i) {
    a.at<double>(0, i) = xl[2 * i];
    a.at<double>(1, i) = xl[2 * i + 1];
    b.at<double>(0, i) = xr[2 * i];
    b.at<double>(1, i) = xr[2 * i + 1];
  }
  auto Rt = [](const Camera& c) {
    cv::Matx34d P;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) P(i, j) = c.R()(i, j);
      P(i, 3) = c.t()[i];
    }
    return cv::Mat(P);
  };
  cv::Mat X4;
  cv::triangulatePoints(Rt(rig.left()), Rt(rig.right()), a, b, X4);
  std::vector<cv::Vec3d> out;
  for (long i = 0; i < n; ++i)
    out.emplace_back(X4.at<double>(0, i) / X4.at<double>(3, i), X4.at<double>(1, i) / X4.at<double>(3, i),
                     X4.at<double>(2, i) / X4.at<double>(3, i));
  return out;
}

TEST(VisionTriangulation, ExactPixelsGiveTheMeetingPoint) {
  for (bool distortion : {false, true}) {
    const StereoRig rig = vtest::sample_like_rig(distortion).with_pose(vtest::rodrigues(0.2, -0.4, 0.1), Eigen::Vector3d(0.1, -0.2, 0.3));
    // World points in front of the (moved) left camera.
    std::vector<cv::Vec3d> p;
    for (const auto& x : points_in_view(500)) p.push_back(rig.left().R().t() * (x - to_cv(rig.left().t())));
    const auto uvl = project(rig.left(), p), uvr = project(rig.right(), p);
    std::vector<double> xyz(3 * p.size()), gap(p.size());
    std::vector<TriangulationStatus> st(p.size());
    triangulate(rig, uvl.data(), uvr.data(), static_cast<long>(p.size()), xyz.data(), gap.data(), st.data());
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(st[i], TriangulationStatus::ok);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(xyz[3 * i + k], p[i][k], 1e-8 * (1 + cv::norm(p[i]))) << distortion;
      EXPECT_LT(gap[i], 1e-9);
    }
  }
}

TEST(VisionTriangulation, LineFormEqualsTheFastPath) {
  const StereoRig rig = vtest::sample_like_rig(true);
  auto p = points_in_view(50);
  auto uvl = project(rig.left(), p), uvr = project(rig.right(), p);
  for (auto& v : uvl) v += vtest::gauss(0.5);  // rays that miss
  std::vector<double> xyz(3 * p.size()), gap(p.size());
  triangulate(rig, uvl.data(), uvr.data(), static_cast<long>(p.size()), xyz.data(), gap.data(), nullptr);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Multivector L1 = rig.left().ray_line(uvl[2 * i], uvl[2 * i + 1]);  // (153)
    const Multivector L2 = rig.right().ray_line(uvr[2 * i], uvr[2 * i + 1]);  // (154)
    Eigen::Vector3d q;
    double g;
    ASSERT_EQ(triangulate_lines(L1, L2, q, g), TriangulationStatus::ok);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(q[k], xyz[3 * i + k], 1e-9 * (1 + cv::norm(p[i])));
    EXPECT_NEAR(g, gap[i], 1e-10);
    EXPECT_GT(g, 0.0);
    // The midpoint is equidistant from both lines and the gap is twice that distance:
    // distance of a point x from a line (c, d) is |(x - c) x d| / |d|.
    const cv::Vec3d x(q[0], q[1], q[2]);
    for (const Camera* cam : {&rig.left(), &rig.right()}) {
      const Ray r = cam == &rig.left() ? rig.left().ray(uvl[2 * i], uvl[2 * i + 1]) : rig.right().ray(uvr[2 * i], uvr[2 * i + 1]);
      EXPECT_NEAR(cv::norm((x - to_cv(r.origin)).cross(to_cv(r.direction))) / cv::norm(to_cv(r.direction)), 0.5 * g, 1e-9);
    }
  }
}

TEST(VisionTriangulation, NoisyPixelsWithinOnePercentOfOpenCV) {
  const StereoRig rig = vtest::sample_like_rig(true);
  const auto p = points_in_view(2000);
  auto uvl = project(rig.left(), p), uvr = project(rig.right(), p);
  for (auto& v : uvl) v += vtest::gauss(0.3);
  for (auto& v : uvr) v += vtest::gauss(0.3);
  std::vector<double> xyz(3 * p.size()), gap(p.size());
  triangulate(rig, uvl.data(), uvr.data(), static_cast<long>(p.size()), xyz.data(), gap.data(), nullptr);
  const auto ref = cv_triangulate(rig, uvl, uvr);
  double e_ours = 0, e_cv = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e_ours += cv::norm(cv::Vec3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) - p[i]);
    e_cv += cv::norm(ref[i] - p[i]);
  }
  e_ours /= p.size();
  e_cv /= p.size();
  RecordProperty("mean_error_midpoint_mm", std::to_string(1e3 * e_ours));
  RecordProperty("mean_error_dlt_mm", std::to_string(1e3 * e_cv));
  EXPECT_LE(e_ours, 1.01 * e_cv) << "midpoint " << e_ours << " m, cv::triangulatePoints " << e_cv << " m";
  EXPECT_GT(e_ours, 0.0);
}

// Bright markers on a dark scene, found by OpenCV's connected components (an
// independent detector), triangulated by both methods.
TEST(VisionTriangulation, RenderedMarkersWithinOnePercentOfOpenCV) {
  const StereoRig rig = vtest::sample_like_rig(true);
  Scene scene;
  scene.background.enabled = false;
  scene.background.base = 20;
  for (int i = 0; i < 40; ++i) {
    const double z = uniform(0.6, 2.0);
    scene.markers.push_back(
        {to_eigen(cv::Vec3d(uniform(-0.3, 0.3) * z, uniform(-0.25, 0.25) * z, z)), 3.0, cv::Scalar::all(250)});
  }
  RenderOptions opt;
  opt.blur_sigma = 0.8;
  opt.noise_sigma = 2.0;
  opt.seed = 7;
  const StereoFrame f = StereoRenderer(rig).render(scene, opt);
  auto detect = [](const cv::Mat& img) {
    cv::Mat bin, labels, stats, centroids;
    cv::threshold(img, bin, 120, 255, cv::THRESH_BINARY);
    const int n = cv::connectedComponentsWithStats(bin, labels, stats, centroids);
    std::vector<cv::Point2d> c;
    for (int i = 1; i < n; ++i) c.emplace_back(centroids.at<double>(i, 0), centroids.at<double>(i, 1));
    return c;
  };
  const auto cl = detect(f.left), cr = detect(f.right);
  // Associate detections with the truth only to pair them up (nearest within 2 px).
  auto nearest = [](const std::vector<cv::Point2d>& c, const cv::Vec2d& uv) {
    int best = -1;
    double bd = 2.0;
    for (std::size_t j = 0; j < c.size(); ++j) {
      const double d = std::hypot(c[j].x - uv[0], c[j].y - uv[1]);
      if (d < bd) bd = d, best = static_cast<int>(j);
    }
    return best;
  };
  std::vector<double> uvl, uvr;
  std::vector<cv::Vec3d> truth;
  for (std::size_t i = 0; i < scene.markers.size(); ++i) {
    if (!f.truth.visible_left[i] || !f.truth.visible_right[i]) continue;
    const int a = nearest(cl, f.truth.uv_left[i]), b = nearest(cr, f.truth.uv_right[i]);
    if (a < 0 || b < 0) continue;
    uvl.insert(uvl.end(), {cl[a].x, cl[a].y});
    uvr.insert(uvr.end(), {cr[b].x, cr[b].y});
    truth.push_back(to_cv(f.truth.points[i]));
  }
  ASSERT_GE(truth.size(), 25u) << "too few markers detected";
  std::vector<double> xyz(3 * truth.size()), gap(truth.size());
  triangulate(rig, uvl.data(), uvr.data(), static_cast<long>(truth.size()), xyz.data(), gap.data(), nullptr);
  const auto ref = cv_triangulate(rig, uvl, uvr);
  double e_ours = 0, e_cv = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    e_ours += cv::norm(cv::Vec3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) - truth[i]) / cv::norm(truth[i]);
    e_cv += cv::norm(ref[i] - truth[i]) / cv::norm(truth[i]);
  }
  EXPECT_LE(e_ours, 1.01 * e_cv) << "relative errors: midpoint " << e_ours / truth.size() << ", DLT " << e_cv / truth.size();
  // Sub-pixel detections (~0.1 px of a 20-60 px disparity): under 0.5 % of the distance.
  EXPECT_LT(e_ours / truth.size(), 5e-3);
}

TEST(VisionTriangulation, ParallelRaysAreReported) {
  // Cameras side by side with the same orientation: the same pixel in both images
  // gives two parallel rays (a point at infinity).  Their distance is the baseline
  // component perpendicular to the ray.
  const cv::Matx33d K(500, 0, 320, 0, 500, 240, 0, 0, 1);
  const StereoRig rig = StereoRig::from_opencv(K, {}, K, {}, cv::Matx33d::eye(), Eigen::Vector3d(-0.1, 0, 0));
  const double uv[2] = {400.0, 200.0};
  double xyz[3], gap;
  TriangulationStatus st;
  triangulate(rig, uv, uv, 1, xyz, &gap, &st);
  EXPECT_EQ(st, TriangulationStatus::parallel);
  EXPECT_TRUE(std::isnan(xyz[0]));
  const cv::Vec3d d(80.0 / 500, -40.0 / 500, 1.0), b(0.1, 0, 0);
  EXPECT_NEAR(gap, cv::norm(b.cross(d)) / cv::norm(d), 1e-12);
  Eigen::Vector3d xyz_lines;
  EXPECT_EQ(triangulate_lines(rig.left().ray_line(400, 200), rig.right().ray_line(400, 200), xyz_lines, gap),
            TriangulationStatus::parallel);
}

TEST(VisionTriangulation, PointBehindTheCamerasIsReported) {
  const cv::Matx33d K(500, 0, 320, 0, 500, 240, 0, 0, 1);
  const StereoRig rig = StereoRig::from_opencv(K, {}, K, {}, cv::Matx33d::eye(), Eigen::Vector3d(-0.1, 0, 0));
  // Disparity of the wrong sign: the rays meet behind the cameras (a bad match).
  const double l[2] = {300.0, 240.0}, r[2] = {340.0, 240.0};
  double xyz[3], gap;
  TriangulationStatus st;
  triangulate(rig, l, r, 1, xyz, &gap, &st);
  EXPECT_EQ(st, TriangulationStatus::behind);
  EXPECT_LT(xyz[2], 0.0);
  EXPECT_NEAR(xyz[2], -500 * 0.1 / 40, 1e-12);  // z = -f b / |disparity|
}

TEST(VisionTriangulation, NonFinitePixelsAreRejected) {
  const StereoRig rig = vtest::sample_like_rig(false);
  const double l[2] = {std::nan(""), 1.0}, r[2] = {1.0, 1.0};
  double xyz[3], gap;
  EXPECT_THROW(triangulate(rig, l, r, 1, xyz, &gap, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
