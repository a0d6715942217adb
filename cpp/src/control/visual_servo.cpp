// Visual servoing of a free camera or a chain; see cgakin/control/visual_servo.hpp.
#include "cgakin/control/visual_servo.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/SVD>

#include "cgakin/control/ibvs.hpp"
#include "cgakin/control/pan_tilt_controller.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"

namespace cgakin {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("VisualServo: " + what); }

std::string num(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

void check_options(const VisualServoOptions& o, std::size_t dof) {
  if (!std::isfinite(o.gain) || !(o.gain > 0)) bad("gain must be finite and > 0, got " + num(o.gain));
  if (!(o.pinv_threshold >= 0 && o.pinv_threshold < 1))
    bad("pinv_threshold must be in [0, 1), got " + num(o.pinv_threshold));
  if (!std::isfinite(o.damping) || o.damping < 0) bad("damping must be finite and >= 0, got " + num(o.damping));
  if (!(o.singular_threshold >= 0 && o.singular_threshold < 1))
    bad("singular_threshold must be in [0, 1), got " + num(o.singular_threshold));
  if (!o.max_rate.empty() && o.max_rate.size() != dof)
    bad("max_rate must have " + std::to_string(dof) + " entries (one per rate) or none, got " +
        std::to_string(o.max_rate.size()));
  for (std::size_t i = 0; i < o.max_rate.size(); ++i)
    if (std::isnan(o.max_rate[i]) || !(o.max_rate[i] > 0))
      bad("max_rate[" + std::to_string(i) + "] must be > 0, got " + num(o.max_rate[i]));
  if (!std::isfinite(o.limit_avoidance_gain) || o.limit_avoidance_gain < 0)
    bad("limit_avoidance_gain must be finite and >= 0, got " + num(o.limit_avoidance_gain));
  if (!(o.limit_avoidance_band >= 0 && o.limit_avoidance_band < 0.5))
    bad("limit_avoidance_band must be in [0, 0.5), got " + num(o.limit_avoidance_band));
  if (o.min_points < 1) bad("min_points must be >= 1, got " + std::to_string(o.min_points));
}

// A motor that moves points rigidly: M ~M = 1 to 1e-9.
void check_unit_motor(const Motor& M, const char* name) {
  for (double c : M.c)
    if (!std::isfinite(c)) bad(std::string(name) + " has a non-finite coefficient");
  const Motor P = M * M.reverse();
  double dev = std::abs(P.c[0] - 1.0);
  for (int i = 1; i < 8; ++i) dev = std::max(dev, std::abs(P.c[i]));
  if (!(dev <= 1e-9)) bad(std::string(name) + " is not a unit motor (|M ~M - 1| = " + num(dev) + ")");
}

// Twist per joint rate of the body point at o (world), in the frame whose world -> frame rotation is R
// (row-major): v_j = R (v_tip,j + w_j x (o - p_tip)), w = R w_j, from the tip's frame Jacobian (eq 72-73).
void body_twists(const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>& frame, const double R[9],
                 const Eigen::Vector3d& o, const Eigen::Vector3d& p_tip, Eigen::MatrixXd& W) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rm(R);
  const Eigen::Vector3d d = o - p_tip;
  for (Eigen::Index j = 0; j < frame.cols(); ++j) {
    const Eigen::Vector3d v = frame.block<3, 1>(0, j), w = frame.block<3, 1>(3, j);
    W.block<3, 1>(0, j) = Rm * (v + w.cross(d));
    W.block<3, 1>(3, j) = Rm * w;
  }
}

}  // namespace

const char* to_string(ServoMount m) noexcept {
  switch (m) {
    case ServoMount::free_camera: return "free_camera";
    case ServoMount::eye_in_hand: return "eye_in_hand";
    case ServoMount::eye_to_hand: return "eye_to_hand";
  }
  return "?";
}

const char* to_string(InteractionChoice c) noexcept {
  switch (c) {
    case InteractionChoice::current: return "current";
    case InteractionChoice::desired: return "desired";
    case InteractionChoice::mean: return "mean";
  }
  return "?";
}

