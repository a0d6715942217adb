// Camera: projection, conformal planes (eq 102-104), rays (eq 153-154).
#include "cgakin/vision/camera.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace cgakin {
namespace {

bool finite(const cv::Matx33d& M) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(M.val[i])) return false;
  return true;
}

std::string mat_str(const cv::Matx33d& M) {
  std::ostringstream s;
  s.precision(6);
  s << "[";
  for (int i = 0; i < 9; ++i) s << (i ? (i % 3 ? ", " : "; ") : "") << M.val[i];
  s << "]";
  return s.str();
}

}  // namespace

Camera::Camera(const cv::Matx33d& K, const std::vector<double>& distortion, const cv::Matx33d& R, const Eigen::Vector3d& t,
               cv::Size image_size)
    : K_(K), dist_(distortion), R_(R), t_(t), size_(image_size) {
  if (!finite(K) || !(K(0, 0) > 0) || !(K(1, 1) > 0) || K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
    throw std::invalid_argument("Camera: expected intrinsics K = [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0, got " +
                                mat_str(K));
  const std::size_t nd = distortion.size();
  if (nd != 0 && nd != 4 && nd != 5 && nd != 8)
    throw std::invalid_argument("Camera: expected 0, 4, 5 or 8 distortion coefficients, got " + std::to_string(nd));
  for (double v : distortion)
    if (!std::isfinite(v)) throw std::invalid_argument("Camera: distortion coefficients contain NaN or infinity");
  if (!finite(R) || !t.allFinite())
    throw std::invalid_argument("Camera: pose contains NaN or infinity");
  const cv::Matx33d RtR = R.t() * R;
  double err = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) err = std::max(err, std::abs(RtR(i, j) - (i == j ? 1.0 : 0.0)));
  if (err > 1e-6 || cv::determinant(R) < 0)
    throw std::invalid_argument("Camera: R is not a rotation (|R^T R - I| = " + std::to_string(err) +
                                ", det = " + std::to_string(cv::determinant(R)) + "): " + mat_str(R));
  if (image_size.width <= 0 || image_size.height <= 0)
    throw std::invalid_argument("Camera: image size must be positive, got " + std::to_string(image_size.width) + "x" +
                                std::to_string(image_size.height));
  update_cache();
}

void Camera::update_cache() {
  Kinv_ = K_.inv();
  k8_.fill(0.0);
  has_dist_ = false;
  for (std::size_t i = 0; i < dist_.size(); ++i) {
    k8_[i] = dist_[i];
    if (dist_[i] != 0.0) has_dist_ = true;
  }
  centre_ = -matx_mul(R_.t(), t_);
}

Camera Camera::from_projection(const cv::Matx34d& P, cv::Size image_size) {
  for (int i = 0; i < 12; ++i)
    if (!std::isfinite(P.val[i])) throw std::invalid_argument("Camera::from_projection: P contains NaN or infinity");
  const cv::Matx33d M = P.get_minor<3, 3>(0, 0);
  const double detM = cv::determinant(M);
  double scale = 0;
  for (int i = 0; i < 9; ++i) scale = std::max(scale, std::abs(M.val[i]));
  if (!(std::abs(detM) > 1e-12 * scale * scale * scale))
    throw std::invalid_argument("Camera::from_projection: the left 3x3 block of P is singular (det = " +
                                std::to_string(detM) + ")");
  cv::Mat K, R, C4;
  cv::decomposeProjectionMatrix(cv::Mat(P), K, R, C4);
  cv::Matx33d Kx = K, Rx = R;
  cv::Vec4d c4 = C4;
  const cv::Vec3d C(c4[0] / c4[3], c4[1] / c4[3], c4[2] / c4[3]);
  // P = lambda K R [I | -C]; fix the signs so that fx, fy > 0, K(2,2) > 0 and
  // det R = +1 (flipping the sign of a column of K and the row of R together).
  for (int i = 0; i < 3; ++i) {
    if (Kx(i, i) < 0) {
      for (int r = 0; r < 3; ++r) Kx(r, i) = -Kx(r, i);
      for (int c = 0; c < 3; ++c) Rx(i, c) = -Rx(i, c);
    }
  }
  if (cv::determinant(Rx) < 0) Rx = -Rx;  // P up to scale: lambda absorbs the sign
  Kx = Kx * (1.0 / Kx(2, 2));
  Kx(1, 0) = Kx(2, 0) = Kx(2, 1) = 0.0;
  Kx(2, 2) = 1.0;
  return Camera(Kx, {}, Rx, -to_eigen(Rx * C), image_size);
}

