// The constant-velocity Kalman filter; see cgakin/control/kalman.hpp.
#include "cgakin/control/kalman.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cgakin {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double x) { return std::to_string(x); }

Eigen::Index checked_dims(int dims) {
  if (dims < 1) throw std::invalid_argument("ConstantVelocityKalman: dims must be >= 1, got " + std::to_string(dims));
  return dims;
}

void check_params(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& r, double s0) {
  if (q.size() < 1) throw std::invalid_argument("ConstantVelocityKalman: expected at least 1 dimension, got 0");
  if (q.size() != r.size())
    throw std::invalid_argument("ConstantVelocityKalman: q has " + std::to_string(q.size()) + " dimensions, r " +
                                std::to_string(r.size()) + "; expected the same");
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i]) || q[i] < 0)
      throw std::invalid_argument("ConstantVelocityKalman: q (the acceleration's spectral density) must be finite "
                                  "and >= 0, got " + num(q[i]) + " (dimension " + std::to_string(i) + ")");
    if (!std::isfinite(r[i]) || !(r[i] > 0))
      throw std::invalid_argument("ConstantVelocityKalman: r (the measurement's standard deviation) must be finite "
                                  "and > 0, got " + num(r[i]) + " (dimension " + std::to_string(i) + ")");
  }
  if (std::isnan(s0) || !(s0 > 0))
    throw std::invalid_argument("ConstantVelocityKalman: initial_velocity_std must be > 0 (inf: unknown), got " +
                                num(s0));
}

}  // namespace

ConstantVelocityKalman::ConstantVelocityKalman(int dims, double q, double r, double initial_velocity_std)
    : ConstantVelocityKalman(Eigen::VectorXd::Constant(checked_dims(dims), q),
                             Eigen::VectorXd::Constant(checked_dims(dims), r), initial_velocity_std) {}

ConstantVelocityKalman::ConstantVelocityKalman(const Eigen::Ref<const Eigen::VectorXd>& q,
                                               const Eigen::Ref<const Eigen::VectorXd>& r, double initial_velocity_std)
    : s0_(initial_velocity_std) {
  check_params(q, r, initial_velocity_std);
  q_ = q;
  r_ = r;
  r2_ = r.cwiseProduct(r);
  const Eigen::Index m = q.size();
  x_.resize(m), v_.resize(m), p11_.resize(m), p12_.resize(m), p22_.resize(m), p1_.resize(m), nu_.resize(m);
  reset();
}

void ConstantVelocityKalman::reset() noexcept {
  stage_ = 0;
  delta_ = 0.0;
  nis_ = kNaN;
  x_.setConstant(kNaN);
  v_.setZero();
  p11_.setConstant(kInf), p12_.setZero(), p22_.setConstant(kInf);
  p1_.setConstant(kInf);
  nu_.setConstant(kNaN);
}

void ConstantVelocityKalman::predict(double dt) {
  if (!std::isfinite(dt) || !(dt > 0))
    throw std::invalid_argument("ConstantVelocityKalman.predict: dt must be a finite time > 0, got " + num(dt));
  if (stage_ == 0) return;
  if (stage_ == 1) {  // the velocity is unknown: count the time to the second measurement
    delta_ += dt;
    p11_.setConstant(kInf);
    return;
  }
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  x_ += dt * v_;
  // P = F P F^T + Q with F = [1 dt; 0 1], Q = q [dt^3/3 dt^2/2; dt^2/2 dt]
  for (Eigen::Index i = 0; i < x_.size(); ++i) {
    const double a = p11_[i], b = p12_[i], c = p22_[i], qi = q_[i];
    p11_[i] = a + 2.0 * dt * b + dt2 * c + qi * dt3 / 3.0;
    p12_[i] = b + dt * c + qi * dt2 / 2.0;
    p22_[i] = c + qi * dt;
  }
}

void ConstantVelocityKalman::check_measurement(const Eigen::Ref<const Eigen::VectorXd>& z, const char* who) const {
  if (z.size() != q_.size())
    throw std::invalid_argument(std::string(who) + ": expected a measurement of " + std::to_string(q_.size()) +
                                " values, got " + std::to_string(z.size()));
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (!std::isfinite(z[i]))
      throw std::invalid_argument(std::string(who) + ": the measurement contains NaN or infinity (entry " +
                                  std::to_string(i) + ")");
}