const char* to_string(ServoStatus s) noexcept {
  switch (s) {
    case ServoStatus::tracking: return "tracking";
    case ServoStatus::saturated: return "saturated";
    case ServoStatus::limited: return "limited";
    case ServoStatus::singular: return "singular";
    case ServoStatus::lost_features: return "lost_features";
  }
  return "?";
}

ServoMount servo_mount_from_string(const std::string& s) {
  for (auto m : {ServoMount::free_camera, ServoMount::eye_in_hand, ServoMount::eye_to_hand})
    if (s == to_string(m)) return m;
  throw std::invalid_argument("mount must be 'free_camera', 'eye_in_hand' or 'eye_to_hand', got '" + s + "'");
}

InteractionChoice interaction_choice_from_string(const std::string& s) {
  for (auto c : {InteractionChoice::current, InteractionChoice::desired, InteractionChoice::mean})
    if (s == to_string(c)) return c;
  throw std::invalid_argument("interaction must be 'current', 'desired' or 'mean', got '" + s + "'");
}

void point_feature_rates(const double* points, const double* depths, const double* velocities, std::size_t n,
                         double* rates) {
  for (std::size_t i = 0; i < n; ++i) {
    const double x = points[2 * i], y = points[2 * i + 1], Z = depths[i];
    const double* u = velocities + 3 * i;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(Z) || !(Z > 0) || !std::isfinite(u[0]) ||
        !std::isfinite(u[1]) || !std::isfinite(u[2]))
      throw std::invalid_argument("point_feature_rates: point " + std::to_string(i) +
                                  " must be finite with depth > 0 and a finite velocity");
    rates[2 * i] = (u[0] - x * u[2]) / Z;
    rates[2 * i + 1] = (u[1] - y * u[2]) / Z;
  }
}

Vec6 motor_twist(const Motor& E) {
  // log(E) = B = -1/2 (w3, -w2, w1 | v) in LineBivector coordinates: the rotation about the line
  // (n, m = p x n) by theta is exp(-theta/2 L) (eq 57) with the twist theta (m, n), and the translator
  // by t is exp(-1/2 t einf); both are linear in the twist, so the map is.
  // M and -M are the same rigid motion; the one with a non-negative scalar part has the rotation angle
  // in [0, pi], the shortest screw.
  Motor M = E;
  if (M.c[0] < 0)
    for (double& c : M.c) c = -c;
  const LineBivector B = log(M);
  Vec6 xi;
  xi << -2.0 * B.c[3], -2.0 * B.c[4], -2.0 * B.c[5], -2.0 * B.c[2], 2.0 * B.c[1], -2.0 * B.c[0];
  return xi;
}

Motor twist_motor(const Vec6& xi) noexcept {
  LineBivector B{{-0.5 * xi[5], 0.5 * xi[4], -0.5 * xi[3], -0.5 * xi[0], -0.5 * xi[1], -0.5 * xi[2]}};
  return exp(B);
}

VisualServo::VisualServo(ServoMount mount, Chain chain, const Motor& cam, VisualServoOptions options)
    : mount_(mount), chain_(std::move(chain)), cam_(cam), opt_(std::move(options)) {
  const std::size_t n = dof();
  if (mount_ != ServoMount::free_camera && n == 0) bad("the chain has no joints");
  check_options(opt_, n);
  check_unit_motor(cam_, mount_ == ServoMount::eye_in_hand ? "camera_in_tip" : "camera_in_world");
  max_rate_ = opt_.max_rate.empty() ? std::vector<double>(n, kInf) : opt_.max_rate;
  lower_.assign(n, -kInf);
  upper_.assign(n, kInf);
  if (mount_ != ServoMount::free_camera && opt_.joint_limits)
    for (std::size_t j = 0; j < n; ++j) lower_[j] = chain_.joint(j).lower, upper_[j] = chain_.joint(j).upper;
}

