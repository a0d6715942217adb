// The pan-tilt head: forward kinematics by motors and IK by spheres (section 7.1,
// eqs 114-118).  See cgakin/ik/pan_tilt.hpp for the conventions.
//
// Closed form of the steps, in the plane pi_1 = l_y ^ p_t (116) with meridian
// coordinates (s, y - h) about the tilt centre p1, s along the horizontal
// direction u of the branch (u towards p_t for the front branch, away for the back):
//   step 1  P_p2 = S_1 ^ pi_1 ^ S_2 (116): the camera p2 = d2 (sin t, cos t) on S_1
//           with p_t - p2 = d3 (cos t, -sin t) on S_2, d3^2 = D^2 - d2^2 (115);
//   step 2  l_2 = p1 -> p2, pi_2* = l_y* ^ e3 (117);
//   step 3  (118) signed: pan = atan2 of u against pi_2's normal e1 (+pi for the back
//           branch); tilt = the signed angle from l_y to l_2 (118 prints l_1*, but the
//           line built in step 2 is l_2*).  Solving the 2x2 rotation above:
//           cos t = (d3 T_s + d2 T_y) / D^2, sin t = (d2 T_s - d3 T_y) / D^2.
#include "cgakin/ik/pan_tilt.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/geometry/entities.hpp"
#include "cgakin/ik/tolerances.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/numeric/angles.hpp"
#include "pair_points.hpp"

namespace cgakin {

using numeric::wrap_angle;

namespace {
constexpr double kPi = numeric::pi;
inline double norm2d(double a, double b) noexcept { return std::sqrt(a * a + b * b); }
}  // namespace

std::array<double, 2> PanTilt::default_lower() noexcept { return {-kPi, -kPi / 2}; }
std::array<double, 2> PanTilt::default_upper() noexcept { return {kPi, kPi / 2}; }

PanTilt::PanTilt(double h, double d2, std::array<double, 2> lower, std::array<double, 2> upper)
    : h_(h), d2_(d2), lower_(lower), upper_(upper) {
  if (!std::isfinite(h)) throw std::invalid_argument("PanTilt: h must be finite, got " + std::to_string(h));
  if (!std::isfinite(d2) || d2 < 0)
    throw std::invalid_argument("PanTilt: d2 must be a finite length >= 0, got " + std::to_string(d2));
  for (int i = 0; i < 2; ++i)
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || lower[i] > upper[i])
      throw std::invalid_argument("PanTilt: joint " + std::to_string(i + 1) + " limits must be finite with lower <= upper");
  const Eigen::Vector3d o(0, 0, 0), p1(0, h, 0), ey(0, 1, 0), ex(1, 0, 0);
  lines_ = {kin::line_bivector(o, ey), kin::line_bivector(p1, ex)};
  // Home camera frame at p2 = p1 + d2 e2: x = -e1 (right), y = -e2 (down), z = e3 (optical
  // axis); the rotation's columns are x, y, z (row-major below).
  const double R[9] = {-1, 0, 0, 0, -1, 0, 0, 0, 1};
  home_ = kin::motor_from_rotation_translation(R, Eigen::Vector3d(0, h + d2, 0));
  chain_ = std::make_shared<const Chain>(chain_from_lines({lines_[0], lines_[1]}, home_,
                                                          {JointType::revolute, JointType::revolute}, {"pan", "tilt"},
                                                          {lower_[0], lower_[1]}, {upper_[0], upper_[1]}, "base", "camera"));
}

Motor PanTilt::fk_motor(const double q[2]) const noexcept {
  return motor_exp(lines_[0], q[0]) * motor_exp(lines_[1], q[1]);
}

void PanTilt::fk(const double q[2], double pose[16]) const noexcept { kin::motor_to_matrix(fk_motor(q) * home_, pose); }

