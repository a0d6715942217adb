// Visual servoing of any chain (Chaumette & Hutchinson, "Visual servo control
// I", IEEE RAM 2006; ViSP's vpServo), with the chain's moved joint lines (eq 71).
//
// Three mounts:
//   free_camera  the output is the camera twist (v, w) in the camera frame,
//                as ViSP's vpSimulatorCamera takes it (EYEINHAND_CAMERA);
//   eye_in_hand  the camera is carried by the chain's tip (pose in the tip frame);
//   eye_to_hand  a fixed camera watches points carried by the tip.
// The task Jacobian is J = sign L W: L the interaction matrix of the features,
// W (6 x dof) the twist of the camera frame per joint rate, in the camera frame
// (ViSP's cVe eJe), sign +1 eye-in-hand, -1 eye-to-hand (ViSP's
// signInteractionMatrix).  Column j of W comes from the moved joint line
// L'_j = (n_j, m_j) (Pluecker direction and moment, eq 71): a point at c moves
// with n_j x c + m_j, so
//   W_j = (R_cw (n_j x c + m_j), R_cw n_j),
// with c the camera centre and R_cw the world-to-camera rotation: for the
// eye-in-hand camera the moving camera, for the eye-to-hand camera the body
// point that coincides with the fixed camera centre.  A prismatic joint's line at
// infinity (0, d) gives W_j = (R_cw d, 0).  Free camera: W = I.
//
// IBVS on n image points.  s = (x_1, y_1, ..., x_n, y_n) normalized image
// coordinates, e = s - s*, L stacked from point_interaction_matrix (ibvs.hpp)
// at the current features and depths (current), the desired ones (desired) or
// the mean of the two (mean), as vpServo::CURRENT / DESIRED / MEAN (desired is
// evaluated at each call's s*: ViSP's DESIRED keeps the first call's L unless
// setForceInteractionMatrixComputation(true); the same for a fixed s*).  The law is
//   qdot = -J^+ (gain e + e_rate),
// with J^+ the pseudo-inverse that zeroes singular values below
// pinv_threshold * sigma_max (ViSP's 1e-6), or a damped least-squares inverse
// near singularities (damping > 0), and e_rate the feed-forward estimate of
// de/dt caused by the target's motion (zero for a still target; Chaumette &
// Hutchinson 2006, section V).  Points flagged not visible drop out of the
// stack; below min_points the servo holds (zero rates, status lost_features).
//
// PBVS by motors.  The error is the motor E from the desired camera (eye-to-hand:
// object) frame to the current one, E = M_d^-1 M (section 10's error motor);
// its logarithm is the screw xi = (v, w) with exp(xi) = E in the current frame,
// and the law  V = -(gain xi + xi_rate)  drives the frame along that one screw
// (E(t) = exp(e^(-gain t) xi)).  Joint rates qdot = W^+ V (eye-to-hand: the
// object's twist Jacobian in the object frame).
//
// Limits: the rates are scaled together to |qdot_i| <= max_rate_i (status
// saturated), then clipped so that q + qdot dt stays within the chain's joint
// limits (status limited).  With limit_avoidance_gain > 0 a secondary task
//   qdot += -k (I - J^+ J) g,  g_i = q_i - (the nearer edge of the band
//   [lower + rho range, upper - rho range]) outside the band, else 0
// (the classical gradient projection, ViSP's I - W^+ W operator) pushes joints
// back into the band in the null space of the task, so the task is unchanged.  A near-singular task
// (sigma_min / sigma_max below singular_threshold) is reported as singular.
// step functions are const and write only to VisualServoData: thread-safe per
// data, allocation-free after the data is sized.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/kinematics/chain.hpp"

