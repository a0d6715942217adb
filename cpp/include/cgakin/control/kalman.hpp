// A constant-velocity Kalman filter: the motion of a target (a 3-D point, or the
// 2n coordinates of n image features) for the feed-forward of a servo.
//
// Model, per dimension i (independent; m dimensions): state (x_i, v_i),
//   x' = v,  v' = w,  w white noise of spectral density q_i (length^2 / s^3)
// (the continuous white-noise-acceleration model, Bar-Shalom, Li & Kirubarajan,
// "Estimation with Applications to Tracking and Navigation", 2001, sec. 6.2.2),
// discretized exactly over a step T:
//   F = [1 T; 0 1],   Q = q [T^3/3  T^2/2; T^2/2  T],
// measurement z_i = x_i + n_i with n_i white of standard deviation r_i (length).
// The dimensions share nothing but the times, so each has its own 2 x 2
// covariance P_i = [p11 p12; p12 p22] and the filter is m scalar filters; the
// update is the scalar Kalman gain K = P H^T / (H P H^T + r^2), H = [1 0].
//
// Initialization.  The first measurement sets the position (variance r^2).  With
// the default initial_velocity_std = inf the velocity is unknown (a diffuse
// prior) until a second measurement at a later time: then, exactly,
//   x = z2,  v = (z2 - z1) / D,   P = [r^2  r^2/D;  r^2/D  (p1 + r^2 + q D^3/3) / D^2]
// (D the time between them, p1 the variance of z1: r^2, or less after repeated
// measurements at the same time), the limit of the filter with P22 -> inf.  Until
// then velocity() is 0 and the covariance holds infinities.  A finite
// initial_velocity_std s0 starts the ordinary filter at the first measurement
// with v = 0, P = diag(r^2, s0^2).
//
// Steady state.  For a constant step T the gains K = (alpha, beta / T) tend to
// the roots of the Riccati equation, with the tracking index lambda = sqrt(q T^3) / r:
//   w = (lambda + sqrt(lambda^2 / 3 + 16)) / 2,  u = (w - sqrt(w^2 - 4)) / 2,
//   alpha = 1 - u^2,  beta = lambda u
// (tests/cpp/test_control_kalman.cpp derives it; lambda -> inf: alpha -> 1,
// beta -> 3 - sqrt 3).
//
// Gating.  nis(z) is the normalized innovation squared of a measurement,
//   sum_i (z_i - x_i)^2 / (p11_i + r_i^2),
// chi-square with m degrees of freedom for a measurement that fits the model
// (NaN while the velocity is unknown); last_nis() is that of the last update.
//
// Everything after construction is allocation-free (the state lives in vectors
// sized once); bad arguments throw std::invalid_argument naming the value.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace cgakin {

/// The filter's whole state (for copies across a process: pickling).
struct ConstantVelocityKalmanState {
  int stage = 0;        ///< 0 no measurement yet, 1 the position only, 2 position and velocity
  double delta = 0.0;   ///< stage 1: time since the first measurement (s)
  double nis = std::numeric_limits<double>::quiet_NaN();  ///< of the last update
  Eigen::VectorXd x, v, p11, p12, p22;  ///< estimate and covariance per dimension
  Eigen::VectorXd p1;                    ///< stage 1: variance of the first position
  Eigen::VectorXd innovation;            ///< z - x of the last update (NaN if none)
};

/// Constant-velocity Kalman filter on m independent dimensions (see the header comment).
class ConstantVelocityKalman {
 public:
  /// m dimensions with the same q (length^2/s^3, >= 0) and r (length, > 0).
  /// initial_velocity_std (length/s, > 0; inf: unknown, the two-point start).
  ConstantVelocityKalman(int dims, double q, double r,
                         double initial_velocity_std = std::numeric_limits<double>::infinity());
  /// q_i and r_i per dimension (equal sizes >= 1).
  ConstantVelocityKalman(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& r,
                         double initial_velocity_std = std::numeric_limits<double>::infinity());

  /// m, the number of coordinates filtered.
  [[nodiscard]] int dims() const noexcept { return static_cast<int>(q_.size()); }
  [[nodiscard]] const Eigen::VectorXd& process_noise() const noexcept { return q_; }  ///< q_i
  [[nodiscard]] const Eigen::VectorXd& measurement_std() const noexcept { return r_; }  ///< r_i
  /// The velocity's prior standard deviation (length/s; inf: the two-point start).
  [[nodiscard]] double initial_velocity_std() const noexcept { return s0_; }

  /// Time update over dt (s, finite, > 0): x += v dt, P = F P F^T + Q.  Before any
  /// measurement it does nothing; before the second it counts the time.
  void predict(double dt);
  /// Measurement update with z (m values, finite).
  void update(const Eigen::Ref<const Eigen::VectorXd>& z);
  /// predict(dt), then update(*z) unless z is nullptr (a missing measurement: predict only).
  void step(double dt, const Eigen::VectorXd* z);
  /// Forget everything (back to no measurement).
  void reset() noexcept;

  /// 0: no measurement yet; 1: a position, the velocity unknown; 2: both.
  [[nodiscard]] int stage() const noexcept { return stage_; }
  [[nodiscard]] bool has_velocity() const noexcept { return stage_ == 2; }
  /// The estimated position x_i (the first measurement in stage 1; NaN in stage 0).
  [[nodiscard]] const Eigen::VectorXd& position() const noexcept { return x_; }
  /// The estimated velocity v_i (0 before stage 2).
  [[nodiscard]] const Eigen::VectorXd& velocity() const noexcept { return v_; }
  /// P_i of dimension i in [0, m): [[var x, cov], [cov, var v]] (inf where unknown).
  [[nodiscard]] Eigen::Matrix2d covariance(int i) const;
  /// Normalized innovation squared of z against the prediction (NaN before stage 2).
  [[nodiscard]] double nis(const Eigen::Ref<const Eigen::VectorXd>& z) const;
  /// The NIS of the last update (NaN if it initialized the filter or there was none).
  [[nodiscard]] double last_nis() const noexcept { return nis_; }
  /// z - x before the last update (NaN if none or it initialized).
  [[nodiscard]] const Eigen::VectorXd& innovation() const noexcept { return nu_; }

  /// A copy of the whole state; set_state() restores one (sizes must be m, stage 0-2).
  [[nodiscard]] ConstantVelocityKalmanState state() const;
  void set_state(const ConstantVelocityKalmanState& s);

 private:
  void check_measurement(const Eigen::Ref<const Eigen::VectorXd>& z, const char* who) const;
  Eigen::VectorXd q_, r_, r2_;
  double s0_;
  int stage_ = 0;
  double delta_ = 0.0, nis_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd x_, v_, p11_, p12_, p22_, p1_, nu_;
};

}  // namespace cgakin