VisualServo VisualServo::free_camera(VisualServoOptions options) {
  return VisualServo(ServoMount::free_camera, Chain({}, Motor::identity()), Motor::identity(), std::move(options));
}
VisualServo VisualServo::eye_in_hand(Chain chain, const Motor& camera_in_tip, VisualServoOptions options) {
  return VisualServo(ServoMount::eye_in_hand, std::move(chain), camera_in_tip, std::move(options));
}
VisualServo VisualServo::eye_to_hand(Chain chain, const Motor& camera_in_world, VisualServoOptions options) {
  return VisualServo(ServoMount::eye_to_hand, std::move(chain), camera_in_world, std::move(options));
}

std::size_t VisualServo::dof() const noexcept { return mount_ == ServoMount::free_camera ? 6 : chain_.dof(); }

VisualServoData VisualServo::make_data(std::size_t n_points) const {
  VisualServoData d;
  const auto nd = static_cast<Eigen::Index>(dof()), rows = static_cast<Eigen::Index>(2 * n_points);
  d.rates = Eigen::VectorXd::Zero(nd);
  d.error = Eigen::VectorXd::Constant(rows, kNaN);
  d.interaction = Eigen::MatrixXd::Zero(rows, 6);
  d.jacobian = Eigen::MatrixXd::Zero(rows, nd);
  d.twist_jacobian = Eigen::MatrixXd::Identity(6, nd);
  d.rhs = Eigen::VectorXd::Zero(rows);
  if (mount_ != ServoMount::free_camera) {
    d.chain.resize(chain_);
    d.frame.resize(6, nd);
  }
  return d;
}

Motor VisualServo::camera_pose(const double* q, std::size_t nq) const {
  switch (mount_) {
    case ServoMount::free_camera:
      if (nq != 0) bad("a free camera has no joints: q must be empty, got " + std::to_string(nq) + " values");
      return Motor::identity();
    case ServoMount::eye_to_hand: chain_.check_q(q, nq); return cam_;
    case ServoMount::eye_in_hand: break;
  }
  return cam_ * tip_motor(chain_, q, nq).reverse();
}

void VisualServo::twist_jacobian(const double* q, std::size_t nq, VisualServoData& data) const {
  const auto nd = static_cast<Eigen::Index>(dof());
  if (data.twist_jacobian.rows() != 6 || data.twist_jacobian.cols() != nd) data.twist_jacobian.resize(6, nd);
  if (mount_ == ServoMount::free_camera) {
    if (nq != 0) bad("a free camera has no joints: q must be empty, got " + std::to_string(nq) + " values");
    data.twist_jacobian.setIdentity();
    return;
  }
  if (data.frame.cols() != nd) data.frame.resize(6, nd);
  data.chain.resize(chain_);
  frame_jacobian(chain_, data.chain, q, nq, data.frame.data());  // checks q, runs forward()
  const Motor C = mount_ == ServoMount::eye_in_hand ? cam_ * data.chain.tip.reverse() : cam_;
  double R[9], t[3];
  kin::motor_rotation(C, R);
  motor_translation(C, t);
  // the camera centre c = -R^T t: the point whose twist the camera (eye-in-hand) or the body at it takes
  const Eigen::Vector3d c(-(R[0] * t[0] + R[3] * t[1] + R[6] * t[2]), -(R[1] * t[0] + R[4] * t[1] + R[7] * t[2]),
                          -(R[2] * t[0] + R[5] * t[1] + R[8] * t[2]));
  body_twists(data.frame, R, c, motor_translation(data.chain.tip), data.twist_jacobian);
}

void VisualServo::prepare(const double* q, std::size_t nq, double dt, VisualServoData& data) const {
  if (!std::isfinite(dt) || !(dt > 0)) bad("dt must be finite and > 0, got " + num(dt));
  twist_jacobian(q, nq, data);
  data.saturated = data.limited = data.singular = false;
  data.damping = 0.0;
}


