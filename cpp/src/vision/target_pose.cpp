// The pose of a target from its image points; see cgakin/vision/target_pose.hpp.
#include "cgakin/vision/target_pose.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "cgakin/geometry/versors.hpp"
#include "cgakin/vision/triangulation.hpp"

namespace cgakin {
namespace {

void check_finite(const double* v, long count, const char* who, const char* what, int per_point) {
  for (long i = 0; i < count; ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string(who) + ": " + what + " contain NaN or infinity (point " +
                                  std::to_string(i / per_point) + ")");
}

// Coincident or collinear object points leave a rotation free (about their line): the
// second singular value of the centred points relative to the first.
void check_spread(const double* xyz, long n, const char* who) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (long i = 0; i < n; ++i) c += Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  c /= double(n);
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) - c;
    S += d * d.transpose();
  }
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S, Eigen::EigenvaluesOnly).eigenvalues();
  // eigenvalues of S are the squared singular values, ascending; their rounding is ~1e-16 of
  // the largest, so the singular values' is ~1e-8: the threshold 1e-6 is above it.
  if (!(ev[2] > 0)) throw std::invalid_argument(std::string(who) + ": the object points coincide (expected a spread target)");
  if (!(std::sqrt(std::max(ev[1], 0.0)) > 1e-6 * std::sqrt(ev[2])))
    throw std::invalid_argument(std::string(who) +
                                ": the object points are collinear (a rotation about their line is free); expected "
                                "at least three points not on one line");
}

void check_input(const double* xyz, const double* uv1, const double* uv2, long n, long min_n, const char* who) {
  if (n < min_n)
    throw std::invalid_argument(std::string(who) + ": expected at least " + std::to_string(min_n) + " points, got " +
                                std::to_string(n));
  check_finite(xyz, 3 * n, who, "object points", 3);
  check_finite(uv1, 2 * n, who, uv2 ? "left pixels" : "pixels", 2);
  if (uv2) check_finite(uv2, 2 * n, who, "right pixels", 2);
  check_spread(xyz, n, who);
}

// Pixels of the points x_cam = R x + t (in front or not) through the camera's K and distortion;
// adds the squared errors to `sum2`, keeps the largest and returns whether all are in front.
bool reprojection(const Camera& cam, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const double* xyz,
                  const double* uv, long n, double& sum2, double& max_px) {
  std::vector<cv::Point3d> p(static_cast<std::size_t>(n));
  bool front = true;
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector3d x = R * Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) + t;
    front = front && x[2] > 0;
    p[std::size_t(i)] = cv::Point3d(x[0], x[1], x[2]);
  }
  std::vector<cv::Point2d> q;
  cv::projectPoints(p, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.K(), cam.distortion(), q);
  for (long i = 0; i < n; ++i) {
    const double du = q[std::size_t(i)].x - uv[2 * i], dv = q[std::size_t(i)].y - uv[2 * i + 1];
    const double e2 = du * du + dv * dv;
    sum2 += e2;
    max_px = std::max(max_px, std::sqrt(e2));
  }
  return front;
}

}  // namespace

const char* to_string(TargetPoseStatus s) noexcept {
  switch (s) {
    case TargetPoseStatus::ok: return "ok";
    case TargetPoseStatus::behind: return "behind";
    case TargetPoseStatus::failed: return "failed";
  }
  return "?";
}