cv::Matx34d Camera::projection_matrix() const noexcept {
  cv::Matx34d Rt;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Rt(i, j) = R_(i, j);
    Rt(i, 3) = t_[i];
  }
  return K_ * Rt;
}

Camera Camera::with_pose(const cv::Matx33d& R, const Eigen::Vector3d& t) const { return Camera(K_, dist_, R, t, size_); }

std::array<Multivector, 3> Camera::planes() const {
  const cv::Matx34d P = projection_matrix();
  std::array<Multivector, 3> pi;
  for (int i = 0; i < 3; ++i)
    pi[i] = P(i, 0) * basis::e1 + P(i, 1) * basis::e2 + P(i, 2) * basis::e3 - P(i, 3) * basis::einf;
  return pi;
}

cv::Vec2d Camera::project_conformal(const Multivector& X) const {
  const auto pi = planes();
  const double m1 = (pi[0] | X).scalar(), m2 = (pi[1] | X).scalar(), m3 = (pi[2] | X).scalar();  // eq (103)
  double size = 0;  // the scale of the terms of pi3 . X, for a relative test
  for (int k = 0; k < Multivector::size; ++k) size += std::abs(pi[2][k]) * std::abs(X[k]);
  if (!(std::abs(m3) > 1e-12 * size) || !std::isfinite(m3))
    throw std::domain_error("Camera::project_conformal: the point lies in the focal plane (pi3 . X = 0)");
  return {m1 / m3, m2 / m3};  // eq (104)
}

void Camera::project(const double* xyz, long n, double* uv, unsigned char* in_front) const noexcept {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double k1 = k8_[0], k2 = k8_[1], p1 = k8_[2], p2 = k8_[3], k3 = k8_[4], k4 = k8_[5], k5 = k8_[6], k6 = k8_[7];
  for (long i = 0; i < n; ++i) {
    const double* x = xyz + 3 * i;
    const double X = R_(0, 0) * x[0] + R_(0, 1) * x[1] + R_(0, 2) * x[2] + t_[0];
    const double Y = R_(1, 0) * x[0] + R_(1, 1) * x[1] + R_(1, 2) * x[2] + t_[1];
    const double Z = R_(2, 0) * x[0] + R_(2, 1) * x[1] + R_(2, 2) * x[2] + t_[2];
    if (!(Z > 0)) {
      uv[2 * i] = uv[2 * i + 1] = nan;
      if (in_front) in_front[i] = 0;
      continue;
    }
    double xn = X / Z, yn = Y / Z;
    if (has_dist_) {
      const double r2 = xn * xn + yn * yn, r4 = r2 * r2, r6 = r4 * r2;
      const double radial = (1 + k1 * r2 + k2 * r4 + k3 * r6) / (1 + k4 * r2 + k5 * r4 + k6 * r6);
      const double xd = xn * radial + 2 * p1 * xn * yn + p2 * (r2 + 2 * xn * xn);
      const double yd = yn * radial + p1 * (r2 + 2 * yn * yn) + 2 * p2 * xn * yn;
      xn = xd;
      yn = yd;
    }
    uv[2 * i] = K_(0, 0) * xn + K_(0, 1) * yn + K_(0, 2);
    uv[2 * i + 1] = K_(1, 1) * yn + K_(1, 2);
    if (in_front) in_front[i] = 1;
  }
}

void Camera::projection_jacobian(const Eigen::Vector3d& x, double J[6]) const {
  const cv::Matx34d P = projection_matrix();
  double m[3];
  for (int i = 0; i < 3; ++i) m[i] = P(i, 0) * x[0] + P(i, 1) * x[1] + P(i, 2) * x[2] + P(i, 3);  // pi_i . X
  const double size = std::abs(P(2, 0) * x[0]) + std::abs(P(2, 1) * x[1]) + std::abs(P(2, 2) * x[2]) + std::abs(P(2, 3));
  if (!(std::abs(m[2]) > 1e-12 * size) || !std::isfinite(m[2]))
    throw std::domain_error("Camera::projection_jacobian: the point lies in the focal plane (pi3 . X = 0)");
  const double kappa = 1.0 / (m[2] * m[2]);  // eq (106)
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) J[3 * r + c] = kappa * (m[2] * P(r, c) - m[r] * P(2, c));  // eq (107)
}

