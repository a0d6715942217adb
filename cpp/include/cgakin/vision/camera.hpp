// A calibrated pinhole camera seen as three conformal planes (paper section 7,
// eqs 102-104) and the back-projected ray of a pixel as a CGA line (eqs 153-154).
//
// Conventions (OpenCV's, docs/design.md section 2):
//   * pose (R, t) maps world to camera: x_cam = R x_world + t; the optical
//     centre is c = -R^T t;  the camera looks along its +z axis;
//   * pixels (u, v): origin at the centre of the top-left pixel, u right, v down;
//   * intrinsics K = [fx s cx; 0 fy cy; 0 0 1];
//   * distortion: OpenCV's model with 0, 4, 5 or 8 coefficients
//     (k1 k2 p1 p2 [k3 [k4 k5 k6]]) applied to normalized coordinates,
//     exactly as cv::projectPoints does.  Undistortion goes through
//     cv::undistortPoints with a TermCriteria.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cgakin/algebra/multivector.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

// 3-vectors at the API are Eigen::Vector3d (docs/design.md section 2); K, R and
// pixels keep OpenCV's types (cv::Matx33d, cv::Vec2d), the vision layer's
// matrices.  These convert at the boundary with OpenCV.
[[nodiscard]] inline cv::Vec3d to_cv(const Eigen::Vector3d& v) noexcept { return {v[0], v[1], v[2]}; }
[[nodiscard]] inline Eigen::Vector3d to_eigen(const cv::Vec3d& v) noexcept { return {v[0], v[1], v[2]}; }
/// M v for an OpenCV 3x3 matrix M.
[[nodiscard]] inline Eigen::Vector3d matx_mul(const cv::Matx33d& M, const Eigen::Vector3d& v) noexcept {
  return {M(0, 0) * v[0] + M(0, 1) * v[1] + M(0, 2) * v[2], M(1, 0) * v[0] + M(1, 1) * v[1] + M(1, 2) * v[2],
          M(2, 0) * v[0] + M(2, 1) * v[1] + M(2, 2) * v[2]};
}

/// A back-projected ray in Plücker form: the OPNS line
///   L* = up(c) ^ up(c + d) ^ einf = (c ^ d) ^ einf + d ^ E          (eq 27, 153)
/// through the optical centre c with direction d; its moment is m = c x d.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();     ///< the optical centre c
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< d, world axes (not normalized: the image of z_cam = 1)
};

class Camera {  ///< a calibrated pinhole camera with OpenCV distortion, x_cam = R x + t
 public:
  /// Identity camera: K = I, no distortion, at the origin looking along +z.
  Camera() = default;
  /// From intrinsics, distortion (0, 4, 5 or 8 coefficients) and pose (x_cam = R x + t).
  /// Throws std::invalid_argument for a non-finite or singular K (fx, fy <= 0,
  /// K(2,:) != (0,0,1)), a distortion vector of another length, a non-rotation R
  /// (|R^T R - I| > 1e-6 or det R < 0), or non-positive image size.
  Camera(const cv::Matx33d& K, const std::vector<double>& distortion, const cv::Matx33d& R, const Eigen::Vector3d& t,
         cv::Size image_size = cv::Size(640, 480));
  /// From a 3x4 projection matrix P = lambda K [R | t] (no distortion), decomposed by
  /// cv::decomposeProjectionMatrix and normalized so that K(2,2) = 1, fx, fy > 0
  /// and det R = +1.  Throws std::invalid_argument if the left 3x3 block is singular.
  static Camera from_projection(const cv::Matx34d& P, cv::Size image_size = cv::Size(640, 480));

  [[nodiscard]] const cv::Matx33d& K() const noexcept { return K_; }  ///< intrinsic matrix (px)
  [[nodiscard]] const std::vector<double>& distortion() const noexcept { return dist_; }
  [[nodiscard]] const cv::Matx33d& R() const noexcept { return R_; }
  [[nodiscard]] const Eigen::Vector3d& t() const noexcept { return t_; }
  [[nodiscard]] cv::Size image_size() const noexcept { return size_; }
  [[nodiscard]] bool has_distortion() const noexcept { return has_dist_; }
  /// Optical centre c = -R^T t (world).
  [[nodiscard]] const Eigen::Vector3d& center() const noexcept { return centre_; }
  /// P = K [R | t].
  [[nodiscard]] cv::Matx34d projection_matrix() const noexcept;
  /// The same camera moved: new pose (R, t).
  [[nodiscard]] Camera with_pose(const cv::Matx33d& R, const Eigen::Vector3d& t) const;