TargetPose target_pose(const Camera& camera, const double* object_xyz, const double* uv, long n) {
  const char* who = "target_pose";
  check_input(object_xyz, uv, nullptr, n, 4, who);
  std::vector<cv::Point3d> obj(static_cast<std::size_t>(n));
  std::vector<cv::Point2d> img(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    obj[std::size_t(i)] = cv::Point3d(object_xyz[3 * i], object_xyz[3 * i + 1], object_xyz[3 * i + 2]);
    img[std::size_t(i)] = cv::Point2d(uv[2 * i], uv[2 * i + 1]);
  }
  TargetPose out;
  cv::Mat rvec, tvec;
  // The closed-form start (SQPnP: any n >= 3, planar or not), then LM on the pixels.
  if (!cv::solvePnP(obj, img, camera.K(), camera.distortion(), rvec, tvec, false, cv::SOLVEPNP_SQPNP)) return out;
  // To convergence in double precision (OpenCV's default stops at FLT_EPSILON).
  cv::solvePnPRefineLM(obj, img, camera.K(), camera.distortion(), rvec, tvec,
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-15));
  cv::Matx33d Rcv;
  cv::Rodrigues(rvec, Rcv);
  Eigen::Matrix3d R;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) R(a, b) = Rcv(a, b);
  const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  if (!R.allFinite() || !t.allFinite()) return out;
  // Rodrigues' matrix is orthonormal to rounding: re-orthonormalize before the motor's 1e-6 check.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R = svd.matrixU() * svd.matrixV().transpose();
  double sum2 = 0;
  out.max_px = 0;
  const bool front = reprojection(camera, R, t, object_xyz, uv, n, sum2, out.max_px);
  out.rms_px = std::sqrt(sum2 / double(n));
  out.pose = rt_to_motor(R, t);
  out.status = front ? TargetPoseStatus::ok : TargetPoseStatus::behind;
  return out;
}

TargetPose target_pose_stereo(const StereoRig& rig, const double* object_xyz, const double* uv_left,
                              const double* uv_right, long n) {
  const char* who = "target_pose_stereo";
  check_input(object_xyz, uv_left, uv_right, n, 3, who);
  std::vector<double> xyz(static_cast<std::size_t>(3 * n)), gap(static_cast<std::size_t>(n)), scratch;
  std::vector<TriangulationStatus> st(static_cast<std::size_t>(n));
  triangulate(rig, uv_left, uv_right, n, xyz.data(), gap.data(), st.data(), &scratch);
  TargetPose out;
  out.max_gap = 0;
  bool front = true;
  // The triangulated points in the left camera's frame, x_l = R_l x + t_l.
  const Camera& L = rig.left();
  Eigen::Matrix3d Rl;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) Rl(a, b) = L.R()(a, b);
  std::vector<Eigen::Vector3d> local(static_cast<std::size_t>(n)), seen(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    if (st[std::size_t(i)] == TriangulationStatus::parallel)
      throw std::invalid_argument(std::string(who) + ": the rays of point " + std::to_string(i) +
                                  " are parallel (no depth): expected a match seen from both cameras");
    front = front && st[std::size_t(i)] == TriangulationStatus::ok;
    out.max_gap = std::max(out.max_gap, gap[std::size_t(i)]);
    local[std::size_t(i)] = Eigen::Vector3d(object_xyz[3 * i], object_xyz[3 * i + 1], object_xyz[3 * i + 2]);
    seen[std::size_t(i)] = Rl * Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) + L.t();
  }
  const Eigen::Matrix4d T = fit_rigid(local.data(), seen.data(), static_cast<int>(n));
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = T.topRightCorner<3, 1>();
  // The right camera sees x_r = R_rel x_l + T_rel.
  const cv::Matx33d Rrel_cv = rig.relative_rotation();
  Eigen::Matrix3d Rrel;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) Rrel(a, b) = Rrel_cv(a, b);
  double sum2 = 0;
  out.max_px = 0;
  front = reprojection(L, R, t, object_xyz, uv_left, n, sum2, out.max_px) && front;
  front = reprojection(rig.right(), Rrel * R, Rrel * t + rig.relative_translation(), object_xyz, uv_right, n, sum2,
                       out.max_px) && front;
  out.rms_px = std::sqrt(sum2 / double(2 * n));
  out.pose = rt_to_motor(R, t);
  out.status = front ? TargetPoseStatus::ok : TargetPoseStatus::behind;
  return out;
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

}  // namespace cgakin