namespace cgakin {

/// Where the camera is: free (the output is its twist), on the chain's tip, or fixed watching the tip.
enum class ServoMount : std::uint8_t { free_camera = 0, eye_in_hand = 1, eye_to_hand = 2 };
/// Which features the interaction matrix is evaluated at (vpServo::CURRENT / DESIRED / MEAN).
enum class InteractionChoice : std::uint8_t { current = 0, desired = 1, mean = 2 };
/// What a servo step did (the Python status strings).
enum class ServoStatus : std::uint8_t {
  tracking = 0,       ///< the plain law
  saturated = 1,      ///< a rate bound scaled the rates
  limited = 2,        ///< a joint limit clipped a rate
  singular = 3,       ///< the task Jacobian is near singular (sigma_min / sigma_max < singular_threshold)
  lost_features = 4,  ///< fewer than min_points points visible (or no pose): zero rates, hold
};

/// "free_camera", "eye_in_hand", "eye_to_hand".
[[nodiscard]] const char* to_string(ServoMount m) noexcept;
/// "current", "desired", "mean".
[[nodiscard]] const char* to_string(InteractionChoice c) noexcept;
/// "tracking", "saturated", "limited", "singular", "lost_features".
[[nodiscard]] const char* to_string(ServoStatus s) noexcept;
/// Inverses of to_string; std::invalid_argument naming the value otherwise.
[[nodiscard]] ServoMount servo_mount_from_string(const std::string& s);
[[nodiscard]] InteractionChoice interaction_choice_from_string(const std::string& s);

/// Gains and limits of VisualServo.
struct VisualServoOptions {
  double gain = 0.5;  ///< lambda (1/s), > 0
  InteractionChoice interaction = InteractionChoice::current;
  double pinv_threshold = 1e-6;  ///< singular values below it times sigma_max are dropped (ViSP's), in [0, 1)
  /// lambda_max of the damped inverse (units of J's singular values); 0: the plain pseudo-inverse (ViSP's).
  double damping = 0.0;
  /// sigma_min / sigma_max below which the step is `singular` and the damping acts, in [0, 1).
  double singular_threshold = 1e-3;
  /// Bounds on |rate_i| (dof entries; 6 for a free camera), > 0; empty: none.
  std::vector<double> max_rate;
  bool joint_limits = true;  ///< clip the rates at the chain's joint limits (needs dt)
  double limit_avoidance_gain = 0.0;  ///< k of the secondary task, >= 0 (0: off)
  double limit_avoidance_band = 0.1;  ///< rho, fraction of each joint's range, in [0, 0.5)
  int min_points = 3;  ///< fewer visible points: lost_features, >= 1
};

/// Results and workspace of VisualServo's steps (sized by the servo; reusable).
struct VisualServoData {
  Eigen::VectorXd rates;        ///< joint rates (dof) or the camera twist (6, free camera)
  Eigen::VectorXd error;        ///< e = s - s* (2n; NaN rows for points not visible) or the screw xi (6)
  Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();  ///< (v, w) of the camera (object) frame
  Eigen::MatrixXd interaction;  ///< L used (2n x 6; zero rows for points not visible)
  Eigen::MatrixXd jacobian;     ///< task Jacobian J = sign L W (2n x dof; zero rows likewise) or W (6 x dof, PBVS)
  Eigen::MatrixXd twist_jacobian;  ///< W (6 x dof; identity for a free camera)
  ServoStatus status = ServoStatus::lost_features;
  bool saturated = false, limited = false, singular = false;
  int points = 0;       ///< visible points used
  int rank = 0;         ///< rank of J after the threshold
  double condition = std::numeric_limits<double>::quiet_NaN();  ///< sigma_min / sigma_max of J
  double damping = 0.0;  ///< lambda used (0: plain pseudo-inverse)
  double error_norm = std::numeric_limits<double>::quiet_NaN();  ///< |e| of the visible rows (or |xi|)
  // scratch
  ChainData chain;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> frame;  // the tip's frame Jacobian
  Eigen::VectorXd rhs;     // rows
  Eigen::VectorXd secondary;  // dof: the limit-avoidance gradient
};

/// Visual servoing of a free camera or a chain (see the header comment).
class VisualServo {
 public:
  /// A free-flying camera: rates are the camera twist (v, w) in the camera frame.
  static VisualServo free_camera(VisualServoOptions options = {});
  /// A camera on the tip of `chain`, its pose in the tip frame x_cam = R x_tip + t given as the motor
  /// camera_in_tip (tip coordinates -> camera coordinates).
  static VisualServo eye_in_hand(Chain chain, const Motor& camera_in_tip, VisualServoOptions options = {});
  /// A fixed camera with pose camera_in_world (world coordinates -> camera coordinates) watching points
  /// carried by the tip of `chain`.
  static VisualServo eye_to_hand(Chain chain, const Motor& camera_in_world, VisualServoOptions options = {});

