// Camera: projection against cv::projectPoints, the conformal planes (eq 102-104),
// rays as CGA lines (eq 153), undistortion, the visual Jacobian (eq 107).
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>

#include "cgakin/vision/camera.hpp"
#include "test_vision_support.hpp"

namespace cgakin {
namespace {

using vtest::uniform;

std::vector<cv::Point3d> random_points(const Camera& cam, int n) {
  std::vector<cv::Point3d> p;
  for (int i = 0; i < n; ++i) {
    // In front of the camera: sample in camera coordinates then map to world.
    const cv::Vec3d xc(uniform(-0.6, 0.6), uniform(-0.45, 0.45), 1.0);
    const cv::Vec3d xw = cam.R().t() * (uniform(0.3, 5.0) * xc - to_cv(cam.t()));
    p.emplace_back(xw[0], xw[1], xw[2]);
  }
  return p;
}

Camera random_camera(std::vector<double> dist) {
  const cv::Matx33d K(uniform(400, 900), 0, uniform(300, 340), 0, uniform(400, 900), uniform(220, 260), 0, 0, 1);
  return Camera(K, dist, vtest::rodrigues(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)),
                to_eigen(cv::Vec3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1))));
}

std::vector<cv::Point2d> cv_project(const Camera& cam, const std::vector<cv::Point3d>& p) {
  cv::Vec3d rvec;
  cv::Rodrigues(cv::Mat(cam.R()), rvec);
  std::vector<cv::Point2d> uv;
  cv::projectPoints(p, rvec, to_cv(cam.t()), cv::Mat(cam.K()), cv::Mat(cam.distortion()), uv);
  return uv;
}

TEST(VisionCamera, ProjectMatchesCvProjectPoints) {
  for (const auto& dist : std::vector<std::vector<double>>{
           {}, {-0.27, -0.04, 0.0018, -0.0003}, {-0.27, -0.04, 0.0018, -0.0003, 0.24},
           {0.1, -0.2, 0.001, 0.002, 0.05, 0.02, -0.01, 0.03}}) {
    const Camera cam = random_camera(dist);
    const auto pts = random_points(cam, 200);
    const auto ref = cv_project(cam, pts);
    std::vector<double> uv(2 * pts.size());
    std::vector<unsigned char> front(pts.size());
    cam.project(&pts[0].x, static_cast<long>(pts.size()), uv.data(), front.data());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      ASSERT_TRUE(front[i]);
      EXPECT_NEAR(uv[2 * i], ref[i].x, 1e-9 * std::max(1.0, std::abs(ref[i].x))) << dist.size() << " coefficients";
      EXPECT_NEAR(uv[2 * i + 1], ref[i].y, 1e-9 * std::max(1.0, std::abs(ref[i].y)));
    }
  }
}

TEST(VisionCamera, BehindTheCameraIsFlagged) {
  const Camera cam;
  const double x[6] = {0, 0, -1, 0, 0, 2};
  double uv[4];
  unsigned char front[2];
  cam.project(x, 2, uv, front);
  EXPECT_EQ(front[0], 0);
  EXPECT_TRUE(std::isnan(uv[0]));
  EXPECT_EQ(front[1], 1);
}

TEST(VisionCamera, ConformalPlanesProjectLikeOpenCV) {
  const Camera cam = random_camera({});
  const auto planes = cam.planes();
  const cv::Matx34d P = cam.projection_matrix();
  const auto pts = random_points(cam, 50);
  const auto ref = cv_project(cam, pts);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Multivector X = up(pts[i].x, pts[i].y, pts[i].z);
    for (int r = 0; r < 3; ++r) {
      // Each plane is a grade-1 element and pi_r . X is row r of P applied to (x, 1) (eq 103).
      EXPECT_EQ(planes[r].grades(0.0), 2u);
      const double expect = P(r, 0) * pts[i].x + P(r, 1) * pts[i].y + P(r, 2) * pts[i].z + P(r, 3);
      EXPECT_NEAR((planes[r] | X).scalar(), expect, 1e-9 * std::abs(expect) + 1e-9);
    }
    const cv::Vec2d s = cam.project_conformal(X);  // eq (104)
    EXPECT_NEAR(s[0], ref[i].x, 1e-8);
    EXPECT_NEAR(s[1], ref[i].y, 1e-8);
  }
  EXPECT_THROW((void)cam.project_conformal(up(cam.center()[0], cam.center()[1], cam.center()[2])), std::domain_error);
}

TEST(VisionCamera, FromProjectionRecoversKRt) {
  for (int trial = 0; trial < 20; ++trial) {
    const Camera cam = random_camera({});
    const double scale = trial % 2 ? -2.5 : 0.7;  // P is defined up to any non-zero scale
    const Camera back = Camera::from_projection(cam.projection_matrix() * scale);
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(back.K().val[i], cam.K().val[i], 1e-7 * 900);
      EXPECT_NEAR(back.R().val[i], cam.R().val[i], 1e-9);
    }
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(back.t()[i], cam.t()[i], 1e-9);
  }
  EXPECT_THROW((void)Camera::from_projection(cv::Matx34d::zeros()), std::invalid_argument);
}