  /// The camera as three conformal planes (eq 102): row i of P = (a, b, c, w)
  /// becomes the IPNS plane pi_i = a e1 + b e2 + c e3 - w einf, so that for a
  /// conformal point X = up(x) the inner product is pi_i . X = a x + b y + c z + w
  /// (because x . einf = 0 and e0 . einf = -1, eq 7).
  [[nodiscard]] std::array<Multivector, 3> planes() const;
  /// Pixel of a conformal point by eq (103)-(104): s = (pi1.X / pi3.X, pi2.X / pi3.X).
  /// This is the linear (distortion-free) camera of the paper.  Throws
  /// std::domain_error if X lies in the focal plane (pi3 . X = 0).
  [[nodiscard]] cv::Vec2d project_conformal(const Multivector& X) const;

  /// Pixels of n world points (xyz, n x 3) with distortion, as cv::projectPoints.
  /// Points behind the camera (z_cam <= 0) project to NaN and are flagged 0 in
  /// `in_front` (if given, n entries).  Allocation-free.
  void project(const double* xyz, long n, double* uv, unsigned char* in_front = nullptr) const noexcept;
  /// The visual Jacobian d(u,v)/dx of the distortion-free camera at x (eq 107):
  /// row i is kappa [(pi3.X) n_i - (pi_i.X) n_3] with n_i the normal of pi_i and
  /// kappa = 1/(pi3.X)^2, since pi . dX = n . dx for a point moving along dx.
  /// J is 2x3 row-major.  Throws std::domain_error in the focal plane.
  void projection_jacobian(const Eigen::Vector3d& x, double J[6]) const;

  /// Normalized image coordinates (x/z, y/z) of n pixels: distortion removed by
  /// cv::undistortPoints with a TermCriteria (tight termination: 40 iterations or 1e-12), K^-1
  /// applied directly when there is no distortion.
  void normalize(const double* uv, long n, double* xy) const;
  /// Distortion removed, back in pixels of the ideal pinhole camera K.
  void undistort(const double* uv, long n, double* uv_ideal) const;

  /// Ray of the pixel (u, v): centre c and direction R^T (x_n, y_n, 1).
  [[nodiscard]] Ray ray(double u, double v) const;
  /// The back-projected ray as a CGA line built with the algebra (eq 153):
  /// L* = up(c) ^ up(c + d) ^ einf (OPNS, grade 3).
  [[nodiscard]] Multivector ray_line(double u, double v) const;
  /// Direction d of the ray of a normalized coordinate (x_n, y_n): R^T (x_n, y_n, 1).
  [[nodiscard]] Eigen::Vector3d ray_direction_normalized(double xn, double yn) const noexcept {
    return {R_(0, 0) * xn + R_(1, 0) * yn + R_(2, 0), R_(0, 1) * xn + R_(1, 1) * yn + R_(2, 1),
            R_(0, 2) * xn + R_(1, 2) * yn + R_(2, 2)};
  }

 private:
  void update_cache();
  cv::Matx33d K_ = cv::Matx33d::eye();
  cv::Matx33d Kinv_ = cv::Matx33d::eye();
  std::vector<double> dist_;
  std::array<double, 8> k8_{};  // k1 k2 p1 p2 k3 k4 k5 k6, zero-padded
  bool has_dist_ = false;
  cv::Matx33d R_ = cv::Matx33d::eye();
  Eigen::Vector3d t_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  cv::Size size_{640, 480};
};

/// Direction d and moment m = c x d of an OPNS line L* = up(c) ^ up(c + d) ^ einf,
/// read off its coefficients (d on e_i ^ E, the bivector c ^ d on e_ij ^ einf).
/// Throws std::invalid_argument if L is not such a line (other grades, or the
/// e_ij ^ e+ and e_ij ^ e- parts differ, relative 1e-9).
void line_plucker(const Multivector& L, Eigen::Vector3d& d, Eigen::Vector3d& m);

}  // namespace cgakin