  /// Where the camera is.
  [[nodiscard]] ServoMount mount() const noexcept { return mount_; }
  /// The options as given (checked).
  [[nodiscard]] const VisualServoOptions& options() const noexcept { return opt_; }
  /// The chain (no joints for a free camera).
  [[nodiscard]] const Chain& chain() const noexcept { return chain_; }
  /// The camera's mounting motor (camera_in_tip or camera_in_world; identity for a free camera).
  [[nodiscard]] const Motor& camera_motor() const noexcept { return cam_; }
  /// Number of rates: the chain's dof, or 6 for a free camera.
  [[nodiscard]] std::size_t dof() const noexcept;

  /// Data sized for n_points points.
  [[nodiscard]] VisualServoData make_data(std::size_t n_points) const;

  /// The camera's pose at q as the world -> camera motor (x_cam = C x_world): camera_in_tip * tip(q)^-1
  /// eye-in-hand, camera_in_world eye-to-hand, identity for a free camera (nq 0).  q checked
  /// (std::invalid_argument).
  [[nodiscard]] Motor camera_pose(const double* q, std::size_t nq) const;

  /// W at q (6 x dof, row-major) in the camera frame: the twist of the camera frame (eye-in-hand) or of the
  /// tip body at the camera centre (eye-to-hand) per joint rate.  Free camera: identity.
  void twist_jacobian(const double* q, std::size_t nq, VisualServoData& data) const;

  /// One IBVS step.  q (nq = dof; ignored for a free camera: nq 0), points / desired (n x 2, normalized
  /// image coordinates), depths / desired_depths (n, > 0), visible (n flags or nullptr: all), error_rate
  /// (2n: de/dt of the target's motion, or nullptr), dt > 0 (for the joint limits).  Throws
  /// std::invalid_argument naming the value for bad sizes, non-finite visible input, depth <= 0, dt <= 0.
  void ibvs(const double* q, std::size_t nq, const double* points, const double* depths, const double* desired,
            const double* desired_depths, std::size_t n, const unsigned char* visible, const double* error_rate,
            double dt, VisualServoData& data) const;

  /// One PBVS step from the current and desired poses of the target in the camera frame (object -> camera
  /// motors, e.g. from PnP).  eye_in_hand / free camera: E = camera-frame error; eye_to_hand: the object
  /// frame's.  error_rate (6 or nullptr): d xi/dt of the target's motion.  Same errors.
  void pbvs(const double* q, std::size_t nq, const Motor& target_in_camera, const Motor& desired_target_in_camera,
            const double* error_rate, double dt, VisualServoData& data) const;

 private:
  VisualServo(ServoMount mount, Chain chain, const Motor& cam, VisualServoOptions options);
  void solve(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& rhs,
             const double* q, double dt, VisualServoData& data) const;
  void prepare(const double* q, std::size_t nq, double dt, VisualServoData& data) const;
  ServoMount mount_;
  Chain chain_;
  Motor cam_;
  VisualServoOptions opt_;
  std::vector<double> max_rate_, lower_, upper_;
};

/// The feed-forward of ibvs() for a moving target: de/dt of n image points (normalized, n x 2, depths n)
/// whose 3-D points move with velocities (n x 3, in the camera frame) past a still camera,
///   sdot_i = ((u_x - x u_z) / Z, (u_y - y u_z) / Z)
/// (minus the translational columns of L times u: a point moving with u is the camera moving with -u).
/// rates: 2n.  Throws std::invalid_argument for non-finite input or a depth <= 0.
void point_feature_rates(const double* points, const double* depths, const double* velocities, std::size_t n,
                         double* rates);

/// The screw xi = (v, w) of a unit motor E, with exp(xi) = E for the twist (v, w) applied for unit time in
/// E's own frame (v the velocity of the origin, w the angular velocity): the twist form of log(E).
[[nodiscard]] Eigen::Matrix<double, 6, 1> motor_twist(const Motor& E);
/// The motor of the twist (v, w) applied for unit time: the inverse of motor_twist.
[[nodiscard]] Motor twist_motor(const Eigen::Matrix<double, 6, 1>& xi) noexcept;

}  // namespace cgakin