void ConstantVelocityKalman::update(const Eigen::Ref<const Eigen::VectorXd>& z) {
  check_measurement(z, "ConstantVelocityKalman.update");
  const Eigen::Index m = z.size();
  if (stage_ == 0) {
    x_ = z;
    v_.setZero();
    nu_.setConstant(kNaN);
    nis_ = kNaN;
    if (std::isinf(s0_)) {  // diffuse velocity: wait for a second measurement
      stage_ = 1;
      delta_ = 0.0;
      p1_ = r2_;
      p11_ = r2_, p12_.setZero(), p22_.setConstant(kInf);
    } else {  // the ordinary filter from v = 0, P = diag(r^2, s0^2)
      stage_ = 2;
      p11_ = r2_, p12_.setZero(), p22_.setConstant(s0_ * s0_);
    }
    return;
  }
  if (stage_ == 1) {
    nu_.setConstant(kNaN);
    nis_ = kNaN;
    if (delta_ == 0.0) {  // again at the same time: the weighted mean of the positions
      for (Eigen::Index i = 0; i < m; ++i) {
        const double w = p1_[i] + r2_[i];
        x_[i] = (r2_[i] * x_[i] + p1_[i] * z[i]) / w;
        p1_[i] = p1_[i] * r2_[i] / w;
      }
      p11_ = p1_;
      return;
    }
    // The two-point start, the exact limit of the filter with var v -> inf (header comment).
    const double D = delta_;
    for (Eigen::Index i = 0; i < m; ++i) {
      v_[i] = (z[i] - x_[i]) / D;
      x_[i] = z[i];
      p11_[i] = r2_[i];
      p12_[i] = r2_[i] / D;
      p22_[i] = (p1_[i] + r2_[i] + q_[i] * D * D * D / 3.0) / (D * D);
    }
    stage_ = 2;
    return;
  }
  double nis = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double a = p11_[i], b = p12_[i], c = p22_[i];
    const double s = a + r2_[i];  // innovation variance H P H^T + r^2
    const double nu = z[i] - x_[i];
    nu_[i] = nu;
    nis += nu * nu / s;
    x_[i] += a / s * nu;  // K = (p11, p12) / s
    v_[i] += b / s * nu;
    // P = (I - K H) P; p22 as (p11 p22 - p12^2 + p22 r^2) / s, which stays >= 0 for a PSD P
    p11_[i] = a * r2_[i] / s;
    p12_[i] = b * r2_[i] / s;
    p22_[i] = ((a * c - b * b) + c * r2_[i]) / s;
  }
  nis_ = nis;
}

void ConstantVelocityKalman::step(double dt, const Eigen::VectorXd* z) {
  if (z) check_measurement(*z, "ConstantVelocityKalman.step");  // before any change of the state
  predict(dt);
  if (z) update(*z);
}

Eigen::Matrix2d ConstantVelocityKalman::covariance(int i) const {
  if (i < 0 || i >= dims())
    throw std::invalid_argument("ConstantVelocityKalman.covariance: dimension " + std::to_string(i) +
                                " outside [0, " + std::to_string(dims()) + ")");
  Eigen::Matrix2d P;
  P << p11_[i], p12_[i], p12_[i], p22_[i];
  return P;
}

double ConstantVelocityKalman::nis(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  check_measurement(z, "ConstantVelocityKalman.nis");
  if (stage_ != 2) return kNaN;
  double s = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double nu = z[i] - x_[i];
    s += nu * nu / (p11_[i] + r2_[i]);
  }
  return s;
}

ConstantVelocityKalmanState ConstantVelocityKalman::state() const {
  ConstantVelocityKalmanState s;
  s.stage = stage_, s.delta = delta_, s.nis = nis_;
  s.x = x_, s.v = v_, s.p11 = p11_, s.p12 = p12_, s.p22 = p22_, s.p1 = p1_, s.innovation = nu_;
  return s;
}

void ConstantVelocityKalman::set_state(const ConstantVelocityKalmanState& s) {
  const Eigen::Index m = q_.size();
  if (s.stage < 0 || s.stage > 2)
    throw std::invalid_argument("ConstantVelocityKalman.set_state: stage must be 0, 1 or 2, got " +
                                std::to_string(s.stage));
  for (const Eigen::VectorXd* a : {&s.x, &s.v, &s.p11, &s.p12, &s.p22, &s.p1, &s.innovation})
    if (a->size() != m)
      throw std::invalid_argument("ConstantVelocityKalman.set_state: expected vectors of " + std::to_string(m) +
                                  " values, got " + std::to_string(a->size()));
  if (std::isnan(s.delta) || s.delta < 0)
    throw std::invalid_argument("ConstantVelocityKalman.set_state: delta must be >= 0, got " + num(s.delta));
  stage_ = s.stage, delta_ = s.delta, nis_ = s.nis;
  x_ = s.x, v_ = s.v, p11_ = s.p11, p12_ = s.p12, p22_ = s.p22, p1_ = s.p1, nu_ = s.innovation;
}

}  // namespace cgakin