void VisualServo::ibvs(const double* q, std::size_t nq, const double* points, const double* depths,
                       const double* desired, const double* desired_depths, std::size_t n,
                       const unsigned char* visible, const double* error_rate, double dt,
                       VisualServoData& data) const {
  if (n == 0) bad("ibvs needs at least one point, got 0");
  if (!points || !depths || !desired || !desired_depths) bad("ibvs: points, depths and desired features are required");
  prepare(q, nq, dt, data);
  const auto rows = static_cast<Eigen::Index>(2 * n), nd = static_cast<Eigen::Index>(dof());
  if (data.error.size() != rows) data.error.resize(rows);
  if (data.rhs.size() != rows) data.rhs.resize(rows);
  if (data.interaction.rows() != rows) data.interaction.resize(rows, 6);
  if (data.jacobian.rows() != rows || data.jacobian.cols() != nd) data.jacobian.resize(rows, nd);
  data.interaction.setZero();
  data.rhs.setZero();
  int m = 0;
  double e2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double xd = desired[2 * i], yd = desired[2 * i + 1], Zd = desired_depths[i];
    if (!std::isfinite(xd) || !std::isfinite(yd) || !std::isfinite(Zd) || !(Zd > 0))
      bad("desired point " + std::to_string(i) + " must be finite with depth > 0, got (" + num(xd) + ", " + num(yd) +
          ", Z " + num(Zd) + ")");
    data.error[2 * i] = data.error[2 * i + 1] = kNaN;
    if (visible && !visible[i]) continue;
    const double x = points[2 * i], y = points[2 * i + 1], Z = depths[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(Z) || !(Z > 0))
      bad("visible point " + std::to_string(i) + " must be finite with depth > 0, got (" + num(x) + ", " + num(y) +
          ", Z " + num(Z) + ")");
    double L[12], Ld[12];
    const InteractionChoice c = opt_.interaction;
    if (c != InteractionChoice::desired) point_interaction_matrix(x, y, Z, L);
    if (c != InteractionChoice::current) point_interaction_matrix(xd, yd, Zd, Ld);
    for (int k = 0; k < 12; ++k) {
      const double v = c == InteractionChoice::current ? L[k] : c == InteractionChoice::desired ? Ld[k]
                                                                                                  : 0.5 * (L[k] + Ld[k]);
      data.interaction(static_cast<Eigen::Index>(2 * i) + k / 6, k % 6) = v;
    }
    for (int r = 0; r < 2; ++r) {
      const auto row = static_cast<Eigen::Index>(2 * i + r);
      const double e = (r == 0 ? x - xd : y - yd);
      data.error[row] = e;
      e2 += e * e;
      double rate = 0.0;
      if (error_rate) {
        rate = error_rate[row];
        if (!std::isfinite(rate)) bad("error_rate[" + std::to_string(row) + "] must be finite, got " + num(rate));
      }
      data.rhs[row] = opt_.gain * e + rate;
    }
    ++m;
  }
  data.points = m;
  data.error_norm = std::sqrt(e2);
  // J = sign L W: the features move with the camera's twist (eye-in-hand) or against the body's (eye-to-hand)
  data.jacobian.noalias() = data.interaction * data.twist_jacobian;
  if (mount_ == ServoMount::eye_to_hand) data.jacobian = -data.jacobian;
  if (m < opt_.min_points) {
    data.rates.setZero();
    data.twist.setZero();
    data.rank = 0;
    data.condition = kNaN;
    data.status = ServoStatus::lost_features;
    return;
  }
  solve(data.jacobian, data.rhs, q, dt, data);
}

void VisualServo::pbvs(const double* q, std::size_t nq, const Motor& target_in_camera,
                       const Motor& desired_target_in_camera, const double* error_rate, double dt,
                       VisualServoData& data) const {
  check_unit_motor(target_in_camera, "target_in_camera");
  check_unit_motor(desired_target_in_camera, "desired_target_in_camera");
  prepare(q, nq, dt, data);
  const auto nd = static_cast<Eigen::Index>(dof());
  Motor E;
  if (mount_ == ServoMount::eye_to_hand) {
    // The object frame's error o*Mo (current object coordinates -> desired ones) and the object's twist
    // Jacobian in the object frame at the object origin.
    E = desired_target_in_camera.reverse() * target_in_camera;
    const Motor O = target_in_camera.reverse() * cam_;  // world -> object
    double R[9];
    kin::motor_rotation(O, R);
    const Eigen::Vector3d o = apply_point(cam_.reverse(), motor_translation(target_in_camera));
    body_twists(data.frame, R, o, motor_translation(data.chain.tip), data.twist_jacobian);
  } else {
    E = desired_target_in_camera * target_in_camera.reverse();  // c*Mc: camera -> desired camera
  }
  const Vec6 xi = motor_twist(E);
  if (data.error.size() != 6) data.error.resize(6);
  if (data.rhs.size() != 6) data.rhs.resize(6);
  if (data.jacobian.rows() != 6 || data.jacobian.cols() != nd) data.jacobian.resize(6, nd);
  data.error = xi;
  data.error_norm = xi.norm();
  for (int r = 0; r < 6; ++r) {
    double rate = 0.0;
    if (error_rate) {
      rate = error_rate[r];
      if (!std::isfinite(rate)) bad("error_rate[" + std::to_string(r) + "] must be finite, got " + num(rate));
    }
    data.rhs[r] = opt_.gain * xi[r] + rate;
  }
  data.points = 0;
  data.jacobian = data.twist_jacobian;
  solve(data.jacobian, data.rhs, q, dt, data);
}