void PanTilt::ik(const Eigen::Vector3d& ptv, PanTiltResult& out) const {
  const double* pt = ptv.data();
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(pt[i]))
      throw std::invalid_argument("PanTilt.ik: target contains NaN or infinity (entry " + std::to_string(i) + ")");
  out.count = 0;
  const double scale = std::abs(h_) + d2_ + std::abs(pt[0]) + std::abs(pt[1]) + std::abs(pt[2]) + 1e-300;
  double rho = norm2d(pt[0], pt[2]);
  const double Ty = pt[1] - h_;
  const double D2 = rho * rho + Ty * Ty;
  if (!std::isfinite(D2))  // |p_t - p1|^2 overflows: no verdict can be computed (never a wrong one)
    throw std::invalid_argument("PanTilt.ik: target too far, |p_t - p1|^2 overflows");
  const double tol = ik_tol::on_axis_rel * scale;
  // (115): d3^2 = D^2 - d2^2; D < d2 means p_t is inside S_1: no tangent from p_t.
  double d3sq = D2 - d2_ * d2_;
  if (d3sq < -2.0 * tol * scale || D2 <= 0.0) {
    out.reach = Reach::unreachable;
    out.reason = ReachReason::behind_or_inside_sphere;
    return;
  }
  const bool tangent = d3sq <= 2.0 * tol * scale;
  const double d3 = tangent ? 0.0 : std::sqrt(d3sq);
  double pan_front;
  const bool on_axis = rho <= ik_tol::on_axis_rel * scale;
  if (on_axis) {
    rho = 0.0;
    pan_front = 0.0;  // pi_1 = l_y ^ p_t undefined: default pi_1 = pi_2 (pan 0)
  } else {
    pan_front = numeric::fast_atan2(pt[0], pt[2]);  // u = R_y(pan) e3 = (sin, 0, cos)
  }
  for (int b = 0; b < 2; ++b) {
    const double Ts = b ? -rho : rho;
    const double tilt = numeric::fast_atan2(d2_ * Ts - d3 * Ty, d3 * Ts + d2_ * Ty);
    const double pan = b ? wrap_angle(pan_front + kPi) : pan_front;
    out.q[out.count] = {pan, tilt};
    out.branch[out.count] = b ? pan_tilt_branch::back : 0u;
    bool ok = true;
    for (int j = 0; j < 2; ++j) {
      double& a = out.q[out.count][j];
      if (a >= lower_[j] && a <= upper_[j]) continue;
      if (a - 2 * kPi >= lower_[j] && a - 2 * kPi <= upper_[j])
        a -= 2 * kPi;
      else if (a + 2 * kPi >= lower_[j] && a + 2 * kPi <= upper_[j])
        a += 2 * kPi;
      else
        ok = false;
    }
    out.within_limits[out.count] = ok;
    ++out.count;
  }
  if (on_axis) {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::target_on_base_axis;
  } else if (tangent) {
    out.reach = Reach::tangent;
    out.reason = ReachReason::behind_or_inside_sphere;
  } else {
    out.reach = Reach::circle;
    out.reason = ReachReason::fixates_target;
  }
}

PanTiltEntities PanTilt::entities(const Eigen::Vector3d& pt, unsigned bits) const {
  using basis::einf;
  if (!pt.allFinite()) throw std::invalid_argument("PanTilt.entities: target contains NaN or infinity");
  PanTiltEntities E;
  const Eigen::Vector3d p1(0, h_, 0);
  const double D2 = (pt - p1).squaredNorm();
  const double d3sq = D2 - d2_ * d2_;
  if (d3sq <= 0) throw std::domain_error("PanTilt.entities: the target is not outside S_1");
  E.S_1 = sphere(p1, d2_);                                  // (114)
  E.S_2 = sphere(pt, std::sqrt(d3sq));                      // (115)
  const Multivector ly_star = up(0, 0, 0) ^ up(0, 1, 0) ^ einf;  // l_y* = p0 ^ p1 ^ einf (a point pair on l_y)
  const Multivector pi1_star = ly_star ^ up(pt);            // (116)
  if (pi1_star.max_abs() <= ik_tol::entity_flat_rel) throw std::domain_error("PanTilt.entities: target on the pan axis, pi_1 undefined");
  E.pi_1 = to_ipns(pi1_star);                     // IPNS plane, so that the meet is an outer product
  E.P_p2 = E.S_1 ^ E.pi_1 ^ E.S_2;                 // (116)
  Eigen::Vector3d a, b;
  if (!ik_detail::pair_points(E.P_p2, a, b, ClassifyTolerance{ClassifyTolerance{}.flat, ik_tol::entity_camera_radius}))
    throw std::domain_error("PanTilt.entities: P_p2 imaginary");
  // front branch: in pi_1 with s towards p_t, the optical axis p_t - p2 is l_2 turned clockwise
  const double rho = norm2d(pt[0], pt[2]), ux = pt[0] / rho, uz = pt[2] / rho;
  auto cross2 = [&](const Eigen::Vector3d& p) {
    const double ls = p[0] * ux + p[2] * uz, ly = p[1] - h_;
    const double as = rho - ls, ay = pt[1] - p[1];
    return ls * ay - ly * as;
  };
  const bool a_front = cross2(a) < cross2(b);
  const bool want_front = !(bits & pan_tilt_branch::back);
  E.p2 = (a_front == want_front) ? a : b;
  E.l_2s = up(p1) ^ up(E.p2) ^ einf;  // (117)
  E.pi_2s = ly_star ^ basis::e3;      // (117)
  return E;
}

}  // namespace cgakin