void Camera::normalize(const double* uv, long n, double* xy) const {
  if (n <= 0) return;
  if (!has_dist_) {
    for (long i = 0; i < n; ++i) {
      const double u = uv[2 * i], v = uv[2 * i + 1];
      xy[2 * i + 1] = Kinv_(1, 1) * v + Kinv_(1, 2);
      xy[2 * i] = Kinv_(0, 0) * u + Kinv_(0, 1) * v + Kinv_(0, 2);
    }
    return;
  }
  // cv::Mat headers over the caller's memory: no copy of the points.
  const cv::Mat src(static_cast<int>(n), 1, CV_64FC2, const_cast<double*>(uv));
  cv::Mat dst(static_cast<int>(n), 1, CV_64FC2, xy);
  cv::undistortPoints(src, dst, cv::Mat(K_), cv::Mat(dist_), cv::noArray(), cv::noArray(),
                          cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-12));
}

void Camera::undistort(const double* uv, long n, double* uv_ideal) const {
  normalize(uv, n, uv_ideal);
  for (long i = 0; i < n; ++i) {
    const double xn = uv_ideal[2 * i], yn = uv_ideal[2 * i + 1];
    uv_ideal[2 * i] = K_(0, 0) * xn + K_(0, 1) * yn + K_(0, 2);
    uv_ideal[2 * i + 1] = K_(1, 1) * yn + K_(1, 2);
  }
}

Ray Camera::ray(double u, double v) const {
  if (!std::isfinite(u) || !std::isfinite(v)) throw std::invalid_argument("Camera::ray: pixel contains NaN or infinity");
  const double uv[2] = {u, v};
  double xy[2];
  normalize(uv, 1, xy);
  Ray r;
  r.origin = centre_;
  r.direction = ray_direction_normalized(xy[0], xy[1]);
  return r;
}

Multivector Camera::ray_line(double u, double v) const {
  const Ray r = ray(u, v);
  return up(r.origin) ^ up(Eigen::Vector3d(r.origin + r.direction)) ^ basis::einf;  // eq (153), OPNS line (eq 27)
}

void line_plucker(const Multivector& L, Eigen::Vector3d& d, Eigen::Vector3d& m) {
  using namespace blade;
  const double scale = L.max_abs();
  if (!(scale > 0) || !L.is_finite()) throw std::invalid_argument("line_plucker: expected a finite non-zero line");
  const Multivector rest = L - L.grade(3);
  const double tol = 1e-9 * scale;
  if (rest.max_abs() > tol) throw std::invalid_argument("line_plucker: expected a grade-3 OPNS line");
  // up(c) ^ up(c + d) ^ einf = d ^ E + (c ^ d) ^ einf, and d ^ E = -d ^ e0 ^ einf (null basis).
  d[0] = -L[e1 | e0 | einf];
  d[1] = -L[e2 | e0 | einf];
  d[2] = -L[e3 | e0 | einf];
  // (c ^ d) ^ einf: the e_ij ^ einf coefficients; a line has no e_ij ^ e0 and no e123 part.
  const double b12 = L[e1 | e2 | einf], b13 = L[e1 | e3 | einf], b23 = L[e2 | e3 | einf];
  if (std::abs(L[e1 | e2 | e0]) > tol || std::abs(L[e1 | e3 | e0]) > tol || std::abs(L[e2 | e3 | e0]) > tol ||
      std::abs(L[e1 | e2 | e3]) > tol)
    throw std::invalid_argument("line_plucker: not a line up(a) ^ up(b) ^ einf (its moment part is not c ^ d ^ einf)");
  // c ^ d = m3 e12 - m2 e13 + m1 e23 with m = c x d.
  m[0] = b23;
  m[1] = -b13;
  m[2] = b12;
}

}  // namespace cgakin
