// Hand-eye calibration by motors (Bayro-Corrochano, Daniilidis & Sommer, "Motor
// algebra for 3D kinematics: the case of the hand-eye calibration", JMIV 2000;
// Daniilidis, "Hand-eye calibration using dual quaternions", IJRR 1999).
//
// Inputs are 4x4 rigid poses: robot poses P_i = base_T_tool (x_base = P_i x_tool) and
// camera poses C_i = camera_T_board (the board in the camera frame, as cv::solvePnP
// gives).  Both setups reduce to one closed chain with two unknown motions X, Y:
//   eye in hand (camera on the tool):   P_i   X C_i = Y,  X = tool_T_camera, Y = base_T_board
//   eye to hand (camera fixed):         P_i^-1 X C_i = Y,  X = base_T_camera, Y = tool_T_board
// so that for two views i, j the motions A = Q_j^-1 Q_i (Q_i = P_i or P_i^-1) and
// B = C_j C_i^-1 satisfy AX = XB, and the chain itself is AX = ZB (Z = Y, the
// robot-world-hand-eye problem of cv::calibrateRobotWorldHandEye).
//
// The linear solution: the screw axes of A and B, as lines, are carried into one
// another by the motor of X, L_A = X L_B ~X (JMIV 2000, the motor form of the screw
// congruence; Daniilidis 1999, a = q b q-bar for dual quaternions), i.e.
// L_A X - X L_B = 0, linear in the 8 motor coefficients.  Stacked over all motion pairs
// and solved by SVD (the normal matrix's eigenvectors), its 2-D null space holds X; the
// combination with a unit rotor and a rigid motor (Daniilidis 1999's two quadratic
// constraints q.q = 1, q.q' = 0) is X.  Y is then the mean of the chain.  A Levenberg-Marquardt refinement of the pose residuals
// Y^-1 Q_i X C_i (X and Y unknown) follows, and, given board corners and intrinsics, one
// of the reprojection error of the corners over all views.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cgakin/algebra/layer.hpp"
#include "cgakin/algebra/motor.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

/// Where the camera is: on the tool (AX = XB with X = tool_T_camera) or fixed beside the robot.
enum class HandEyeSetup {
  eye_in_hand,  ///< camera on the tool, board fixed: X = tool_T_camera, Y = base_T_board
  eye_to_hand   ///< camera fixed, board on the tool: X = base_T_camera, Y = tool_T_board
};

/// The verdict of a hand-eye calibration: ok, or which motion is missing.
enum class HandEyeStatus {
  ok,             ///< X and Y solved
  too_few_poses,  ///< fewer than 3 poses: fewer than 2 motions
  no_rotation,    ///< every motion is (almost) a pure translation: the rotation axes are unknown
  parallel_axes   ///< all rotations are about parallel axes: X's translation along them is unknown
};

/// "ok", "too_few_poses", "no_rotation" or "parallel_axes".
[[nodiscard]] const char* hand_eye_status_name(HandEyeStatus s) noexcept;

struct HandEyeOptions {  ///< settings of hand_eye
  /// Motions turning by less than this (rad) count as pure translations: their axes are unknown.
  double min_angle = 0.05;
  /// Two rotation axes closer than this angle (rad) count as parallel.
  double min_axis_angle = 0.05;
  bool refine = true;     ///< run the Levenberg-Marquardt refinement of the pose residuals
  int max_iterations = 50;  ///< of each refinement
};