void VisualServo::solve(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& rhs,
                        const double* q, double dt, VisualServoData& data) const {
  // One SVD per thread, reused: no allocation while the task's size stays the same.
  thread_local Eigen::JacobiSVD<Eigen::MatrixXd> svd;
  svd.compute(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  const Eigen::Index k = sv.size();
  const double smax = k ? sv[0] : 0.0;
  int rank = 0;
  for (Eigen::Index i = 0; i < k; ++i)
    if (sv[i] > opt_.pinv_threshold * smax && sv[i] > 0) ++rank;
  data.rank = rank;
  data.condition = smax > 0 ? sv[k - 1] / smax : 0.0;
  data.singular = data.condition < opt_.singular_threshold;
  const double lambda = opt_.damping > 0 ? damping_of(data.condition, opt_.damping, opt_.singular_threshold) : 0.0;
  data.damping = lambda;
  // x = J^+ rhs (ViSP's thresholded pseudo-inverse) or the damped sum_i v_i s_i / (s_i^2 + lambda^2) u_i . rhs
  auto& x = data.rates;
  x.setZero();
  const auto& U = svd.matrixU();
  const auto& V = svd.matrixV();
  for (Eigen::Index i = 0; i < k; ++i) {
    const double s = sv[i];
    double f = 0.0;
    if (lambda > 0)
      f = s / (s * s + lambda * lambda);
    else if (i < rank)
      f = 1.0 / s;
    if (f != 0.0) x.noalias() += (f * U.col(i).dot(rhs)) * V.col(i);
  }
  x = -x;
  const std::size_t nd = dof();
  if (mount_ != ServoMount::free_camera && opt_.limit_avoidance_gain > 0) {
    // The secondary task in the null space of J: -k (I - V_r V_r^T) g (header comment).
    Eigen::VectorXd& g = data.secondary;
    if (g.size() != static_cast<Eigen::Index>(nd)) g.resize(static_cast<Eigen::Index>(nd));
    g.setZero();
    for (std::size_t j = 0; j < nd; ++j) {
      const double lo = lower_[j], hi = upper_[j];
      if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
      const double band = opt_.limit_avoidance_band * (hi - lo), a = lo + band, b = hi - band;
      if (q[j] < a) g[static_cast<Eigen::Index>(j)] = q[j] - a;
      else if (q[j] > b) g[static_cast<Eigen::Index>(j)] = q[j] - b;
    }
    for (int i = 0; i < rank; ++i) g.noalias() -= V.col(i).dot(g) * V.col(i);
    x.noalias() -= opt_.limit_avoidance_gain * g;
  }
  static const double zeros[6] = {0, 0, 0, 0, 0, 0};
  const double* q0 = mount_ == ServoMount::free_camera ? zeros : q;
  limit_rates(q0, static_cast<int>(nd), dt, max_rate_.data(), lower_.data(), upper_.data(), x.data(), data.saturated,
              data.limited);
  data.twist.noalias() = data.twist_jacobian * x;
  data.status = data.singular  ? ServoStatus::singular
                : data.limited ? ServoStatus::limited
                : data.saturated ? ServoStatus::saturated
                                 : ServoStatus::tracking;
}

}  // namespace cgakin
