// Synthetic hand-eye data with a known X and Y, pose noise, and OpenCV's solvers on the same data.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "cgakin/vision/hand_eye.hpp"

namespace cgakin::hetest {

using Mat4 = Eigen::Matrix4d;

inline Mat4 pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

inline Mat4 inv(const Mat4& T) {
  const Eigen::Matrix3d Rt = T.topLeftCorner<3, 3>().transpose();
  return pose(Rt, -Rt * T.topRightCorner<3, 1>());
}

inline Eigen::Vector3d gauss3(std::mt19937_64& g, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return {n(g), n(g), n(g)};
}

inline Eigen::Matrix3d rot(const Eigen::Vector3d& w) {
  const double a = w.norm();
  return a > 0 ? Eigen::AngleAxisd(a, w / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

inline Eigen::Matrix3d random_rotation(std::mt19937_64& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(g), n(g), n(g), n(g));
  return q.normalized().toRotationMatrix();
}

/// T exp(noise): a rotation by a Gaussian rotation vector (sigma_r rad per axis) and a
/// Gaussian translation (sigma_t per axis), in T's own frame.
inline Mat4 perturbed(const Mat4& T, std::mt19937_64& g, double sigma_r, double sigma_t) {
  return T * pose(rot(gauss3(g, sigma_r)), gauss3(g, sigma_t));
}

struct Data {  ///< a synthetic calibration: truth and (noisy) measurements
  Mat4 X, Y;                          ///< truth (see HandEyeSetup)
  std::vector<Mat4> robot, camera;    ///< measured base_T_tool and camera_T_board
};

/// n views of a board from a camera on the tool (eye in hand) or of a board on the tool
/// from a fixed camera (eye to hand); lengths in units of `scale` (1: metres, 1e3: mm).
/// Each view sees the board about 0.5 m ahead, turned by up to max_turn rad about a random
/// axis; the robot poses follow from the chain (eye in hand P = Y C^-1 X^-1, eye to hand
/// P = X C Y^-1), the board facing the camera if `facing`.  Noise (sigma_r rad, sigma_t
/// length per axis) on every measured pose.
inline Data make_data(std::mt19937_64& g, int n, HandEyeSetup setup, double scale, double sigma_r, double sigma_t,
                      double max_turn = 0.6, bool facing = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Data d;
  d.X = pose(random_rotation(g), scale * Eigen::Vector3d(0.05 * u(g), 0.05 * u(g), 0.1 + 0.05 * u(g)));
  d.Y = pose(random_rotation(g), scale * Eigen::Vector3d(0.6 + 0.1 * u(g), 0.1 * u(g), 0.3 + 0.1 * u(g)));
  // facing: the board's plane faces the camera (its normal along the optical axis) up to max_turn
  const Eigen::Matrix3d R0 = facing ? Eigen::Matrix3d::Identity() : random_rotation(g);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d w(u(g), u(g), u(g));
    const Mat4 C = pose(rot(max_turn * std::abs(u(g)) * w.normalized()) * R0,
                        scale * Eigen::Vector3d(0.1 * u(g), 0.1 * u(g), 0.5 + 0.1 * u(g)));
    const Mat4 P = setup == HandEyeSetup::eye_in_hand ? Mat4(d.Y * inv(C) * inv(d.X)) : Mat4(d.X * C * inv(d.Y));
    d.robot.push_back(sigma_r > 0 || sigma_t > 0 ? perturbed(P, g, sigma_r, sigma_t) : P);
    d.camera.push_back(sigma_r > 0 || sigma_t > 0 ? perturbed(C, g, sigma_r, sigma_t) : C);
  }
  return d;
}

/// The rotation angle between two poses (rad).
inline double rotation_error(const Mat4& a, const Mat4& b) {
  const Eigen::Matrix3d D = a.topLeftCorner<3, 3>().transpose() * b.topLeftCorner<3, 3>();
  return Eigen::AngleAxisd(D).angle();
}
/// The distance between the translations of two poses.
inline double translation_error(const Mat4& a, const Mat4& b) {
  return (a.topRightCorner<3, 1>() - b.topRightCorner<3, 1>()).norm();
}

inline void split(const std::vector<Mat4>& T, std::vector<cv::Mat>& R, std::vector<cv::Mat>& t) {
  R.clear(), t.clear();
  for (const auto& M : T) {
    cv::Mat r(3, 3, CV_64F), v(3, 1, CV_64F);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) r.at<double>(a, b) = M(a, b);
      v.at<double>(a) = M(a, 3);
    }
    R.push_back(r), t.push_back(v);
  }
}

inline Mat4 join(const cv::Mat& R, const cv::Mat& t) {
  Mat4 T = Mat4::Identity();
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) T(a, b) = R.at<double>(a, b);
    T(a, 3) = t.at<double>(a);
  }
  return T;
}

/// X by cv::calibrateHandEye (gripper2base = the robot poses, or their inverses for eye to
/// hand as OpenCV's documentation says; target2cam = the camera poses).
inline Mat4 opencv_hand_eye(const Data& d, HandEyeSetup setup, cv::HandEyeCalibrationMethod method) {
  std::vector<Mat4> robot = d.robot;
  if (setup == HandEyeSetup::eye_to_hand)
    for (auto& P : robot) P = inv(P);
  std::vector<cv::Mat> Rg, tg, Rc, tc;
  split(robot, Rg, tg);
  split(d.camera, Rc, tc);
  cv::Mat R, t;
  cv::calibrateHandEye(Rg, tg, Rc, tc, R, t, method);
  return join(R, t);
}

/// (X, Y) by cv::calibrateRobotWorldHandEye: world2cam = camera poses, base2gripper = the
/// inverse robot poses; X = (gripper2cam)^-1, Y = (base2world)^-1 (eye in hand).
inline void opencv_robot_world(const Data& d, cv::RobotWorldHandEyeCalibrationMethod method, Mat4& X, Mat4& Y) {
  std::vector<Mat4> base2gripper;
  for (const auto& P : d.robot) base2gripper.push_back(inv(P));
  std::vector<cv::Mat> Rw, tw, Rb, tb;
  split(d.camera, Rw, tw);
  split(base2gripper, Rb, tb);
  cv::Mat Rbw, tbw, Rgc, tgc;
  cv::calibrateRobotWorldHandEye(Rw, tw, Rb, tb, Rbw, tbw, Rgc, tgc, method);
  X = inv(join(Rgc, tgc));
  Y = inv(join(Rbw, tbw));
}

}  // namespace cgakin::hetest