TEST(VisionCamera, RayIsTheCgaLineThroughCentreAndPoint) {
  const Camera cam = random_camera({-0.27, -0.04, 0.0018, -0.0003, 0.24});
  const auto pts = random_points(cam, 30);
  const auto uv = cv_project(cam, pts);
  const cv::Vec3d c = to_cv(cam.center());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Multivector L = cam.ray_line(uv[i].x, uv[i].y);  // eq (153)
    // The world point lies on the line: up(x) ^ L* = 0 (OPNS incidence), to the size of L.
    const Multivector X = up(pts[i].x, pts[i].y, pts[i].z);
    const Multivector inc = X ^ L;
    EXPECT_LT(inc.max_abs(), 1e-7 * L.max_abs() * (1 + pts[i].dot(pts[i]))) << inc.str();
    // So does the optical centre.
    EXPECT_LT((up(c[0], c[1], c[2]) ^ L).max_abs(), 1e-9 * L.max_abs() * (1 + c.dot(c)));
    // Plücker read-back: d is parallel to x - c and m = c x d.
    Eigen::Vector3d d, m;
    line_plucker(L, d, m);
    const cv::Vec3d dv(d[0], d[1], d[2]), xc = cv::Vec3d(pts[i].x, pts[i].y, pts[i].z) - c;
    EXPECT_LT(cv::norm(dv.cross(xc)), 1e-8 * cv::norm(dv) * cv::norm(xc));
    const cv::Vec3d mm = c.cross(dv);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(m[k], mm[k], 1e-12 * (1 + cv::norm(mm)));
  }
  Eigen::Vector3d d, m;
  EXPECT_THROW(line_plucker(basis::e1 ^ basis::e2, d, m), std::invalid_argument);
  EXPECT_THROW((void)cam.ray(std::nan(""), 0), std::invalid_argument);
}

TEST(VisionCamera, NormalizeUndoesDistortion) {
  const Camera cam = random_camera({-0.27, -0.04, 0.0018, -0.0003, 0.24});
  const auto pts = random_points(cam, 100);
  const auto uv = cv_project(cam, pts);
  std::vector<double> xy(2 * uv.size());
  cam.normalize(&uv[0].x, static_cast<long>(uv.size()), xy.data());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const cv::Vec3d xc = cam.R() * cv::Vec3d(pts[i].x, pts[i].y, pts[i].z) + to_cv(cam.t());
    EXPECT_NEAR(xy[2 * i], xc[0] / xc[2], 1e-9);
    EXPECT_NEAR(xy[2 * i + 1], xc[1] / xc[2], 1e-9);
  }
}

TEST(VisionCamera, VisualJacobianMatchesFiniteDifferences) {
  const Camera cam = random_camera({});
  for (const auto& p : random_points(cam, 20)) {
    const double x[3] = {p.x, p.y, p.z};
    double J[6];
    cam.projection_jacobian(Eigen::Vector3d(x[0], x[1], x[2]), J);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]}, up_[2], um[2];
      xp[k] += h;
      xm[k] -= h;
      cam.project(xp, 1, up_);
      cam.project(xm, 1, um);
      EXPECT_NEAR(J[k], (up_[0] - um[0]) / (2 * h), 1e-4 * (1 + std::abs(J[k])));
      EXPECT_NEAR(J[3 + k], (up_[1] - um[1]) / (2 * h), 1e-4 * (1 + std::abs(J[3 + k])));
    }
  }
}

TEST(VisionCamera, BadParametersAreRejected) {
  const cv::Matx33d I = cv::Matx33d::eye();
  const Eigen::Vector3d z(0, 0, 0);
  EXPECT_THROW(Camera(cv::Matx33d(-1, 0, 0, 0, 1, 0, 0, 0, 1), {}, I, z), std::invalid_argument);
  EXPECT_THROW(Camera(I, {0.1, 0.2, 0.3}, I, z), std::invalid_argument);
  EXPECT_THROW(Camera(I, {}, cv::Matx33d(1, 0, 0, 0, 1, 0, 0, 0, 2), z), std::invalid_argument);
  EXPECT_THROW(Camera(I, {}, cv::Matx33d(1, 0, 0, 0, 1, 0, 0, 0, -1), z), std::invalid_argument);
  EXPECT_THROW(Camera(I, {}, I, Eigen::Vector3d(std::nan(""), 0, 0)), std::invalid_argument);
  EXPECT_THROW(Camera(I, {}, I, z, cv::Size(0, 480)), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
