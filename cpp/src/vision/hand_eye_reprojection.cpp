// Hand-eye refinement by the reprojection error of board corners over all views, and the
// camera poses from corners by cv::solvePnP.
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>

#include "cgakin/vision/hand_eye.hpp"
#include "hand_eye_detail.hpp"

namespace cgakin {

using namespace hand_eye_detail;

namespace {

void check_corners(const std::vector<std::vector<cv::Point2d>>& corners, const std::vector<cv::Point3d>& board,
                   const cv::Matx33d& K, const std::vector<double>& dist, const char* who) {
  if (board.size() < 4)
    throw std::invalid_argument(std::string(who) + ": expected at least 4 board points, got " + std::to_string(board.size()));
  for (const auto& p : board)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw std::invalid_argument(std::string(who) + ": board_points contain NaN or infinity");
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (corners[i].size() != board.size())
      throw std::invalid_argument(std::string(who) + ": corners[" + std::to_string(i) + "] has " +
                                  std::to_string(corners[i].size()) + " points, expected one per board point (" +
                                  std::to_string(board.size()) + ")");
    for (const auto& p : corners[i])
      if (!std::isfinite(p.x) || !std::isfinite(p.y))
        throw std::invalid_argument(std::string(who) + ": corners[" + std::to_string(i) + "] contain NaN or infinity");
  }
  bool finite = true;
  for (double v : K.val) finite = finite && std::isfinite(v);
  for (double v : dist) finite = finite && std::isfinite(v);
  if (!finite || !(K(0, 0) > 0) || !(K(1, 1) > 0) || K(2, 2) != 1.0)
    throw std::invalid_argument(std::string(who) + ": expected finite intrinsics K with fx, fy > 0 and K[2,2] = 1");
  const std::size_t nd = dist.size();
  if (nd != 0 && nd != 4 && nd != 5 && nd != 8)
    throw std::invalid_argument(std::string(who) + ": expected 0, 4, 5 or 8 distortion coefficients, got " +
                                std::to_string(nd));
}

// The reprojection residuals (2 per corner, px) of the predicted camera poses
// C_i = X^-1 Q_i^-1 Y (the chain Q_i X C_i = Y solved for C_i).
Eigen::VectorXd reprojection_residuals(const std::vector<Mat4>& Q, const Mat4& X, const Mat4& Y,
                                       const std::vector<std::vector<cv::Point2d>>& corners,
                                       const std::vector<cv::Point3d>& board, const cv::Matx33d& K,
                                       const std::vector<double>& dist) {
  const std::size_t m = board.size();
  Eigen::VectorXd r(static_cast<Eigen::Index>(2 * m * Q.size()));
  const Mat4 Xi = inverse(X);
  std::vector<cv::Point2d> uv;
  for (std::size_t i = 0; i < Q.size(); ++i) {
    const Mat4 C = Xi * inverse(Q[i]) * Y;
    cv::Matx33d R;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) R(a, b) = C(a, b);
    cv::Vec3d rvec, tvec(C(0, 3), C(1, 3), C(2, 3));
    cv::Rodrigues(R, rvec);
    cv::projectPoints(board, rvec, tvec, K, dist, uv);
    for (std::size_t k = 0; k < m; ++k) {
      r[static_cast<Eigen::Index>(2 * (i * m + k))] = uv[k].x - corners[i][k].x;
      r[static_cast<Eigen::Index>(2 * (i * m + k) + 1)] = uv[k].y - corners[i][k].y;
    }
  }
  return r;
}

}  // namespace

std::vector<Eigen::Matrix4d> board_poses(const std::vector<std::vector<cv::Point2d>>& corners,
                                         const std::vector<cv::Point3d>& board_points, const cv::Matx33d& K,
                                         const std::vector<double>& distortion) {
  check_corners(corners, board_points, K, distortion, "board_poses");
  std::vector<Eigen::Matrix4d> out(corners.size(), Eigen::Matrix4d::Identity());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    cv::Vec3d rvec, tvec;
    if (!cv::solvePnP(board_points, corners[i], K, distortion, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE))
      throw std::invalid_argument("board_poses: cv::solvePnP found no pose for corners[" + std::to_string(i) + "]");
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) out[i](a, b) = R(a, b);
      out[i](a, 3) = tvec[a];
    }
  }
  return out;
}