struct HandEyeResult {  ///< the result of hand_eye and its refinements
  HandEyeStatus status = HandEyeStatus::too_few_poses;  ///< ok, or which motion is missing
  std::string message;  ///< the verdict in words: what to add when not ok
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();  ///< the hand-eye pose (see HandEyeSetup); identity unless ok
  Eigen::Matrix4d Y = Eigen::Matrix4d::Identity();  ///< the other end of the chain (see HandEyeSetup)
  Eigen::Matrix4d X_linear = Eigen::Matrix4d::Identity();  ///< X of the linear (SVD) solution
  double rotation_rms = 0;     ///< RMS rotation residual of the chain Y^-1 Q_i X C_i, rad
  double translation_rms = 0;  ///< RMS translation residual of the chain, input length units
  double reprojection_rms = -1;  ///< RMS distance of the reprojected corners in px; -1 when not computed
  /// Conditioning of the motion set: sigma_1 / sigma_6 of the stacked linear system (the
  /// null space is sigma_7, sigma_8); large means nearly degenerate motions.
  double condition = 0;
  /// The largest angle (rad) between two rotation axes of the motions: the spread that fixes X.
  double axis_spread = 0;
  int motions = 0;        ///< motion pairs used by the linear solution
  int iterations = 0;     ///< Levenberg-Marquardt iterations of the last refinement
  /// status == ok.
  [[nodiscard]] bool ok() const noexcept { return status == HandEyeStatus::ok; }
};

/// The motor formulation's linear solution: X from motion pairs (A_k, B_k) with A_k X = X B_k,
/// as unit motors (the screw-axis congruence L_A X = X L_B, solved as Daniilidis 1999 does).
/// Returns the status (ok; no_rotation or parallel_axes for degenerate pairs; too_few_poses
/// for fewer than 2) and sets X, message, condition, axis_spread and motions of `out`.
/// Throws std::invalid_argument if a motor is not a unit rigid motor.
HandEyeStatus hand_eye_motors(const std::vector<Motor>& A, const std::vector<Motor>& B, HandEyeResult& out,
                              const HandEyeOptions& options = {});

/// Hand-eye calibration from N robot poses (base_T_tool) and N camera poses (camera_T_board).
/// Throws std::invalid_argument for mismatched counts, non-finite or non-rigid matrices (naming
/// the pose); a degenerate motion set is a status with a message, never a wrong X.
[[nodiscard]] HandEyeResult hand_eye(const std::vector<Eigen::Matrix4d>& robot,
                                     const std::vector<Eigen::Matrix4d>& camera,
                                     HandEyeSetup setup = HandEyeSetup::eye_in_hand,
                                     const HandEyeOptions& options = {});

/// The robot-world-hand-eye problem AX = ZB of cv::calibrateRobotWorldHandEye, in hand_eye's
/// terms: robot poses base_T_tool, camera poses camera_T_world (the board is the world).
/// Returns X = tool_T_camera and Y = base_T_world, both refined together.
[[nodiscard]] HandEyeResult robot_world_hand_eye(const std::vector<Eigen::Matrix4d>& robot,
                                                 const std::vector<Eigen::Matrix4d>& camera,
                                                 const HandEyeOptions& options = {});

/// Refine X and Y of an ok result by the reprojection error of board corners over all views:
/// corners[i] are the pixels of board_points in view i (OpenCV's conventions, K and distortion
/// as in cv::projectPoints).  Sets reprojection_rms and the pose residuals.  Throws
/// std::invalid_argument for mismatched counts or shapes, std::domain_error if `initial` is not ok.
[[nodiscard]] HandEyeResult refine_hand_eye_reprojection(
    const HandEyeResult& initial, const std::vector<Eigen::Matrix4d>& robot,
    const std::vector<std::vector<cv::Point2d>>& corners, const std::vector<cv::Point3d>& board_points,
    const cv::Matx33d& K, const std::vector<double>& distortion, HandEyeSetup setup = HandEyeSetup::eye_in_hand,
    int max_iterations = 50);

/// Camera poses camera_T_board from corner pixels by cv::solvePnP (SOLVEPNP_ITERATIVE), one per view.
/// Throws std::invalid_argument for fewer than 4 points or mismatched counts.
[[nodiscard]] std::vector<Eigen::Matrix4d> board_poses(const std::vector<std::vector<cv::Point2d>>& corners,
                                                       const std::vector<cv::Point3d>& board_points,
                                                       const cv::Matx33d& K, const std::vector<double>& distortion);

/// The rigid-pose check of the inputs: finite, last row (0 0 0 1), R^T R = 1 and det R = +1 to
/// 1e-6.  Throws std::invalid_argument naming `what` (e.g. "robot[3]") and the defect.
void check_rigid_pose(const Eigen::Matrix4d& T, const std::string& what);

}  // namespace cgakin