HandEyeResult refine_hand_eye_reprojection(const HandEyeResult& initial, const std::vector<Eigen::Matrix4d>& robot,
                                           const std::vector<std::vector<cv::Point2d>>& corners,
                                           const std::vector<cv::Point3d>& board, const cv::Matx33d& K,
                                           const std::vector<double>& dist, HandEyeSetup setup, int max_iterations) {
  if (!initial.ok())
    throw std::domain_error(std::string("refine_hand_eye_reprojection: the initial result is not ok (") +
                            hand_eye_status_name(initial.status) + ")");
  if (corners.size() != robot.size())
    throw std::invalid_argument("refine_hand_eye_reprojection: expected one corner set per robot pose, got " +
                                std::to_string(corners.size()) + " and " + std::to_string(robot.size()));
  check_corners(corners, board, K, dist, "refine_hand_eye_reprojection");
  const std::vector<Mat4> Q = chain_robot_side(robot, setup);
  HandEyeResult r = initial;
  // Gauss-Newton / Levenberg-Marquardt on X exp(dx), Y exp(dy) (12 unknowns) with central
  // differences: the residuals are pixels through OpenCV's distortion model.
  double scale = 0;
  for (const auto& p : board) scale = std::max(scale, std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z));
  const double h[2] = {1e-6, 1e-6 * std::max(scale, 1e-300)};
  Eigen::VectorXd res = reprojection_residuals(Q, r.X, r.Y, corners, board, K, dist);
  double f = res.squaredNorm(), lambda = 1e-3;
  r.iterations = 0;
  for (int it = 0; it < max_iterations; ++it, ++r.iterations) {
    Eigen::MatrixXd J(res.size(), 12);
    for (int k = 0; k < 12; ++k) {
      Eigen::Matrix<double, 12, 1> d = Eigen::Matrix<double, 12, 1>::Zero();
      d[k] = h[(k % 6) / 3];
      const auto fp = reprojection_residuals(Q, right_update(r.X, d.head<6>()), right_update(r.Y, d.tail<6>()),
                                             corners, board, K, dist);
      const auto fm = reprojection_residuals(Q, right_update(r.X, -d.head<6>()), right_update(r.Y, -d.tail<6>()),
                                             corners, board, K, dist);
      J.col(k) = (fp - fm) / (2.0 * d[k]);
    }
    const Eigen::Matrix<double, 12, 12> H = J.transpose() * J;
    const Eigen::Matrix<double, 12, 1> g = J.transpose() * res;
    bool accepted = false;
    while (!accepted && lambda < 1e10) {
      const Eigen::Matrix<double, 12, 1> d = lm_step(H, g, lambda);
      const Mat4 Xn = right_update(r.X, d.head<6>()), Yn = right_update(r.Y, d.tail<6>());
      const Eigen::VectorXd rn = reprojection_residuals(Q, Xn, Yn, corners, board, K, dist);
      if (rn.squaredNorm() <= f) {
        const bool done = f - rn.squaredNorm() <= 1e-15 * f;
        r.X = Xn, r.Y = Yn, res = rn, accepted = true, lambda = std::max(lambda * 0.1, 1e-12);
        f = res.squaredNorm();
        if (done) lambda = 1e10;  // converged: stop below
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted || lambda >= 1e10) break;
  }
  r.reprojection_rms = std::sqrt(f / (0.5 * static_cast<double>(res.size())));
  // The pose residuals against the solvePnP poses of the same corners.
  chain_rms(Q, board_poses(corners, board, K, dist), r.X, r.Y, r.rotation_rms, r.translation_rms);
  return r;
}

}  // namespace cgakin
